//! Reach benchmarks: inverse kinematics of reachable targets by the
//! protocol of TRAC-IK (targets from uniformly random joint angles within
//! the limits, cold start) on the paper's 5 x 6 arm, for the three tasks
//! (position, pointing, pose); and the workspace map of a 3 x 4 arm.
//! The solve rates and the percentiles are in `hyperarm bench` and
//! docs/performance.md.
//!
//! `cargo bench -p hyperarm --bench reach`. Kept short (2 shared cores).

use criterion::{criterion_group, criterion_main, Criterion};
use hyperarm::reach::{IkOptions, IkSolver, IkTarget, Workspace, WorkspaceOptions};
use hyperarm::{Arm, JointLimits, Segment};
use std::hint::black_box;
use std::time::Duration;

/// SplitMix64 uniform in [0, 1).
fn uniform(s: &mut u64) -> f64 {
    *s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *s;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// `count` targets of `rows` rows from random angles within the limits.
fn targets(arm: &Arm, rows: usize, count: usize) -> Vec<IkTarget> {
    let mut s = 0x1c_0001u64;
    (0..count)
        .filter_map(|_| {
            let th: Vec<[f64; 2]> = arm
                .segments()
                .iter()
                .map(|seg| {
                    let l = seg.limits;
                    [0, 1].map(|k| l.lower[k] + (l.upper[k] - l.lower[k]) * uniform(&mut s))
                })
                .collect();
            let f = arm.fk_joints(&th).ok()?;
            match rows {
                3 => IkTarget::position_only(f.translation).ok(),
                5 => IkTarget::pointing(f.translation, f.z_axis()).ok(),
                _ => IkTarget::pose(&f).ok(),
            }
        })
        .collect()
}

fn ik(c: &mut Criterion) {
    let arm = Arm::paper();
    let mut g = c.benchmark_group("ik");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    let mut solver = IkSolver::new(&arm, IkOptions::default()).expect("valid options");
    for (name, rows) in [("position", 3), ("pointing", 5), ("pose", 6)] {
        let ts = targets(&arm, rows, 256);
        let mut i = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) % ts.len();
                black_box(solver.solve(black_box(&ts[i])))
            })
        });
    }
    g.bench_function("solver_new", |b| {
        b.iter(|| black_box(IkSolver::new(&arm, IkOptions::default())))
    });
    g.finish();
}

fn workspace(c: &mut Criterion) {
    let seg = Segment {
        subsegments: 4,
        link_length: 0.1,
        limits: JointLimits::symmetric(15f64.to_radians()),
    };
    let arm = Arm::uniform(3, seg).expect("valid arm");
    let options = WorkspaceOptions {
        samples: 1 << 22,
        ..WorkspaceOptions::default()
    };
    let mut g = c.benchmark_group("workspace");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    g.bench_function("short_arm_2cm_4M_samples", |b| {
        b.iter(|| black_box(Workspace::build(&arm, 0.02, &options)))
    });
    g.finish();
}

criterion_group!(benches, ik, workspace);
criterion_main!(benches);
