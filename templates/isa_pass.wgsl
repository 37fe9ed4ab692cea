{{ include }}
// An engine's G-buffer pass: per pixel, position, normal, reflection,
// exponent, albedo and specular from a storage buffer; the sphere lights
// {%- if shape.probe %} and an RGB probe{% endif %} from a uniform buffer.
struct PassLight {
    position_radius: vec4<f32>,
    radiance: vec4<f32>,
}

struct PassScene {
    lights: array<PassLight, {{ shape.lights }}>,
{%- if shape.probe %}
    probe: array<vec4<f32>, {{ shape.coefficients }}>,
{%- endif %}
}

@group(0) @binding(0) var<storage, read> gbuffer: array<f32>;
@group(0) @binding(1) var<storage, read_write> color: array<vec4<f32>>;
@group(0) @binding(2) var<uniform> scene: PassScene;

fn pass_sphere(point: array<f32, {{ shape.point_size }}>, position: vec3<f32>, light: PassLight) -> vec3<f32> {
    let to_light = light.position_radius.xyz - position;
    let distance = length(to_light);
    let sin_half = min(light.position_radius.w / distance, 1.0);
    return {{ shape.prefix }}sphere_light(point, to_light / distance, sqrt(1.0 - sin_half * sin_half), light.radiance.xyz);
}

@compute @workgroup_size({{ shape.workgroup_size }})
fn {{ shape.entry_point }}(@builtin(global_invocation_id) id: vec3<u32>) {
    let p = id.x * {{ shape.pixel_stride }}u;
    let position = vec3<f32>(gbuffer[p], gbuffer[p + 1u], gbuffer[p + 2u]);
    let n = vec3<f32>(gbuffer[p + 3u], gbuffer[p + 4u], gbuffer[p + 5u]);
    let r = vec3<f32>(gbuffer[p + 6u], gbuffer[p + 7u], gbuffer[p + 8u]);
    let s = gbuffer[p + 9u];
    let albedo = vec3<f32>(gbuffer[p + 10u], gbuffer[p + 11u], gbuffer[p + 12u]);
    let specular = gbuffer[p + 13u];
    let point = {{ shape.prefix }}shading_point(n, r, s, albedo, specular);
    var total = vec3<f32>(0.0);
{%- for k in 0..shape.lights %}
    total += pass_sphere(point, position, scene.lights[{{ k }}]);
{%- endfor %}
{%- if shape.probe %}
    total += {{ shape.prefix }}environment_light(point, array<vec3<f32>, {{ shape.coefficients }}>(
{%- for i in 0..shape.coefficients %}scene.probe[{{ i }}].xyz{% if i + 1 < shape.coefficients %}, {% endif %}{% endfor -%}
    ));
{%- endif %}
    color[id.x] = vec4<f32>(total, 1.0);
}
