{%- for line in header %}
// {{ line }}
{%- endfor %}
{{ functions }}
// The map, as the projection kernel reads it (docs/environment.md, "The projection kernel").
struct {{ p }}ProjectionMap {
    width: u32,
    height: u32,
    // 0: equirectangular; 1: cube faces left to right; 2: top to bottom;
    // 3: a horizontal cross.
    arrangement: u32,
    // Texels each invocation adds up before the workgroup's reduction.
    texels_per_invocation: u32,
}

@group(0) @binding(0) var<uniform> {{ p }}projection_map: {{ p }}ProjectionMap;
// RGB radiance, row-major from the top row, one map after another (the
// dispatch's y is the map); alpha unused.
@group(0) @binding(1) var<storage, read> {{ p }}projection_texels: array<vec4<f32>>;
// Exact solid angles rounded once from f64: one per row (equirectangular),
// or one per texel of a face (cube, the same on all six).
@group(0) @binding(2) var<storage, read> {{ p }}projection_solid_angles: array<f32>;
// Σ L·Y_i·Ω over each workgroup's texels, {{ count }} per workgroup, the
// workgroups of one map after another: the host adds them up.
@group(0) @binding(3) var<storage, read_write> {{ p }}projection_sums: array<vec4<f32>>;

var<workgroup> {{ p }}projection_scratch: array<vec3<f32>, {{ workgroup_size * lanes }}>;

// The direction through texel `index`'s sample (xyz) and its solid angle
// (w; 0 in a cross's unread cells).
fn {{ p }}projection_texel(index: u32) -> vec4<f32> {
    let map = {{ p }}projection_map;
    let row = index / map.width;
    let column = index % map.width;
    if map.arrangement == 0u {
        // The samples' height: a third of the way from the row's middle
        // angle to its mean height, as the CPU's projection takes it.
        let theta = 3.14159265358979 * (f32(row) + 0.5) / f32(map.height);
        let quarter_row = sin(0.785398163397448 / f32(map.height));
        let y = cos(theta) * (1.0 - 2.0 * quarter_row * quarter_row / 3.0);
        let r = sqrt(max(0.0, 1.0 - y * y));
        let phi = 6.28318530717959 * (f32(column) + 0.5) / f32(map.width);
        let direction = vec3<f32>(-r * sin(phi), y, r * cos(phi));
        return vec4<f32>(direction, {{ p }}projection_solid_angles[row]);
    }
    var n = min(map.width, map.height);
    var face = column / n;
    var u = column % n;
    var v = row;
    if map.arrangement == 2u {
        face = row / n;
        u = column;
        v = row % n;
    } else if map.arrangement == 3u {
        n = map.height / 3u;
        u = column % n;
        v = row % n;
        // The cells of +x, −x, +y, −y, +z, −z in the 4×3 grid, as cy·4 + cx.
        switch (row / n) * 4u + column / n {
            case 6u: { face = 0u; }
            case 4u: { face = 1u; }
            case 1u: { face = 2u; }
            case 9u: { face = 3u; }
            case 5u: { face = 4u; }
            case 7u: { face = 5u; }
            default: { return vec4<f32>(0.0, 0.0, 1.0, 0.0); }
        }
    }
    let s = 2.0 * (f32(u) + 0.5) / f32(n) - 1.0;
    let t = 2.0 * (f32(v) + 0.5) / f32(n) - 1.0;
    // Vulkan's cube-map faces: +x, −x, +y, −y, +z, −z.
    var direction = vec3<f32>(-s, -t, -1.0);
    switch face {
        case 0u: { direction = vec3<f32>(1.0, -t, -s); }
        case 1u: { direction = vec3<f32>(-1.0, -t, s); }
        case 2u: { direction = vec3<f32>(s, 1.0, t); }
        case 3u: { direction = vec3<f32>(s, -1.0, -t); }
        case 4u: { direction = vec3<f32>(s, -t, 1.0); }
        default: {}
    }
    return vec4<f32>(normalize(direction), {{ p }}projection_solid_angles[v * n + u]);
}

// Workgroup (g, m) sums texels [g·K·{{ workgroup_size }}, (g + 1)·K·{{ workgroup_size }}) of map m, K = texels_per_invocation.
@compute @workgroup_size({{ workgroup_size }})
fn {{ p }}project_environment(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let map = {{ p }}projection_map;
    let count = map.width * map.height;
    let first_texel = group.y * count;
    let first_sum = (group.y * groups.x + group.x) * {{ count }}u;
    var sums: array<vec3<f32>, {{ count }}>;
    for (var k = 0u; k < map.texels_per_invocation; k++) {
        let index = (group.x * map.texels_per_invocation + k) * {{ workgroup_size }}u + lane;
        let texel = {{ p }}projection_texel(min(index, count - 1u));
        // Past the end, or in a cross's unread cells (which may hold anything).
        if index < count && texel.w > 0.0 {
            let y = {{ eval }}(texel.xyz);
            let weighted = {{ p }}projection_texels[first_texel + index].rgb * texel.w;
{%- for i in 0..count %}
            sums[{{ i }}] += weighted * y[{{ i }}];
{%- endfor %}
        }
    }
    // The workgroup adds {{ lanes }} coefficients at a time: each of its
    // barriers is a suspension point that a CPU driver compiles as such, and
    // one per coefficient took lavapipe seconds at 9 bands.
{%- for (first, width) in chunks %}
{%- for k in 0..*width %}
    {{ p }}projection_scratch[lane * {{ lanes }}u + {{ k }}u] = sums[{{ first + k }}];
{%- endfor %}
    {{ p }}reduce(lane);
    if lane < {{ width }}u {
        {{ p }}projection_sums[first_sum + {{ first }}u + lane] = vec4<f32>({{ p }}projection_scratch[lane], 0.0);
    }
    workgroupBarrier();
{%- endfor %}
}

// Adds the workgroup's scratch values into scratch[0..{{ lanes }}], each of
// the {{ lanes }} coefficients halving in turn.
fn {{ p }}reduce(lane: u32) {
    workgroupBarrier();
    for (var half = {{ workgroup_size / 2 }}u; half > 0u; half >>= 1u) {
        if lane < half {
{%- for k in 0..lanes %}
            {{ p }}projection_scratch[lane * {{ lanes }}u + {{ k }}u] += {{ p }}projection_scratch[(lane + half) * {{ lanes }}u + {{ k }}u];
{%- endfor %}
        }
        workgroupBarrier();
    }
}
