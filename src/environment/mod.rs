//! Environments in: equirectangular and cube-strip radiance maps projected
//! to RGB SH, each texel weighted by its exact solid angle (docs/environment.md).
//!
//! [`EnvironmentMap`] holds the texels and knows their geometry;
//! [`project`] sums L·Y·Ω over them in f64 with [`Basis`], the f64 twin of
//! the IR's `sh_eval`. Decoding files (`load`) needs the `maps` feature.

mod basis;
#[cfg(feature = "maps")]
mod decode;
mod deringing;
mod encoding;
mod engine;
mod file;
mod form;
#[cfg(feature = "gpu")]
mod gpu;
mod grid;
mod kernel;
mod map;
mod project;
mod rotate;
mod sampler;
mod synthetic;

pub use basis::{Basis, fibonacci_sphere};
#[cfg(feature = "maps")]
pub use decode::load;
// For `project --preview`.
#[cfg(feature = "cli")]
pub(crate) use deringing::target_values;
pub use deringing::{Deringing, Minimum, Target, WindowChoice, certified_minimum, find_window};
pub use encoding::{Encoding, EncodingError};
pub use engine::EngineLayout;
pub use file::{EncodedValues, LayoutValues, Source, probe_json, read_coefficients};
pub use form::{FormValues, ProbeForm};
#[cfg(feature = "gpu")]
pub use gpu::{GpuProjection, project_on_gpu};
pub use grid::{Bounds, GRID_HEADER_WORDS, ProbeGrid, parse_dimensions};
pub use kernel::{KernelInputs, coefficients_from_sums, entry_point, kernel_wgsl};
pub use map::{EnvironmentMap, Layout};
pub use project::{
    Probe, Projection, Rotation, check_within_f32, project, project_without_rmse, rmse_against,
};
pub use rotate::rotate_probe;
#[cfg(feature = "gpu")]
pub use sampler::sample_on_gpu;
pub use sampler::{GridBinding, sampler_entry_point, sampler_wgsl};
pub use synthetic::Synthetic;
