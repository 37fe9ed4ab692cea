//! The emitted projection kernel on the GPU against the CPU's f64 projection.

use shgen::bands::Bands;
use shgen::environment::{
    Basis, EnvironmentMap, Layout, Projection, Rotation, project, project_on_gpu,
};
use shgen::exact::coefficient_count;
use shgen::gpu::{AdapterChoice, Gpu};

/// A sky with a sun: smooth, with one sharp feature, positive.
fn sky(d: [f64; 3]) -> [f64; 3] {
    let sun = [0.3, 0.8, -0.52];
    let toward = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
    let glow = if toward > 0.98 { 40.0 } else { 0.0 };
    [
        0.6 + 0.4 * d[1] + glow,
        0.7 + 0.3 * d[1] + glow,
        1.0 + 0.5 * d[1].max(0.0) + glow,
    ]
}

#[test]
fn the_kernel_agrees_with_the_cpu_within_f32_summation_error() {
    // One pipeline per band count, whatever the layout.
    let gpu = Gpu::new(&AdapterChoice::Auto).unwrap().keeping_pipelines();
    for (layout, size) in [
        (Layout::Equirect, 128),
        (Layout::HorizontalStrip, 48),
        (Layout::VerticalStrip, 16),
        (Layout::HorizontalCross, 24),
    ] {
        let map = EnvironmentMap::render(layout, size, sky);
        // A cross's unread corner may hold anything: the kernel skips it.
        let map = match layout {
            Layout::HorizontalCross => {
                let mut texels = map.texels().to_vec();
                texels[0] = [f32::NAN; 3];
                EnvironmentMap::new(map.width(), map.height(), texels).unwrap()
            }
            _ => map,
        };
        for bands in [3, 9] {
            let bands = Bands::of(bands);
            let cpu = project(
                &map,
                &Projection {
                    bands,
                    window: shgen::Window::NONE,
                    rotation: Rotation::IDENTITY,
                },
            );
            let gpu = project_on_gpu(&gpu, &[&map], bands, 1).unwrap();
            // M_i = Σ |L·Y_i·Ω|: the scale of each sum's rounding.
            let magnitude = magnitudes(&map, bands.get());
            for (i, (g, c)) in gpu.coefficients[0]
                .iter()
                .zip(&cpu.coefficients)
                .enumerate()
            {
                for ch in 0..3 {
                    // Measured: at most 1.7·ε·M, at 9 bands.
                    let bound = 8.0 * f64::from(f32::EPSILON) * magnitude[i][ch];
                    let error = (g[ch] - c[ch]).abs();
                    assert!(
                        error <= bound,
                        "{layout:?} at {} bands, coefficient {i}: GPU {} vs CPU {} (bound {bound:e})",
                        bands.get(),
                        g[ch],
                        c[ch]
                    );
                }
            }
        }
    }
}

/// Σ |L·Y_i·Ω| per coefficient and channel.
fn magnitudes(map: &EnvironmentMap, bands: u32) -> Vec<[f64; 3]> {
    let count = coefficient_count(bands);
    let basis = Basis::new(bands);
    let mut y = vec![0.0; count];
    let mut out = vec![[0.0; 3]; count];
    map.for_each_texel(|d, omega, radiance| {
        basis.eval(d, &mut y);
        for (sums, y) in out.iter_mut().zip(&y) {
            for ch in 0..3 {
                sums[ch] += (f64::from(radiance[ch]) * y * omega).abs();
            }
        }
    });
    out
}
