//! Probe grids: many probes in one encoding over a box, as one storage
//! buffer (docs/environment.md, "Probe grids"), and the f64 trilinear
//! reference that `sh_probe_grid_sample` is held to.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::exact::coefficient_count;

use super::encoding::Encoding;

/// Words before the probes: dimensions (3), flags, low corner (3), words
/// per probe, high corner (3), zero.
pub const GRID_HEADER_WORDS: usize = 12;
/// Bit 0 of the flags: one f32 validity weight per probe follows the probes.
const HAS_VALIDITY: u32 = 1;

/// An axis-aligned box, low corner then high.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bounds {
    /// The corner of probe (0, 0, 0).
    pub min: [f32; 3],
    /// The corner of the last probe.
    pub max: [f32; 3],
}

impl Bounds {
    /// Reads `X,Y,Z:X,Y,Z`, the low corner below the high on every axis.
    pub fn parse(text: &str) -> std::result::Result<Bounds, String> {
        let syntax = || format!("bounds are X,Y,Z:X,Y,Z (low corner, high corner), got '{text}'");
        let corner = |part: &str| -> Option<[f32; 3]> {
            let values: Vec<f32> = part
                .split(',')
                .map(|v| v.trim().parse::<f32>().ok().filter(|v| v.is_finite()))
                .collect::<Option<_>>()?;
            values.try_into().ok()
        };
        let (low, high) = text.split_once(':').ok_or_else(syntax)?;
        let (min, max) = (
            corner(low).ok_or_else(syntax)?,
            corner(high).ok_or_else(syntax)?,
        );
        if (0..3).any(|a| min[a] >= max[a]) {
            return Err(format!(
                "bounds need the low corner below the high on every axis, got '{text}'"
            ));
        }
        Ok(Bounds { min, max })
    }
}

/// Reads `NXxNYxNZ` (or `NX,NY,NZ`): probes along each axis, each at least 1.
pub fn parse_dimensions(text: &str) -> std::result::Result<[u32; 3], String> {
    let values: Option<Vec<u32>> = text
        .split(['x', ','])
        .map(|v| v.trim().parse::<u32>().ok().filter(|&n| n >= 1))
        .collect();
    values
        .and_then(|v| v.try_into().ok())
        .filter(|d: &[u32; 3]| d.iter().map(|&n| u64::from(n)).product::<u64>() <= 1 << 24)
        .ok_or_else(|| {
            format!("a grid is NXxNYxNZ, each from 1, at most 2^24 probes, got '{text}'")
        })
}

/// Probes on a regular grid over a box, probe (i, j, k) at
/// min + (i, j, k)·(max − min)/(dimensions − 1), i fastest.
#[derive(Clone, Debug)]
pub struct ProbeGrid {
    bands: u32,
    encoding: Encoding,
    dimensions: [u32; 3],
    bounds: Bounds,
    /// Each probe's words, in grid order.
    probes: Vec<Vec<u32>>,
    validity: Option<Vec<f32>>,
}

impl ProbeGrid {
    /// The grid of `probes` (coefficients in grid order) encoded by
    /// `encoding`, with a validity weight per probe where given.
    pub fn new(
        encoding: Encoding,
        dimensions: [u32; 3],
        bounds: Bounds,
        probes: &[Vec<[f64; 3]>],
        validity: Option<Vec<f32>>,
    ) -> Result<ProbeGrid> {
        let count = dimensions.iter().product::<u32>() as usize;
        if probes.len() != count {
            return Err(Error::usage(format!(
                "a {}x{}x{} grid holds {count} probes, got {}",
                dimensions[0],
                dimensions[1],
                dimensions[2],
                probes.len()
            )));
        }
        if let Some(weights) = &validity
            && (weights.len() != count || weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)))
        {
            return Err(Error::usage(format!(
                "validity needs {count} finite weights of at least 0, one per probe, got {}",
                weights.len()
            )));
        }
        let bands = crate::exact::band_count(probes[0].len());
        let probes = probes
            .iter()
            .enumerate()
            .map(|(i, p)| {
                encoding
                    .encode(p)
                    .map_err(|e| e.context(format!("probe {i}")))
            })
            .collect::<Result<_>>()?;
        Ok(ProbeGrid {
            bands,
            encoding,
            dimensions,
            bounds,
            probes,
            validity,
        })
    }

    /// The band count of its probes.
    pub fn bands(&self) -> u32 {
        self.bands
    }

    /// How its probes are encoded.
    pub fn encoding(&self) -> Encoding {
        self.encoding
    }

    /// The storage buffer `sh_probe_grid_sample` reads: the header, each
    /// probe's words, then the validity weights where there are some.
    pub fn buffer(&self) -> Vec<u32> {
        let flags = if self.validity.is_some() {
            HAS_VALIDITY
        } else {
            0
        };
        let [low, high] = [self.bounds.min, self.bounds.max].map(|c| c.map(f32::to_bits));
        let mut words = vec![
            self.dimensions[0],
            self.dimensions[1],
            self.dimensions[2],
            flags,
            low[0],
            low[1],
            low[2],
            self.encoding.words(self.bands) as u32,
            high[0],
            high[1],
            high[2],
            0,
        ];
        debug_assert_eq!(words.len(), GRID_HEADER_WORDS);
        words.extend(self.probes.iter().flatten());
        words.extend(self.validity.iter().flatten().map(|w| w.to_bits()));
        words
    }

    /// The coefficients at `position` in f64, as `sh_probe_grid_sample`
    /// computes them in f32: the position clamped into the box, then
    /// trilinear between the eight probes about it, each weight times the
    /// probe's validity and renormalised (plain trilinear where the eight
    /// validities are all 0).
    pub fn sample(&self, position: [f32; 3]) -> Vec<[f64; 3]> {
        let mut first = [0u32; 3];
        let mut last = [0u32; 3];
        let mut t = [0f64; 3];
        for a in 0..3 {
            let (low, high) = (f64::from(self.bounds.min[a]), f64::from(self.bounds.max[a]));
            let n = self.dimensions[a];
            let cell =
                ((f64::from(position[a]) - low) / (high - low)).clamp(0.0, 1.0) * f64::from(n - 1);
            first[a] = (cell.floor() as u32).min(n.max(2) - 2);
            last[a] = (first[a] + 1).min(n - 1);
            t[a] = cell - f64::from(first[a]);
        }
        let corners: Vec<(usize, f64)> = (0..8)
            .map(|c| {
                let mut index = [0u32; 3];
                let mut weight = 1.0;
                for a in 0..3 {
                    let upper = c >> a & 1 == 1;
                    index[a] = if upper { last[a] } else { first[a] };
                    weight *= if upper { t[a] } else { 1.0 - t[a] };
                }
                let [nx, ny, _] = self.dimensions;
                (
                    (index[0] + nx * (index[1] + ny * index[2])) as usize,
                    weight,
                )
            })
            .collect();
        let weights: Vec<f64> = match &self.validity {
            Some(validity) => {
                let valid: Vec<f64> = corners
                    .iter()
                    .map(|&(i, w)| w * f64::from(validity[i]))
                    .collect();
                let total: f64 = valid.iter().sum();
                if total > 0.0 {
                    valid.iter().map(|w| w / total).collect()
                } else {
                    corners.iter().map(|&(_, w)| w).collect()
                }
            }
            None => corners.iter().map(|&(_, w)| w).collect(),
        };
        let mut out = vec![[0.0; 3]; coefficient_count(self.bands)];
        for (&(index, _), weight) in corners.iter().zip(weights) {
            let probe = self.encoding.decode(&self.probes[index], self.bands);
            for (o, p) in out.iter_mut().zip(probe) {
                for ch in 0..3 {
                    o[ch] += weight * p[ch];
                }
            }
        }
        out
    }

    /// The grid file: its shape, its encoding, the maps it came from, and
    /// the buffer, pretty JSON ending in a newline.
    pub fn json(&self, maps: &[String]) -> String {
        #[derive(Serialize)]
        struct GridFile<'a> {
            bands: u32,
            encoding: Encoding,
            layout: &'static str,
            dimensions: [u32; 3],
            bounds: Bounds,
            header_words: usize,
            words_per_probe: usize,
            maps: &'a [String],
            validity: Option<&'a [f32]>,
            buffer: Vec<u32>,
        }
        let file = GridFile {
            bands: self.bands,
            encoding: self.encoding,
            layout: self.encoding.layout(),
            dimensions: self.dimensions,
            bounds: self.bounds,
            header_words: GRID_HEADER_WORDS,
            words_per_probe: self.encoding.words(self.bands),
            maps,
            validity: self.validity.as_deref(),
            buffer: self.buffer(),
        };
        serde_json::to_string_pretty(&file).expect("a grid serialises") + "\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(validity: Option<Vec<f32>>) -> ProbeGrid {
        // Probe (i, j, k)'s coefficient c holds i + 10j + 100k + 1000c in red.
        let probes: Vec<Vec<[f64; 3]>> = (0..6)
            .map(|p| {
                let (i, j) = (p % 2, p / 2);
                (0..4)
                    .map(|c| [(i + 10 * j + 1000 * c) as f64, 1.0, 0.0])
                    .collect()
            })
            .collect();
        let bounds = Bounds::parse("0,0,0:1,2,1").unwrap();
        ProbeGrid::new(Encoding::F32, [2, 3, 1], bounds, &probes, validity).unwrap()
    }

    #[test]
    fn trilinear_reproduces_a_linear_field_and_clamps_outside() {
        let grid = grid(None);
        let at = |p: [f32; 3]| grid.sample(p)[1][0];
        assert_eq!(at([0.0, 0.0, 0.0]), 1000.0);
        assert!((at([0.5, 1.5, 0.7]) - (1000.0 + 0.5 + 15.0)).abs() < 1e-9);
        // Outside: the nearest point of the box.
        assert!((at([-3.0, 9.0, 5.0]) - (1000.0 + 20.0)).abs() < 1e-9);
        assert_eq!(grid.sample([0.2, 0.2, 0.2])[0][1], 1.0);
    }

    #[test]
    fn validity_skips_a_probe_and_falls_back_where_all_are_invalid() {
        let mut weights = vec![1.0; 6];
        weights[1] = 0.0; // probe (1, 0, 0)
        let skipping = grid(Some(weights));
        assert_eq!(skipping.sample([0.9, 0.0, 0.0])[0][0], 0.0);
        let none = grid(Some(vec![0.0; 6]));
        assert!((none.sample([0.5, 0.0, 0.0])[0][0] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn bad_shapes_are_refused() {
        assert!(Bounds::parse("0,0,0:1,0,1").is_err());
        assert!(Bounds::parse("0,0:1,1").is_err());
        assert!(parse_dimensions("4x0x4").is_err());
        assert_eq!(parse_dimensions("4x2x1"), Ok([4, 2, 1]));
        let probes = vec![vec![[0.0; 3]; 4]; 5];
        let bounds = Bounds::parse("0,0,0:1,1,1").unwrap();
        assert!(ProbeGrid::new(Encoding::F16, [2, 3, 1], bounds, &probes, None).is_err());
    }
}
