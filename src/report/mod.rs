//! Reports about the generated code.

pub mod ops;

use serde::Serialize;

use crate::bands::Bands;

/// RMSE of the outgoing radiance, one band count's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BandError {
    pub bands: Bands,
    pub rmse: f64,
}
