#version 450
#extension GL_GOOGLE_include_directive : require
#include "{{ include }}"

// A pass as users write it: a loop over a uniform array of sphere lights,
// and the probe {{ shape.probe.description() }}, the environment {% if shape.environment_first %}before{% else %}after{% endif %} the lights.
layout(local_size_x = {{ shape.workgroup_size }}) in;

struct SphereLight { vec3 position; float radius; vec3 radiance; };
layout(std430, set = 0, binding = 0) readonly buffer GBuffer { vec4 gbuffer[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Color { vec4 color[]; };
layout(std140, set = 0, binding = 2) uniform Probe { {% if shape.probe.is_vec3() %}vec3{% else %}vec4{% endif %} probe[{{ shape.coefficients }}]; };
layout(std140, set = 0, binding = 3) uniform Lights { SphereLight lights[{{ shape.lights }}]; };

vec3 environment(float point[{{ shape.point_size }}]) {
{%- match shape.probe %}
{%- when UserProbe::CopyLoop %}
    vec3 environment[{{ shape.coefficients }}];
    for (uint i = 0u; i < {{ shape.coefficients }}u; i++) {
        environment[i] = probe[i].xyz;
    }
    return {{ shape.prefix }}environment_light(point, environment);
{%- when UserProbe::Vec3 %}
    return {{ shape.prefix }}environment_light(point, probe);
{%- when UserProbe::Padded %}
    return {{ shape.prefix }}environment_light_padded(point, probe);
{%- endmatch %}
}

vec3 shade_pixel(vec3 p, vec3 n, vec3 view, vec3 albedo) {
    vec3 r = reflect(-view, n);
    float point[{{ shape.point_size }}] = {{ shape.prefix }}shading_point(n, r, 64.0, albedo, 0.3);
    vec3 radiance = vec3(0.0);
{%- if shape.environment_first %}
    radiance += environment(point);
{%- endif %}
    for (uint i = 0u; i < {{ shape.lights }}u; i++) {
        vec3 to_light = lights[i].position - p;
        float distance = length(to_light);
        float sin_half = lights[i].radius / distance;
        float cos_half = sqrt(1.0 - sin_half * sin_half);
        radiance += {{ shape.prefix }}sphere_light(point, to_light / distance, cos_half, lights[i].radiance);
    }
{%- if !shape.environment_first %}
    radiance += environment(point);
{%- endif %}
    return radiance;
}

void main() {
    uint at = gl_GlobalInvocationID.x * 3u;
    vec3 albedo = vec3(gbuffer[at].w, gbuffer[at + 1u].w, gbuffer[at + 2u].w);
    color[gl_GlobalInvocationID.x] = vec4(shade_pixel(gbuffer[at].xyz, gbuffer[at + 1u].xyz, gbuffer[at + 2u].xyz, albedo), 1.0);
}
