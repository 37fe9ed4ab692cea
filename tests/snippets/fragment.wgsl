// `shgen emit --bands 9 --include -o sh9.wgsl`, pasted or imported above.
struct SphereLight { position: vec3<f32>, radius: f32, radiance: vec3<f32> }
@group(0) @binding(0) var<uniform> probe: array<vec4<f32>, 81>;   // RGB in .xyz
@group(0) @binding(1) var<uniform> lights: array<SphereLight, 2>;

fn shade_pixel(p: vec3<f32>, n: vec3<f32>, view: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    let r = reflect(-view, n);
    let point = sh_shading_point(n, r, 64.0, albedo, 0.3);   // once per pixel
    var radiance = vec3<f32>(0.0);
    for (var i = 0u; i < 2u; i++) {
        let to_light = lights[i].position - p;
        let distance = length(to_light);
        let sin_half = lights[i].radius / distance;
        let cos_half = sqrt(1.0 - sin_half * sin_half);
        radiance += sh_sphere_light(point, to_light / distance, cos_half, lights[i].radiance);
    }
    // The probe as the buffer holds it, after the lights: no copy loop.
    return radiance + sh_environment_light_padded(point, probe);
}
