//! The integration tests, one binary: its harness runs every test on every
//! core (the GPU tests' shader compiles beside the CPU tests), and the
//! crate with its GPU stack is linked once. Each module is one file of
//! `tests/`, and a filter picks them: `cargo test --release --test
//! integration generated::`.

mod common;
mod reference;

mod architecture;
mod backends;
mod bench;
mod brackets_exact;
mod brackets_reference;
mod builder;
mod cli;
mod composers;
mod deringing;
mod docs;
mod emit_targets;
mod emit_wgsl;
mod environment;
mod environment_gpu;
mod forms;
mod fuzz_cli;
mod generated;
mod gpu;
mod hostile;
mod ir_methods;
mod isa;
mod layouts;
mod light_loop;
mod lights;
mod low_order;
mod markdown_snippets;
mod methods_reference;
mod ops;
mod packaging;
mod paths;
mod prescale;
mod probe_grid;
mod project;
mod reassociate;
mod rotation;
mod scene;
mod schedule;
mod splats;
mod triple;
mod validate;
mod window;
mod zonal;
mod zonal_products;
