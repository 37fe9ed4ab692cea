// The low-order forms written by hand in SHforHLSL's way (our rendition of
// its formulas, TheRealMJP/SHforHLSL, MIT): basis constants from
// Pi = 3.141592654, no Condon-Shortley phase, C[1] ~ y, C[2] ~ z, C[3] ~ x,
// RGB as one vec3 per coefficient. Its loops are written out, as HLSL's
// compilers unroll them (wgpu keeps every WGSL loop a loop).
const HAND_PI: f32 = 3.141592654;
const HAND_BASIS_L0: f32 = 0.282094792;
const HAND_BASIS_L1: f32 = 0.488602512;
const HAND_BASIS_L2_MN2: f32 = 1.09254843;
const HAND_BASIS_L2_MN1: f32 = 1.09254843;
const HAND_BASIS_L2_M0: f32 = 0.315391565;
const HAND_BASIS_L2_M1: f32 = 1.09254843;
const HAND_BASIS_L2_M2: f32 = 0.546274215;
const HAND_COSINE_A0: f32 = 3.141592654;
const HAND_COSINE_A1: f32 = 2.094395103;
const HAND_COSINE_A2: f32 = 0.785398164;

fn hand_evaluate_l1(sh: array<vec3<f32>, 4>, d: vec3<f32>) -> vec3<f32> {
    return HAND_BASIS_L0 * sh[0] + HAND_BASIS_L1 * d.y * sh[1] + HAND_BASIS_L1 * d.z * sh[2]
        + HAND_BASIS_L1 * d.x * sh[3];
}

fn hand_evaluate_l2(sh: array<vec3<f32>, 9>, d: vec3<f32>) -> vec3<f32> {
    return HAND_BASIS_L0 * sh[0] + HAND_BASIS_L1 * d.y * sh[1] + HAND_BASIS_L1 * d.z * sh[2]
        + HAND_BASIS_L1 * d.x * sh[3] + HAND_BASIS_L2_MN2 * d.x * d.y * sh[4]
        + HAND_BASIS_L2_MN1 * d.y * d.z * sh[5] + HAND_BASIS_L2_M0 * (3.0 * d.z * d.z - 1.0) * sh[6]
        + HAND_BASIS_L2_M1 * d.x * d.z * sh[7] + HAND_BASIS_L2_M2 * (d.x * d.x - d.y * d.y) * sh[8];
}

fn hand_irradiance_l1(sh: array<vec3<f32>, 4>, n: vec3<f32>) -> vec3<f32> {
    let c = array<vec3<f32>, 4>(sh[0] * HAND_COSINE_A0, sh[1] * HAND_COSINE_A1,
        sh[2] * HAND_COSINE_A1, sh[3] * HAND_COSINE_A1);
    return hand_evaluate_l1(c, n);
}

fn hand_irradiance_l2(sh: array<vec3<f32>, 9>, n: vec3<f32>) -> vec3<f32> {
    let c = array<vec3<f32>, 9>(sh[0] * HAND_COSINE_A0, sh[1] * HAND_COSINE_A1,
        sh[2] * HAND_COSINE_A1, sh[3] * HAND_COSINE_A1, sh[4] * HAND_COSINE_A2,
        sh[5] * HAND_COSINE_A2, sh[6] * HAND_COSINE_A2, sh[7] * HAND_COSINE_A2,
        sh[8] * HAND_COSINE_A2);
    return hand_evaluate_l2(c, n);
}

// CalculateIrradianceGeomerics of one channel (the Lite RGB form calls it per channel).
fn hand_geomerics_channel(c0: f32, c1: f32, c2: f32, c3: f32, n: vec3<f32>) -> f32 {
    let r0 = max(c0, 0.00001);
    let r1 = 0.5 * vec3<f32>(c3, c1, c2);
    let len_r1 = max(length(r1), 0.00001);
    let q = 0.5 * (1.0 + dot(r1 / len_r1, n));
    let p = 1.0 + 2.0 * len_r1 / r0;
    let a = (1.0 - len_r1 / r0) / (1.0 + len_r1 / r0);
    return r0 * (a + (1.0 - a) * (p + 1.0) * pow(abs(q), p));
}

fn hand_geomerics(sh: array<vec3<f32>, 4>, n: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(hand_geomerics_channel(sh[0].x, sh[1].x, sh[2].x, sh[3].x, n),
        hand_geomerics_channel(sh[0].y, sh[1].y, sh[2].y, sh[3].y, n),
        hand_geomerics_channel(sh[0].z, sh[1].z, sh[2].z, sh[3].z, n));
}

fn hand_zh3_hallucinate(sh: array<vec3<f32>, 4>, n: vec3<f32>) -> vec3<f32> {
    let lum = vec3<f32>(0.2126, 0.7152, 0.0722);
    let axis = normalize(vec3<f32>(dot(sh[3], lum), dot(sh[1], lum), dot(sh[2], lum)));
    var ratio = vec3<f32>(abs(dot(vec3<f32>(sh[3].x, sh[1].x, sh[2].x), axis)),
        abs(dot(vec3<f32>(sh[3].y, sh[1].y, sh[2].y), axis)),
        abs(dot(vec3<f32>(sh[3].z, sh[1].z, sh[2].z), axis)));
    ratio /= sh[0];
    let zonal = sh[0] * (0.08 * ratio + 0.6 * ratio * ratio);
    let fz = dot(axis, n);
    let zh_dir = sqrt(5.0 / (16.0 * HAND_PI)) * (3.0 * fz * fz - 1.0);
    return hand_irradiance_l1(sh, n) + (HAND_PI * 0.25) * zonal * zh_dir;
}

// ZH3 stored beside L1: the zonal term of one channel about its own L1 axis.
fn hand_zh3_channel(c1: f32, c2: f32, c3: f32, z: f32, n: vec3<f32>) -> f32 {
    let axis = normalize(vec3<f32>(c3, c1, c2));
    let fz = dot(axis, n);
    return z * sqrt(5.0 / (16.0 * HAND_PI)) * (3.0 * fz * fz - 1.0);
}

fn hand_zh3(z: array<vec3<f32>, 5>, n: vec3<f32>) -> vec3<f32> {
    let l1 = array<vec3<f32>, 4>(z[0], z[1], z[2], z[3]);
    let zonal = vec3<f32>(hand_zh3_channel(z[1].x, z[2].x, z[3].x, z[4].x, n),
        hand_zh3_channel(z[1].y, z[2].y, z[3].y, z[4].y, n),
        hand_zh3_channel(z[1].z, z[2].z, z[3].z, z[4].z, n));
    return hand_irradiance_l1(l1, n) + (HAND_PI * 0.25) * zonal;
}

// ZH3 stored beside L1, every channel about the luminance L1 axis.
fn hand_zh3_luminance(z: array<vec3<f32>, 5>, n: vec3<f32>) -> vec3<f32> {
    let l1 = array<vec3<f32>, 4>(z[0], z[1], z[2], z[3]);
    let lum = vec3<f32>(0.2126, 0.7152, 0.0722);
    let axis = normalize(vec3<f32>(dot(z[3], lum), dot(z[1], lum), dot(z[2], lum)));
    let fz = dot(axis, n);
    let zh_dir = sqrt(5.0 / (16.0 * HAND_PI)) * (3.0 * fz * fz - 1.0);
    return hand_irradiance_l1(l1, n) + (HAND_PI * 0.25) * z[4] * zh_dir;
}

// OptimalLinearDirection: the channels' L1 summed, then normalised.
fn hand_optimal_linear_direction(sh: array<vec3<f32>, 4>) -> vec3<f32> {
    let ones = vec3<f32>(1.0);
    return normalize(vec3<f32>(dot(sh[3], ones), dot(sh[1], ones), dot(sh[2], ones)));
}

// ApproximateDirectionalLight's light, then a normalised Phong lobe of it.
fn hand_dominant_specular(sh: array<vec3<f32>, 4>, n: vec3<f32>, r: vec3<f32>, s: f32) -> vec3<f32> {
    let direction = hand_optimal_linear_direction(sh);
    let colour = (HAND_BASIS_L1 * direction.y * sh[1] + HAND_BASIS_L1 * direction.z * sh[2]
        + HAND_BASIS_L1 * direction.x * sh[3]) * (867.0 / (316.0 * HAND_PI));
    let lobe = (s + 1.0) / (2.0 * HAND_PI) * pow(max(dot(r, direction), 0.0), s);
    return colour * lobe * max(dot(n, direction), 0.0);
}

fn hand_lerp_l2(x: array<vec3<f32>, 9>, y: array<vec3<f32>, 9>, s: f32) -> array<vec3<f32>, 9> {
    return array<vec3<f32>, 9>(x[0] * (1.0 - s) + y[0] * s, x[1] * (1.0 - s) + y[1] * s,
        x[2] * (1.0 - s) + y[2] * s, x[3] * (1.0 - s) + y[3] * s, x[4] * (1.0 - s) + y[4] * s,
        x[5] * (1.0 - s) + y[5] * s, x[6] * (1.0 - s) + y[6] * s, x[7] * (1.0 - s) + y[7] * s,
        x[8] * (1.0 - s) + y[8] * s);
}

fn hand_l2_to_l1(sh: array<vec3<f32>, 9>) -> array<vec3<f32>, 4> {
    return array<vec3<f32>, 4>(sh[0], sh[1], sh[2], sh[3]);
}

// DotProduct of a probe with a lobe of one channel.
fn hand_dot_l2(sh: array<vec3<f32>, 9>, lobe: array<f32, 9>) -> vec3<f32> {
    return sh[0] * lobe[0] + sh[1] * lobe[1] + sh[2] * lobe[2] + sh[3] * lobe[3]
        + sh[4] * lobe[4] + sh[5] * lobe[5] + sh[6] * lobe[6] + sh[7] * lobe[7] + sh[8] * lobe[8];
}

// A Gaussian splat's colour as the reference rasteriser computes it: our
// rendition of computeColorFromSH (graphdeco-inria/diff-gaussian-rasterization,
// forward.cu), with its constants, one vec3 per coefficient as it holds them.
const HAND_SH_C0: f32 = 0.28209479177387814;
const HAND_SH_C1: f32 = 0.4886025119029199;
const HAND_SH_C2 = array<f32, 5>(1.0925484305920792, -1.0925484305920792, 0.31539156525252005,
    -1.0925484305920792, 0.5462742152960396);
const HAND_SH_C3 = array<f32, 7>(-0.5900435899266435, 2.890611442640554, -0.4570457994644658,
    0.3731763325901154, -0.4570457994644658, 1.445305721320277, -0.5900435899266435);

fn hand_splat_colour(deg: i32, sh: array<vec3<f32>, 16>, pos: vec3<f32>, campos: vec3<f32>) -> vec3<f32> {
    let dir = normalize(pos - campos);
    var result = HAND_SH_C0 * sh[0];
    if (deg > 0) {
        let x = dir.x;
        let y = dir.y;
        let z = dir.z;
        result = result - HAND_SH_C1 * y * sh[1] + HAND_SH_C1 * z * sh[2] - HAND_SH_C1 * x * sh[3];
        if (deg > 1) {
            let xx = x * x;
            let yy = y * y;
            let zz = z * z;
            let xy = x * y;
            let yz = y * z;
            let xz = x * z;
            result = result + HAND_SH_C2[0] * xy * sh[4] + HAND_SH_C2[1] * yz * sh[5]
                + HAND_SH_C2[2] * (2.0 * zz - xx - yy) * sh[6] + HAND_SH_C2[3] * xz * sh[7]
                + HAND_SH_C2[4] * (xx - yy) * sh[8];
            if (deg > 2) {
                result = result + HAND_SH_C3[0] * y * (3.0 * xx - yy) * sh[9]
                    + HAND_SH_C3[1] * xy * z * sh[10] + HAND_SH_C3[2] * y * (4.0 * zz - xx - yy) * sh[11]
                    + HAND_SH_C3[3] * z * (2.0 * zz - 3.0 * xx - 3.0 * yy) * sh[12]
                    + HAND_SH_C3[4] * x * (4.0 * zz - xx - yy) * sh[13]
                    + HAND_SH_C3[5] * z * (xx - yy) * sh[14] + HAND_SH_C3[6] * x * (xx - 3.0 * yy) * sh[15];
            }
        }
    }
    result = result + 0.5;
    return max(result, vec3<f32>(0.0));
}
