//! Eq. 11 with world-frame input: the zxzxz rotation into the normal frame,
//! run by the f64 interpreter after the exact passes, against an
//! independent f64 evaluation of the harmonics.

use std::f64::consts::PI;
use std::time::Instant;

use shgen::exact::{Radical, coefficient_count};
use shgen::ir::{Interpreter, Module, Name, OpCount};
use shgen::methods::{
    Method, NORMAL_FRAME_ANGLES_WGSL, library, mul_cos, mul_cos_world, normal_frame_angles_f64,
    rotate_zxzxz, signed_permutation_band, x90_band,
};
use shgen::passes::{Options, optimize_module};

/// The functions of the method alone, optimised: the full library would
/// also build the Gaunt triple product, which is slow at 16 bands.
fn rotation_module(bands: u32) -> Module {
    let mut module = Module::default();
    for f in [mul_cos(bands), rotate_zxzxz(bands), mul_cos_world(bands)] {
        module.add(f);
    }
    optimize_module(&module, Options::default())
}

fn interpreter(bands: u32) -> Interpreter {
    Interpreter::new(&rotation_module(bands))
}

/// Uniform in [−1, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }

    fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [self.next(), self.next(), self.next()];
            let r2 = v.iter().map(|c| c * c).sum::<f64>();
            if r2 > 0.01 && r2 < 1.0 {
                return unit(v);
            }
        }
    }
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let r = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    v.map(|c| c / r)
}

/// Real SH, ACN order, Condon–Shortley phase, by the textbook recurrence
/// for P_l^m / sin^m θ and Re/Im of (x + iy)^m; independent of the library.
fn harmonics(bands: u32, d: [f64; 3]) -> Vec<f64> {
    let [x, y, z] = d;
    let bands = bands as usize;
    let mut out = vec![0.0; bands * bands];
    let (mut re, mut im) = (1.0f64, 0.0f64);
    let mut diagonal = 1.0; // (−1)^m (2m−1)!!
    for m in 0..bands {
        if m > 0 {
            (re, im) = (re * x - im * y, re * y + im * x);
            diagonal *= -((2 * m - 1) as f64);
        }
        let mut legendre = vec![diagonal];
        for l in m + 1..bands {
            let previous = legendre[l - m - 1];
            let before = if l >= m + 2 { legendre[l - m - 2] } else { 0.0 };
            legendre.push(
                ((2 * l - 1) as f64 * z * previous - (l + m - 1) as f64 * before) / (l - m) as f64,
            );
        }
        for l in m..bands {
            let ratio: f64 = (l - m + 1..=l + m).map(|k| k as f64).product();
            let k = ((2 * l + 1) as f64 / (4.0 * PI) / ratio).sqrt() * legendre[l - m];
            let i = l * (l + 1);
            if m == 0 {
                out[i] = k;
            } else {
                out[i + m] = 2f64.sqrt() * k * re;
                out[i - m] = 2f64.sqrt() * k * im;
            }
        }
    }
    out
}

fn evaluate(bands: u32, coefficients: &[f64], d: [f64; 3]) -> f64 {
    harmonics(bands, d)
        .iter()
        .zip(coefficients)
        .map(|(y, c)| y * c)
        .sum()
}

/// Rᵀ·d for R = Ry(β)·Rz(α): Rᵀ = Rz(−α)·Ry(−β).
fn inverse_rotate(angles: [f64; 4], d: [f64; 3]) -> [f64; 3] {
    let [ca, sa, cb, sb] = angles;
    let [x, y, z] = d;
    let (x, z) = (cb * x - sb * z, sb * x + cb * z);
    [ca * x + sa * y, -sa * x + ca * y, z]
}

/// Checks f_normal(d) = f_world(Rᵀ·d) at random d and f_normal(+z) = f_world(n).
fn check_rotation(
    interpreter: &Interpreter,
    bands: u32,
    n: [f64; 3],
    random: &mut Random,
    tolerance: f64,
) {
    let world = random.vector(coefficient_count(bands));
    let angles = normal_frame_angles_f64(n);
    assert!(angles.iter().all(|a| a.is_finite()), "angles of {n:?}");
    let normal = interpreter
        .run(Name::RotateZxzxz, &[world.clone(), angles.to_vec()])
        .unwrap();
    assert!(normal.iter().all(|c| c.is_finite()));
    let mut directions: Vec<[f64; 3]> = (0..8).map(|_| random.unit()).collect();
    directions.push([0.0, 0.0, 1.0]);
    for d in directions {
        let expected = evaluate(bands, &world, inverse_rotate(angles, d));
        let got = evaluate(bands, &normal, d);
        assert!(
            (got - expected).abs() < tolerance,
            "bands {bands}, n {n:?}, d {d:?}: {got} vs {expected}"
        );
    }
    let at_normal = evaluate(bands, &world, n);
    let at_pole = evaluate(bands, &normal, [0.0, 0.0, 1.0]);
    assert!(
        (at_pole - at_normal).abs() < tolerance,
        "bands {bands}, n {n:?}: f_normal(+z) = {at_pole}, f_world(n) = {at_normal}"
    );
}

#[test]
fn the_harmonics_of_the_test_match_known_values() {
    let d = unit([0.3, -0.5, 0.7]);
    let y = harmonics(3, d);
    let [x, yy, z] = d;
    let expected = [
        0.282095,
        -0.488603 * yy,
        0.488603 * z,
        -0.488603 * x,
        1.092548 * x * yy,
        -1.092548 * yy * z,
        0.315392 * (3.0 * z * z - 1.0),
        -1.092548 * x * z,
        0.546274 * (x * x - yy * yy),
    ];
    for (i, (a, b)) in y.iter().zip(expected).enumerate() {
        assert!((a - b).abs() < 1e-6, "Y_{i}: {a} vs {b}");
    }
}

#[test]
fn rotation_into_the_normal_frame_agrees_with_rotated_directions() {
    let mut random = Random(7);
    for bands in 1..=9 {
        let interpreter = interpreter(bands);
        for _ in 0..4 {
            let n = random.unit();
            check_rotation(&interpreter, bands, n, &mut random, 1e-12);
        }
    }
    let interpreter = interpreter(16);
    for _ in 0..3 {
        let n = random.unit();
        check_rotation(&interpreter, 16, n, &mut random, 1e-10);
    }
}

#[test]
fn poles_and_axes_stay_finite_and_correct() {
    let mut random = Random(11);
    let near = 1e-7;
    let normals = [
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        unit([near, 0.0, 1.0]),
        unit([0.0, -near, 1.0]),
        unit([near, near, -1.0]),
        unit([-near, 0.0, -1.0]),
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
    ];
    for bands in [3, 9, 16] {
        let interpreter = interpreter(bands);
        for n in normals {
            check_rotation(&interpreter, bands, n, &mut random, 1e-9);
        }
    }
}

#[test]
fn normal_frame_angles_map_the_normal_to_plus_z() {
    let mut random = Random(3);
    for _ in 0..100 {
        let n = random.unit();
        let angles = normal_frame_angles_f64(n);
        // Rᵀ·(+z) = n.
        let back = inverse_rotate(angles, [0.0, 0.0, 1.0]);
        for (a, b) in back.iter().zip(n) {
            assert!((a - b).abs() < 1e-15, "{n:?} → {back:?}");
        }
    }
    assert_eq!(
        normal_frame_angles_f64([0.0, 0.0, -1.0]),
        [1.0, 0.0, -1.0, 0.0]
    );
}

/// Σ_j a_j·b_j exactly; every product in one sum shares √(q_i·q_k), so
/// the partial sums stay single radicals.
fn exact_dot(a: &[Radical], b: &[Radical]) -> Radical {
    a.iter().zip(b).fold(Radical::zero(), |sum, (x, y)| {
        sum.checked_add(&x.mul(y))
            .expect("products of one row pair share their radical")
    })
}

#[test]
fn x90_matrices_are_exactly_orthogonal() {
    for l in 0..16u32 {
        let size = 2 * l as usize + 1;
        let matrix = x90_band(l);
        let rows: Vec<&[Radical]> = matrix.chunks(size).collect();
        for i in 0..size {
            for k in 0..size {
                let expected = if i == k {
                    Radical::one()
                } else {
                    Radical::zero()
                };
                assert_eq!(
                    exact_dot(rows[i], rows[k]),
                    expected,
                    "l {l}, rows {i}, {k}"
                );
            }
        }
    }
}

#[test]
fn x_minus_90_is_the_transpose_of_x_plus_90() {
    // Rotating by X(−90°) composes with X(+90°): (x, y, z) ↦ (x, −z, y).
    for l in 0..8u32 {
        let size = 2 * l as usize + 1;
        let plus = x90_band(l);
        let minus = signed_permutation_band(l, [(0, false), (2, true), (1, false)]);
        for i in 0..size {
            for j in 0..size {
                assert_eq!(minus[i * size + j], plus[j * size + i], "l {l}, ({i}, {j})");
            }
        }
    }
}

#[test]
fn world_frame_eq11_at_three_bands_is_ramamoorthi_hanrahan_irradiance() {
    let interpreter = Interpreter::new(&optimize_module(
        &library(3, &[Method::Eq11Rot]),
        Options::default(),
    ));
    let mut random = Random(5);
    for _ in 0..50 {
        let l = random.vector(9);
        let n = random.unit();
        let t = interpreter
            .run(
                Name::MulCosWorld,
                &[l.clone(), normal_frame_angles_f64(n).to_vec()],
            )
            .unwrap();
        let diffuse = interpreter.run(Name::DiffuseFromProduct, &[t]).unwrap()[0];
        // R&H's real SH drop the Condon–Shortley phase: their Y_11, Y_1,−1,
        // Y_21, Y_2,−1 are the negatives of ours, so those coefficients flip.
        let [l00, l1m1, l10, l11, l2m2, l2m1, l20, l21, l22] =
            [l[0], -l[1], l[2], -l[3], l[4], -l[5], l[6], -l[7], l[8]];
        let (c1, c2, c3, c4, c5) = (0.429043, 0.511664, 0.743125, 0.886227, 0.247708);
        let [x, y, z] = n;
        let irradiance = c1 * l22 * (x * x - y * y) + c3 * l20 * z * z + c4 * l00 - c5 * l20
            + 2.0 * c1 * (l2m2 * x * y + l21 * x * z + l2m1 * y * z)
            + 2.0 * c2 * (l11 * x + l1m1 * y + l10 * z);
        // R&H's constants carry six digits.
        assert!(
            (diffuse - irradiance).abs() < 1e-5,
            "n {n:?}: {diffuse} vs {irradiance}"
        );
    }
}

#[test]
fn multiplies_stay_within_k_plus_the_zxzxz_budget() {
    let budgets = [(3, 19 + 56), (5, 77 + 208), (7, 191 + 488), (9, 377 + 924)];
    let mut report = Vec::new();
    for bands in 1..=16 {
        let start = Instant::now();
        let module = rotation_module(bands);
        let elapsed = start.elapsed();
        let counts = OpCount::of_module(&module);
        let (total, rotation) = (
            counts[&Name::MulCosWorld.into()],
            counts[&Name::RotateZxzxz.into()],
        );
        report.push(format!(
            "N={bands}: mul_cos_world mul {} add {} (rotation mul {} add {}), built in {elapsed:.2?}",
            total.mul, total.add, rotation.mul, rotation.add
        ));
        if let Some((_, budget)) = budgets.iter().find(|(b, _)| *b == bands) {
            assert!(total.mul <= *budget, "N={bands}: {} > {budget}", total.mul);
        }
    }
    println!("{}", report.join("\n"));
}

#[test]
fn the_wgsl_prelude_is_valid_wgsl() {
    let name = format!("sh_{}", Name::NormalFrameAngles);
    let source = NORMAL_FRAME_ANGLES_WGSL.replace("{name}", &name);
    let module = naga::front::wgsl::parse_str(&source).expect("prelude parses");
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .expect("prelude validates");
    assert!(source.contains(&format!("fn {name}(n: vec3<f32>) -> vec4<f32>")));
}

#[test]
fn eq11_rot_is_a_method_with_its_cli_name() {
    assert!(Method::ALL.contains(&Method::Eq11Rot));
    assert_eq!(Method::Eq11Rot.name(), "eq11-rot");
    assert_eq!(Method::Eq11Rot.function(), Name::MulCosWorld);
    assert_eq!(Method::Eq11Rot.max_bands(), 16);
    assert_eq!(
        serde_json::to_string(&Method::Eq11Rot).unwrap(),
        "\"eq11-rot\""
    );
}

#[test]
fn signs_of_the_x90_matrices_are_absorbed_into_sums() {
    // x·(−1) from the ±1 entries of X(±90°) moves into subtractions.
    let minus_one = Radical::from_integer(-1);
    for bands in 2..=9 {
        let mut module = Module::default();
        module.add(rotate_zxzxz(bands));
        let optimised = optimize_module(&module, Options::default());
        let body = &optimised.function(Name::RotateZxzxz).unwrap().body;
        let negations = body
            .iter()
            .filter(|op| match op {
                shgen::ir::Op::Mul(a, b) => [a, b].iter().any(|o| o.constant() == Some(&minus_one)),
                _ => false,
            })
            .count();
        assert_eq!(negations, 0, "{bands} bands");
    }
}
