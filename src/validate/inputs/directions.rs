//! The hard directions (axes, and the neighbours of ±z and ±x down to where
//! `normal_frame_angles` takes its pole branch) and the frame angles the
//! GPU gets for a normal.

use super::to_f32;
use crate::methods::normal_frame_angles_f64;

/// Axes, and directions within 1e-7 of ±z and ±x (in the two perpendicular
/// directions and diagonally), and within 1e-16 of ±z, where
/// `normal_frame_angles` takes its pole branch.
pub(super) fn hard_directions() -> Vec<(String, [f64; 3])> {
    let axes: [(&str, [f64; 3]); 6] = [
        ("+z", [0.0, 0.0, 1.0]),
        ("-z", [0.0, 0.0, -1.0]),
        ("+x", [1.0, 0.0, 0.0]),
        ("-x", [-1.0, 0.0, 0.0]),
        ("+y", [0.0, 1.0, 0.0]),
        ("-y", [0.0, -1.0, 0.0]),
    ];
    let mut cases: Vec<(String, [f64; 3])> = axes
        .iter()
        .map(|(name, d)| (format!("exactly {name}"), *d))
        .collect();
    for (name, axis) in &axes[..4] {
        let perpendicular: [[f64; 3]; 2] = if axis[2] != 0.0 {
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        } else {
            [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        };
        let [p, q] = perpendicular;
        let mut offsets = vec![
            (1e-7, p),
            (-1e-7, q),
            (1e-7, [p[0] + q[0], p[1] + q[1], p[2] + q[2]]),
        ];
        if axis[2] != 0.0 {
            offsets.push((1e-16, p));
        }
        for (epsilon, direction) in offsets {
            let moved = normalise([
                axis[0] + epsilon * direction[0],
                axis[1] + epsilon * direction[1],
                axis[2] + epsilon * direction[2],
            ]);
            cases.push((format!("within {:e} of {name}", epsilon.abs()), moved));
        }
    }
    cases
}

pub(super) fn normalise(d: [f64; 3]) -> [f64; 3] {
    let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    d.map(|c| c / norm)
}

/// The angles of the f32 normal nearest `n`, as the GPU would get them.
pub(super) fn angles_of(n: [f64; 3]) -> Vec<f32> {
    let n32 = n.map(|c| f64::from(c as f32));
    to_f32(&normal_frame_angles_f64(n32))
}
