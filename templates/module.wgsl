{% if let Some(path) = import_path %}#define_import_path {{ path }}

{% endif -%}
{% for line in header %}// {{ line }}
{% endfor %}
{%- for native in natives %}
{{ native }}
{%- endfor %}
{%- for f in functions %}
// {{ f.doc }}
fn {{ f.name }}({{ f.params }}) -> {{ f.result }} {
{%- for s in f.statements %}
    let {{ s.name }} = {{ s.value }};
{%- endfor %}
    return {{ f.returned }};
}
{% endfor %}
{%- if let Some(light_loop) = light_loop %}
{{ light_loop }}
{%- endif %}
{%- if !kernels.is_empty() %}
// Batch kernels: record r of {{ globals.input }} holds the parameters of one
// call, flattened, and zeros up to a whole vec4; the result goes to record r
// of {{ globals.output }}, the same way. Whole vec4s: a driver compiles one
// access per four floats in a fraction of the time of one per float.
struct {{ globals.batch_type }} {
    count: u32,
}

@group(0) @binding(0) var<storage, read> {{ globals.input }}: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> {{ globals.output }}: array<vec4<f32>>;
@group(0) @binding(2) var<uniform> {{ globals.batch }}: {{ globals.batch_type }};
{% for k in kernels %}
@compute @workgroup_size({{ workgroup_size }})
fn {{ k.name }}(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let record = id.x + id.y * groups.x * {{ workgroup_size }}u;
    if (record >= {{ globals.batch }}.count) {
        return;
    }
    let src = record * {{ k.input_vec4s }}u;
    let dst = record * {{ k.output_vec4s }}u;
{%- for i in 0..k.input_vec4s %}
    let q{{ i }} = {{ globals.input }}[src + {{ i }}u];
{%- endfor %}
    let result = {{ k.function }}({{ k.args }});
{%- for store in k.stores %}
    {{ globals.output }}[dst + {{ loop.index0 }}u] = vec4<f32>({{ store }});
{%- endfor %}
}
{% endfor %}
{%- endif %}
