//! Reports about the generated code.

pub mod ops;
