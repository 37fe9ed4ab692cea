struct sh_SphereLight {          // 32 bytes, WGSL storage and std430 layout
    position: vec3<f32>,         // world position (offset 0)
    radius: f32,                 // offset 12
    radiance: vec3<f32>,         // RGB radiance (offset 16)
}
struct sh_DirectionalLight {     // 32 bytes
    direction: vec3<f32>,        // unit world direction to the light (offset 0)
    radiance: vec3<f32>,         // RGB irradiance (offset 16)
}
@group(0) @binding(3) var<storage, read> sh_sphere_lights: array<sh_SphereLight>;
@group(0) @binding(4) var<storage, read> sh_directional_lights: array<sh_DirectionalLight>;

// and the loop over them:
// fn sh_shade(p: vec3<f32>, n: vec3<f32>, r: vec3<f32>, s: f32, albedo: vec3<f32>, specular: f32
//             /*, environment_l: array<vec3<f32>, N²> with an environment */) -> vec3<f32>
