//! The committed header is the one cbindgen generates from the sources:
//! `HYPERARM_BLESS=1 cargo test -p hyperarm-c --test header` rewrites it.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::Path;

fn generated() -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let mut out = Vec::new();
    cbindgen::generate_with_config(dir, config)
        .expect("cbindgen reads the crate")
        .write(&mut out);
    String::from_utf8(out).unwrap()
}

#[test]
fn the_committed_header_is_the_generated_one() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/hyperarm.h");
    let text = generated();
    if std::env::var_os("HYPERARM_BLESS").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "include/hyperarm.h is not the header cbindgen generates from the sources: \
         run HYPERARM_BLESS=1 cargo test -p hyperarm-c --test header and commit it"
    );
}

#[test]
fn the_header_states_its_thread_safety_and_declares_every_entry_point() {
    let text = generated();
    assert!(text.contains("Thread safety:"));
    for f in [
        "hyperarm_arm_new(",
        "hyperarm_arm_from_urdf_file(",
        "hyperarm_arm_fk(",
        "hyperarm_arm_fk_joints(",
        "hyperarm_arm_joint_angles(",
        "hyperarm_arm_equivalent(",
        "hyperarm_tracker_step(",
        "hyperarm_tracker_approach(",
        "hyperarm_last_error_message(",
        "hyperarm_paper_arc(",
    ] {
        assert!(text.contains(f), "{f} is not declared");
    }
}
