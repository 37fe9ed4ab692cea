//! Helpers shared by the integration tests; each test binary uses a subset.
#![allow(dead_code)]

pub mod binary;
pub mod naga_count;
pub mod random;
pub mod tools;
