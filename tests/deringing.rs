//! `--window auto` on the sky of issue 39: a uniform sky with a sun of 1.5°
//! radius 10⁶ times as bright (`Synthetic::Sun`), whose 9-band irradiance
//! dips to −1.3% of its peak and radiance to −14%. The window found is
//! proven ≥ 0 and within 1% of the largest cutoff that a dense sample of
//! other directions does not refute.

use std::f64::consts::PI;

use shgen::brackets::WindowKind;
use shgen::environment::{
    Basis, EnvironmentMap, Layout, Projection, Rotation, Synthetic, Target, certified_minimum,
    find_window, project_without_rmse,
};
use shgen::exact::degree_order;

/// The sun sky's unwindowed 9-band probe, from a 512×256 map.
fn sun_probe() -> Vec<[f64; 3]> {
    let map = EnvironmentMap::render(Layout::Equirect, 256, |d| Synthetic::Sun.radiance(d));
    let projection = Projection {
        bands: shgen::bands::Bands::of(9),
        window: shgen::Window::NONE,
        rotation: Rotation::IDENTITY,
    };
    project_without_rmse(&map, &projection).coefficients
}

/// The largest cutoff W, from 36 bands down by 1/16 band and then by
/// 1/256, at which none of 8000 seeded random directions sees the target
/// below 0 under sinc⁴ (per band, in f64): no cutoff the scan passed holds.
fn largest_not_refuted(coefficients: &[[f64; 3]], target: Target) -> f64 {
    let basis = Basis::new(9);
    let factors: Vec<f64> = (0..9)
        .map(|l| match target {
            Target::Radiance => 1.0,
            Target::Irradiance => shgen::brackets::clamped_cosine_convolution(l).to_f64(),
        })
        .collect();
    let mut random = crate::common::random::Random(0x0123_4567_89ab_cdef);
    let mut y = vec![0.0; 81];
    let per_band: Vec<[[f64; 9]; 3]> = (0..8000)
        .map(|_| {
            basis.eval(random.unit(), &mut y);
            let mut bands = [[0.0; 9]; 3];
            for (i, yi) in y.iter().enumerate() {
                let l = degree_order(i).0 as usize;
                for ch in 0..3 {
                    bands[ch][l] += factors[l] * coefficients[i][ch] * yi;
                }
            }
            bands
        })
        .collect();
    let sinc4 = |x: f64| {
        if x >= 1.0 {
            0.0
        } else if x == 0.0 {
            1.0
        } else {
            ((PI * x).sin() / (PI * x)).powi(4)
        }
    };
    let refuted = |w: f64| {
        let weights: Vec<f64> = (0..9).map(|l| sinc4(l as f64 / w)).collect();
        per_band.iter().any(|sample| {
            sample
                .iter()
                .any(|bands| bands.iter().zip(&weights).map(|(b, w)| b * w).sum::<f64>() < 0.0)
        })
    };
    let mut p = 36 * 256;
    while p > 256 && refuted(f64::from(p) / 256.0) {
        p -= 16;
    }
    let mut fine = p + 15;
    while fine > p && refuted(f64::from(fine) / 256.0) {
        fine -= 1;
    }
    f64::from(fine) / 256.0
}

#[test]
fn auto_proves_the_sun_sky_non_negative_at_nearly_the_largest_cutoff() {
    let probe = sun_probe();
    for (target, dip) in [(Target::Irradiance, -0.013), (Target::Radiance, -0.13)] {
        let before = certified_minimum(&probe, shgen::Window::NONE, target);
        for m in &before {
            assert!(m.sampled / m.peak < dip, "{target:?}: {m:?}");
            assert!(m.certified <= m.sampled);
        }
        let window = find_window(&probe, target, WindowKind::Sinc4);
        for m in certified_minimum(&probe, window, target) {
            assert!(m.certified >= 0.0, "{target:?} under {window}: {m:?}");
        }
        let chosen: f64 = {
            let cutoff = window.to_string();
            let (p, q) = cutoff["sinc4:".len()..]
                .split_once('/')
                .unwrap_or((&cutoff[6..], "1"));
            p.parse::<f64>().unwrap() / q.parse::<f64>().unwrap()
        };
        let largest = largest_not_refuted(&probe, target);
        assert!(
            chosen >= 0.99 * largest,
            "{target:?}: {window} ({chosen}) against {largest} not refuted"
        );
    }
}

#[test]
fn project_writes_the_window_it_proved_and_refuses_a_bad_target() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sun.exr");
    crate::common::maps::save_map(
        &map,
        &EnvironmentMap::render(Layout::Equirect, 128, |d| Synthetic::Sun.radiance(d)),
    );
    let out = dir.path().join("probe.json");
    let run = project_at_nine_bands(&map, "auto:radiance", "-o", &out);
    let stdout = crate::common::binary::success(&run);
    assert!(stdout.contains("window auto (radiance, sinc4)"), "{stdout}");
    let probe: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let deringing = &probe["deringing"];
    assert_eq!(probe["window"], deringing["window"]);
    assert_eq!(deringing["target"], "radiance");
    for ch in 0..3 {
        assert!(deringing["after"][ch]["certified"].as_f64().unwrap() >= 0.0);
        assert!(deringing["before"][ch]["sampled"].as_f64().unwrap() < 0.0);
    }
    for (window, says) in [
        ("auto:brightness", "expected auto[:radiance|irradiance]"),
        (
            "auto:irradiance:gauss",
            "expected auto[:radiance|irradiance]",
        ),
    ] {
        let run = project_at_nine_bands(&map, window, "-o", &out);
        let (code, message) = crate::common::binary::failure(&run);
        assert_eq!(code, 2);
        assert!(message.contains(says), "{message}");
    }
}

/// Runs `shgen project MAP --bands 9 --window WINDOW OUTPUT_FLAG OUTPUT`.
fn project_at_nine_bands(
    map: &std::path::Path,
    window: &str,
    output_flag: &str,
    output: &std::path::Path,
) -> std::process::Output {
    crate::common::binary::shgen(&[
        std::ffi::OsStr::new("project"),
        map.as_os_str(),
        "--bands".as_ref(),
        "9".as_ref(),
        "--window".as_ref(),
        window.as_ref(),
        output_flag.as_ref(),
        output.as_os_str(),
    ])
}

/// Whether a PNG holds a pure red pixel, `--preview`'s mark of a channel
/// below 0, and its size.
fn has_red(png: &[u8]) -> (bool, (u32, u32)) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .unwrap();
    let mut rgb = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut rgb).unwrap();
    let red = rgb.chunks(3).any(|p| p == [255, 0, 0]);
    (red, (frame.width, frame.height))
}

#[test]
fn the_preview_shows_the_sky_ringing_and_auto_without_it() {
    // The sky as tests/deringing.rs's other tests have it, from a 512×256 map.
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sun.hdr");
    let sky = EnvironmentMap::render(Layout::Equirect, 256, |d| Synthetic::Sun.radiance(d));
    crate::common::maps::save_map(&map, &sky);
    let preview = |window: &str| {
        let png = dir.path().join(format!("{window}.png"));
        let run = project_at_nine_bands(&map, window, "--preview", &png);
        crate::common::binary::success(&run);
        std::fs::read(png).unwrap()
    };
    // The README shows these two: refresh them with UPDATE_EXPECT=1.
    for (window, shown, red) in [
        ("none", "deringing-none.png", true),
        ("auto", "deringing-auto.png", false),
    ] {
        let png = preview(window);
        assert_eq!(has_red(&png), (red, (512, 256)), "{window}");
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("docs")
            .join(shown);
        if std::env::var_os("UPDATE_EXPECT").is_some() {
            std::fs::write(&path, &png).unwrap();
        }
        assert!(
            std::fs::read(&path).ok() == Some(png),
            "{} is stale: refresh with UPDATE_EXPECT=1",
            path.display()
        );
    }
    // With auto:radiance the preview is the radiance, proven ≥ 0 too.
    assert_eq!(has_red(&preview("auto:radiance")), (false, (512, 256)));
}
