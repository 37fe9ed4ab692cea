{%- if let Some(binding) = l.sphere_binding %}
// A sphere light as the engine holds it, 32 bytes (WGSL storage and std430
// layout): world position, radius, RGB radiance.
struct {{ sphere_light }} {
    position: vec3<f32>,
    radius: f32,
    radiance: vec3<f32>,
}

@group({{ l.group }}) @binding({{ binding }}) var<storage, read> {{ sphere_lights }}: array<{{ sphere_light }}>;
{% endif %}
{%- if let Some(binding) = l.directional_binding %}
// A directional light, 32 bytes: unit world direction to the light, RGB irradiance.
struct {{ directional_light }} {
    direction: vec3<f32>,
    radiance: vec3<f32>,
}

@group({{ l.group }}) @binding({{ binding }}) var<storage, read> {{ directional_lights }}: array<{{ directional_light }}>;
{% endif %}
// L_o (RGB) at world position p: {{ shading_point }} once, then every light of the buffers.
fn {{ shade }}({{ params }}) -> vec3<f32> {
    let point = {{ shading_point }}(n, r, s, {{ albedo }}, specular);
    var total = vec3<f32>(0.0);
{%- if l.sphere_binding.is_some() %}
    for (var i = 0u; i < arrayLength(&{{ sphere_lights }}); i++) {
        let light = {{ sphere_lights }}[i];
        // The cap the sphere subtends at p: sin α = radius / distance.
        let to_light = light.position - p;
        let distance = length(to_light);
        let sin_half = min(light.radius / distance, 1.0);
        let cos_half = sqrt(1.0 - sin_half * sin_half);
        total += {{ sphere_light_call }}(point, to_light / distance, cos_half, light.radiance);
    }
{%- endif %}
{%- if l.directional_binding.is_some() %}
    for (var i = 0u; i < arrayLength(&{{ directional_lights }}); i++) {
        let light = {{ directional_lights }}[i];
        total += {{ directional_light_call }}(point, light.direction, light.radiance);
    }
{%- endif %}
{%- if l.environment %}
    total += {{ environment_light_call }}(point, environment_l);
{%- endif %}
    return total;
}
