// The crate's own WGSL joined to the include that build.rs wrote: the
// source an engine hands to wgpu's create_shader_module.
const SH9: &str = include_str!(concat!(env!("OUT_DIR"), "/sh9.wgsl"));

const LIT: &str = "
fn lit(n: vec3f, r: vec3f, gloss: f32, albedo: vec3f, ks: f32, to_light: vec3f, cos_half: f32, radiance: vec3f) -> vec3f {
    return sh_shade_sphere_light(n, r, gloss, albedo, ks, to_light, cos_half, radiance);
}
";

fn main() {
    let source = format!("{SH9}{LIT}");
    print!("{source}");
}
