//! The `cables` fuzz target: the body is `hyperarm_fuzz::cables::run`, which the
//! stable replay test (`tests/replay.rs`) runs on the corpus too.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hyperarm_fuzz::cables::run(data));
