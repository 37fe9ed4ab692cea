//! A splat scene turned by a rotation: positions, normals and orientations
//! turned by R, and each splat's SH by the band blocks of `rotate_matrix`,
//! so that every splat looks from R·d as it looked from d.

use std::time::Instant;

use rayon::prelude::*;

use crate::environment::Rotation;
use crate::exact::coefficient_count;
use crate::ir::{Interpreter, Name};
use crate::methods::registry::module_of;

use super::SplatFile;

/// How long turning a file took, and where its SH turned.
#[derive(Clone, Copy, Debug)]
pub struct RotationTiming {
    pub splats: usize,
    pub seconds: f64,
    /// The bulk kernel's dispatches, where the SH turned on the GPU.
    pub kernel_seconds: Option<f64>,
}

impl RotationTiming {
    pub fn per_million(&self) -> f64 {
        self.seconds * 1e6 / self.splats.max(1) as f64
    }
}

/// The band blocks of `rotate_matrix` at `bands` for `rotation`, in f64,
/// row-major band by band from band 1 (band 0 does not turn): what
/// `rotate_splat` takes, from the emitted `rotation_blocks`.
pub fn band_blocks(bands: u32, rotation: &Rotation) -> Vec<f64> {
    let module = module_of(&[Name::RotationBlocks], bands);
    let column_major = crate::methods::column_major(&rotation.rows()).to_vec();
    Interpreter::new(&module)
        .run(Name::RotationBlocks, &[column_major])
        .expect("rotation_blocks runs on any finite matrix")
}

/// The unit quaternion (w, x, y, z) of a rotation matrix (Shepperd).
fn quaternion_of(m: [[f64; 3]; 3]) -> [f64; 4] {
    let trace = m[0][0] + m[1][1] + m[2][2];
    let q = if trace > 0.0 {
        let s = 2.0 * (trace + 1.0).sqrt();
        [
            s / 4.0,
            (m[2][1] - m[1][2]) / s,
            (m[0][2] - m[2][0]) / s,
            (m[1][0] - m[0][1]) / s,
        ]
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = 2.0 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
        [
            (m[2][1] - m[1][2]) / s,
            s / 4.0,
            (m[0][1] + m[1][0]) / s,
            (m[0][2] + m[2][0]) / s,
        ]
    } else if m[1][1] > m[2][2] {
        let s = 2.0 * (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt();
        [
            (m[0][2] - m[2][0]) / s,
            (m[0][1] + m[1][0]) / s,
            s / 4.0,
            (m[1][2] + m[2][1]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt();
        [
            (m[1][0] - m[0][1]) / s,
            (m[0][2] + m[2][0]) / s,
            (m[1][2] + m[2][1]) / s,
            s / 4.0,
        ]
    };
    let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    q.map(|c| c / norm)
}

/// a ⊗ b, the Hamilton product of quaternions (w, x, y, z).
fn hamilton([aw, ax, ay, az]: [f64; 4], [bw, bx, by, bz]: [f64; 4]) -> [f64; 4] {
    [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]
}

/// `file` turned by `rotation`, in place: the SH on `gpu` by the bulk
/// kernel where one is given and f_dc and f_rest are adjacent, else on the
/// CPU's threads, as the rest of each splat.
pub fn rotate(
    file: &mut SplatFile,
    rotation: &Rotation,
    #[cfg(feature = "gpu")] gpu: Option<&crate::gpu::Gpu>,
) -> crate::error::Result<RotationTiming> {
    let start = Instant::now();
    let bands = file.degree() as u32 + 1;
    let n = coefficient_count(bands);
    let blocks = band_blocks(bands, rotation);
    let turn = quaternion_of(rotation.rows());
    let index = |name: &str| file.index(name);
    let position = [index("x"), index("y"), index("z")].map(|i| i.expect("checked when read"));
    let normal = [index("nx"), index("ny"), index("nz")];
    let orientation = [0, 1, 2, 3].map(|k| index(&format!("rot_{k}")).expect("checked when read"));
    #[cfg(feature = "gpu")]
    let dc = index("f_dc_0").expect("checked when read");
    let rest = index("f_rest_0");
    #[cfg(feature = "gpu")]
    let kernel_seconds = match gpu {
        Some(gpu) if rest.is_some_and(|rest| rest == dc + 3) => {
            Some(super::gpu::rotate_sh_on_gpu(gpu, file, dc, &blocks)?)
        }
        _ => None,
    };
    #[cfg(not(feature = "gpu"))]
    let kernel_seconds = None;
    let rest = rest.filter(|_| kernel_seconds.is_none());
    let stride = file.stride();
    let vector = |splat: &mut [f32], at: [usize; 3]| {
        let turned = rotation.apply(at.map(|i| f64::from(splat[i])));
        for (i, v) in at.into_iter().zip(turned) {
            splat[i] = v as f32;
        }
    };
    file.values.par_chunks_mut(stride).for_each(|splat| {
        vector(splat, position);
        if let [Some(x), Some(y), Some(z)] = normal {
            vector(splat, [x, y, z]);
        }
        let q = hamilton(turn, orientation.map(|i| f64::from(splat[i])));
        for (i, v) in orientation.into_iter().zip(q) {
            splat[i] = v as f32;
        }
        let Some(rest) = rest else { return };
        for channel in 0..3 {
            // Coefficient i ≥ 1 of this channel; band 0 does not turn.
            let at = |i: usize| rest + channel * (n - 1) + i - 1;
            let c: Vec<f64> = (1..n).map(|i| f64::from(splat[at(i)])).collect();
            let mut entries = blocks.as_slice();
            for l in 1..bands as usize {
                let (first, size) = (l * l, 2 * l + 1);
                let (block, later) = entries.split_at(size * size);
                for (i, row) in block.chunks_exact(size).enumerate() {
                    let sum: f64 = row.iter().zip(&c[first - 1..]).map(|(d, c)| d * c).sum();
                    splat[at(first + i)] = sum as f32;
                }
                entries = later;
            }
        }
    });
    Ok(RotationTiming {
        splats: file.count(),
        seconds: start.elapsed().as_secs_f64(),
        kernel_seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quaternion_of_a_matrix_turns_as_the_matrix_does() {
        for (axis, degrees) in [
            ([0.0, 0.0, 1.0], 90.0),
            ([1.0, 2.0, -0.5], 170.0),
            ([1.0, 0.0, 0.0], 180.0),
        ] {
            let r = Rotation::axis_angle(axis, degrees).unwrap();
            let [w, x, y, z] = quaternion_of(r.rows());
            let v = [0.3, -0.7, 0.2];
            // q·v·q* for the pure quaternion v.
            let turned = hamilton(
                hamilton([w, x, y, z], [0.0, v[0], v[1], v[2]]),
                [w, -x, -y, -z],
            );
            let expected = r.apply(v);
            for k in 0..3 {
                assert!(
                    (turned[k + 1] - expected[k]).abs() < 1e-12,
                    "{axis:?} {degrees}"
                );
            }
        }
    }
}
