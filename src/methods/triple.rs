//! The generic triple product (a ⊗ b)_k = Σ_ij Γ_ijk a_i b_j (Eq. 5), by
//! three exact algorithms that give the same function and differ in cost.

use std::collections::BTreeMap;

use num_rational::BigRational;
use num_traits::{One, Zero};

use crate::brackets;
use crate::exact::{Harmonic, Radical, basis, coefficient_count};
use crate::ir::{Function, FunctionBuilder, Name, Operand, Role, Ty};

use super::products::Scatter;

crate::vocabulary::vocabulary! {
    "triple product";
    /// How `triple` is computed. Each algorithm is exact in the generator; they
    /// differ in operation count and in rounding in f32.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
    pub enum TripleProduct {
        /// Each non-zero Γ_ijk scales its pair a_i b_j + a_j b_i, summed in
        /// scatter order: the direct sum, kept for comparison.
        Gaunt = "gaunt",
        /// Per output, the pairs that share |Γ| are summed before one multiply:
        /// Snyder's factoring over exact equal coefficients.
        Factored = "factored",
        /// Ring by ring in z: synthesise both inputs per azimuthal order, convolve
        /// exactly in m, project back by an exact rational quadrature.
        Rings = "rings",
    }
}

impl TripleProduct {
    /// The algorithm `triple` uses at `bands` unless asked otherwise: the
    /// fewest operations (mul + add) among those whose f32 error stays within
    /// 4× of Gaunt's (docs/runs/validate.md). `tests/triple.rs` checks the choice
    /// against the counts.
    pub fn default_for(bands: u32) -> TripleProduct {
        if bands <= 6 {
            TripleProduct::Factored
        } else {
            TripleProduct::Rings
        }
    }

    /// `triple(a, b)` at `bands` by this algorithm, unoptimised.
    pub fn build(self, bands: u32) -> Function {
        match self {
            TripleProduct::Gaunt => gaunt(bands),
            TripleProduct::Factored => factored(bands),
            TripleProduct::Rings => rings(bands),
        }
    }
}

/// `triple(a, b)` by the default algorithm at `bands`.
pub fn triple(bands: u32) -> Function {
    TripleProduct::default_for(bands).build(bands)
}

fn new_triple(bands: u32, how: &str) -> (FunctionBuilder, Vec<Operand>, Vec<Operand>) {
    let mut f = FunctionBuilder::new(
        Name::Triple,
        format!("(a ⊗ b)_k = Σ_ij Γ_ijk a_i b_j (Eq. 5), truncated to N bands; {how}."),
    );
    let a = f.param("a", Role::Sh { bands });
    let b = f.param("b", Role::Sh { bands });
    (f, a, b)
}

/// The pair products a_i b_j + a_j b_i (a_i b_i on the diagonal) of every
/// unordered pair {i ≤ j} with a non-zero Γ, each with its (k, Γ_ijk).
fn gaunt_pairs(
    f: &mut FunctionBuilder,
    a: &[Operand],
    b: &[Operand],
    bands: u32,
) -> Vec<(Operand, Vec<(usize, Radical)>)> {
    let mut pairs: BTreeMap<(usize, usize), Vec<(usize, Radical)>> = BTreeMap::new();
    for e in brackets::gaunt(bands).iter().filter(|e| e.i <= e.j) {
        pairs
            .entry((e.i, e.j))
            .or_default()
            .push((e.k, e.value.clone()));
    }
    pairs
        .into_iter()
        .map(|((i, j), terms)| {
            let p = if i == j {
                f.mul(a[i].clone(), b[i].clone())
            } else {
                let ab = f.mul(a[i].clone(), b[j].clone());
                let ba = f.mul(a[j].clone(), b[i].clone());
                f.add(ab, ba)
            };
            (p, terms)
        })
        .collect()
}

fn gaunt(bands: u32) -> Function {
    let (mut f, a, b) = new_triple(bands, "each Γ_ijk scales its pair");
    let pairs = gaunt_pairs(&mut f, &a, &b, bands);
    let mut scatter = Scatter::new(coefficient_count(bands));
    for (p, terms) in pairs {
        for (k, c) in &terms {
            scatter.add(&mut f, *k, c, &p);
        }
    }
    f.finish(Ty::Array(coefficient_count(bands)), scatter.finish())
}

fn factored(bands: u32) -> Function {
    let (mut f, a, b) = new_triple(bands, "pairs sharing |Γ| summed before one multiply");
    let n = coefficient_count(bands);
    let mut rows: Vec<Vec<(Radical, Operand)>> = vec![Vec::new(); n];
    for (p, terms) in gaunt_pairs(&mut f, &a, &b, bands) {
        for (k, c) in terms {
            rows[k].push((c, p.clone()));
        }
    }
    let outputs = rows.into_iter().map(|terms| f.linear(terms)).collect();
    f.finish(Ty::Array(n), outputs)
}

/// The azimuthal factor of a real harmonic: cos(mφ) for m ≥ 0 (1 at m = 0),
/// sin(|m|φ) for m < 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Trig {
    Cos,
    Sin,
}

/// One azimuthal component of a function on a ring: its order and factor.
type Component = (u32, Trig);

fn component(m: i32) -> Component {
    (m.unsigned_abs(), if m < 0 { Trig::Sin } else { Trig::Cos })
}

/// Where 2·x(φ)·y(φ) sends the product of components x and y: the
/// components of the sum and difference orders, each with its sign.
fn convolution(x: Component, y: Component) -> Vec<(Component, i8)> {
    let ((m1, t1), (m2, t2)) = (x, y);
    let sum = m1 + m2;
    let difference = m1.abs_diff(m2);
    // sin((m1 − m2)φ) = −sin(|m1 − m2|φ) when m2 > m1.
    let flip: i8 = if m1 >= m2 { 1 } else { -1 };
    match (t1, t2) {
        // 2 cos cos = cos(m1+m2) + cos(m1−m2)
        (Trig::Cos, Trig::Cos) => vec![((sum, Trig::Cos), 1), ((difference, Trig::Cos), 1)],
        // 2 sin sin = cos(m1−m2) − cos(m1+m2)
        (Trig::Sin, Trig::Sin) => vec![((difference, Trig::Cos), 1), ((sum, Trig::Cos), -1)],
        // 2 cos(m1) sin(m2) = sin(m1+m2) − sin(m1−m2)
        (Trig::Cos, Trig::Sin) if difference == 0 => vec![((sum, Trig::Sin), 1)],
        (Trig::Cos, Trig::Sin) => vec![((sum, Trig::Sin), 1), ((difference, Trig::Sin), -flip)],
        // 2 sin(m1) cos(m2) = sin(m1+m2) + sin(m1−m2)
        (Trig::Sin, Trig::Cos) if difference == 0 => vec![((sum, Trig::Sin), 1)],
        (Trig::Sin, Trig::Cos) => vec![((sum, Trig::Sin), 1), ((difference, Trig::Sin), flip)],
    }
}

/// √(q/π)·ρ^|m|·Q_lm(z) with ρ² = 1 − z²: Y_lm on the ring z without its
/// azimuthal factor.
fn ring_value(h: &Harmonic, z: &BigRational) -> Radical {
    let q_of_z: BigRational = h.legendre.iter().rev().fold(BigRational::zero(), |acc, c| {
        acc * z + BigRational::from(c.clone())
    });
    let rho_power = num_traits::pow(BigRational::one() - z * z, h.m.unsigned_abs() as usize);
    Radical::from_rational(q_of_z)
        .mul(&Radical::sqrt(rho_power))
        .mul(&h.normalisation())
}

/// Whether Q_lm is even in z.
fn even(h: &Harmonic) -> bool {
    (h.l - h.m.unsigned_abs()).is_multiple_of(2)
}

/// An input on one ring, per component and parity of Q_lm in z: at ±z
/// each component is its even part ± its odd part.
type Parities = BTreeMap<(Component, bool), Operand>;

/// One ring pair ±z (or the ring z = 0) of the rule.
struct Ring<'a> {
    harmonics: &'a [Harmonic],
    /// [`ring_value`] of each harmonic.
    values: Vec<Radical>,
    /// V of each order whose rule uses this ring.
    weights: Vec<Option<&'a BigRational>>,
}

impl Ring<'_> {
    fn in_rule(&self, m: u32) -> bool {
        self.weights.get(m as usize).is_some_and(Option::is_some)
    }

    /// Synthesises `x` on the ring: Σ_l x_lm·(ring value), per component and parity.
    fn parities(&self, f: &mut FunctionBuilder, x: &[Operand]) -> Parities {
        let mut parts: BTreeMap<(Component, bool), Vec<(Radical, Operand)>> = BTreeMap::new();
        for (i, h) in self.harmonics.iter().enumerate() {
            if !self.values[i].is_zero() {
                parts
                    .entry((component(h.m), even(h)))
                    .or_default()
                    .push((self.values[i].clone(), x[i].clone()));
            }
        }
        parts
            .into_iter()
            .map(|(key, terms)| (key, f.linear(terms)))
            .collect()
    }

    /// The components at the side `side` (+1 for z, −1 for −z).
    fn at_side(f: &mut FunctionBuilder, parts: &Parities, side: i8) -> Vec<(Component, Operand)> {
        let mut components: Vec<Component> = parts.keys().map(|&(c, _)| c).collect();
        components.dedup();
        components
            .into_iter()
            .map(|c| {
                let even_part = parts.get(&(c, true)).map(|e| (Radical::one(), e.clone()));
                let odd_part = parts
                    .get(&(c, false))
                    .map(|o| (Radical::from_integer(side.into()), o.clone()));
                (c, f.linear(even_part.into_iter().chain(odd_part).collect()))
            })
            .collect()
    }

    /// 2·(a·b) per component on one side, for the orders this ring serves.
    fn doubled_product(
        &self,
        f: &mut FunctionBuilder,
        a: &[(Component, Operand)],
        b: &[(Component, Operand)],
    ) -> BTreeMap<Component, Operand> {
        let mut doubled: BTreeMap<Component, Vec<(Radical, Operand)>> = BTreeMap::new();
        for (x, ax) in a {
            for (y, by) in b {
                let targets: Vec<(Component, i8)> = convolution(*x, *y)
                    .into_iter()
                    .filter(|&((m, _), _)| self.in_rule(m))
                    .collect();
                if targets.is_empty() {
                    continue;
                }
                let p = f.mul(ax.clone(), by.clone());
                for (target, sign) in targets {
                    doubled
                        .entry(target)
                        .or_default()
                        .push((Radical::from_integer(sign.into()), p.clone()));
                }
            }
        }
        doubled
            .into_iter()
            .map(|(c, terms)| (c, f.linear(terms)))
            .collect()
    }

    /// Adds this ring's quadrature terms to each output h_lm:
    /// V·√(q/π)·∫trig²dφ·ρ^m·Q_lm(z)·h_m(z), with h = (2h)/2; at −z, Q_lm
    /// takes the sign of its parity. `sides` holds 2h at z, then at −z.
    fn project(
        &self,
        f: &mut FunctionBuilder,
        sides: &[BTreeMap<Component, Operand>],
        scatter: &mut Scatter,
    ) {
        for (k, h) in self.harmonics.iter().enumerate() {
            let c = component(h.m);
            let Some(weight) = self.weights[c.0 as usize] else {
                continue;
            };
            // Both sides have the same products, so a component is on both or neither.
            let Some(plus) = sides[0].get(&c).cloned() else {
                continue;
            };
            if self.values[k].is_zero() {
                continue;
            }
            let half_azimuthal = match c.0 {
                0 => Radical::pi_power(2),
                _ => Radical::pi_power(2).mul(&Radical::from_rational(BigRational::new(
                    1.into(),
                    2.into(),
                ))),
            };
            let constant = self.values[k]
                .mul(&Radical::from_rational(weight.clone()))
                .mul(&half_azimuthal);
            let value = match sides.get(1).map(|side| side[&c].clone()) {
                None => plus,
                Some(minus) if even(h) => f.add(plus, minus),
                Some(minus) => f.sub(plus, minus),
            };
            scatter.add(f, k, &constant, &value);
        }
    }
}

fn rings(bands: u32) -> Function {
    let (mut f, a, b) = new_triple(
        bands,
        "ring by ring in z: synthesis, exact convolution in m, exact rational quadrature",
    );
    let n = coefficient_count(bands);
    let harmonics = basis(bands);
    let rule = brackets::ring_rule(bands);
    let mut scatter = Scatter::new(n);
    for (r, z) in rule.nodes.iter().enumerate() {
        let ring = Ring {
            harmonics: &harmonics,
            values: harmonics.iter().map(|h| ring_value(h, z)).collect(),
            weights: (0..bands).map(|m| rule.weight(m, r)).collect(),
        };
        let (a_parts, b_parts) = (ring.parities(&mut f, &a), ring.parities(&mut f, &b));
        let sides: &[i8] = if z.is_zero() { &[1] } else { &[1, -1] };
        let products: Vec<BTreeMap<Component, Operand>> = sides
            .iter()
            .map(|&side| {
                let a_ring = Ring::at_side(&mut f, &a_parts, side);
                let b_ring = Ring::at_side(&mut f, &b_parts, side);
                ring.doubled_product(&mut f, &a_ring, &b_ring)
            })
            .collect();
        ring.project(&mut f, &products, &mut scatter);
    }
    f.finish(Ty::Array(n), scatter.finish())
}
