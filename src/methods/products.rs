//! SH products with the clamped cosine (Eq. 5 after ZH projection, Eq. 10,
//! Eq. 11) and by zonal functions; the triple product is in `triple`.

use std::collections::BTreeMap;

use crate::brackets::{self, PairEntry, TripleEntry, ZonalKernel};
use crate::exact::{Radical, coefficient_count, degree_order};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};

use super::eval::emit_eval;

/// Accumulates Σ c·p into outputs in the order terms arrive, so that only
/// the partial sums stay live (long bodies split cheaply). Products by the
/// same constant are shared by common-subexpression elimination.
pub(super) struct Scatter {
    sums: Vec<Option<Operand>>,
}

impl Scatter {
    pub(super) fn new(outputs: usize) -> Self {
        Scatter {
            sums: vec![None; outputs],
        }
    }

    pub(super) fn add(&mut self, f: &mut FunctionBuilder, k: usize, c: &Radical, p: &Operand) {
        let scaled = if c.abs().is_one() {
            p.clone()
        } else {
            f.mul(p.clone(), Operand::Const(c.abs()))
        };
        let negative = c.signum() < 0;
        self.sums[k] = Some(match self.sums[k].take() {
            None if negative => f.mul(scaled, Operand::Const(Radical::from_integer(-1))),
            None => scaled,
            Some(sum) if negative => f.sub(sum, scaled),
            Some(sum) => f.add(sum, scaled),
        });
    }

    pub(super) fn finish(self) -> Vec<Operand> {
        self.sums
            .into_iter()
            .map(|s| s.unwrap_or(Operand::Const(Radical::zero())))
            .collect()
    }
}

/// `mul_cos(l) -> array<f32, N²>`: T_k = Σ_i K_ik l_i (Eq. 11), with L in the normal frame (n = +z).
pub fn mul_cos(bands: u32) -> Function {
    let doc = "T = P_N[L·cos⁺] in the normal frame n = +z: T_k = Σ_i K_ik L_i (Eq. 11).";
    local_product(
        Name::MulCos,
        doc,
        brackets::clamped_cosine_local(bands),
        bands,
    )
}

/// `mul_<kernel>(l) -> array<f32, N²>`: T_k = Σ_i K^f_ik l_i, Eq. 11 for the
/// zonal function f of `kernel`, with L in the normal frame.
pub fn mul_zonal(kernel: ZonalKernel, bands: u32) -> Function {
    let doc = format!(
        "T = P_N[L·f] in the normal frame n = +z for f(z) = {}: T_k = Σ_i K^f_ik L_i.",
        kernel.formula()
    );
    let entries = brackets::zonal_local(kernel, bands);
    local_product(Name::MulZonal(kernel), doc, entries, bands)
}

/// T_k = Σ_i M_ik l_i for the sparse `matrix`.
fn local_product(
    name: Name,
    doc: impl Into<String>,
    matrix: Vec<PairEntry>,
    bands: u32,
) -> Function {
    let n = coefficient_count(bands);
    let mut f = FunctionBuilder::new(name, doc);
    let l = f.param("l", Role::Sh { bands });
    let outputs = rows(matrix, n)
        .into_iter()
        .map(|terms| {
            let terms = terms.into_iter().map(|(c, i)| (c, l[i].clone())).collect();
            f.linear(terms)
        })
        .collect();
    f.finish(Ty::Array(n), outputs)
}

/// The rows of the sparse `matrix` of order `n`: T_k = Σ (c, i) c·l_i.
pub(super) fn rows(matrix: Vec<PairEntry>, n: usize) -> Vec<Vec<(Radical, usize)>> {
    let mut rows = vec![Vec::new(); n];
    for e in matrix {
        rows[e.k].push((e.value, e.i));
    }
    rows
}

/// `mul_cos_eq5(l, n)`: the cosine projected to N bands around n
/// (c_lm = Â_l·Y_lm(n)), then the generic triple product.
pub fn mul_cos_eq5(bands: u32) -> Function {
    let count = coefficient_count(bands);
    let mut f = FunctionBuilder::new(
        Name::MulCosEq5,
        "T = L ⊗ c with c_lm = √(4π/(2l+1))·z_l·Y_lm(n), the cosine projected to N bands (Eq. 5).",
    );
    let l = f.param("l", Role::Sh { bands });
    let normal = f.param("n", Role::Direction);
    let y = emit_eval(
        &mut f,
        [normal[0].clone(), normal[1].clone(), normal[2].clone()],
        bands,
    );
    let convolution: Vec<Radical> = (0..bands)
        .map(brackets::clamped_cosine_convolution)
        .collect();
    let cosine: Vec<Operand> = y
        .into_iter()
        .enumerate()
        .map(|(i, yi)| {
            let factor = convolution[degree_order(i).0 as usize].clone();
            f.linear(vec![(factor, yi)])
        })
        .collect();
    let t = f.call(Name::Triple, vec![l, cosine], Ty::Array(count));
    f.finish(Ty::Array(count), t)
}

/// `mul_cos_eq10(l, n)`, or `mul_cos_eq10_l3` with the cosine limited to
/// `cosine_limit` = 3 bands:
/// T_k = Σ_i Σ_j [Γ_ijk·√(4π/(2l_j+1))·z_{l_j}]·L_i·Y_j(n) (Eq. 10).
pub fn mul_cos_eq10(bands: u32, cosine_limit: Option<u32>) -> Function {
    let count = coefficient_count(bands);
    let cosine_bands = cosine_limit.unwrap_or(bands);
    let (name, doc) = if cosine_limit.is_some() {
        (
            Name::MulCosEq10L3,
            "Eq. 10 with the cosine limited to l_j < 3.",
        )
    } else {
        (
            Name::MulCosEq10,
            "T_k = Σ_ij [Γ_ijk·√(4π/(2l_j+1))·z_{l_j}]·L_i·Y_j(n) (Eq. 10).",
        )
    };
    let mut f = FunctionBuilder::new(name, doc);
    let l = f.param("l", Role::Sh { bands });
    let normal = f.param("n", Role::Direction);
    let y = emit_eval(
        &mut f,
        [normal[0].clone(), normal[1].clone(), normal[2].clone()],
        bands.min(cosine_bands),
    );
    let mut pairs: BTreeMap<(usize, usize), Vec<(usize, Radical)>> = BTreeMap::new();
    for TripleEntry { i, j, k, value } in brackets::clamped_cosine_zh(bands, cosine_bands) {
        pairs.entry((i, j)).or_default().push((k, value));
    }
    let mut scatter = Scatter::new(count);
    for ((i, j), terms) in pairs {
        let p = f.mul(l[i].clone(), y[j].clone());
        for (k, c) in &terms {
            scatter.add(&mut f, *k, c, &p);
        }
    }
    f.finish(Ty::Array(count), scatter.finish())
}

/// `dot(a, b) -> f32`: ∫ f g dω = Σ_i a_i b_i (Eq. 4).
pub fn dot(bands: u32) -> Function {
    let n = coefficient_count(bands);
    let mut f = FunctionBuilder::new(Name::Dot, "∫ f g dω = Σ_i a_i b_i (Eq. 4).");
    let a = f.param("a", Role::Sh { bands });
    let b = f.param("b", Role::Sh { bands });
    let terms = (0..n)
        .map(|i| (Radical::one(), f.mul(a[i].clone(), b[i].clone())))
        .collect();
    let sum = f.linear(terms);
    f.finish(Ty::Scalar, vec![sum])
}

/// `diffuse_from_product(t) -> f32`: D = √(4π)·t_0 (Eq. 9).
pub fn diffuse_from_product(bands: u32) -> Function {
    let mut f = FunctionBuilder::new(
        Name::DiffuseFromProduct,
        "D = ∫ L·cos⁺ dω = √(4π)·T_0 from T = L ⊗ cos (Eq. 9).",
    );
    let t = f.param("t", Role::Sh { bands });
    let d = f.linear(vec![(brackets::diffuse_from_product(), t[0].clone())]);
    f.finish(Ty::Scalar, vec![d])
}
