#include "sh3.hlsl"

float3 irradiance(float r[9], float g[9], float b[9], float3 n) {
    float4 angles = sh_normal_frame_angles(n);
    return float3(sh_diffuse_from_product(sh_mul_cos_world(r, angles)), sh_diffuse_from_product(sh_mul_cos_world(g, angles)), sh_diffuse_from_product(sh_mul_cos_world(b, angles)));
}
