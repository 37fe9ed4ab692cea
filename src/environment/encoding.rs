//! Probes as engines ship them, quantised: each encoding packs a probe's
//! RGB coefficients into 32-bit words. The CPU encoder and an f64 decoder
//! are here, and so are the WGSL statements that decode the same words,
//! which the grid sampler and `sh_decode_probe` are made of
//! (docs/environment.md, "Encodings").

use half::f16;
use serde::Serialize;

use crate::emit::literal;
use crate::error::{Error, Result};
use crate::exact::{Radical, band_count, coefficient_count, degree_order};

crate::vocabulary::vocabulary! {
    "probe encoding";
    /// How a probe's coefficients are stored.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum Encoding {
        /// f32 bits, three words per coefficient: no quantisation.
        F32 = "f32",
        /// binary16, two halves to a word (`unpack2x16float`).
        F16 = "f16",
        /// L0 as binary16, every other coefficient as its ratio to L0 in
        /// unorm8 (`unpack4x8unorm`), Godot's L1/L0 form for any band count.
        RatioUnorm8 = "ratio-unorm8",
        /// The same ratios in [0, 1] as binary16: what BC6H's unsigned
        /// mode compresses.
        RatioF16 = "ratio-f16",
        /// One word per coefficient: three sign-and-8-bit magnitudes under
        /// a 5-bit shared exponent, RGB9E5's layout with a sign.
        SharedExponent = "shared-exponent",
        /// The luminance SH in f32 and L0's chroma (YCoCg) in two f32,
        /// RTX Remix's form: every coefficient takes L0's colour.
        LumaChroma = "luma-chroma",
    }
}

/// The largest finite binary16.
const F16_MAX: f64 = 65504.0;
/// The shared exponent's bias and mantissa bits: a value is m·2^(e − 15 − 8).
const EXPONENT_BIAS: i32 = 15;
const MANTISSA_BITS: i32 = 8;
/// The ratio encodings' unorm8 code of a zero ratio: codes 0..=254 are
/// (code − 127)/127 of the band's bound, so that 0 and ±1 are exact.
const RATIO_ZERO_CODE: f64 = 127.0;

impl Encoding {
    /// 32-bit words per probe of `bands` bands.
    pub fn words(self, bands: u32) -> usize {
        let count = coefficient_count(bands);
        match self {
            Encoding::F32 => 3 * count,
            Encoding::F16 => (3 * count).div_ceil(2),
            Encoding::RatioUnorm8 => 2 + (3 * (count - 1)).div_ceil(4),
            Encoding::RatioF16 => (4 + 3 * (count - 1)).div_ceil(2),
            Encoding::SharedExponent => count,
            Encoding::LumaChroma => count + 2,
        }
    }

    /// What the words hold, for the probe file and the docs.
    pub fn layout(self) -> &'static str {
        match self {
            Encoding::F32 => "word 3i+c: coefficient i's channel c as f32 bits",
            Encoding::F16 => {
                "half 3i+c (word h/2, low half first): coefficient i's channel c as binary16"
            }
            Encoding::RatioUnorm8 => {
                "halves 0..2 (words 0, 1): L0's r, g, b as binary16; byte 3(i-1)+c of words 2..: code q of coefficient i >= 1, channel c, which is L0·sqrt(2l+1)·(q - 127)/127"
            }
            Encoding::RatioF16 => {
                "halves 0..2: L0's r, g, b as binary16, half 3 zero; half 4+3(i-1)+c: v in [0, 1] of coefficient i >= 1, channel c, which is L0·sqrt(2l+1)·(2v - 1)"
            }
            Encoding::SharedExponent => {
                "word i: bits 0-8, 9-17, 18-26 channel r, g, b (bit 8 of each its sign, bits 0-7 its magnitude m), bits 27-31 the exponent e: channel = ±m·2^(e-23)"
            }
            Encoding::LumaChroma => {
                "word i < N²: coefficient i's luminance (r + 2g + b)/4 as f32; words N², N²+1: L0's chroma co, cg over its luminance: coefficient i = Y_i·(1 + co - cg, 1 + cg, 1 - co - cg)"
            }
        }
    }

    /// `coefficients` ([r, g, b] in ACN order) as the encoding's words, or
    /// an error naming a value beyond what the encoding holds.
    pub fn encode(self, coefficients: &[[f64; 3]]) -> Result<Vec<u32>> {
        let words: Vec<u32> = match self {
            Encoding::F32 => coefficients
                .iter()
                .flatten()
                .map(|&c| (c as f32).to_bits())
                .collect(),
            Encoding::F16 => pack_halves(
                &coefficients
                    .iter()
                    .flatten()
                    .map(|&c| half(c))
                    .collect::<Result<Vec<_>>>()?,
            ),
            Encoding::RatioUnorm8 | Encoding::RatioF16 => self.encode_ratios(coefficients)?,
            Encoding::SharedExponent => coefficients
                .iter()
                .map(|&c| shared_exponent(c))
                .collect::<Result<_>>()?,
            Encoding::LumaChroma => {
                let luma: Vec<f64> = coefficients.iter().map(|&c| luminance(c)).collect();
                let [co, cg] = chroma(coefficients[0]);
                luma.iter()
                    .chain([&co, &cg])
                    .map(|&v| (v as f32).to_bits())
                    .collect()
            }
        };
        debug_assert_eq!(words.len(), self.words(band_count(coefficients.len())));
        Ok(words)
    }

    /// L0's halves, then each other coefficient's ratio to the L0 the
    /// decoder reads: a channel whose L0 is 0 stores the ratio 0, so its
    /// coefficients decode to 0 and never to NaN.
    fn encode_ratios(self, coefficients: &[[f64; 3]]) -> Result<Vec<u32>> {
        let [r, g, b] = coefficients[0];
        let l0 = [half(r)?, half(g)?, half(b)?];
        let ratios = coefficients[1..].iter().enumerate().flat_map(|(j, c)| {
            let bound = ratio_bound(degree_order(j + 1).0);
            (0..3).map(move |ch| {
                let base = l0[ch].to_f64();
                if base == 0.0 {
                    0.0
                } else {
                    (c[ch] / (base * bound)).clamp(-1.0, 1.0)
                }
            })
        });
        Ok(match self {
            Encoding::RatioUnorm8 => {
                let mut words = pack_halves(&[l0[0], l0[1], l0[2], f16::ZERO]);
                let codes: Vec<u8> = ratios
                    .map(|r| (RATIO_ZERO_CODE + RATIO_ZERO_CODE * r).round() as u8)
                    .collect();
                words.extend(codes.chunks(4).map(|bytes| {
                    let mut word = [0u8; 4];
                    word[..bytes.len()].copy_from_slice(bytes);
                    u32::from_le_bytes(word)
                }));
                words
            }
            _ => {
                let mut halves = vec![l0[0], l0[1], l0[2], f16::ZERO];
                halves.extend(ratios.map(|r| f16::from_f64((r + 1.0) / 2.0)));
                pack_halves(&halves)
            }
        })
    }

    /// The coefficients that `words` hold, in f64: the values the shader's
    /// decoder computes, before its own f32 rounding.
    pub fn decode(self, words: &[u32], bands: u32) -> Vec<[f64; 3]> {
        let count = coefficient_count(bands);
        let halves = || {
            words
                .iter()
                .flat_map(|w| [*w as u16, (*w >> 16) as u16])
                .map(|bits| f16::from_bits(bits).to_f64())
                .collect::<Vec<_>>()
        };
        match self {
            Encoding::F32 => (0..count)
                .map(|i| [0, 1, 2].map(|ch| f64::from(f32::from_bits(words[3 * i + ch]))))
                .collect(),
            Encoding::F16 => {
                let h = halves();
                (0..count)
                    .map(|i| [0, 1, 2].map(|ch| h[3 * i + ch]))
                    .collect()
            }
            Encoding::RatioUnorm8 | Encoding::RatioF16 => {
                let h = halves();
                let l0 = [h[0], h[1], h[2]];
                let ratio = |j: usize| -> f64 {
                    if self == Encoding::RatioUnorm8 {
                        let byte = (words[2 + j / 4] >> (8 * (j % 4))) & 0xff;
                        (f64::from(byte) - RATIO_ZERO_CODE) / RATIO_ZERO_CODE
                    } else {
                        2.0 * h[4 + j] - 1.0
                    }
                };
                std::iter::once(l0)
                    .chain((1..count).map(|i| {
                        let bound = ratio_bound(degree_order(i).0);
                        [0, 1, 2].map(|ch| l0[ch] * bound * ratio(3 * (i - 1) + ch))
                    }))
                    .collect()
            }
            Encoding::SharedExponent => words[..count]
                .iter()
                .map(|&w| {
                    let scale = 2f64.powi((w >> 27) as i32 - EXPONENT_BIAS - MANTISSA_BITS);
                    [0, 9, 18].map(|shift| {
                        let field = (w >> shift) & 0x1ff;
                        let magnitude = f64::from(field & 0xff) * scale;
                        if field & 0x100 != 0 {
                            -magnitude
                        } else {
                            magnitude
                        }
                    })
                })
                .collect(),
            Encoding::LumaChroma => {
                let value = |i: usize| f64::from(f32::from_bits(words[i]));
                let colour = colour(value(count), value(count + 1));
                (0..count).map(|i| colour.map(|c| value(i) * c)).collect()
            }
        }
    }

    /// WGSL statements that decode one probe, whose word i is the
    /// expression `word(i)`, into `let {tag}c{i}: vec3<f32>` for each
    /// coefficient i: the same arithmetic as [`Encoding::decode`] in f32.
    pub fn decode_wgsl(self, bands: u32, tag: &str, word: &dyn Fn(usize) -> String) -> Vec<String> {
        let count = coefficient_count(bands);
        let words = self.words(bands);
        let mut lines = Vec::new();
        let unpack_halves = |lines: &mut Vec<String>, first: usize| {
            for w in first..words {
                lines.push(format!("let {tag}h{w} = unpack2x16float({});", word(w)));
            }
        };
        let half = |h: usize| format!("{tag}h{}.{}", h / 2, ["x", "y"][h % 2]);
        let rgb = |a: String, b: String, c: String| format!("vec3<f32>({a}, {b}, {c})");
        match self {
            Encoding::F32 => {
                for i in 0..count {
                    lines.push(format!(
                        "let {tag}c{i} = bitcast<vec3<f32>>(vec3<u32>({}, {}, {}));",
                        word(3 * i),
                        word(3 * i + 1),
                        word(3 * i + 2)
                    ));
                }
            }
            Encoding::F16 => {
                unpack_halves(&mut lines, 0);
                for i in 0..count {
                    let value = rgb(half(3 * i), half(3 * i + 1), half(3 * i + 2));
                    lines.push(format!("let {tag}c{i} = {value};"));
                }
            }
            Encoding::RatioUnorm8 | Encoding::RatioF16 => {
                let unorm = self == Encoding::RatioUnorm8;
                if unorm {
                    for w in 0..2 {
                        lines.push(format!("let {tag}h{w} = unpack2x16float({});", word(w)));
                    }
                    for w in 2..words {
                        lines.push(format!("let {tag}u{w} = unpack4x8unorm({});", word(w)));
                    }
                } else {
                    unpack_halves(&mut lines, 0);
                }
                lines.push(format!("let {tag}c0 = {};", rgb(half(0), half(1), half(2))));
                let stored = |j: usize| {
                    if unorm {
                        format!("{tag}u{}.{}", 2 + j / 4, ["x", "y", "z", "w"][j % 4])
                    } else {
                        half(4 + j)
                    }
                };
                for i in 1..count {
                    let j = 3 * (i - 1);
                    // c = L0·B·(q − 127)/127 = L0·(u·255B/127 − B) for u = q/255,
                    // or L0·(v·2B − B).
                    let bound = exact_ratio_bound(degree_order(i).0);
                    let scale = if unorm {
                        bound.mul(&Radical::from_rational(num_rational::BigRational::new(
                            255.into(),
                            127.into(),
                        )))
                    } else {
                        bound.mul(&Radical::from_integer(2))
                    };
                    lines.push(format!(
                        "let {tag}c{i} = {tag}c0 * ({} * {} - vec3<f32>({}));",
                        rgb(stored(j), stored(j + 1), stored(j + 2)),
                        literal(&scale),
                        literal(&bound),
                    ));
                }
            }
            Encoding::SharedExponent => {
                // 2^(e − 23) built as f32 bits, and each sign bit moved to
                // bit 31: no exp2, no multiply by ±1.
                for i in 0..count {
                    lines.push(format!("let {tag}w{i} = {};", word(i)));
                    lines.push(format!(
                        "let {tag}m{i} = vec3<u32>({tag}w{i}, {tag}w{i} >> 9u, {tag}w{i} >> 18u);"
                    ));
                    lines.push(format!(
                        "let {tag}c{i} = bitcast<vec3<f32>>(bitcast<vec3<u32>>(vec3<f32>({tag}m{i} & vec3<u32>(255u)) * bitcast<f32>((({tag}w{i} >> 27u) + {}u) << 23u)) | (({tag}m{i} & vec3<u32>(256u)) << vec3<u32>(23u)));",
                        127 - EXPONENT_BIAS - MANTISSA_BITS
                    ));
                }
            }
            Encoding::LumaChroma => {
                lines.push(format!(
                    "let {tag}chroma = bitcast<vec2<f32>>(vec2<u32>({}, {}));",
                    word(count),
                    word(count + 1)
                ));
                lines.push(format!(
                    "let {tag}colour = vec3<f32>(1.0 + {tag}chroma.x - {tag}chroma.y, 1.0 + {tag}chroma.y, 1.0 - {tag}chroma.x - {tag}chroma.y);"
                ));
                for i in 0..count {
                    lines.push(format!(
                        "let {tag}c{i} = bitcast<f32>({}) * {tag}colour;",
                        word(i)
                    ));
                }
            }
        }
        lines
    }
}

/// √(2l + 1): |L_lm| ≤ √(2l + 1)·L0 for a non-negative radiance, since
/// Σ_m Y_lm² = (2l + 1)/4π, so the ratio over it lies in [−1, 1].
fn exact_ratio_bound(l: u32) -> Radical {
    Radical::sqrt(num_rational::BigRational::from_integer((2 * l + 1).into()))
}

fn ratio_bound(l: u32) -> f64 {
    exact_ratio_bound(l).to_f64()
}

/// `value` as binary16, or an error past its largest finite value.
fn half(value: f64) -> Result<f16> {
    if value.abs() > F16_MAX {
        return Err(Error::usage(format!(
            "the coefficient {value:e} is beyond binary16's largest, {F16_MAX}"
        )));
    }
    Ok(f16::from_f64(value))
}

/// Halves two to a word, the first in the low 16 bits (`unpack2x16float`).
fn pack_halves(halves: &[f16]) -> Vec<u32> {
    halves
        .chunks(2)
        .map(|pair| {
            let high = pair.get(1).map_or(0, |h| h.to_bits());
            u32::from(pair[0].to_bits()) | (u32::from(high) << 16)
        })
        .collect()
}

/// One coefficient's [r, g, b] under one shared exponent, each magnitude
/// rounded to 8 bits.
fn shared_exponent(rgb: [f64; 3]) -> Result<u32> {
    let largest = rgb.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let biased_max = (1 << 5) - 1;
    let limit = 255.0 * 2f64.powi(biased_max - EXPONENT_BIAS - MANTISSA_BITS);
    if largest > limit {
        return Err(Error::usage(format!(
            "the coefficient {largest:e} is beyond the shared exponent's largest, {limit}"
        )));
    }
    // The least exponent whose 8-bit magnitudes hold the largest channel.
    let mut exponent = 0;
    while exponent < biased_max
        && (largest / 2f64.powi(exponent - EXPONENT_BIAS - MANTISSA_BITS)).round() > 255.0
    {
        exponent += 1;
    }
    let scale = 2f64.powi(exponent - EXPONENT_BIAS - MANTISSA_BITS);
    let mut word = (exponent as u32) << 27;
    for (ch, c) in rgb.iter().enumerate() {
        let magnitude = ((c.abs() / scale).round() as u32).min(255);
        let sign = u32::from(*c < 0.0 && magnitude > 0) << 8;
        word |= (sign | magnitude) << (9 * ch);
    }
    Ok(word)
}

/// YCoCg's luminance of one coefficient.
fn luminance([r, g, b]: [f64; 3]) -> f64 {
    (r + 2.0 * g + b) / 4.0
}

/// L0's chroma (co, cg) over its luminance: grey where L0 is black.
fn chroma(l0: [f64; 3]) -> [f64; 2] {
    let [r, g, b] = l0;
    let y = luminance(l0);
    if y == 0.0 {
        return [0.0, 0.0];
    }
    [(r - b) / 2.0 / y, (-r + 2.0 * g - b) / 4.0 / y]
}

/// The RGB of unit luminance and chroma (co, cg).
fn colour(co: f64, cg: f64) -> [f64; 3] {
    [1.0 + co - cg, 1.0 + cg, 1.0 - co - cg]
}

/// What an encoding costs a probe: its bytes, and the error it adds to
/// the irradiance over a sphere of normals.
#[derive(Clone, Debug, Serialize)]
pub struct EncodingError {
    /// The encoding.
    pub encoding: Encoding,
    /// Bytes per probe.
    pub bytes: usize,
    /// RMSE of the irradiance against the unquantised probe's, over the
    /// channels and normals.
    pub rmse: f64,
    /// The RMSE as a share of the largest irradiance.
    pub relative_rmse: f64,
    /// The largest error.
    pub max: f64,
    /// The largest error as a share of the largest irradiance.
    pub relative_max: f64,
}

/// Normals the irradiance errors are measured over.
const ERROR_NORMALS: usize = 4096;

impl EncodingError {
    /// `encoding`'s error on `coefficients`, with the words it stores.
    pub fn of(encoding: Encoding, coefficients: &[[f64; 3]]) -> Result<(EncodingError, Vec<u32>)> {
        let bands = band_count(coefficients.len());
        let words = encoding.encode(coefficients)?;
        let decoded = encoding.decode(&words, bands);
        let differences: Vec<[f64; 3]> = decoded
            .iter()
            .zip(coefficients)
            .map(|(d, c)| [0, 1, 2].map(|ch| d[ch] - c[ch]))
            .collect();
        let normals = super::fibonacci_sphere(ERROR_NORMALS);
        let irradiance = |of: &[[f64; 3]]| {
            super::deringing::target_values(of, super::Target::Irradiance, normals.iter().copied())
        };
        let (mut squares, mut max, mut peak) = (0.0f64, 0.0f64, 0.0f64);
        for (exact, error) in irradiance(coefficients)
            .iter()
            .zip(irradiance(&differences))
        {
            for ch in 0..3 {
                squares += error[ch] * error[ch];
                max = max.max(error[ch].abs());
                peak = peak.max(exact[ch].abs());
            }
        }
        let rmse = (squares / (3 * ERROR_NORMALS) as f64).sqrt();
        let share = |e: f64| if peak > 0.0 { e / peak } else { 0.0 };
        Ok((
            EncodingError {
                encoding,
                bytes: 4 * words.len(),
                rmse,
                relative_rmse: share(rmse),
                max,
                relative_max: share(max),
            },
            words,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::Basis;

    /// A directional light of colour `rgb` from `d`, projected to `bands`.
    fn directional(bands: u32, d: [f64; 3], rgb: [f64; 3]) -> Vec<[f64; 3]> {
        let mut y = vec![0.0; coefficient_count(bands)];
        Basis::new(bands).eval(d, &mut y);
        y.iter().map(|yi| rgb.map(|c| c * yi)).collect()
    }

    #[test]
    fn each_encoding_decodes_within_its_precision() {
        let probe = directional(3, [0.48, 0.6, 0.64], [2.0, 0.7, 0.1]);
        for encoding in Encoding::ALL {
            let words = encoding.encode(&probe).unwrap();
            assert_eq!(words.len(), encoding.words(3));
            let decoded = encoding.decode(&words, 3);
            let tolerance = match encoding {
                Encoding::F32 => 1e-7,
                Encoding::F16 => 1e-3,
                Encoding::RatioUnorm8 | Encoding::SharedExponent => 1e-2,
                Encoding::RatioF16 => 2e-3,
                // One colour for every coefficient: exact for one light.
                Encoding::LumaChroma => 1e-6,
            };
            for (d, p) in decoded.iter().zip(&probe) {
                for ch in 0..3 {
                    assert!(
                        (d[ch] - p[ch]).abs() <= tolerance * probe[0][0].abs(),
                        "{encoding:?}: {d:?} against {p:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_single_directional_light_decodes_without_nan_in_its_black_channels() {
        // L0 is 0 in green and blue, and 1e-30 (below binary16) in red.
        for rgb in [[1.0, 0.0, 0.0], [1e-30, 0.0, 0.0], [5.0, 1e-9, 0.0]] {
            let probe = directional(3, [0.0, 0.0, 1.0], rgb);
            for encoding in Encoding::ALL {
                let decoded = encoding.decode(&encoding.encode(&probe).unwrap(), 3);
                assert!(
                    decoded.iter().flatten().all(|c| c.is_finite()),
                    "{encoding:?} of {rgb:?}: {decoded:?}"
                );
                let (error, _) = EncodingError::of(encoding, &probe).unwrap();
                assert!(error.rmse.is_finite() && error.max.is_finite());
            }
        }
    }

    #[test]
    fn values_beyond_an_encoding_are_refused() {
        let probe = directional(2, [0.0, 1.0, 0.0], [1e6, 1.0, 1.0]);
        for encoding in [
            Encoding::F16,
            Encoding::RatioUnorm8,
            Encoding::SharedExponent,
        ] {
            let error = encoding.encode(&probe).unwrap_err().to_string();
            assert!(error.contains("beyond"), "{encoding:?}: {error}");
        }
        assert!(Encoding::F32.encode(&probe).is_ok());
    }

    #[test]
    fn shared_exponent_keeps_the_largest_channel_to_eight_bits() {
        for value in [1.0, 255.0, 256.0, 0.013, -3.5e4] {
            let word = shared_exponent([value, value / 3.0, 0.0]).unwrap();
            let decoded = Encoding::SharedExponent.decode(&[word], 1)[0];
            assert!(
                (decoded[0] - value).abs() <= value.abs() / 256.0,
                "{value}: {decoded:?}"
            );
            assert_eq!(decoded[2], 0.0);
        }
    }
}
