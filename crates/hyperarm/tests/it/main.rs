//! The integration tests of the core, one binary with a module per topic
//! (the allocation tests are a binary of their own, `alloc.rs`: they install
//! a counting global allocator).
#![allow(clippy::unwrap_used, missing_docs)]

#[path = "../common/mod.rs"]
mod common;

mod cables;
mod golden;
mod kinematics;
mod obstacles;
mod properties;
mod reach;
mod redundancy;
mod regressions;
mod tracking;
