//! Kinematics benchmarks on the paper's 5 x 6 arm (60 axes): the equivalent
//! arm (2N = 10 products) against the full chain done the traditional way
//! (one 4x4 DH product per axis, 2*N*n = 60 of them) and done as well as it
//! can be done, both Jacobians, the mapping, and the batch FK in SIMD lanes.
//!
//! `cargo bench -p hyperarm --bench kinematics`. Kept short (2 shared cores):
//! small samples, 1 s of measurement per function.

use criterion::{criterion_group, criterion_main, Criterion};
use hyperarm::Arm;
use std::hint::black_box;
use std::time::Duration;

/// A configuration inside the eq. 29 cone of every segment.
const Q: [f64; 10] = [0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2];

fn kinematics(c: &mut Criterion) {
    let arm = Arm::paper();
    let theta = arm.joint_angles(&Q).expect("valid q");
    let angles = arm.expand(&theta).expect("valid theta");
    let mut cols = vec![[0.0; 6]; arm.dof()];
    let mut th = vec![[0.0; 2]; arm.segment_count()];
    let mut q = vec![0.0; arm.dof()];

    let mut g = c.benchmark_group("kinematics");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));

    // the transcendental floor: one sin/cos pair of an angle
    let x = 0.734_f64;
    g.bench_function("sin_cos_std", |b| b.iter(|| black_box(x).sin_cos()));
    g.bench_function("sin_cos_fused", |b| {
        b.iter(|| hyperarm::math::trig::sin_cos(black_box(x)))
    });
    g.bench_function("equivalent_fk", |b| {
        b.iter(|| arm.fk_unchecked(black_box(&Q)))
    });
    g.bench_function("equivalent_fk_checked", |b| {
        b.iter(|| arm.fk(black_box(&Q)).expect("valid"))
    });
    // a batch of 1024 configurations in SIMD lanes (throughput: per element)
    const BATCH: usize = 1024;
    let qs: Vec<f64> = (0..BATCH * Q.len())
        .map(|k| Q[k % Q.len()] + 1e-4 * (k / Q.len()) as f64)
        .collect();
    let mut frames = vec![hyperarm::Frame::identity(); BATCH];
    g.throughput(criterion::Throughput::Elements(BATCH as u64));
    g.bench_function("equivalent_fk_many_1024", |b| {
        b.iter(|| arm.fk_many_unchecked(black_box(&qs), black_box(&mut frames)))
    });
    let mut cols_many = vec![[0.0; 6]; qs.len()];
    g.bench_function("equivalent_jacobian_many_1024", |b| {
        b.iter(|| arm.jacobian_many_unchecked(black_box(&qs), black_box(&mut cols_many)))
    });
    let thetas: Vec<[f64; 2]> = qs
        .chunks_exact(Q.len())
        .flat_map(|q| arm.joint_angles(q).expect("valid"))
        .collect();
    g.bench_function("joint_jacobian_many_1024", |b| {
        b.iter(|| arm.joint_jacobian_many_unchecked(black_box(&thetas), black_box(&mut cols_many)))
    });
    g.throughput(criterion::Throughput::Elements(1));
    g.bench_function("chain_fk_dh_traditional", |b| {
        b.iter(|| arm.fk_chain_dh(black_box(&angles)).expect("valid"))
    });
    g.bench_function("chain_fk_all_angles", |b| {
        b.iter(|| arm.fk_chain(black_box(&angles)).expect("valid"))
    });
    g.bench_function("chain_fk_joints_shared_angles", |b| {
        b.iter(|| arm.fk_joints(black_box(&theta)).expect("valid"))
    });
    g.bench_function("equivalent_jacobian_into", |b| {
        b.iter(|| arm.jacobian_into(black_box(&Q), black_box(&mut cols)))
    });
    g.bench_function("joint_jacobian_into", |b| {
        b.iter(|| arm.joint_jacobian_into(black_box(&theta), black_box(&mut cols)))
    });
    g.bench_function("joint_angles_into", |b| {
        b.iter(|| arm.joint_angles_into(black_box(&Q), black_box(&mut th)))
    });
    g.bench_function("equivalent_into", |b| {
        b.iter(|| arm.equivalent_into(black_box(&theta), black_box(&mut q)))
    });
    g.finish();
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
