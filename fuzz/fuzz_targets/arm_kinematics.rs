//! The `arm_kinematics` fuzz target: the body is `hyperarm_fuzz::arm_kinematics::run`, which the
//! stable replay test (`tests/replay.rs`) runs on the corpus too.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hyperarm_fuzz::arm_kinematics::run(data));
