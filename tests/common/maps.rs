//! Environment maps for the tests: band-limited ones rendered from known
//! coefficients, and maps written as `.hdr` or `.exr` files.

use std::path::Path;

use shgen::environment::{Basis, EnvironmentMap, Layout};
use shgen::exact::{coefficient_count, degree_order};

/// A band-limited environment: coefficients that fall as 1/(l + 1), with
/// enough of band 0 to keep the radiance positive.
pub fn synthetic(bands: u32) -> Vec<[f64; 3]> {
    (0..coefficient_count(bands))
        .map(|i| {
            let l = degree_order(i).0 as f64;
            let wobble = |k: f64| ((i as f64 + 1.0) * k).sin() / (l + 1.0);
            if i == 0 {
                [6.0, 5.0, 7.0]
            } else {
                [wobble(1.3), wobble(2.1), wobble(0.7)]
            }
        })
        .collect()
}

/// Σ c_i·Y_i rendered at the texels' sample directions of `layout`.
pub fn render(layout: Layout, size: usize, coefficients: &[[f64; 3]]) -> EnvironmentMap {
    let basis = Basis::new(coefficients.len().isqrt() as u32);
    EnvironmentMap::render(layout, size, |d| {
        let mut y = vec![0.0; coefficients.len()];
        basis.eval(d, &mut y);
        let mut value = [0.0; 3];
        for (c, y) in coefficients.iter().zip(&y) {
            for ch in 0..3 {
                value[ch] += c[ch] * y;
            }
        }
        value
    })
}

/// Writes `width × height` RGB texels as `.hdr` or `.exr`, by the extension.
pub fn save(path: &Path, width: usize, height: usize, texels: &[[f32; 3]]) {
    let raw = texels.iter().flatten().copied().collect();
    let image = image::Rgb32FImage::from_raw(width as u32, height as u32, raw).unwrap();
    image::DynamicImage::ImageRgb32F(image).save(path).unwrap();
}

/// Writes `map` as `.hdr` or `.exr`, by the extension.
pub fn save_map(path: &Path, map: &EnvironmentMap) {
    save(path, map.width(), map.height(), map.texels());
}
