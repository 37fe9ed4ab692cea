//! Radiance maps and the exact geometry of their texels: the direction of
//! each texel's sample and the solid angle it covers.

use std::f64::consts::PI;

use serde::Serialize;

/// How a map's texels cover the sphere. Directions are in the frame the
/// probe's SH use; +y is the map's up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// width = 2·height. Row r spans the polar angle θ ∈ [πr/H, π(r+1)/H]
    /// from +y, column c the azimuth φ ∈ [2πc/W, 2π(c+1)/W]; the direction
    /// is (−sin θ·sin φ, cos θ, sin θ·cos φ), so the image's centre looks
    /// along −z and its right along +x. A texel's direction takes the
    /// middle φ and a cos θ a little off the middle angle's, which makes
    /// the projection fourth-order accurate (`Geometry::sample_height`).
    Equirect,
    /// Six square faces left to right (width = 6·height): +x, −x, +y, −y,
    /// +z, −z, each oriented as Vulkan's cube-map faces.
    HorizontalStrip,
    /// The same six faces top to bottom (height = 6·width).
    VerticalStrip,
    /// The same six faces as a horizontal cross (width·3 = height·4), in
    /// cells of a 4×3 grid: +y above +z; −x, +z, +x, −z across the middle
    /// row; −y below +z. The faces fold into the cube unturned; the six
    /// other cells are not read.
    HorizontalCross,
}

/// The cell of each face, +x, −x, +y, −y, +z, −z, in a horizontal cross.
const CROSS_CELLS: [(usize, usize); 6] = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)];

impl Layout {
    /// Every layout.
    pub const ALL: [Layout; 4] = [
        Layout::Equirect,
        Layout::HorizontalStrip,
        Layout::VerticalStrip,
        Layout::HorizontalCross,
    ];

    /// The layout that `width × height` texels have, from their aspect.
    pub fn of_size(width: usize, height: usize) -> Result<Layout, String> {
        match (width, height) {
            (w, h) if w > 0 && w == 2 * h => Ok(Layout::Equirect),
            (w, h) if h > 0 && w == 6 * h => Ok(Layout::HorizontalStrip),
            (w, h) if w > 0 && h == 6 * w => Ok(Layout::VerticalStrip),
            (w, h) if h > 0 && h % 3 == 0 && 3 * w == 4 * h => Ok(Layout::HorizontalCross),
            (w, h) => Err(format!(
                "a {w}×{h} map is neither equirectangular (width = 2·height), a cube strip (width = 6·height or height = 6·width) nor a horizontal cross (width·3 = height·4)"
            )),
        }
    }

    /// Its number in the kernels' `arrangement`: 0 equirectangular, 1 and
    /// 2 the strips, 3 the cross.
    pub fn arrangement(self) -> u32 {
        match self {
            Layout::Equirect => 0,
            Layout::HorizontalStrip => 1,
            Layout::VerticalStrip => 2,
            Layout::HorizontalCross => 3,
        }
    }

    /// The side of a cube face of a `width × height` map of this layout.
    fn face_size(self, width: usize, height: usize) -> usize {
        match self {
            Layout::HorizontalCross => height / 3,
            _ => width.min(height),
        }
    }

    /// The face and its texel (u, v) at (`column`, `row`) of a cube
    /// layout; `None` in a cross's unread cells and for equirect.
    fn cube_texel(self, n: usize, column: usize, row: usize) -> Option<(usize, usize, usize)> {
        match self {
            Layout::Equirect => None,
            Layout::HorizontalStrip => Some((column / n, column % n, row)),
            Layout::VerticalStrip => Some((row / n, column, row % n)),
            Layout::HorizontalCross => CROSS_CELLS
                .iter()
                .position(|&cell| cell == (column / n, row / n))
                .map(|face| (face, column % n, row % n)),
        }
    }

    /// The (column, row) of texel (u, v) of `face`: `cube_texel` inverted.
    fn cube_position(self, n: usize, face: usize, u: usize, v: usize) -> (usize, usize) {
        match self {
            Layout::HorizontalStrip => (face * n + u, v),
            Layout::VerticalStrip => (u, face * n + v),
            _ => {
                let (cx, cy) = CROSS_CELLS[face];
                (cx * n + u, cy * n + v)
            }
        }
    }
}

/// An RGB radiance map, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    layout: Layout,
    width: usize,
    height: usize,
    texels: Vec<[f32; 3]>,
}

impl EnvironmentMap {
    /// `width × height` texels, row-major. The layout follows from the
    /// aspect; every texel must be finite and non-negative.
    pub fn new(width: usize, height: usize, texels: Vec<[f32; 3]>) -> Result<Self, String> {
        let layout = Layout::of_size(width, height)?;
        if texels.len() != width * height {
            return Err(format!(
                "{} texels for a {width}×{height} map",
                texels.len()
            ));
        }
        let n = layout.face_size(width, height);
        let read = |i: usize| {
            layout == Layout::Equirect || layout.cube_texel(n, i % width, i / width).is_some()
        };
        if let Some(i) = (0..texels.len())
            .find(|&i| read(i) && texels[i].iter().any(|c| !(c.is_finite() && *c >= 0.0)))
        {
            let what = if texels[i].iter().any(|c| c.is_nan()) {
                "NaN"
            } else if texels[i].iter().any(|c| c.is_infinite()) {
                "infinite"
            } else {
                "negative"
            };
            return Err(format!(
                "texel ({}, {}) is {what}: radiance must be finite and non-negative",
                i % width,
                i / width
            ));
        }
        Ok(EnvironmentMap {
            layout,
            width,
            height,
            texels,
        })
    }

    /// A map of `layout` whose texels are `radiance` at their centres: a
    /// synthetic environment. `size` is the height of an equirectangular
    /// map, or the side of a cube face.
    pub fn render(
        layout: Layout,
        size: usize,
        radiance: impl Fn([f64; 3]) -> [f64; 3] + Sync,
    ) -> Self {
        let (width, height) = match layout {
            Layout::Equirect => (2 * size, size),
            Layout::HorizontalStrip => (6 * size, size),
            Layout::VerticalStrip => (size, 6 * size),
            Layout::HorizontalCross => (4 * size, 3 * size),
        };
        let geometry = Geometry::new(layout, width, height);
        let mut texels = vec![[0.0f32; 3]; width * height];
        use rayon::prelude::*;
        texels
            .par_chunks_mut(width)
            .enumerate()
            .for_each(|(row, texels)| {
                geometry.row(row, |column, direction, _| {
                    texels[column] = radiance(direction).map(|c| c as f32);
                });
            });
        EnvironmentMap {
            layout,
            width,
            height,
            texels,
        }
    }

    /// How the texels cover the sphere.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Texels per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Row-major, row 0 at the top.
    pub fn texels(&self) -> &[[f32; 3]] {
        &self.texels
    }

    /// The texels as a GPU buffer holds them: a little-endian vec4 each,
    /// alpha 0.
    pub fn texel_bytes(&self) -> Vec<u8> {
        self.texels
            .iter()
            .flat_map(|t| [t[0], t[1], t[2], 0.0])
            .flat_map(f32::to_le_bytes)
            .collect()
    }

    /// The distinct solid angles of the texels, exact to f64: one per row
    /// of an equirectangular map, one per texel of a cube face (all six
    /// faces share them).
    pub fn solid_angles(&self) -> Vec<f64> {
        let geometry = self.geometry();
        match self.layout {
            Layout::Equirect => (0..self.height)
                .map(|row| geometry.equirect_solid_angle(row))
                .collect(),
            _ => geometry.face_solid_angles,
        }
    }

    /// The radiance of the texel that holds unit direction `d`.
    pub fn radiance_at(&self, [x, y, z]: [f64; 3]) -> [f32; 3] {
        let cell = |fraction: f64, n: usize| ((fraction * n as f64) as usize).min(n - 1);
        let (column, row) = match self.layout {
            Layout::Equirect => {
                let theta = y.clamp(-1.0, 1.0).acos();
                let phi = (-x).atan2(z).rem_euclid(2.0 * PI);
                (
                    cell(phi / (2.0 * PI), self.width),
                    cell(theta / PI, self.height),
                )
            }
            layout => {
                let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
                // The inverse of `cube_direction`: the major axis, then (s, t).
                let (face, s, t) = if ax >= ay && ax >= az {
                    if x > 0.0 {
                        (0, -z / ax, -y / ax)
                    } else {
                        (1, z / ax, -y / ax)
                    }
                } else if ay >= az {
                    if y > 0.0 {
                        (2, x / ay, z / ay)
                    } else {
                        (3, x / ay, -z / ay)
                    }
                } else if z > 0.0 {
                    (4, x / az, -y / az)
                } else {
                    (5, -x / az, -y / az)
                };
                let n = layout.face_size(self.width, self.height);
                let (u, v) = (cell((s + 1.0) / 2.0, n), cell((t + 1.0) / 2.0, n));
                layout.cube_position(n, face, u, v)
            }
        };
        self.texels[row * self.width + column]
    }

    /// Calls `texel(direction, solid_angle, radiance)` for every texel,
    /// row by row from the top.
    pub fn for_each_texel(&self, mut texel: impl FnMut([f64; 3], f64, [f32; 3])) {
        let geometry = self.geometry();
        for row in 0..self.height {
            geometry.row(row, |column, direction, omega| {
                texel(direction, omega, self.texels[row * self.width + column]);
            });
        }
    }

    pub(crate) fn geometry(&self) -> Geometry {
        Geometry::new(self.layout, self.width, self.height)
    }
}

/// Per-texel directions and solid angles, with what rows share computed once.
pub(crate) struct Geometry {
    layout: Layout,
    width: usize,
    height: usize,
    /// Equirect: (sin φ, cos φ) of each column's centre.
    azimuths: Vec<(f64, f64)>,
    /// Cube: the solid angle of texel (u, v) of a face, the same on all six.
    face_solid_angles: Vec<f64>,
    /// Cube: 2(k + ½)/n − 1, the face coordinate of texel k's centre.
    face_centres: Vec<f64>,
}

impl Geometry {
    fn new(layout: Layout, width: usize, height: usize) -> Geometry {
        let face = layout.face_size(width, height);
        let (azimuths, face_solid_angles) = match layout {
            Layout::Equirect => (
                (0..width)
                    .map(|c| (2.0 * PI * (c as f64 + 0.5) / width as f64).sin_cos())
                    .collect(),
                Vec::new(),
            ),
            _ => (Vec::new(), cube_face_solid_angles(face)),
        };
        let face_centres = match layout {
            Layout::Equirect => Vec::new(),
            _ => (0..face)
                .map(|k| 2.0 * (k as f64 + 0.5) / face as f64 - 1.0)
                .collect(),
        };
        Geometry {
            layout,
            width,
            height,
            azimuths,
            face_solid_angles,
            face_centres,
        }
    }

    pub(crate) fn rows(&self) -> usize {
        self.height
    }

    /// (sin θ, cos θ) at the middle of equirectangular row `row`.
    fn polar(&self, row: usize) -> (f64, f64) {
        (PI * (row as f64 + 0.5) / self.height as f64).sin_cos()
    }

    /// cos θ of equirectangular row `row`'s samples: a third of the way
    /// from the row's middle angle to its mean height (cos θ0 + cos θ1)/2,
    /// cos θ_mid·(1 − (1 − cos(π/2H))/3). Sampling at the middle angle errs
    /// by +h²/24·∫z·f′ over the sphere, at the mean height by −h²/12·∫z·f′
    /// (h = π/H); a third of the way cancels the h² term, and the rule errs
    /// by O(h⁴). The direction stays within its row: at most h/12 from
    /// the middle, in the rows at the poles.
    fn sample_height(&self, row: usize) -> f64 {
        let quarter_row = PI / (4.0 * self.height as f64);
        // 1 − cos(π/2H) = 2·sin²(π/4H), which does not cancel.
        self.polar(row).1 * (1.0 - 2.0 * quarter_row.sin().powi(2) / 3.0)
    }

    /// (2π/W)·(cos θ0 − cos θ1) of equirectangular row `row`, as the
    /// product 2π/W·2 sin(π/2H)·sin θ: no cancellation.
    fn equirect_solid_angle(&self, row: usize) -> f64 {
        let half_row = PI / (2.0 * self.height as f64);
        2.0 * PI / self.width as f64 * 2.0 * half_row.sin() * self.polar(row).0
    }

    /// Calls `texel(column, direction, solid_angle)` for each texel of `row`.
    pub(crate) fn row(&self, row: usize, mut texel: impl FnMut(usize, [f64; 3], f64)) {
        match self.layout {
            Layout::Equirect => {
                let cos_theta = self.sample_height(row);
                let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
                let solid_angle = self.equirect_solid_angle(row);
                for (column, &(sin_phi, cos_phi)) in self.azimuths.iter().enumerate() {
                    let direction = [-sin_theta * sin_phi, cos_theta, sin_theta * cos_phi];
                    texel(column, direction, solid_angle);
                }
            }
            layout => {
                // One face per block of n columns, u running along it.
                let n = self.face_centres.len();
                for first in (0..self.width).step_by(n) {
                    if let Some((face, _, v)) = layout.cube_texel(n, first, row) {
                        let t = self.face_centres[v];
                        for (u, &s) in self.face_centres.iter().enumerate() {
                            let direction = normalised(cube_direction(face, s, t));
                            texel(first + u, direction, self.face_solid_angles[v * n + u]);
                        }
                    }
                }
            }
        }
    }
}

/// The direction through face coordinates (s, t) ∈ [−1, 1]² of cube face
/// `face` (+x, −x, +y, −y, +z, −z), t down the face: Vulkan's table.
fn cube_direction(face: usize, s: f64, t: f64) -> [f64; 3] {
    match face {
        0 => [1.0, -t, -s],
        1 => [-1.0, -t, s],
        2 => [s, 1.0, t],
        3 => [s, -1.0, -t],
        4 => [s, -t, 1.0],
        _ => [-s, -t, -1.0],
    }
}

fn normalised([x, y, z]: [f64; 3]) -> [f64; 3] {
    let r = (x * x + y * y + z * z).sqrt();
    [x / r, y / r, z / r]
}

/// Ω of each texel of an n×n face: A(x0, y0) − A(x0, y1) − A(x1, y0) +
/// A(x1, y1) over its corners, A(x, y) = atan2(x·y, √(x² + y² + 1)), each
/// corner's A computed once for the texels that share it.
fn cube_face_solid_angles(n: usize) -> Vec<f64> {
    let corner = |k: usize| 2.0 * k as f64 / n as f64 - 1.0;
    let a = |x: f64, y: f64| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    let corners: Vec<f64> = (0..=n)
        .flat_map(|v| (0..=n).map(move |u| a(corner(u), corner(v))))
        .collect();
    let at = |u: usize, v: usize| corners[v * (n + 1) + u];
    let mut out = Vec::with_capacity(n * n);
    for v in 0..n {
        for u in 0..n {
            out.push(at(u, v) - at(u, v + 1) - at(u + 1, v) + at(u + 1, v + 1));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn total_solid_angle(layout: Layout, size: usize) -> f64 {
        let map = EnvironmentMap::render(layout, size, |_| [0.0; 3]);
        let geometry = map.geometry();
        let mut total = 0.0;
        for row in 0..geometry.rows() {
            geometry.row(row, |_, d, omega| {
                assert!((d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - 1.0).abs() < 1e-12);
                assert!(omega > 0.0);
                total += omega;
            });
        }
        total
    }

    #[test]
    fn texels_cover_the_sphere_once() {
        for layout in Layout::ALL {
            for size in [1, 3, 64] {
                let total = total_solid_angle(layout, size);
                assert!(
                    (total - 4.0 * PI).abs() < 1e-12,
                    "{layout:?} {size}: {total}"
                );
            }
        }
    }

    #[test]
    fn cube_faces_face_their_axes() {
        let axes = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        for (face, axis) in axes.iter().enumerate() {
            assert_eq!(&cube_direction(face, 0.0, 0.0), axis);
        }
        // Vulkan: on +z, s grows along +x and t along −y.
        assert_eq!(cube_direction(4, 1.0, 1.0), [1.0, -1.0, 1.0]);
    }

    #[test]
    fn equirect_centre_looks_along_minus_z() {
        let geometry = Geometry::new(Layout::Equirect, 4, 2);
        let mut directions = Vec::new();
        geometry.row(0, |_, d, _| directions.push(d));
        // Columns 1 and 2 straddle the centre: z < 0 on both, x < 0 then > 0.
        assert!(directions[1][2] < 0.0 && directions[2][2] < 0.0);
        assert!(directions[1][0] < 0.0 && directions[2][0] > 0.0);
        assert!(directions[0][1] > 0.0);
    }

    /// Each texel's centre looks the texel itself up.
    #[test]
    fn lookup_inverts_the_texel_directions() {
        for layout in Layout::ALL {
            let mut map = EnvironmentMap::render(layout, 7, |_| [0.0; 3]);
            for (index, t) in map.texels.iter_mut().enumerate() {
                *t = [index as f32; 3];
            }
            let mut seen = 0;
            map.for_each_texel(|d, _, radiance| {
                assert_eq!(map.radiance_at(d), radiance, "{layout:?} {d:?}");
                seen += 1;
            });
            let texels = if layout == Layout::Equirect {
                14 * 7
            } else {
                6 * 7 * 7
            };
            assert_eq!(seen, texels, "{layout:?}");
        }
    }

    /// A cross's six unread cells may hold anything.
    #[test]
    fn a_cross_reads_its_faces_alone() {
        let mut texels = vec![[1.0f32; 3]; 12];
        texels[0] = [f32::NAN; 3];
        texels[11] = [-1.0; 3];
        let map = EnvironmentMap::new(4, 3, texels).unwrap();
        let mut total = 0.0;
        map.for_each_texel(|_, omega, radiance| total += omega * f64::from(radiance[0]));
        assert!((total - 4.0 * PI).abs() < 1e-12);
        let mut texels = vec![[1.0f32; 3]; 12];
        texels[5] = [f32::NAN; 3];
        assert!(
            EnvironmentMap::new(4, 3, texels)
                .unwrap_err()
                .contains("texel (1, 1) is NaN")
        );
    }

    #[test]
    fn bad_maps_are_refused() {
        assert!(
            EnvironmentMap::new(3, 2, vec![[0.0; 3]; 6])
                .unwrap_err()
                .contains("neither")
        );
        assert!(EnvironmentMap::new(0, 0, vec![]).is_err());
        let mut texels = vec![[1.0; 3]; 8];
        texels[5] = [0.0, f32::NAN, 0.0];
        assert_eq!(
            EnvironmentMap::new(4, 2, texels.clone()).unwrap_err(),
            "texel (1, 1) is NaN: radiance must be finite and non-negative"
        );
        texels[5] = [0.0, -1.0, 0.0];
        assert!(
            EnvironmentMap::new(4, 2, texels)
                .unwrap_err()
                .contains("negative")
        );
    }
}
