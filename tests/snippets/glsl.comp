#version 450
#extension GL_GOOGLE_include_directive : require
#include "sh9.glsl"

vec3 lit(vec3 n, vec3 r, float gloss, vec3 albedo, float ks, vec3 to_light, float cos_half, vec3 radiance) {
    return sh_shade_sphere_light(n, r, gloss, albedo, ks, to_light, cos_half, radiance);
}
