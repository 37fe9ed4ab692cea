//! Reports about the generated code.

pub mod ops;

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
