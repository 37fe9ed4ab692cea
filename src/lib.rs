//! shgen: exact spherical-harmonics shading code generation.
//!
//! # The library
//!
//! A build script names what it wants with a [`Builder`] and writes its
//! [`Generated`] files, as `shgen emit` does (docs/library.md, "The
//! `Builder`"):
//!
//! ```
//! let generated = shgen::Builder::new(3)
//!     .languages(&[shgen::Lang::Wgsl])
//!     .generate()?;
//! assert!(generated.files[0].name.ends_with(".wgsl"));
//! # Ok::<(), shgen::Error>(())
//! ```
//!
//! [`environment`] projects HDR environment maps to RGB SH probes (its
//! file decoder needs the `maps` feature), and emits the GPU projection
//! kernel. [`Error`] is every failure, a one-line message whose
//! [`ErrorKind`] sets the command line's exit code.
//!
//! # The stages
//!
//! The pipeline: `exact` arithmetic → `brackets` → `ir` built by
//! `methods` → `passes` → `emit` (WGSL) → `backends` (naga) → `gpu`
//! validation → reports; `isa` reads what a driver's compiler makes of the
//! code, `generate` runs the code-generation stages in order, and `cli` is
//! the command line (ARCHITECTURE.md). Those modules are public for
//! shgen's binary and tests, and hidden from these docs: they are not a
//! stable API.
#![deny(missing_docs)]

#[doc(hidden)]
pub mod backends;
pub mod bands;
#[cfg(feature = "gpu")]
#[doc(hidden)]
pub mod bench;
#[doc(hidden)]
pub mod brackets;
#[doc(hidden)]
pub mod builder;
mod cache;
#[doc(hidden)]
pub mod checks;
#[cfg(feature = "cli")]
#[doc(hidden)]
pub mod cli;
#[doc(hidden)]
pub mod emit;
pub mod environment;
pub mod error;
#[doc(hidden)]
pub mod exact;
#[cfg(feature = "gpu")]
#[doc(hidden)]
pub mod forms;
#[doc(hidden)]
pub mod generate;
mod geometry;
#[cfg(feature = "gpu")]
#[doc(hidden)]
pub mod gpu;
mod input;
#[doc(hidden)]
pub mod ir;
#[cfg(feature = "gpu")]
#[doc(hidden)]
pub mod isa;
#[doc(hidden)]
pub mod methods;
#[doc(hidden)]
pub mod output;
#[doc(hidden)]
pub mod passes;
#[doc(hidden)]
pub mod report;
#[doc(hidden)]
pub mod scene;
#[doc(hidden)]
pub mod splats;
#[cfg(feature = "gpu")]
#[doc(hidden)]
pub mod validate;
mod vocabulary;

pub use backends::{Lang, Output};
pub use brackets::{Window, ZonalKernel};
pub use builder::{Builder, Generated, GeneratedFile};
pub use error::{Error, ErrorKind, Result};
pub use generate::Channels;
pub use methods::paths::{Path, Terms};
pub use methods::{Method, TripleProduct};
