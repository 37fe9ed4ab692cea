{%- for line in header %}
// {{ line }}
{%- endfor %}
{{ functions }}
// A buffer of Gaussian splats' SH turned by one rotation: each invocation
// reads one splat's {{ floats }} SH floats (f_dc, then f_rest, from float
// `first` of its `stride`), turns them by the band blocks with
// {{ p }}rotate_splat, and writes them to its own {{ floats }} floats.
// The blocks are what {{ p }}rotation_blocks(m) of the include gives for the
// rotation matrix m (shgen::splats::band_blocks on the CPU), four floats to
// a vec4, the last padded with zeros.
struct {{ p }}SplatLayout {
    count: u32,
    stride: u32,
    first: u32,
    unused: u32,
}

@group(0) @binding(0) var<uniform> {{ p }}splat_layout: {{ p }}SplatLayout;
@group(0) @binding(1) var<uniform> {{ p }}splat_blocks: array<vec4<f32>, {{ block_vec4s }}>;
@group(0) @binding(2) var<storage, read> {{ p }}splats: array<f32>;
@group(0) @binding(3) var<storage, read_write> {{ p }}turned: array<f32>;

@compute @workgroup_size({{ workgroup_size }})
fn {{ p }}rotate_splats(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if k >= {{ p }}splat_layout.count {
        return;
    }
    let base = k * {{ p }}splat_layout.stride + {{ p }}splat_layout.first;
    let sh = array<f32, {{ floats }}>(
{%- for i in 0..floats %}
        {{ p }}splats[base + {{ i }}u],
{%- endfor %}
    );
    let b = {{ p }}splat_blocks;
    let blocks = array<f32, {{ block_floats }}>(
{%- for i in 0..block_floats %}
        b[{{ i / 4 }}].{{ lanes[i % 4] }},
{%- endfor %}
    );
    let out = {{ p }}rotate_splat(sh, blocks);
    let o = k * {{ floats }}u;
{%- for i in 0..floats %}
    {{ p }}turned[o + {{ i }}u] = out[{{ i }}];
{%- endfor %}
}
