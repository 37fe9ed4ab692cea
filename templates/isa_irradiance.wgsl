{{ include }}
// A G-buffer pass of diffuse lighting by an RGB SH probe: per pixel, the
// normal and albedo from a storage buffer, the probe from a uniform buffer,
// albedo × max(irradiance, 0) out. Irradiance: {{ shape.form_name }}.
@group(0) @binding(0) var<storage, read> gbuffer: array<f32>;
@group(0) @binding(1) var<storage, read_write> color: array<vec4<f32>>;
@group(0) @binding(2) var<uniform> probe: array<vec4<f32>, {{ shape.probe_vec4s }}>;

@compute @workgroup_size({{ shape.workgroup_size }})
fn {{ shape.entry_point }}(@builtin(global_invocation_id) id: vec3<u32>) {
    let p = id.x * 6u;
    let n = vec3<f32>(gbuffer[p], gbuffer[p + 1u], gbuffer[p + 2u]);
    let albedo = vec3<f32>(gbuffer[p + 3u], gbuffer[p + 4u], gbuffer[p + 5u]);
{%- if shape.form == "none" %}
    let radiance = albedo;
{%- else if shape.form == "filament" %}
    // Filament's irradianceSH: coefficients pre-scaled on the CPU.
    var e = probe[0].xyz + probe[1].xyz * n.y + probe[2].xyz * n.z + probe[3].xyz * n.x;
{%- if shape.coefficients > 4 %}
    e += probe[4].xyz * (n.y * n.x) + probe[5].xyz * (n.y * n.z) + probe[6].xyz * (3.0 * n.z * n.z - 1.0)
        + probe[7].xyz * (n.z * n.x) + probe[8].xyz * (n.x * n.x - n.y * n.y);
{%- endif %}
    let radiance = albedo * max(e, vec3<f32>(0.0));
{%- else if shape.form == "threejs" %}
    // three.js's shGetIrradianceAt: plain coefficients, the constants here.
    var e = probe[0].xyz * 0.886227 + probe[1].xyz * (2.0 * 0.511664 * n.y)
        + probe[2].xyz * (2.0 * 0.511664 * n.z) + probe[3].xyz * (2.0 * 0.511664 * n.x);
{%- if shape.coefficients > 4 %}
    e += probe[4].xyz * (2.0 * 0.429043 * n.x * n.y) + probe[5].xyz * (2.0 * 0.429043 * n.y * n.z)
        + probe[6].xyz * (0.743125 * n.z * n.z - 0.247708) + probe[7].xyz * (2.0 * 0.429043 * n.x * n.z)
        + probe[8].xyz * (0.429043 * (n.x * n.x - n.y * n.y));
{%- endif %}
    let radiance = albedo * 0.31830987 * max(e, vec3<f32>(0.0));
{%- else if shape.form == "prescaled" %}
    // The pre-scaled probe, packed four floats to a vec4.
    let radiance = albedo * max({{ shape.prefix }}irradiance_prescaled_rgb(probe, n), vec3<f32>(0.0));
{%- else %}
    let l = array<vec3<f32>, {{ shape.coefficients }}>(
{%- for i in 0..shape.coefficients %}probe[{{ i }}].xyz{% if i + 1 < shape.coefficients %}, {% endif %}{% endfor -%}
    );
    let radiance = max({{ shape.prefix }}shade_rgb(l, n, albedo), vec3<f32>(0.0));
{%- endif %}
    color[id.x] = vec4<f32>(radiance, 1.0);
}
