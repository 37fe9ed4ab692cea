//! The emitted grid sampler on the GPU against the f64 trilinear
//! reference, in every encoding, at the grid's corners, edges and faces,
//! inside and outside it.

use shgen::bands::Bands;
use shgen::environment::{Bounds, Encoding, ProbeGrid, sample_on_gpu, sampler_wgsl};
use shgen::exact::{coefficient_count, degree_order};
use shgen::gpu::{AdapterChoice, Gpu};

/// A seeded uniform stream in [0, 1).
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Probes a non-negative radiance could give: L0 in [0.5, 2] per channel,
/// each other coefficient within a third of its bound √(2l+1)·L0.
fn probes(count: usize, bands: u32, stream: &mut Stream) -> Vec<Vec<[f64; 3]>> {
    (0..count)
        .map(|_| {
            let l0 = [0, 1, 2].map(|_| 0.5 + 1.5 * stream.next());
            (0..coefficient_count(bands))
                .map(|i| {
                    let l = degree_order(i).0;
                    if l == 0 {
                        return l0;
                    }
                    let bound = f64::from(2 * l + 1).sqrt() / 3.0;
                    l0.map(|c| c * bound * (2.0 * stream.next() - 1.0))
                })
                .collect()
        })
        .collect()
}

/// The box's corners, edge middles and face centres, the probes' own
/// points, points just inside and outside, far outside, and random inside.
fn positions(bounds: Bounds, dimensions: [u32; 3], stream: &mut Stream) -> Vec<[f32; 3]> {
    let at = |f: [f64; 3]| -> [f32; 3] {
        [0, 1, 2].map(|a| {
            let (low, high) = (f64::from(bounds.min[a]), f64::from(bounds.max[a]));
            (low + f[a] * (high - low)) as f32
        })
    };
    let mut points = Vec::new();
    let marks = [-2.0, -1e-3, 0.0, 0.5, 1.0, 1.0 + 1e-3, 3.0];
    for x in marks {
        for y in marks {
            for z in marks {
                points.push(at([x, y, z]));
            }
        }
    }
    for i in 0..dimensions[0] {
        for j in 0..dimensions[1] {
            for k in 0..dimensions[2] {
                let f = |n: u32, d: u32| {
                    if d > 1 {
                        f64::from(n) / f64::from(d - 1)
                    } else {
                        0.0
                    }
                };
                points.push(at([
                    f(i, dimensions[0]),
                    f(j, dimensions[1]),
                    f(k, dimensions[2]),
                ]));
            }
        }
    }
    points.extend((0..64).map(|_| at([stream.next(), stream.next(), stream.next()])));
    points
}

#[test]
fn the_sampler_matches_the_f64_trilinear_reference_in_every_encoding() {
    let gpu = Gpu::new(&AdapterChoice::Auto).unwrap();
    let mut stream = Stream(0x5eed);
    let bounds = Bounds::parse("-1,0,2.5:3,0.5,6").unwrap();
    for (e, encoding) in Encoding::ALL.into_iter().enumerate() {
        for (bands, dimensions) in [(3, [3, 2, 4]), (2, [1, 3, 2])] {
            let count = dimensions.iter().product::<u32>() as usize;
            let probes = probes(count, bands, &mut stream);
            // Every other encoding with validity: one probe out, one half in.
            let validity = (e % 2 == 1).then(|| {
                let mut weights = vec![1.0; count];
                weights[1] = 0.0;
                weights[count - 1] = 0.5;
                weights
            });
            let grid = ProbeGrid::new(encoding, dimensions, bounds, &probes, validity).unwrap();
            let points = positions(bounds, dimensions, &mut stream);
            let samples = sample_on_gpu(&gpu, &grid, &points).unwrap();
            let scale = (0..count)
                .flat_map(|_| probes.iter().flatten().flatten())
                .fold(0.0f64, |m, c| m.max(c.abs()));
            for (point, sample) in points.iter().zip(&samples) {
                let reference = grid.sample(*point);
                for (k, (s, r)) in sample.iter().zip(&reference).enumerate() {
                    for ch in 0..3 {
                        let error = (f64::from(s[ch]) - r[ch]).abs();
                        assert!(
                            error <= 4e-6 * scale,
                            "{encoding:?} at {bands} bands, {point:?}, coefficient {k}: GPU {} vs f64 {}",
                            s[ch],
                            r[ch]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn the_sampler_translates_to_every_language() {
    for encoding in Encoding::ALL {
        let wgsl = sampler_wgsl(Bands::of(3), encoding, Default::default(), "sh_", &[]).unwrap();
        for lang in [
            shgen::backends::Lang::Glsl,
            shgen::backends::Lang::GlslEs,
            shgen::backends::Lang::Spirv,
            shgen::backends::Lang::Msl,
            shgen::backends::Lang::Hlsl,
        ] {
            shgen::backends::translate(&wgsl, lang, &Default::default())
                .unwrap_or_else(|e| panic!("{encoding:?} in {lang:?}: {e}"));
        }
    }
}
