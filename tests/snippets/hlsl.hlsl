#include "sh9.hlsl"

float3 lit(float3 n, float3 r, float gloss, float3 albedo, float ks, float3 to_light, float cos_half, float3 radiance) {
    return sh_shade_sphere_light(n, r, gloss, albedo, ks, to_light, cos_half, radiance);
}
