#version 450
{%- if !include.is_empty() %}
#extension GL_GOOGLE_include_directive : require
#include "{{ include }}"
{%- endif %}

// A G-buffer pass of diffuse lighting by an RGB SH probe: per pixel, the
// normal and albedo from a storage buffer, the probe from a uniform buffer,
// albedo × max(irradiance, 0) out. Irradiance: {{ shape.form_name }}.
layout(local_size_x = {{ shape.workgroup_size }}) in;

layout(std430, set = 0, binding = 0) readonly buffer GBuffer { float gbuffer[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Color { vec4 color[]; };
layout(std140, set = 0, binding = 2) uniform Probe { vec4 probe[{{ shape.probe_vec4s }}]; };

void main() {
    uint p = gl_GlobalInvocationID.x * 6u;
    vec3 n = vec3(gbuffer[p], gbuffer[p + 1u], gbuffer[p + 2u]);
    vec3 albedo = vec3(gbuffer[p + 3u], gbuffer[p + 4u], gbuffer[p + 5u]);
{%- if shape.form == "none" %}
    vec3 radiance = albedo;
{%- else if shape.form == "filament" %}
    // Filament's irradianceSH: coefficients pre-scaled on the CPU.
    vec3 e = probe[0].xyz + probe[1].xyz * n.y + probe[2].xyz * n.z + probe[3].xyz * n.x;
{%- if shape.coefficients > 4 %}
    e += probe[4].xyz * (n.y * n.x) + probe[5].xyz * (n.y * n.z) + probe[6].xyz * (3.0 * n.z * n.z - 1.0)
        + probe[7].xyz * (n.z * n.x) + probe[8].xyz * (n.x * n.x - n.y * n.y);
{%- endif %}
    vec3 radiance = albedo * max(e, vec3(0.0));
{%- else if shape.form == "threejs" %}
    // three.js's shGetIrradianceAt: plain coefficients, the constants here.
    vec3 e = probe[0].xyz * 0.886227 + probe[1].xyz * (2.0 * 0.511664 * n.y)
        + probe[2].xyz * (2.0 * 0.511664 * n.z) + probe[3].xyz * (2.0 * 0.511664 * n.x);
{%- if shape.coefficients > 4 %}
    e += probe[4].xyz * (2.0 * 0.429043 * n.x * n.y) + probe[5].xyz * (2.0 * 0.429043 * n.y * n.z)
        + probe[6].xyz * (0.743125 * n.z * n.z - 0.247708) + probe[7].xyz * (2.0 * 0.429043 * n.x * n.z)
        + probe[8].xyz * (0.429043 * (n.x * n.x - n.y * n.y));
{%- endif %}
    vec3 radiance = albedo * 0.31830987 * max(e, vec3(0.0));
{%- else if shape.form == "prescaled" %}
    // The pre-scaled probe, packed four floats to a vec4.
    vec3 radiance = albedo * max({{ shape.prefix }}irradiance_prescaled_rgb(probe, n), vec3(0.0));
{%- else %}
    vec3 l[{{ shape.coefficients }}] = vec3[{{ shape.coefficients }}](
{%- for i in 0..shape.coefficients %}probe[{{ i }}].xyz{% if i + 1 < shape.coefficients %}, {% endif %}{% endfor -%}
    );
    vec3 radiance = max({{ shape.prefix }}shade_rgb(l, n, albedo), vec3(0.0));
{%- endif %}
    color[gl_GlobalInvocationID.x] = vec4(radiance, 1.0);
}
