//! Reports about the generated code.

pub mod ops;
mod per_pixel;

pub use per_pixel::{PerPixel, per_pixel};

use serde::Serialize;

use crate::bands::Bands;
use crate::brackets::Window;

/// The error of the outgoing radiance at one band count under one window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BandError {
    pub bands: Bands,
    pub window: Window,
    pub rmse: f64,
    /// Ringing: the share of the shading points (or covered pixels) with a
    /// negative channel.
    pub negative_share: f64,
    /// The most negative radiance of any channel (0 when none is).
    pub most_negative: f64,
}

/// What a driver's compiler made of one shader, in brief (`shgen isa` has
/// every statistic): the subset that sets its cost on the GPU.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShaderStatistics {
    /// The driver: an AMD family on RADV's null device, or `adapter`.
    pub target: String,
    /// The compiler front end: naga or glslang.
    pub front: String,
    pub vgprs: u64,
    pub sgprs: u64,
    pub spilled_vgprs: u64,
    pub spilled_sgprs: u64,
    /// Waves (subgroups) a SIMD keeps in flight.
    pub waves: u64,
    pub instructions: u64,
    /// The compiler's estimate of busy cycles for one wave.
    pub inverse_throughput: u64,
}

impl ShaderStatistics {
    /// The Markdown table of `rows`, headed.
    pub fn markdown(rows: &[ShaderStatistics]) -> String {
        let mut text = "| driver | front end | VGPRs | SGPRs | spilled VGPRs | spilled SGPRs | waves | instructions | inverse throughput |\n|---|---|---|---|---|---|---|---|---|\n".to_string();
        for r in rows {
            text += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                r.target,
                r.front,
                r.vgprs,
                r.sgprs,
                r.spilled_vgprs,
                r.spilled_sgprs,
                r.waves,
                r.instructions,
                r.inverse_throughput
            );
        }
        text
    }
}
