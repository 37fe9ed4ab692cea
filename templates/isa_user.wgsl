{{ include }}
// A pass as users write it: a loop over a uniform array of sphere lights,
// and the probe {{ shape.probe.description() }}, the environment {% if shape.environment_first %}before{% else %}after{% endif %} the lights.
struct SphereLight { position: vec3<f32>, radius: f32, radiance: vec3<f32> }
@group(0) @binding(0) var<storage, read> gbuffer: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> color: array<vec4<f32>>;
@group(0) @binding(2) var<uniform> probe: array<{% if shape.probe.is_vec3() %}vec3<f32>{% else %}vec4<f32>{% endif %}, {{ shape.coefficients }}>;
@group(0) @binding(3) var<uniform> lights: array<SphereLight, {{ shape.lights }}>;

fn environment(point: array<f32, {{ shape.point_size }}>) -> vec3<f32> {
{%- match shape.probe %}
{%- when UserProbe::CopyLoop %}
    var environment: array<vec3<f32>, {{ shape.coefficients }}>;
    for (var i = 0u; i < {{ shape.coefficients }}u; i++) {
        environment[i] = probe[i].xyz;
    }
    return {{ shape.prefix }}environment_light(point, environment);
{%- when UserProbe::Vec3 %}
    return {{ shape.prefix }}environment_light(point, probe);
{%- when UserProbe::Padded %}
    return {{ shape.prefix }}environment_light_padded(point, probe);
{%- endmatch %}
}

fn shade_pixel(p: vec3<f32>, n: vec3<f32>, view: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    let r = reflect(-view, n);
    let point = {{ shape.prefix }}shading_point(n, r, 64.0, albedo, 0.3);
    var radiance = vec3<f32>(0.0);
{%- if shape.environment_first %}
    radiance += environment(point);
{%- endif %}
    for (var i = 0u; i < {{ shape.lights }}u; i++) {
        let to_light = lights[i].position - p;
        let distance = length(to_light);
        let sin_half = lights[i].radius / distance;
        let cos_half = sqrt(1.0 - sin_half * sin_half);
        radiance += {{ shape.prefix }}sphere_light(point, to_light / distance, cos_half, lights[i].radiance);
    }
{%- if !shape.environment_first %}
    radiance += environment(point);
{%- endif %}
    return radiance;
}

@compute @workgroup_size({{ shape.workgroup_size }})
fn {{ shape.entry_point }}(@builtin(global_invocation_id) id: vec3<u32>) {
    let at = id.x * 3u;
    let albedo = vec3<f32>(gbuffer[at].w, gbuffer[at + 1u].w, gbuffer[at + 2u].w);
    color[id.x] = vec4<f32>(shade_pixel(gbuffer[at].xyz, gbuffer[at + 1u].xyz, gbuffer[at + 2u].xyz, albedo), 1.0);
}
