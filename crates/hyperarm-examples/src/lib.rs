//! The runnable examples of the `hyperarm` crate, in `examples/`:
//! `cargo run --release -p hyperarm-examples --example 02_paper_simulation`.
//!
//! They live in their own package so that building them compiles only
//! `hyperarm` and its two dependencies, not the crate's test and benchmark
//! dependencies (criterion, proptest), which Cargo builds for every example
//! of a package.
