//! shgen: exact spherical-harmonics shading code generation.
//!
//! The pipeline: [`exact`] arithmetic → [`brackets`] → IR → passes → WGSL →
//! naga backends → wgpu validation → reports. See ARCHITECTURE.md.

pub mod brackets;
pub mod cli;
pub mod exact;
pub mod gpu;
