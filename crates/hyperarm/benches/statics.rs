//! Statics benchmarks on the paper's 5 x 6 arm (60 axes) at one
//! configuration, no payload, with their workspaces: the holding torques on
//! the active angles and on every axis, the inverse dynamics, the cable
//! Jacobian, and the cable tensions of one pose (gravity torques, cable
//! Jacobian and the five segment problems; pretension
//! `DEFAULT_MIN_TENSION`, no maximum), the numbers of `docs/statics.md`.
//!
//! `cargo bench -p hyperarm --bench statics`. Kept short (2 shared cores).

use criterion::{criterion_group, criterion_main, Criterion};
use hyperarm::{
    Arm, CableModel, Payload, StaticsWorkspace, TensionLimits, TensionWorkspace,
    DEFAULT_MIN_TENSION,
};
use std::hint::black_box;
use std::time::Duration;

/// The configuration of `hyperarm bench` (equivalent coordinates, rad).
const Q: [f64; 10] = [0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2];

fn statics(c: &mut Criterion) {
    let arm = Arm::paper();
    let theta = arm.joint_angles(&Q).expect("valid q");
    let rates = vec![[0.3, -0.2]; arm.segment_count()];
    let payload = Payload::none();
    let model = CableModel::default_for(&arm).expect("default routing");
    let limits = TensionLimits::new(DEFAULT_MIN_TENSION, f64::INFINITY).expect("valid");
    let mut ws = StaticsWorkspace::new(&arm);
    let mut tws = TensionWorkspace::new(&model);
    let mut active = vec![[0.0; 2]; arm.segment_count()];
    let mut axes = vec![0.0; arm.axis_count()];
    let mut lengths = vec![0.0; model.cable_count()];
    let mut jac = vec![0.0; model.cable_count() * arm.dof()];
    let mut tensions = vec![0.0; model.cable_count()];

    let mut g = c.benchmark_group("statics");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    g.bench_function("gravity_torques", |b| {
        b.iter(|| arm.gravity_torques_unchecked(black_box(&theta), &payload, &mut ws, &mut active))
    });
    g.bench_function("axis_gravity_torques", |b| {
        b.iter(|| {
            arm.axis_gravity_torques_into(black_box(&theta), &payload, &mut ws, &mut axes)
                .expect("valid")
        })
    });
    g.bench_function("inverse_dynamics", |b| {
        b.iter(|| {
            arm.inverse_dynamics_unchecked(
                black_box(&theta),
                &rates,
                &rates,
                &payload,
                &mut ws,
                &mut active,
            )
        })
    });
    g.bench_function("cable_jacobian", |b| {
        b.iter(|| model.cable_lengths_and_jacobian_into(black_box(&theta), &mut lengths, &mut jac))
    });
    g.bench_function("cable_tensions", |b| {
        b.iter(|| {
            model
                .cable_tensions_into(
                    black_box(&theta),
                    &payload,
                    &limits,
                    &mut tws,
                    &mut tensions,
                )
                .expect("valid")
        })
    });
    g.finish();
}

criterion_group!(benches, statics);
criterion_main!(benches);
