//! A probe grid's projection, time per probe, at 64×64, 128×128 and
//! 256×256 per cube face: the CPU's f64 projection (every core, without
//! the reconstruction's RMSE, as a grid's probes are made) and the
//! emitted kernel on the GPU adapter that `shgen` picks (lavapipe where
//! there is no GPU), a batch of maps per dispatch, as `shgen project
//! --grid --gpu` runs them. `cargo bench --bench probe_grid`; the README
//! quotes it.

use std::time::Instant;

use shgen::Window;
use shgen::bands::Bands;
use shgen::environment::{
    EnvironmentMap, Layout, Projection, Rotation, project_on_gpu, project_without_rmse,
};
use shgen::gpu::{AdapterChoice, Gpu};

/// Maps per grid, and the timed repeats whose median is reported.
const MAPS: usize = 16;
const RUNS: u32 = 5;

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// A sky with a sun, its sun turned with `k`: positive, with a sharp feature.
fn sky(k: usize) -> impl Fn([f64; 3]) -> [f64; 3] {
    let angle = k as f64 * 0.4;
    let sun = [angle.cos() * 0.6, 0.8, angle.sin() * 0.6];
    move |d| {
        let toward = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
        let glow = if toward > 0.98 { 40.0 } else { 0.0 };
        [0.6 + 0.4 * d[1] + glow, 0.7 + 0.3 * d[1] + glow, 1.0 + glow]
    }
}

fn main() {
    let gpu = Gpu::new(&AdapterChoice::Auto).expect("a GPU adapter");
    println!(
        "{}, {MAPS} maps a grid, median of {RUNS}",
        gpu.adapter_name()
    );
    println!("| per face | bands | CPU ms per probe | GPU ms per probe | dispatches |");
    println!("|---|---|---|---|---|");
    for face in [64, 128, 256] {
        let maps: Vec<EnvironmentMap> = (0..MAPS)
            .map(|k| EnvironmentMap::render(Layout::HorizontalStrip, face, sky(k)))
            .collect();
        let refs: Vec<&EnvironmentMap> = maps.iter().collect();
        for bands in [3, 9] {
            let bands = Bands::of(bands);
            let projection = Projection {
                bands,
                window: Window::NONE,
                rotation: Rotation::IDENTITY,
            };
            let cpu = median(
                (0..RUNS)
                    .map(|_| {
                        let started = Instant::now();
                        for map in &maps {
                            std::hint::black_box(project_without_rmse(map, &projection));
                        }
                        1e3 * started.elapsed().as_secs_f64() / MAPS as f64
                    })
                    .collect(),
            );
            let on_gpu = project_on_gpu(&gpu, &refs, bands, RUNS).expect("the kernel runs");
            println!(
                "| {face}×{face} | {} | {cpu:.3} | {:.3} | {} |",
                bands.get(),
                median(on_gpu.times_ms.clone()) / MAPS as f64,
                on_gpu.dispatches
            );
        }
    }
}
