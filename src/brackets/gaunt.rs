use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use crate::cache::{PerKey, shared};
use crate::exact::{Domain, Harmonic, Integrator, Radical, basis};

use super::TripleEntry;

/// The non-zero Γ_ijk = ∫ Y_i Y_j Y_k dω for i, j, k below bands², sorted.
///
/// Each unordered triple is integrated once. Triples that break the parity
/// or triangle rule of l are skipped: those integrals are exactly zero.
pub fn gaunt(bands: u32) -> Arc<[TripleEntry]> {
    // Every method and test at a band count needs the same tensor: computed
    // once, under the lock, and shared rather than copied.
    static CACHE: PerKey<[TripleEntry]> = Mutex::new(BTreeMap::new());
    shared(&CACHE, bands, compute)
}

fn compute(bands: u32) -> Vec<TripleEntry> {
    let harmonics = basis(bands);
    let n = harmonics.len();
    // Rows a are dealt round-robin to the cores; each has its own moment cache.
    let workers = std::thread::available_parallelism()
        .map_or(1, |p| p.get())
        .min(n.max(1));
    let unordered: Vec<([usize; 3], Radical)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|worker| {
                let harmonics = &harmonics;
                scope.spawn(move || {
                    let mut integrator = Integrator::new(Domain::Sphere);
                    let mut found = Vec::new();
                    for a in (worker..n).step_by(workers) {
                        for b in a..n {
                            for c in b..n {
                                let (ha, hb, hc) = (&harmonics[a], &harmonics[b], &harmonics[c]);
                                if !selection_rules_allow(ha, hb, hc) {
                                    continue;
                                }
                                let value = integrator.product(&[ha, hb, hc], 0);
                                if !value.is_zero() {
                                    found.push(([a, b, c], value));
                                }
                            }
                        }
                    }
                    found
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("Gaunt worker"))
            .collect()
    });
    let mut entries = Vec::new();
    for ([a, b, c], value) in unordered {
        let mut permutations = vec![
            [a, b, c],
            [a, c, b],
            [b, a, c],
            [b, c, a],
            [c, a, b],
            [c, b, a],
        ];
        permutations.sort();
        permutations.dedup();
        entries.extend(permutations.into_iter().map(|[i, j, k]| TripleEntry {
            i,
            j,
            k,
            value: value.clone(),
        }));
    }
    entries.sort_by_key(|e| (e.i, e.j, e.k));
    entries
}

/// Parity (Y_lm(−ω) = (−1)^l Y_lm(ω)), the triangle rule of l, and the
/// azimuthal rule |m_c| = |m_a| ± |m_b|.
pub(super) fn selection_rules_allow(a: &Harmonic, b: &Harmonic, c: &Harmonic) -> bool {
    let (la, lb, lc) = (a.l, b.l, c.l);
    let (ma, mb, mc) = (a.m.unsigned_abs(), b.m.unsigned_abs(), c.m.unsigned_abs());
    (la + lb + lc) % 2 == 0
        && lc <= la + lb
        && lc >= la.abs_diff(lb)
        && (mc == ma + mb || mc == ma.abs_diff(mb))
}
