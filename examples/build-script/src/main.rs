// The crate's own WGSL joined to the include that build.rs wrote, then
// parsed and validated by naga, as wgpu's create_shader_module does.
const SH9: &str = include_str!(concat!(env!("OUT_DIR"), "/sh9.wgsl"));

const LIT: &str = "
fn lit(n: vec3f, r: vec3f, gloss: f32, albedo: vec3f, ks: f32, to_light: vec3f, cos_half: f32, radiance: vec3f) -> vec3f {
    return sh_shade_sphere_light(n, r, gloss, albedo, ks, to_light, cos_half, radiance);
}
";

fn main() {
    let source = format!("{SH9}{LIT}");
    let module = naga::front::wgsl::parse_str(&source).expect("the shader parses");
    naga::valid::Validator::new(Default::default(), Default::default())
        .validate(&module)
        .expect("the shader validates");
    println!(
        "{} functions, {} bytes of WGSL",
        module.functions.len(),
        source.len()
    );
}
