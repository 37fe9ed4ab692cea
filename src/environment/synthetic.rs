//! Environments made by formula, on which the probe forms are measured
//! (`shgen forms`): the bench's own lights, an overcast sky, a sky with a
//! small sun and a room lit by one window. +y is up, as in an
//! equirectangular map.

use super::map::{EnvironmentMap, Layout};
use crate::geometry::{dot, normalise};

crate::vocabulary::vocabulary! {
    "environment";
    /// An environment made by formula.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum Synthetic {
        /// The bench's mixed scene seen from its middle sphere: three
        /// coloured sphere lights on black.
        Bench = "bench",
        /// A CIE overcast sky, L ∝ (1 + 2 sin h)/3 at elevation h, over a
        /// ground of a fifth of the zenith.
        Overcast = "overcast",
        /// A uniform blue sky with a sun of 1.5° radius 10⁶ times as bright,
        /// 50° up, over a dark ground: where L2 irradiance goes negative.
        Sun = "sun",
        /// A dim room lit by one bright window.
        Window = "window",
    }
}

/// Where the bench's mixed scene is seen from: its middle sphere's centre.
const BENCH_EYE: [f64; 3] = [0.0, 0.0, 0.8];

/// The mixed scene's sphere lights: centre (z up), radius, RGB radiance.
const BENCH_LIGHTS: [([f64; 3], f64, [f64; 3]); 3] = [
    ([-3.0, -2.5, 4.0], 1.9, [9.8, 7.6, 5.5]),
    ([3.5, -1.0, 1.6], 1.3, [4.5, 6.7, 10.2]),
    ([0.5, 3.5, 4.5], 2.9, [3.1, 3.1, 3.6]),
];

impl Synthetic {
    /// The radiance from unit direction `d` (+y up).
    pub fn radiance(self, d: [f64; 3]) -> [f64; 3] {
        match self {
            Synthetic::Bench => {
                // The scene is z-up: its (x, y, z) is the map's (x, −z, y).
                for (centre, radius, colour) in BENCH_LIGHTS {
                    let to = [
                        centre[0] - BENCH_EYE[0],
                        centre[2] - BENCH_EYE[2],
                        -(centre[1] - BENCH_EYE[1]),
                    ];
                    let distance = dot(to, to).sqrt();
                    let cos_half = (1.0 - (radius / distance).powi(2)).sqrt();
                    if dot(d, normalise(to)) >= cos_half {
                        return colour;
                    }
                }
                [0.0; 3]
            }
            Synthetic::Overcast => {
                let zenith = [0.9, 0.95, 1.0];
                let scale = if d[1] >= 0.0 {
                    (1.0 + 2.0 * d[1]) / 3.0
                } else {
                    0.2
                };
                zenith.map(|c| c * scale)
            }
            Synthetic::Sun => {
                let elevation = 50f64.to_radians();
                let sun = [elevation.cos(), elevation.sin(), 0.0];
                let sky = [0.4, 0.6, 1.0];
                if dot(d, sun) >= 1.5f64.to_radians().cos() {
                    sky.map(|c| c * 1e6)
                } else if d[1] >= 0.0 {
                    sky
                } else {
                    [0.05, 0.05, 0.04]
                }
            }
            Synthetic::Window => {
                // A window on the +x wall, 44° wide and 24° tall, from the
                // floor's height upwards.
                let window =
                    d[0] > 0.0 && (d[2] / d[0]).abs() < 0.4 && (0.0..0.45).contains(&(d[1] / d[0]));
                if window {
                    [30.0, 29.0, 27.0]
                } else if d[1] < -0.3 {
                    [0.06, 0.05, 0.04]
                } else {
                    [0.03, 0.03, 0.035]
                }
            }
        }
    }

    /// The environment as an equirectangular map `height` texels high,
    /// each texel the radiance at its centre.
    pub fn map(self, height: usize) -> EnvironmentMap {
        EnvironmentMap::render(Layout::Equirect, height, |d| self.radiance(d))
    }
}
