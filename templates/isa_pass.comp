#version 450
#extension GL_GOOGLE_include_directive : require
#include "{{ include }}"

// An engine's G-buffer pass: per pixel, position, normal, reflection,
// exponent, albedo and specular from a storage buffer; the sphere lights
// {%- if shape.probe %} and an RGB probe{% endif %} from a uniform buffer.
layout(local_size_x = {{ shape.workgroup_size }}) in;

struct PassLight {
    vec4 position_radius;
    vec4 radiance;
};

layout(std430, set = 0, binding = 0) readonly buffer GBuffer { float gbuffer[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Color { vec4 color[]; };
layout(std140, set = 0, binding = 2) uniform PassScene {
    PassLight lights[{{ shape.lights }}];
{%- if shape.probe %}
    vec4 probe[{{ shape.coefficients }}];
{%- endif %}
} scene;

vec3 pass_sphere(float point[{{ shape.point_size }}], vec3 position, PassLight light) {
    vec3 to_light = light.position_radius.xyz - position;
    float distance = length(to_light);
    float sin_half = min(light.position_radius.w / distance, 1.0);
    return {{ shape.prefix }}sphere_light(point, to_light / distance, sqrt(1.0 - sin_half * sin_half), light.radiance.xyz);
}

void main() {
    uint p = gl_GlobalInvocationID.x * {{ shape.pixel_stride }}u;
    vec3 position = vec3(gbuffer[p], gbuffer[p + 1u], gbuffer[p + 2u]);
    vec3 n = vec3(gbuffer[p + 3u], gbuffer[p + 4u], gbuffer[p + 5u]);
    vec3 r = vec3(gbuffer[p + 6u], gbuffer[p + 7u], gbuffer[p + 8u]);
    float s = gbuffer[p + 9u];
    vec3 albedo = vec3(gbuffer[p + 10u], gbuffer[p + 11u], gbuffer[p + 12u]);
    float specular = gbuffer[p + 13u];
    float point[{{ shape.point_size }}] = {{ shape.prefix }}shading_point(n, r, s, albedo, specular);
    vec3 total = vec3(0.0);
{%- for k in 0..shape.lights %}
    total += pass_sphere(point, position, scene.lights[{{ k }}]);
{%- endfor %}
{%- if shape.probe %}
    total += {{ shape.prefix }}environment_light(point, vec3[{{ shape.coefficients }}](
{%- for i in 0..shape.coefficients %}scene.probe[{{ i }}].xyz{% if i + 1 < shape.coefficients %}, {% endif %}{% endfor -%}
    ));
{%- endif %}
    color[gl_GlobalInvocationID.x] = vec4(total, 1.0);
}
