//! Projection of environment maps against band-limited and cap
//! environments whose coefficients are known, and the quadrature table
//! docs/environment.md quotes (`tests/out/environment_quadrature.md`, refreshed
//! with `UPDATE_EXPECT=1`).

use crate::common;

use std::f64::consts::PI;

use common::maps::{render, synthetic};
use shgen::Window;
use shgen::bands::Bands;
use shgen::environment::{Basis, EnvironmentMap, Layout, Projection, Rotation, project};
use shgen::exact::{coefficient_count, degree_order};
use shgen::ir::{Interpreter, Module, Name};

/// ‖found − expected‖ / ‖expected‖ over every coefficient and channel.
fn relative_error(found: &[[f64; 3]], expected: &[[f64; 3]]) -> f64 {
    let difference: f64 = found
        .iter()
        .zip(expected)
        .flat_map(|(a, b)| (0..3).map(move |ch| (a[ch] - b[ch]).powi(2)))
        .sum();
    let norm: f64 = expected.iter().flatten().map(|x| x * x).sum();
    (difference / norm).sqrt()
}

fn projection(bands: u32) -> Projection {
    Projection {
        bands: Bands::of(bands),
        window: Window::NONE,
        rotation: Rotation::IDENTITY,
    }
}

/// The equirectangular heights and cube-face sides of the table: each
/// cube has about the texels (side ≈ height/√3) of the map beside it.
const SIZES: [(usize, usize); 5] = [(16, 9), (32, 18), (64, 37), (128, 74), (256, 148)];

fn quadrature_error(layout: Layout, size: usize, bands: u32) -> f64 {
    let c = synthetic(bands);
    relative_error(
        &project(&render(layout, size, &c), &projection(bands)).coefficients,
        &c,
    )
}

#[test]
fn a_band_limited_map_at_256_by_128_is_recovered() {
    // Measured: 7.5e-9 and 1.7e-7.
    let at_3 = quadrature_error(Layout::Equirect, 128, 3);
    let at_9 = quadrature_error(Layout::Equirect, 128, 9);
    assert!(at_3 < 1e-8, "3 bands: {at_3:e}");
    assert!(at_9 < 1e-6, "9 bands: {at_9:e}");
    // Fourth order: the error falls sixteenfold as the texels halve.
    let coarser = quadrature_error(Layout::Equirect, 64, 9);
    assert!(
        (15.0..17.0).contains(&(coarser / at_9)),
        "{coarser:e} / {at_9:e}"
    );
    // A cube strip's texel centres are second order: fourfold.
    let (fine, coarse) = (
        quadrature_error(Layout::HorizontalStrip, 74, 9),
        quadrature_error(Layout::HorizontalStrip, 37, 9),
    );
    assert!(
        (3.8..4.2).contains(&(coarse / fine)),
        "{coarse:e} / {fine:e}"
    );
}

/// The table of relative error against resolution, as docs/environment.md has it.
#[test]
fn quadrature_table_is_current() {
    let mut table =
        String::from("| bands | equirect | error | cube strip | error |\n|---|---|---|---|---|\n");
    for bands in [3, 9] {
        for (height, face) in SIZES {
            table += &format!(
                "| {bands} | {}×{height} | {:.1e} | 6×{face}×{face} | {:.1e} |\n",
                2 * height,
                quadrature_error(Layout::Equirect, height, bands),
                quadrature_error(Layout::HorizontalStrip, face, bands),
            );
        }
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/out/environment_quadrature.md");
    if std::env::var_os("UPDATE_EXPECT").is_some() {
        std::fs::write(&path, &table).unwrap();
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_default();
    assert_eq!(table, expected, "refresh with UPDATE_EXPECT=1");
    let docs = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/environment.md"),
    )
    .unwrap();
    assert!(
        docs.contains(&table),
        "docs/environment.md's quadrature table differs from {}",
        path.display()
    );
}

#[test]
fn strips_and_the_cross_project_alike() {
    let c = synthetic(5);
    let horizontal = project(&render(Layout::HorizontalStrip, 24, &c), &projection(5));
    for layout in [Layout::VerticalStrip, Layout::HorizontalCross] {
        let other = project(&render(layout, 24, &c), &projection(5));
        assert!(
            relative_error(&horizontal.coefficients, &other.coefficients) < 1e-13,
            "{layout:?}"
        );
    }
}

/// A cap of half-angle α about a, radiance 1: L_lm = √(4π/(2l+1))·z_l·Y_lm(a)
/// with z_l from the IR's `cap_zh`.
fn cap_coefficients(bands: u32, cos_alpha: f64, axis: [f64; 3]) -> Vec<[f64; 3]> {
    let mut module = Module::default();
    module.add(shgen::methods::cap_zh(bands));
    let z = Interpreter::new(&module)
        .run(Name::CapZh, &[vec![cos_alpha]])
        .unwrap();
    let mut y = vec![0.0; coefficient_count(bands)];
    Basis::new(bands).eval(axis, &mut y);
    y.iter()
        .enumerate()
        .map(|(i, y)| {
            let l = degree_order(i).0 as f64;
            let value = (4.0 * PI / (2.0 * l + 1.0)).sqrt() * z[l as usize] * y;
            [value; 3]
        })
        .collect()
}

#[test]
fn a_cap_converges_to_cap_zh_rotated_to_its_axis() {
    let (bands, cos_alpha) = (9, 0.8);
    let axis = [0.36, 0.48, 0.8];
    let inside = |d: [f64; 3]| d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2] >= cos_alpha;
    let expected = cap_coefficients(bands, cos_alpha, axis);
    let errors: Vec<f64> = [64, 256]
        .map(|size| {
            let map = EnvironmentMap::render(Layout::Equirect, size, |d| {
                [f64::from(u8::from(inside(d))); 3]
            });
            relative_error(&project(&map, &projection(bands)).coefficients, &expected)
        })
        .to_vec();
    // Measured: 1.2% at 128×64, 0.17% at 512×256.
    assert!(
        errors[1] < 2.5e-3 && errors[1] < errors[0] / 4.0,
        "{errors:?}"
    );
}

#[test]
fn a_rotation_turns_the_environment() {
    let (bands, cos_alpha) = (5, 0.9);
    let map = EnvironmentMap::render(Layout::HorizontalStrip, 96, |d| {
        [f64::from(u8::from(d[1] >= cos_alpha)); 3]
    });
    let rotation = Rotation::axis_angle([1.0, 0.0, 0.0], 90.0).unwrap();
    let turned = rotation.apply([0.0, 1.0, 0.0]);
    assert!(
        (turned[2] - 1.0).abs() < 1e-15,
        "+y turns to +z: {turned:?}"
    );
    let probe = project(
        &map,
        &Projection {
            rotation,
            ..projection(bands)
        },
    );
    let error = relative_error(
        &probe.coefficients,
        &cap_coefficients(bands, cos_alpha, turned),
    );
    assert!(error < 2e-2, "{error:e}");
}

/// A probe turned by `rotate_probe` is the probe of its map turned: at
/// R·d it takes the value the original takes at d, for any band count and
/// rotation (the quadrature is exact), and the map's projection under R
/// agrees within the map's own quadrature error.
#[test]
fn a_probe_turns_as_its_map_does() {
    let mut random = common::random::Random(5);
    for bands in [1, 2, 3, 9, 16] {
        let count = coefficient_count(bands);
        let original: Vec<[f64; 3]> = (0..count).map(|_| [(); 3].map(|_| random.next())).collect();
        let rotation = Rotation::axis_angle(random.unit(), 360.0 * random.next()).unwrap();
        let turned = shgen::environment::rotate_probe(&original, &rotation);
        let basis = Basis::new(bands);
        let value = |c: &[[f64; 3]], d: [f64; 3]| {
            let mut y = vec![0.0; count];
            basis.eval(d, &mut y);
            [0, 1, 2].map(|ch| y.iter().zip(c).map(|(y, c)| y * c[ch]).sum::<f64>())
        };
        for _ in 0..20 {
            let d = random.unit();
            let (before, after) = (value(&original, d), value(&turned, rotation.apply(d)));
            for ch in 0..3 {
                assert!(
                    (before[ch] - after[ch]).abs() < 1e-11,
                    "{bands} bands: {before:?} {after:?}"
                );
            }
        }
        let back = shgen::environment::rotate_probe(&turned, &rotation.inverse());
        assert!(relative_error(&back, &original) < 1e-12, "{bands} bands");
    }
    let bands = 5;
    let map = render(Layout::Equirect, 128, &synthetic(bands));
    let rotation = Rotation::axis_angle([1.0, 2.0, 3.0], 40.0).unwrap();
    let projected = |rotation| {
        project(
            &map,
            &Projection {
                rotation,
                ..projection(bands)
            },
        )
        .coefficients
    };
    let turned = shgen::environment::rotate_probe(&projected(Rotation::IDENTITY), &rotation);
    let error = relative_error(&turned, &projected(rotation));
    assert!(error < 1e-5, "{error:e}");
}

#[test]
fn spectrum_rmse_and_window_agree() {
    let bands = 4;
    let c = synthetic(bands);
    let map = render(Layout::Equirect, 64, &c);
    let plain = project(&map, &projection(bands));
    // Band-limited: the bands hold the map's energy; the rest is quadrature.
    let held: f64 = plain.energy_per_band.iter().map(|e| e[0]).sum();
    assert!((held / plain.map_energy[0] - 1.0).abs() < 1e-3);
    let rmse_of = |probe: &shgen::environment::Probe| probe.rmse.expect("project measures it");
    assert!(
        rmse_of(&plain).iter().all(|&e| e < 2e-3),
        "{:?}",
        plain.rmse
    );
    // Two bands drop the rest, which Parseval puts in the RMSE.
    let truncated = project(&map, &projection(2));
    let dropped: f64 = plain.energy_per_band[2..].iter().map(|e| e[0]).sum();
    let rmse = (dropped / (4.0 * PI)).sqrt();
    assert!(
        (rmse_of(&truncated)[0] / rmse - 1.0).abs() < 1e-2,
        "{} vs {rmse}",
        rmse_of(&truncated)[0]
    );
    // hann:4 scales band l by (1 + cos(πl/4))/2.
    let window = Window::parse("hann:4").unwrap();
    let hann = project(
        &map,
        &Projection {
            window,
            ..projection(bands)
        },
    );
    for (i, (w, p)) in hann
        .coefficients
        .iter()
        .zip(&plain.coefficients)
        .enumerate()
    {
        let l = degree_order(i).0 as f64;
        let weight = (1.0 + (PI * l / 4.0).cos()) / 2.0;
        assert!((w[1] - weight * p[1]).abs() < 1e-12);
    }
}
