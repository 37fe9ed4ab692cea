//! `project --preview`: a probe's irradiance (or radiance) over the sphere
//! as an equirectangular PNG, laid out as `project` reads equirectangular
//! maps, so that ringing shows: every pixel with a channel below 0 is red.

use std::f64::consts::PI;

use crate::environment::{Target, target_values};
use crate::error::Result;

/// The preview's width in pixels; its height is half that.
pub const WIDTH: usize = 512;

/// Red: where a channel is below 0.
const NEGATIVE: [u8; 3] = [255, 0, 0];

/// The PNG of `coefficients`' `target` over the sphere, each channel over
/// the largest value of any channel, on sRGB's curve.
pub fn preview_png(coefficients: &[[f64; 3]], target: Target) -> Result<Vec<u8>> {
    let height = WIDTH / 2;
    let directions = (0..WIDTH * height).map(|pixel| {
        let theta = ((pixel / WIDTH) as f64 + 0.5) / height as f64 * PI;
        let phi = ((pixel % WIDTH) as f64 + 0.5) / WIDTH as f64 * 2.0 * PI;
        // The inverse of the reader's θ = acos y, φ = atan2(−x, z).
        [
            -theta.sin() * phi.sin(),
            theta.cos(),
            theta.sin() * phi.cos(),
        ]
    });
    let values = target_values(coefficients, target, directions);
    let peak = values.iter().flatten().fold(0.0_f64, |a, &v| a.max(v));
    let rgb: Vec<u8> = values
        .iter()
        .flat_map(|v| match v.iter().any(|&c| c < 0.0) {
            true => NEGATIVE,
            false => v.map(|c| crate::bench::srgb_byte((c / peak) as f32)),
        })
        .collect();
    crate::bench::encode_png(WIDTH as u32, height as u32, &rgb)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::Basis;

    /// The colour of the pixel nearest direction d in a decoded preview.
    fn pixel_toward(png: &[u8], [x, y, z]: [f64; 3]) -> [u8; 3] {
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut data = vec![0; reader.output_buffer_size()];
        reader.next_frame(&mut data).unwrap();
        let row = (y.acos() / PI * (WIDTH / 2) as f64) as usize;
        let column = ((-x).atan2(z).rem_euclid(2.0 * PI) / (2.0 * PI) * WIDTH as f64) as usize;
        let at = 3 * (row * WIDTH + column);
        [data[at], data[at + 1], data[at + 2]]
    }

    #[test]
    fn a_ringing_probe_shows_red_where_it_dips_below_zero() {
        // A directional light toward +z at 3 bands: its radiance dips below 0
        // at z = −1/5, its irradiance at z = −8/15, and both are above 0 at −z.
        let basis = Basis::new(3);
        let mut y = vec![0.0; 9];
        basis.eval([0.0, 0.0, 1.0], &mut y);
        let probe: Vec<[f64; 3]> = y.iter().map(|&v| [v; 3]).collect();
        let toward = |z: f64| [(1.0 - z * z).sqrt(), 0.0, z];
        let radiance = preview_png(&probe, Target::Radiance).unwrap();
        assert_eq!(pixel_toward(&radiance, toward(1.0)), [255, 255, 255]);
        assert_eq!(pixel_toward(&radiance, toward(-0.2)), NEGATIVE);
        let irradiance = preview_png(&probe, Target::Irradiance).unwrap();
        assert_eq!(pixel_toward(&irradiance, toward(-8.0 / 15.0)), NEGATIVE);
        let [r, g, b] = pixel_toward(&irradiance, toward(-1.0));
        assert!(r == g && g == b && r > 0, "{r} {g} {b}");
    }
}
