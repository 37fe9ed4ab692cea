import package::sh9::sh_shade_sphere_light;

fn lit(n: vec3f, r: vec3f, gloss: f32, albedo: vec3f, ks: f32, to_light: vec3f, cos_half: f32, radiance: vec3f) -> vec3f {
    return sh_shade_sphere_light(n, r, gloss, albedo, ks, to_light, cos_half, radiance);
}
