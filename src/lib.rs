//! shgen: exact spherical-harmonics shading code generation.
//!
//! The pipeline: [`exact`] arithmetic → [`brackets`] → IR → passes → WGSL →
//! naga backends → wgpu validation → reports. See ARCHITECTURE.md.

pub mod backends;
pub mod brackets;
pub mod cli;
pub mod emit;
pub mod generate;
pub mod exact;
pub mod ir;
pub mod methods;
pub mod passes;
