//! The exact quadrature in z of the ring-wise triple product
//! (docs/math.md, "Computing the triple product").
//!
//! On a ring of constant z the product of two band-limited functions is an
//! exact convolution in the azimuthal order m. Projecting the product back
//! on the harmonics of order m integrates (1−z²)^m times a polynomial of
//! degree 3(N−1) − 2m in z, so each order m has its own interpolatory rule
//! R_m, exact for that weight and degree: 3(N−1) − 2m + 1 rational nodes,
//! or one more where that count is even, so that z = 0 is always a node
//! (without it, even band counts lose up to 3× more in f32:
//! docs/runs/validate.md). The nodes of every R_m are drawn from one symmetric
//! set, so that the inputs are synthesised once per ring.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::cache::{PerKey, shared};
use crate::exact::{Domain, z_moment};

/// The nodes z ≥ 0 of the rings (each z > 0 stands for the pair ±z) and,
/// per order m, the weight V of each node in R_m.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RingRule {
    /// Ascending, z ≥ 0.
    pub nodes: Vec<BigRational>,
    /// `weights[m][r]`: V of node r in R_m (the same at −z), or `None` when
    /// R_m does not use it. Σ_r V_r g(z_r) = ∫ g dz over [−1, 1] for every
    /// g = (1−z²)^m·p with deg p ≤ 3(N−1) − 2m.
    pub weights: Vec<Vec<Option<BigRational>>>,
}

impl RingRule {
    /// V of node `r` in R_m, when R_m uses it.
    pub fn weight(&self, m: u32, r: usize) -> Option<&BigRational> {
        self.weights[m as usize][r].as_ref()
    }
}

/// The rule at `bands` bands, computed once per band count.
pub fn ring_rule(bands: u32) -> Arc<RingRule> {
    static CACHE: PerKey<RingRule> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bands, compute_ring_rule)
}

fn compute_ring_rule(bands: u32) -> RingRule {
    assert!(bands >= 1, "a triple product has at least one band");
    let degree = 3 * (bands - 1);
    // The least odd count: z = 0 is a node.
    let odd = |n: u32| n | 1;
    let nodes = half_targets(odd(degree + 1));
    let weights = (0..bands)
        .map(|m| {
            let count = odd(degree + 1 - 2 * m);
            let chosen = nearest_nodes(&nodes, &half_targets(count));
            let symmetric: Vec<BigRational> = chosen
                .iter()
                .flat_map(|&r| {
                    let z = nodes[r].clone();
                    if z.is_zero() {
                        vec![z]
                    } else {
                        vec![-z.clone(), z]
                    }
                })
                .collect();
            let mut row = vec![None; nodes.len()];
            let rule = InterpolatoryRule::new(&symmetric, m);
            for &r in &chosen {
                let z = &nodes[r];
                let damping = num_traits::pow(BigRational::one() - z * z, m as usize);
                row[r] = Some(rule.weight(z) / damping);
            }
            row
        })
        .collect();
    RingRule { nodes, weights }
}

/// The targets z ≥ 0 among n points u(3−u²)/2 at u = (2i+1−n)/n: Chebyshev's
/// clustering at ±1 (1 − z ∝ (1 − u)²) with rational values, ascending.
fn half_targets(count: u32) -> Vec<BigRational> {
    let n = i64::from(count);
    (0..n)
        .map(|i| BigRational::new(BigInt::from(2 * i + 1 - n), BigInt::from(n)))
        .filter(|u| !u.is_negative())
        .map(|u| &u * (BigRational::from_integer(3.into()) - &u * &u) / BigInt::from(2))
        .collect()
}

/// For each target, in order, the index of the nearest node not yet taken
/// (the lower one on a tie).
fn nearest_nodes(nodes: &[BigRational], targets: &[BigRational]) -> Vec<usize> {
    let mut taken = vec![false; nodes.len()];
    let mut chosen: Vec<usize> = targets
        .iter()
        .map(|t| {
            let r = (0..nodes.len())
                .filter(|&r| !taken[r])
                .min_by(|&p, &q| (&nodes[p] - t).abs().cmp(&(&nodes[q] - t).abs()))
                .expect("fewer targets than nodes");
            taken[r] = true;
            r
        })
        .collect();
    chosen.sort_unstable();
    chosen
}

/// The interpolatory rule for the weight (1−z²)^m on a set of nodes.
struct InterpolatoryRule {
    /// P(z) = Π_s (z − z_s), by ascending coefficients.
    node_polynomial: Vec<BigRational>,
    /// ∫ z^k (1−z²)^m dz for k below the node count.
    moments: Vec<BigRational>,
}

impl InterpolatoryRule {
    fn new(nodes: &[BigRational], m: u32) -> Self {
        let mut node_polynomial = vec![BigRational::one()];
        for s in nodes {
            let mut next = vec![BigRational::zero(); node_polynomial.len() + 1];
            for (k, c) in node_polynomial.iter().enumerate() {
                next[k + 1] += c;
                next[k] -= c * s;
            }
            node_polynomial = next;
        }
        let moments = (0..nodes.len() as u32)
            .map(|k| z_moment(k, m, Domain::Sphere))
            .collect();
        InterpolatoryRule {
            node_polynomial,
            moments,
        }
    }

    /// ∫ (1−z²)^m ℓ(z) dz for the Lagrange polynomial ℓ of `node`:
    /// ℓ = Q/Q(node) with Q = P/(z − node), and Q(node) = P'(node).
    fn weight(&self, node: &BigRational) -> BigRational {
        // Synthetic division, from the leading coefficient down.
        let degree = self.node_polynomial.len() - 1;
        let mut quotient = vec![BigRational::zero(); degree];
        let mut carry = BigRational::zero();
        for k in (1..=degree).rev() {
            carry = &self.node_polynomial[k] + &carry * node;
            quotient[k - 1] = carry.clone();
        }
        let at_node = quotient
            .iter()
            .rev()
            .fold(BigRational::zero(), |acc, c| acc * node + c);
        let integral: BigRational = quotient
            .iter()
            .zip(&self.moments)
            .filter(|(c, _)| !c.is_zero())
            .map(|(c, moment)| c * moment)
            .sum();
        integral / at_node
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn integral(rule: &RingRule, m: u32, g: impl Fn(&BigRational) -> BigRational) -> BigRational {
        rule.nodes
            .iter()
            .enumerate()
            .filter_map(|(r, z)| {
                let v = rule.weight(m, r)?;
                Some(if z.is_zero() {
                    v * g(z)
                } else {
                    v * (g(z) + g(&-z.clone()))
                })
            })
            .sum()
    }

    #[test]
    fn each_order_integrates_its_weight_times_polynomials_of_its_degree_exactly() {
        for bands in 1..=9 {
            let rule = ring_rule(bands);
            for m in 0..bands {
                let degree = 3 * (bands - 1) - 2 * m;
                for k in 0..=degree + 1 {
                    let exact = z_moment(k, m, Domain::Sphere);
                    let damping =
                        |z: &BigRational| num_traits::pow(BigRational::one() - z * z, m as usize);
                    let quadrature = integral(&rule, m, |z| {
                        damping(z) * num_traits::pow(z.clone(), k as usize)
                    });
                    // Exact up to the degree; a symmetric rule of an odd number of nodes also integrates the next odd power.
                    if k <= degree || k % 2 == 1 {
                        assert_eq!(quadrature, exact, "{bands} bands, m = {m}, z^{k}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_weights_are_nearly_all_positive() {
        // Σ|W| / ∫(1−z²)^m: 1 when every weight is positive. Large alternating weights would lose f32 accuracy.
        for bands in 1..=9 {
            let rule = ring_rule(bands);
            for m in 0..bands {
                let absolute = integral(&rule, m, |z| {
                    num_traits::pow(BigRational::one() - z * z, m as usize)
                });
                let mut sum_abs = BigRational::zero();
                for (r, z) in rule.nodes.iter().enumerate() {
                    if let Some(v) = rule.weight(m, r) {
                        let w = (v * num_traits::pow(BigRational::one() - z * z, m as usize)).abs();
                        sum_abs += if z.is_zero() { w } else { w * BigInt::from(2) };
                    }
                }
                let ratio = sum_abs / absolute;
                assert!(
                    ratio <= BigRational::new(3.into(), 2.into()),
                    "{bands} bands, m = {m}: Σ|W|/∫w = {ratio}"
                );
            }
        }
    }
}
