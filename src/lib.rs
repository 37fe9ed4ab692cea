//! shgen: exact spherical-harmonics shading code generation.
//!
//! The pipeline: [`exact`] arithmetic → [`brackets`] → [`ir`] built by
//! [`methods`] → [`passes`] → [`emit`] (WGSL) → [`backends`] (naga) →
//! [`gpu`] validation → reports; [`isa`] reads what a driver's compiler
//! makes of the code. [`generate`] runs the code-generation
//! stages in order; [`cli`] is the command line. See ARCHITECTURE.md.

pub mod backends;
pub mod bands;
#[cfg(feature = "gpu")]
pub mod bench;
pub mod brackets;
pub mod builder;
mod cache;
pub mod checks;
#[cfg(feature = "cli")]
pub mod cli;
pub mod emit;
pub mod environment;
pub mod error;
pub mod exact;
pub mod generate;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod ir;
#[cfg(feature = "gpu")]
pub mod isa;
pub mod methods;
pub mod output;
pub mod passes;
pub mod report;
pub mod scene;
#[cfg(feature = "gpu")]
pub mod validate;
mod vocabulary;

pub use backends::{Lang, Output};
pub use brackets::Window;
pub use builder::{Builder, Generated, GeneratedFile};
pub use error::{Error, ErrorKind, Result};
pub use generate::Channels;
pub use methods::paths::{Path, Terms};
pub use methods::{Method, TripleProduct};
