//! The bodies of the cargo-fuzz targets of hyperarm (`fuzz_targets/`), as
//! functions: each target calls its `run`, and the replay test
//! (`tests/replay.rs`, stable `cargo test`) calls the same `run` on every
//! stored input, so a crash found by a fuzzer is replayed by the tests.

pub mod arm_kinematics;
pub mod cables;
pub mod common;
pub mod tracking;
