//! Linear HDR images: error against the reference, and PNG output.

use super::ImageError;
use crate::error::{Error, Result};

/// Error at which the difference heat-map saturates, in linear radiance.
const HEAT_MAP_FULL_SCALE: f32 = 0.1;

/// Linear RGB radiance per pixel, row-major, with a coverage flag
/// (1 where the camera ray hit the scene).
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    /// RGBA: radiance and coverage.
    pub pixels: Vec<[f32; 4]>,
}

impl Image {
    /// The image from a `array<vec4<f32>>` read back from the GPU.
    pub fn from_bytes(width: u32, height: u32, bytes: &[u8]) -> Result<Image> {
        let expected = width as usize * height as usize * 16;
        if bytes.len() != expected {
            return Err(Error::internal(format!(
                "image of {width}x{height} needs {expected} bytes, got {}",
                bytes.len()
            )));
        }
        let pixels = bytes
            .chunks_exact(16)
            .map(|pixel| {
                std::array::from_fn(|c| {
                    f32::from_le_bytes(pixel[4 * c..4 * c + 4].try_into().expect("4 bytes"))
                })
            })
            .collect();
        Ok(Image {
            width,
            height,
            pixels,
        })
    }

    /// The radiance of both added, pixel by pixel, with `self`'s coverage
    /// (both images render the same geometry).
    pub fn plus(&self, other: &Image) -> Image {
        let pixels = self
            .pixels
            .iter()
            .zip(&other.pixels)
            .map(|(a, b)| [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3]])
            .collect();
        Image {
            width: self.width,
            height: self.height,
            pixels,
        }
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|p| p.iter().flat_map(|c| c.to_le_bytes()))
            .collect()
    }

    /// The error against `reference` over the pixels it covers: the RMSE
    /// and the ringing.
    pub fn error(&self, reference: &Image) -> ImageError {
        let (rmse, negative_share, most_negative) = self.measure(reference);
        ImageError {
            rmse_x100: 100.0 * rmse,
            negative_share,
            most_negative,
        }
    }

    /// Root-mean-square error of the radiance, clamped at zero as displayed,
    /// over every colour channel of the pixels `reference` covers.
    pub fn rmse(&self, reference: &Image) -> f64 {
        self.measure(reference).0
    }

    /// In one pass over the pixels `reference` covers: the RMSE, the share
    /// of pixels where some channel's radiance is negative, and the most
    /// negative value (0 when none is).
    fn measure(&self, reference: &Image) -> (f64, f64, f64) {
        let mut sum = 0.0;
        let mut covered = 0usize;
        let mut negative = 0usize;
        let mut lowest = 0.0f32;
        for (pixel, truth) in self.pixels.iter().zip(&reference.pixels) {
            if truth[3] > 0.0 {
                covered += 1;
                for c in 0..3 {
                    let error = f64::from(pixel[c].max(0.0)) - f64::from(truth[c]);
                    sum += error * error;
                }
                let least = pixel[..3].iter().copied().fold(f32::INFINITY, f32::min);
                if least < 0.0 {
                    negative += 1;
                    lowest = lowest.min(least);
                }
            }
        }
        let rmse = (sum / (3 * covered).max(1) as f64).sqrt();
        (
            rmse,
            negative as f64 / covered.max(1) as f64,
            f64::from(lowest),
        )
    }

    /// Clamped to [0, 1] and sRGB-encoded, as an 8-bit RGB PNG.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        let data: Vec<u8> = self
            .pixels
            .iter()
            .flat_map(|p| [p[0], p[1], p[2]].map(srgb_byte))
            .collect();
        encode_png(self.width, self.height, &data)
    }

    /// |self − reference| averaged over channels, mapped black → red →
    /// yellow → white up to [`HEAT_MAP_FULL_SCALE`].
    pub fn difference_png(&self, reference: &Image) -> Result<Vec<u8>> {
        let data: Vec<u8> = self
            .pixels
            .iter()
            .zip(&reference.pixels)
            .flat_map(|(pixel, truth)| {
                let error: f32 = (0..3)
                    .map(|c| (pixel[c].max(0.0) - truth[c]).abs())
                    .sum::<f32>()
                    / 3.0;
                heat((error / HEAT_MAP_FULL_SCALE).clamp(0.0, 1.0))
            })
            .collect();
        encode_png(self.width, self.height, &data)
    }
}

fn heat(t: f32) -> [u8; 3] {
    let channel = |start: f32| ((3.0 * t - start).clamp(0.0, 1.0) * 255.0).round() as u8;
    [channel(0.0), channel(1.0), channel(2.0)]
}

/// A linear value in [0, 1] on sRGB's curve, as a byte.
pub(crate) fn srgb_byte(linear: f32) -> u8 {
    let x = linear.clamp(0.0, 1.0);
    let encoded = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (encoded * 255.0).round() as u8
}

/// An 8-bit RGB PNG of `rgb`, row-major.
pub(crate) fn encode_png(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut writer| writer.write_image_data(rgb))
        .map_err(|e| Error::internal(format!("encoding PNG: {e}")))?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(pixels: Vec<[f32; 4]>) -> Image {
        Image {
            width: pixels.len() as u32,
            height: 1,
            pixels,
        }
    }

    #[test]
    fn rmse_clamps_negatives_and_skips_uncovered_pixels() {
        let reference = image(vec![[0.0, 0.0, 0.0, 1.0], [1.0, 1.0, 1.0, 0.0]]);
        let shaded = image(vec![[-5.0, 0.0, 0.3, 1.0], [9.0, 9.0, 9.0, 1.0]]);
        let expected = (0.09f64 / 3.0).sqrt();
        assert!((shaded.rmse(&reference) - expected).abs() < 1e-7);
    }

    #[test]
    fn bytes_round_trip() {
        let original = image(vec![[0.5, -1.0, 2.0, 1.0]]);
        let copy = Image::from_bytes(1, 1, &original.to_bytes()).unwrap();
        assert_eq!(copy, original);
        assert!(Image::from_bytes(2, 1, &original.to_bytes()).is_err());
    }

    #[test]
    fn srgb_encoding_endpoints() {
        assert_eq!(srgb_byte(-1.0), 0);
        assert_eq!(srgb_byte(0.5), 188);
        assert_eq!(srgb_byte(7.0), 255);
    }
}
