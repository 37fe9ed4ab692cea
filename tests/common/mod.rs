//! Helpers shared by the integration tests; each test binary uses a subset.
#![allow(dead_code)]

pub mod binary;
pub mod maps;
pub mod naga_count;
pub mod pipeline;
pub mod random;
pub mod references;
pub mod side;
pub mod tools;

/// The band counts the GPU and validator sweeps run: by default the smallest
/// two, the engines' 3, an odd one between, and 9, where functions are split
/// and the triple product is largest; all of 1..9 with `SHGEN_FULL_SWEEP=1`,
/// as `shgen validate --method all --path all` does. The golden files pin
/// every band count's output byte for byte.
pub fn swept_bands() -> Vec<u32> {
    if full_sweep() {
        (1..=9).collect()
    } else {
        vec![1, 2, 3, 5, 9]
    }
}

/// Whether the sweeps run in full (`SHGEN_FULL_SWEEP=1`): every band count,
/// and every RGB form at 9 bands.
pub fn full_sweep() -> bool {
    std::env::var_os("SHGEN_FULL_SWEEP").is_some()
}
