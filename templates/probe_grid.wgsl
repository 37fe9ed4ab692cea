{%- for line in header %}
// {{ line }}
{%- endfor %}
// A probe grid (docs/environment.md, "Probe grids"): 12 header words
// (probes along x, y, z; flags, bit 0 set where validity weights follow;
// the low corner's x, y, z as f32 bits; words per probe; the high
// corner's; 0), then each probe's {{ words }} words in {{ encoding }}, x fastest,
// then one f32 validity weight per probe where the flags say so.
@group({{ group }}) @binding({{ binding }}) var<storage, read> {{ p }}probe_grid: array<u32>;

// A probe's {{ count }} coefficients from its {{ words }} words in {{ encoding }}.
fn {{ p }}decode_probe(words: array<u32, {{ words }}>) -> array<vec3<f32>, {{ count }}> {
{%- for line in decode %}
    {{ line }}
{%- endfor %}
    return array<vec3<f32>, {{ count }}>({{ coefficients }});
}

// The words of probe `index` of the grid.
fn {{ p }}probe_grid_words(index: u32) -> array<u32, {{ words }}> {
    let base = {{ header_words }}u + index * {{ words }}u;
    return array<u32, {{ words }}>({{ word_loads }});
}

// The grid's coefficients at `position`: trilinear between the eight probes
// about it. A position outside the grid's box takes the nearest point of
// the box. Where the grid has validity weights, each probe's trilinear
// weight is multiplied by its validity and the eight renormalised (plain
// trilinear where all eight are 0), so that a probe inside a wall drops out.
fn {{ p }}probe_grid_sample(position: vec3<f32>) -> array<vec3<f32>, {{ count }}> {
    let dimensions = vec3<u32>({{ p }}probe_grid[0], {{ p }}probe_grid[1], {{ p }}probe_grid[2]);
    let low = bitcast<vec3<f32>>(vec3<u32>({{ p }}probe_grid[4], {{ p }}probe_grid[5], {{ p }}probe_grid[6]));
    let high = bitcast<vec3<f32>>(vec3<u32>({{ p }}probe_grid[8], {{ p }}probe_grid[9], {{ p }}probe_grid[10]));
    let cell = clamp((position - low) / (high - low), vec3<f32>(0.0), vec3<f32>(1.0)) * vec3<f32>(dimensions - 1u);
    let first = min(vec3<u32>(cell), max(dimensions, vec3<u32>(2u)) - 2u);
    let last = min(first + 1u, dimensions - 1u);
    let t = cell - vec3<f32>(first);
    let s = 1.0 - t;
{%- for c in corners %}
    let index{{ c.n }} = {{ c.x }} + dimensions.x * ({{ c.y }} + dimensions.y * {{ c.z }});
    var weight{{ c.n }} = {{ c.weight }};
{%- endfor %}
    if ({{ p }}probe_grid[3] & 1u) != 0u {
        let validity = {{ header_words }}u + dimensions.x * dimensions.y * dimensions.z * {{ words }}u;
{%- for c in corners %}
        let valid{{ c.n }} = weight{{ c.n }} * bitcast<f32>({{ p }}probe_grid[validity + index{{ c.n }}]);
{%- endfor %}
        let total = {% for c in corners %}{% if !loop.first %} + {% endif %}valid{{ c.n }}{% endfor %};
        if total > 0.0 {
{%- for c in corners %}
            weight{{ c.n }} = valid{{ c.n }} / total;
{%- endfor %}
        }
    }
    var sum: array<vec3<f32>, {{ count }}>;
{%- for c in corners %}
    let probe{{ c.n }} = {{ p }}decode_probe({{ p }}probe_grid_words(index{{ c.n }}));
{%- for k in 0..count %}
    sum[{{ k }}] += weight{{ c.n }} * probe{{ c.n }}[{{ k }}];
{%- endfor %}
{%- endfor %}
    return sum;
}

// The batch kernel: the grid sampled at each position (xyz of a vec4),
// {{ count }} vec4s (rgb, then 0) per position.
@group({{ group }}) @binding({{ binding + 1 }}) var<storage, read> {{ p }}probe_grid_positions: array<vec4<f32>>;
@group({{ group }}) @binding({{ binding + 2 }}) var<storage, read_write> {{ p }}probe_grid_samples: array<vec4<f32>>;

@compute @workgroup_size({{ workgroup_size }})
fn {{ p }}probe_grid_kernel(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&{{ p }}probe_grid_positions) {
        return;
    }
    let sample = {{ p }}probe_grid_sample({{ p }}probe_grid_positions[i].xyz);
{%- for k in 0..count %}
    {{ p }}probe_grid_samples[i * {{ count }}u + {{ k }}u] = vec4<f32>(sample[{{ k }}], 0.0);
{%- endfor %}
}
