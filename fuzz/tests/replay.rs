//! Replays every stored input of the fuzz targets through the code the
//! targets run (`hyperarm_fuzz::<target>::run`), on the stable toolchain:
//! the committed seeds (`seeds/<target>/`), the inputs of past findings
//! (`regressions/<target>/`) and, where a fuzzer ran, its local corpus
//! (`corpus/<target>/`, not committed). An input that panics fails the test,
//! which names its file.

use std::fs;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// Where the inputs of a target are stored, below `fuzz/`.
const DIRS: [&str; 3] = ["seeds", "regressions", "corpus"];

/// The input files of `target`, sorted.
fn inputs(target: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in DIRS {
        let Ok(entries) = fs::read_dir(root.join(dir).join(target)) else {
            continue;
        };
        let mut these: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file())
            .collect();
        these.sort();
        files.extend(these);
    }
    files
}

/// Runs `run` on every stored input of `target`; fails naming the inputs
/// that panicked, or when there is no committed input at all.
fn replay(target: &str, run: fn(&[u8])) {
    let files = inputs(target);
    assert!(
        !files.is_empty(),
        "no stored input of {target} under fuzz/{{seeds,regressions,corpus}}/{target}"
    );
    let mut failed = Vec::new();
    for f in &files {
        let data = fs::read(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        if catch_unwind(AssertUnwindSafe(|| run(&data))).is_err() {
            failed.push(f.display().to_string());
        }
    }
    assert!(
        failed.is_empty(),
        "{target}: {} of {} stored inputs panicked: {failed:?}",
        failed.len(),
        files.len()
    );
    eprintln!("{target}: {} stored inputs replayed", files.len());
}

#[test]
fn arm_kinematics_inputs() {
    replay("arm_kinematics", hyperarm_fuzz::arm_kinematics::run);
}

#[test]
fn cables_inputs() {
    replay("cables", hyperarm_fuzz::cables::run);
}

#[test]
fn tracking_inputs() {
    replay("tracking", hyperarm_fuzz::tracking::run);
}
