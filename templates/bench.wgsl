// shgen bench: an analytic scene (spheres on a ground plane, spherical lights and an environment map),
// ray-cast once per pixel and shaded without visibility (the paper's magenta path).
{{ functions }}

struct Frame {
    eye: vec4<f32>,
    forward: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    width: u32,
    height: u32,
    light_count: u32,
    sphere_count: u32,
    ground_material: u32,
    seed: u32,
    strata: u32,
    // The visibility cone's C: light arrives from n·ω > C (0: the hemisphere).
    cone_cos: f32,
    // shade_samples: the G-buffer's covered pixels, and how many times over they are shaded.
    sample_count: u32,
    repeats: u32,
    // The environment: its SH's band count (0: none), its map's arrangement
    // (0 equirectangular, 1 and 2 cube strips, 3 a horizontal cross, as `shgen project`
    // reads them) and size.
    environment_bands: u32,
    map_arrangement: u32,
    map_width: u32,
    map_height: u32,
    // Rows of the matrix that takes world directions into the map's frame.
    map_x: vec4<f32>,
    map_y: vec4<f32>,
    map_z: vec4<f32>,
}

struct Sphere {
    center: vec3<f32>,
    radius: f32,
    material: u32,
}

struct Light {
    position: vec3<f32>,
    radius: f32,
    colour: vec3<f32>,
}

// Lambert (albedo) plus normalized Phong (specular, exponent) around the reflection vector,
// or where ggx_alpha > 0 GGX of that roughness with F0 = specular.
struct Material {
    albedo: vec3<f32>,
    specular: f32,
    exponent: f32,
    ggx_alpha: f32,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read> spheres: array<Sphere>;
@group(0) @binding(2) var<storage, read> lights: array<Light>;
@group(0) @binding(3) var<storage, read> materials: array<Material>;
@group(0) @binding(4) var<storage, read_write> image: array<vec4<f32>>;
// The covered pixels of the G-buffer, three vec4 each (see `gbuffer`).
@group(0) @binding(5) var<storage, read> samples: array<vec4<f32>>;
// The environment's SH in the world frame, a vec4 per coefficient (ACN).
@group(0) @binding(6) var<storage, read> environment_sh: array<vec4<f32>>;
// Its map's texels, row-major from the top.
@group(0) @binding(7) var<storage, read> environment_map: array<vec4<f32>>;

const PI: f32 = 3.14159265;

struct Hit {
    found: bool,
    position: vec3<f32>,
    normal: vec3<f32>,
    material: u32,
}

fn camera_ray(pixel: vec2<u32>) -> vec3<f32> {
    let size = vec2<f32>(f32(frame.width), f32(frame.height));
    let ndc = (vec2<f32>(pixel) + 0.5) / size * 2.0 - 1.0;
    return normalize(frame.forward.xyz + ndc.x * frame.right.xyz - ndc.y * frame.up.xyz);
}

// Nearest hit among the spheres and the ground plane z = 0.
fn trace(origin: vec3<f32>, direction: vec3<f32>) -> Hit {
    var hit = Hit(false, vec3<f32>(0.0), vec3<f32>(0.0, 0.0, 1.0), 0u);
    var nearest = 1e30;
    if direction.z < 0.0 {
        nearest = -origin.z / direction.z;
        hit = Hit(true, origin + nearest * direction, vec3<f32>(0.0, 0.0, 1.0), frame.ground_material);
    }
    for (var i = 0u; i < frame.sphere_count; i++) {
        let sphere = spheres[i];
        let offset = origin - sphere.center;
        let b = dot(offset, direction);
        let discriminant = b * b - dot(offset, offset) + sphere.radius * sphere.radius;
        if discriminant > 0.0 {
            let distance = -b - sqrt(discriminant);
            if distance > 0.0 && distance < nearest {
                nearest = distance;
                let position = origin + distance * direction;
                hit = Hit(true, position, (position - sphere.center) / sphere.radius, sphere.material);
            }
        }
    }
    return hit;
}

// A sphere light seen from p: a cap around `direction` of half-angle α, sin α = r/d.
struct Cap {
    direction: vec3<f32>,
    cos_half: f32,
    // 1 − cos α without cancellation: sin²α/(1 + cos α).
    one_minus_cos: f32,
}

fn light_cap(light: Light, p: vec3<f32>) -> Cap {
    let to_light = light.position - p;
    let distance = length(to_light);
    let sin_half = min(light.radius / distance, 1.0);
    let cos_half = sqrt(1.0 - sin_half * sin_half);
    return Cap(to_light / distance, cos_half, sin_half * sin_half / (1.0 + cos_half));
}
{% if let Some(glue) = shading %}
// Every piece of SH work is a call to the generated functions above.
fn shade(hit: Hit, view: vec3<f32>) -> vec3<f32> {
    let n = hit.normal;
    let material = materials[hit.material];
    let reflected = reflect(-view, n);
{%- for line in glue.setup %}
    {{ line }}
{%- endfor %}
    var radiance = vec3<f32>(0.0);
    for (var j = 0u; j < frame.light_count; j++) {
        let cap = light_cap(lights[j], hit.position);
{%- for line in glue.per_light %}
        {{ line }}
{%- endfor %}
    }
{%- for line in glue.environment %}
    {{ line }}
{%- endfor %}
    return radiance;
}
{%- else if reference %}

// PCG hash (Jarzynski and Olano 2020).
fn hash(value: u32) -> u32 {
    let state = value * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn uniform01(key: u32) -> f32 {
    return f32(hash(key) >> 8u) * (1.0 / 16777216.0);
}

// The map's radiance toward world direction `w`: the texel that holds it.
fn environment_radiance(w: vec3<f32>) -> vec3<f32> {
    let d = vec3<f32>(dot(frame.map_x.xyz, w), dot(frame.map_y.xyz, w), dot(frame.map_z.xyz, w));
    let width = frame.map_width;
    let height = frame.map_height;
    var column = 0u;
    var row = 0u;
    if frame.map_arrangement == 0u {
        let theta = acos(clamp(d.y, -1.0, 1.0));
        var phi = atan2(-d.x, d.z);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        column = min(u32(phi / (2.0 * PI) * f32(width)), width - 1u);
        row = min(u32(theta / PI * f32(height)), height - 1u);
    } else {
        // The major axis picks the face; Vulkan's table gives (s, t) on it.
        let a = abs(d);
        var face = 0u;
        var s = 0.0;
        var t = 0.0;
        if a.x >= a.y && a.x >= a.z {
            face = select(1u, 0u, d.x > 0.0);
            s = select(d.z, -d.z, d.x > 0.0) / a.x;
            t = -d.y / a.x;
        } else if a.y >= a.z {
            face = select(3u, 2u, d.y > 0.0);
            s = d.x / a.y;
            t = select(-d.z, d.z, d.y > 0.0) / a.y;
        } else {
            face = select(5u, 4u, d.z > 0.0);
            s = select(-d.x, d.x, d.z > 0.0) / a.z;
            t = -d.y / a.z;
        }
        var n = min(width, height);
        if frame.map_arrangement == 3u {
            n = height / 3u;
        }
        let u = min(u32((s + 1.0) * 0.5 * f32(n)), n - 1u);
        let v = min(u32((t + 1.0) * 0.5 * f32(n)), n - 1u);
        if frame.map_arrangement == 1u {
            column = face * n + u;
            row = v;
        } else if frame.map_arrangement == 2u {
            column = u;
            row = face * n + v;
        } else {
            // The cross's cells of +x, −x, +y, −y, +z, −z, as (column, row).
            var cells = array<vec2<u32>, 6>(
                vec2<u32>(2u, 1u), vec2<u32>(0u, 1u), vec2<u32>(1u, 0u),
                vec2<u32>(1u, 2u), vec2<u32>(1u, 1u), vec2<u32>(3u, 1u),
            );
            column = cells[face].x * n + u;
            row = cells[face].y * n + v;
        }
    }
    return environment_map[row * width + column].xyz;
}

// The specular BRDF toward ω: k_s·(s+1)/(2π)·max(0, r·ω)^s, or GGX's D·G·F/(4·(n·ω)·(n·v))
// with Smith's height-correlated G and Schlick's F of F0 = k_s.
fn specular_brdf(material: Material, n: vec3<f32>, view: vec3<f32>, reflected: vec3<f32>, omega: vec3<f32>) -> f32 {
    if material.ggx_alpha == 0.0 {
        let scale = material.specular * (material.exponent + 1.0) / (2.0 * PI);
        return scale * pow(max(0.0, dot(reflected, omega)), material.exponent);
    }
    let n_l = dot(n, omega);
    if n_l <= 0.0 {
        return 0.0;
    }
    let n_v = max(dot(n, view), 1e-4);
    let h = normalize(omega + view);
    let n_h = max(dot(n, h), 0.0);
    let a2 = material.ggx_alpha * material.ggx_alpha;
    let d_root = n_h * n_h * (a2 - 1.0) + 1.0;
    let d = a2 / (PI * d_root * d_root);
    let g_over = 0.5 / (n_l * sqrt(n_v * n_v * (1.0 - a2) + a2) + n_v * sqrt(n_l * n_l * (1.0 - a2) + a2));
    // pow of a base rounded below 0 is NaN.
    let fresnel = material.specular + (1.0 - material.specular) * pow(clamp(1.0 - dot(view, h), 0.0, 1.0), 5.0);
    return d * g_over * fresnel;
}

// ∫_cap L·(ρ/π + f_s)·cos⁺·V dω, f_s the specular BRDF, by strata² stratified uniform cone
// samples, with V = [n·ω > cone_cos]; and the same integral of the environment map over the
// hemisphere about n, by strata² stratified uniform samples.
fn shade(hit: Hit, view: vec3<f32>, pixel_key: u32) -> vec3<f32> {
    let n = hit.normal;
    let material = materials[hit.material];
    let reflected = reflect(-view, n);
    let strata = frame.strata;
    var radiance = vec3<f32>(0.0);
    for (var j = 0u; j < frame.light_count; j++) {
        let cap = light_cap(lights[j], hit.position);
        let w = cap.direction;
        let helper = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), abs(w.x) > 0.5);
        let u = normalize(cross(helper, w));
        let v = cross(w, u);
        // One partial sum per stratum row keeps f32 accumulation error below the noise.
        var sum = vec3<f32>(0.0);
        for (var a = 0u; a < strata; a++) {
            var row = vec3<f32>(0.0);
            for (var b = 0u; b < strata; b++) {
                let key = hash(pixel_key ^ hash(j * strata * strata + a * strata + b));
                let one_minus_cos = cap.one_minus_cos * (f32(a) + uniform01(key)) / f32(strata);
                let cos_theta = 1.0 - one_minus_cos;
                let sin_theta = sqrt(max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
                let phi = 2.0 * PI * (f32(b) + uniform01(key ^ 0x9e3779b9u)) / f32(strata);
                let omega = cos_theta * w + sin_theta * (cos(phi) * u + sin(phi) * v);
                let cosine = dot(n, omega);
                if cosine > frame.cone_cos {
                    let lobe = specular_brdf(material, n, view, reflected, omega);
                    row += (material.albedo / PI + lobe) * cosine;
                }
            }
            sum += row;
        }
        let solid_angle = 2.0 * PI * cap.one_minus_cos;
        radiance += lights[j].colour * sum * (solid_angle / f32(strata * strata));
    }
    if frame.environment_bands > 0u {
        let helper = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), abs(n.x) > 0.5);
        let u = normalize(cross(helper, n));
        let v = cross(n, u);
        var sum = vec3<f32>(0.0);
        for (var a = 0u; a < strata; a++) {
            var row = vec3<f32>(0.0);
            for (var b = 0u; b < strata; b++) {
                let key = hash(pixel_key ^ hash(0x5bd1e995u + a * strata + b));
                let cos_theta = (f32(a) + uniform01(key)) / f32(strata);
                let sin_theta = sqrt(max(0.0, 1.0 - cos_theta * cos_theta));
                let phi = 2.0 * PI * (f32(b) + uniform01(key ^ 0x9e3779b9u)) / f32(strata);
                let omega = cos_theta * n + sin_theta * (cos(phi) * u + sin(phi) * v);
                if cos_theta > frame.cone_cos {
                    let lobe = specular_brdf(material, n, view, reflected, omega);
                    row += environment_radiance(omega) * (material.albedo / PI + lobe) * cos_theta;
                }
            }
            sum += row;
        }
        radiance += sum * (2.0 * PI / f32(strata * strata));
    }
    return radiance;
}
{%- else %}

// The same ray cast and light loop with no SH work: n·ω_light per light.
fn shade(hit: Hit, view: vec3<f32>) -> vec3<f32> {
    let material = materials[hit.material];
    var radiance = vec3<f32>(0.0);
    for (var j = 0u; j < frame.light_count; j++) {
        let cap = light_cap(lights[j], hit.position);
        radiance += lights[j].colour * material.albedo * max(0.0, dot(hit.normal, cap.direction)) * cap.one_minus_cos;
    }
    return radiance;
}
{%- endif %}

{%- if !reference %}

// The G-buffer, three vec4 per pixel: the hit's position and material
// (its bits), its normal and whether there is a hit, and the view direction.
@compute @workgroup_size(8, 8)
fn gbuffer(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= frame.width || id.y >= frame.height {
        return;
    }
    let index = id.y * frame.width + id.x;
    let direction = camera_ray(id.xy);
    let hit = trace(frame.eye.xyz, direction);
    image[3u * index] = vec4<f32>(hit.position, bitcast<f32>(hit.material));
    image[3u * index + 1u] = vec4<f32>(hit.normal, select(0.0, 1.0, hit.found));
    image[3u * index + 2u] = vec4<f32>(-direction, 0.0);
}

// Shading alone: each covered pixel of the G-buffer, frame.repeats times
// over, each time into its own slot so that none is skipped.
@compute @workgroup_size(64)
fn shade_samples(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let slot = id.x + id.y * groups.x * 64u;
    if slot >= frame.sample_count * frame.repeats {
        return;
    }
    let sample = slot % frame.sample_count;
    let at = samples[3u * sample];
    let hit = Hit(true, at.xyz, samples[3u * sample + 1u].xyz, bitcast<u32>(at.w));
    image[slot] = vec4<f32>(shade(hit, samples[3u * sample + 2u].xyz), 1.0);
}
{%- endif %}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= frame.width || id.y >= frame.height {
        return;
    }
    let index = id.y * frame.width + id.x;
    let direction = camera_ray(id.xy);
    let hit = trace(frame.eye.xyz, direction);
    var colour = vec4<f32>(0.0);
    if hit.found {
{%- if reference %}
        colour = vec4<f32>(shade(hit, -direction, hash(index ^ hash(frame.seed))), 1.0);
{%- else %}
        colour = vec4<f32>(shade(hit, -direction), 1.0);
{%- endif %}
    }
    image[index] = colour;
}
