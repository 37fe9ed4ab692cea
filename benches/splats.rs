//! The two splat kernels' time per million splats on the GPU adapter that
//! `shgen` picks (lavapipe where there is no GPU): the colour
//! (`sh_splat_colour`'s batch kernel, one record per splat: its SH, its
//! position and the camera) and the bulk rotation (`shgen rotate`'s kernel),
//! at SH degrees 1 to 3. `cargo bench --bench splats`; docs/cli.md quotes it.

use shgen::bands::Bands;
use shgen::emit::{DEFAULT_PREFIX, WORKGROUP_SIZE, batch_record_floats, kernel_name};
use shgen::environment::Rotation;
use shgen::generate::{ModuleOptions, Pipeline};
use shgen::gpu::{AdapterChoice, Buffer, Gpu, Job, Shader};
use shgen::ir::Name;
use shgen::methods::registry::module_of;
use shgen::methods::splat_floats;
use shgen::splats::{SplatFile, rotate};

const SPLATS: usize = 1_000_000;
/// Splats of one colour dispatch: a degree-3 record of 54 floats each stays
/// under wgpu's default 128 MiB storage binding.
const COLOUR_SPLATS: usize = 1 << 19;
const RUNS: usize = 9;

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Floats from a fixed LCG, in [−2, 2).
fn values(count: usize, seed: u64) -> Vec<f32> {
    let mut state = seed;
    (0..count)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) * 4.0 - 2.0
        })
        .collect()
}

/// Seconds per million splats of the colour batch kernel: the median of
/// [`RUNS`] timed dispatches of [`COLOUR_SPLATS`].
fn colour(gpu: &Gpu, bands: Bands) -> f64 {
    let options = ModuleOptions::new(bands);
    let module = module_of(&[Name::SplatColour], bands.get());
    let wgsl = Pipeline::of_module(module, &options)
        .kernels_wgsl()
        .expect("the colour kernel is emitted");
    // Each record (SH, position, camera) in whole vec4s, as the kernel reads it.
    let record = batch_record_floats(splat_floats(bands.get()) + 6);
    let input: Vec<u8> = values(COLOUR_SPLATS * record, 7)
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let mut count = (COLOUR_SPLATS as u32).to_le_bytes().to_vec();
    count.resize(16, 0);
    let entry = kernel_name(DEFAULT_PREFIX, Name::SplatColour.into());
    let output = gpu
        .run(&Job {
            shader: Shader::Wgsl(&wgsl),
            entry_point: &entry,
            buffers: vec![
                Buffer::Storage(&input),
                Buffer::ReadWrite {
                    size: (4 * batch_record_floats(3) * COLOUR_SPLATS) as u64,
                },
                Buffer::Uniform(&count),
            ],
            workgroups: [(COLOUR_SPLATS as u32).div_ceil(WORKGROUP_SIZE), 1, 1],
            repeats: RUNS as u32,
        })
        .expect("the colour kernel runs");
    median(output.times_ms) / 1e3 * 1e6 / COLOUR_SPLATS as f64
}

/// Seconds per million splats of the bulk rotation kernel's dispatches, as
/// `shgen rotate` runs them: the median of [`RUNS`] turns.
fn rotation(gpu: &Gpu, bands: Bands) -> f64 {
    let mut file = SplatFile::new(SPLATS, bands.get() as usize - 1, false);
    file.values = values(file.values.len(), 11);
    let turn = Rotation::axis_angle([1.0, -2.0, 0.5], 73.0).expect("a rotation");
    let times = (0..RUNS)
        .map(|_| {
            let timing = rotate(&mut file, &turn, Some(gpu)).expect("the splats turn");
            timing.kernel_seconds.expect("the SH turned on the GPU")
        })
        .collect();
    median(times) * 1e6 / SPLATS as f64
}

fn main() {
    let gpu = Gpu::new(&AdapterChoice::Auto).expect("a GPU adapter");
    println!(
        "Seconds per million splats on {}, median of {RUNS}:",
        gpu.adapter_name()
    );
    println!("degree | colour | rotation");
    for degree in 1..=3u32 {
        let bands = Bands::new(degree + 1).expect("2 to 4 bands");
        println!(
            "{degree} | {:.4} | {:.4}",
            colour(&gpu, bands),
            rotation(&gpu, bands)
        );
    }
}
