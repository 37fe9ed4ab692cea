//! The view-dependent colour of a 3D Gaussian splat, as the reference
//! rasteriser of Kerbl et al. 2023 computes it (`computeColorFromSH`): the
//! RGB SH of degree 0..3 at the direction from the camera to the splat,
//! plus 0.5, clamped at 0. Its basis is shgen's (real, Condon–Shortley,
//! ACN order), so the coefficients go in as they are; only their layout is
//! the .ply's: f_dc (the RGB of coefficient 0), then f_rest, channel-major
//! (every coefficient of red from 1 on, then green, then blue).

use crate::exact::{Radical, coefficient_count};
use crate::ir::{Builtin, Function, FunctionBuilder, Name, Operand, Role, Ty};

use super::low_order::evaluate_channels;

/// Floats of one splat's SH at `bands` in the .ply's layout: 3 per coefficient.
pub fn splat_floats(bands: u32) -> usize {
    Role::Splat { bands }.ty().components()
}

/// Index, in the .ply's layout, of channel `c` of coefficient `i` at `bands`.
pub fn splat_index(bands: u32, i: usize, c: usize) -> usize {
    match i {
        0 => c,
        _ => 3 + c * (coefficient_count(bands) - 1) + i - 1,
    }
}

/// `splat_colour(sh, position, camera) -> vec3`:
/// max(0, 0.5 + Σ_i sh_i·Y_i(normalize(position − camera))) per channel.
pub fn splat_colour(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::SplatColour,
        "A Gaussian splat's colour seen from camera: max(0, 0.5 + Σ_i sh_i·Y_i(d)) per channel, d = normalize(position − camera), sh as a 3DGS .ply stores it (f_dc, then f_rest channel-major).",
    );
    let sh = f.param("sh", Role::Splat { bands });
    let position = f.param("position", Role::Position);
    let camera = f.param("camera", Role::Position);
    let offset: Vec<Operand> = (0..3)
        .map(|k| f.sub(position[k].clone(), camera[k].clone()))
        .collect();
    let squares: Vec<Operand> = offset.iter().map(|o| f.mul(o.clone(), o.clone())).collect();
    let xy = f.add(squares[0].clone(), squares[1].clone());
    let length_squared = f.add(xy, squares[2].clone());
    let inverse_length = f.builtin(Builtin::InverseSqrt, vec![length_squared]);
    let d: Vec<Operand> = offset
        .iter()
        .map(|o| f.mul(o.clone(), inverse_length.clone()))
        .collect();
    let count = coefficient_count(bands);
    let channels = [0, 1, 2].map(|c| {
        (0..count)
            .map(|i| sh[splat_index(bands, i, c)].clone())
            .collect()
    });
    let values = evaluate_channels(&mut f, &channels, &d, bands);
    let half = Operand::Const(Radical::from_rational(num_rational::BigRational::new(
        1.into(),
        2.into(),
    )));
    let zero = Operand::Const(Radical::zero());
    let colour = values
        .into_iter()
        .map(|v| {
            let lifted = f.add(v, half.clone());
            f.builtin(Builtin::Max, vec![lifted, zero.clone()])
        })
        .collect();
    f.finish(Ty::Vec3, colour)
}

/// Floats of the band blocks of a rotation past band 0: Σ_{1≤l<N} (2l+1)².
pub fn band_block_floats(bands: u32) -> usize {
    Role::BandBlocks { bands }.ty().components()
}

/// `rotate_splat(sh, blocks) -> array<f32, 3N²>`: a splat's SH in the .ply's
/// layout turned by a rotation's band blocks (row-major, band 1 first, as
/// `rotate_matrix` gives them for one matrix): the bulk kernel's work per
/// splat, every index constant.
pub fn rotate_splat(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::RotateSplat,
        "A splat's SH (f_dc, then f_rest channel-major) turned by the band blocks of one rotation, row-major from band 1 on.",
    );
    let sh = f.param("sh", Role::Splat { bands });
    let blocks = f.param("blocks", Role::BandBlocks { bands });
    let mut out = sh.clone();
    let mut first_entry = 0;
    for l in 1..bands as usize {
        let (first, size) = (l * l, 2 * l + 1);
        for c in 0..3 {
            for i in 0..size {
                let mut sum: Option<Operand> = None;
                for j in 0..size {
                    let term = f.mul(
                        blocks[first_entry + i * size + j].clone(),
                        sh[splat_index(bands, first + j, c)].clone(),
                    );
                    sum = Some(match sum {
                        None => term,
                        Some(total) => f.add(total, term),
                    });
                }
                out[splat_index(bands, first + i, c)] = sum.expect("a band has entries");
            }
        }
        first_entry += size * size;
    }
    f.finish(Ty::Array(splat_floats(bands)), out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Interpreter, Module};
    use crate::methods::registry::module_of;

    /// Our rendition of the reference rasteriser's `computeColorFromSH`
    /// (graphdeco-inria/diff-gaussian-rasterization, forward.cu), in f64,
    /// with its printed constants, on coefficient-major RGB.
    fn reference(degree: usize, sh: &[[f64; 3]], position: [f64; 3], camera: [f64; 3]) -> [f64; 3] {
        const C0: f64 = 0.28209479177387814;
        const C1: f64 = 0.4886025119029199;
        const C2: [f64; 5] = [
            1.0925484305920792,
            -1.0925484305920792,
            0.31539156525252005,
            -1.0925484305920792,
            0.5462742152960396,
        ];
        const C3: [f64; 7] = [
            -0.5900435899266435,
            2.890611442640554,
            -0.4570457994644658,
            0.3731763325901154,
            -0.4570457994644658,
            1.445305721320277,
            -0.5900435899266435,
        ];
        let o = [0, 1, 2].map(|k| position[k] - camera[k]);
        let length = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
        let [x, y, z] = o.map(|c| c / length);
        let (xx, yy, zz, xy, yz, xz) = (x * x, y * y, z * z, x * y, y * z, x * z);
        let mut basis = vec![C0];
        if degree > 0 {
            basis.extend([-C1 * y, C1 * z, -C1 * x]);
        }
        if degree > 1 {
            basis.extend([
                C2[0] * xy,
                C2[1] * yz,
                C2[2] * (2.0 * zz - xx - yy),
                C2[3] * xz,
                C2[4] * (xx - yy),
            ]);
        }
        if degree > 2 {
            basis.extend([
                C3[0] * y * (3.0 * xx - yy),
                C3[1] * xy * z,
                C3[2] * y * (4.0 * zz - xx - yy),
                C3[3] * z * (2.0 * zz - 3.0 * xx - 3.0 * yy),
                C3[4] * x * (4.0 * zz - xx - yy),
                C3[5] * z * (xx - yy),
                C3[6] * x * (xx - 3.0 * yy),
            ]);
        }
        [0, 1, 2].map(|c| {
            let sum: f64 = basis.iter().zip(sh).map(|(b, s)| b * s[c]).sum();
            (sum + 0.5).max(0.0)
        })
    }

    #[test]
    fn the_colour_is_the_reference_rasterisers_at_every_degree() {
        for bands in 1..=4u32 {
            let module: Module = module_of(&[Name::SplatColour], bands);
            let interpreter = Interpreter::new(&module);
            let count = coefficient_count(bands);
            for k in 0..20 {
                let t = k as f64;
                let rgb: Vec<[f64; 3]> = (0..count)
                    .map(|i| [0, 1, 2].map(|c| ((i * 7 + c * 3 + k) % 13) as f64 / 6.0 - 1.0))
                    .collect();
                let mut flat = vec![0.0; splat_floats(bands)];
                for (i, value) in rgb.iter().enumerate() {
                    for c in 0..3 {
                        flat[splat_index(bands, i, c)] = value[c];
                    }
                }
                let position = [t.sin() * 3.0, t.cos() - 0.5, 0.3 * t - 2.0];
                let camera = [0.5, -1.0, 2.0];
                let got = interpreter
                    .run(
                        Name::SplatColour,
                        &[flat, position.to_vec(), camera.to_vec()],
                    )
                    .unwrap();
                let want = reference(bands as usize - 1, &rgb, position, camera);
                for c in 0..3 {
                    assert!(
                        (got[c] - want[c]).abs() < 1e-12,
                        "{bands} bands: {got:?} {want:?}"
                    );
                }
            }
        }
    }
}
