//! Reports about the generated code.

pub mod ops;

use serde::Serialize;

use crate::bands::Bands;
use crate::brackets::Window;

/// RMSE of the outgoing radiance at one band count under one window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BandError {
    pub bands: Bands,
    pub window: Window,
    pub rmse: f64,
}
