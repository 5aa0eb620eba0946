//! Tracking benchmarks on the paper's 5 x 6 arm: one resolved-rate step
//! (eqs. 13-19: equivalent FK, chain-rule Jacobian, damped least squares,
//! update, exact limits) and the whole paper scenario (approach from the
//! straight arm + 101 nodes of the arc of eq. 27, 100 steps each), with
//! `TrackOptions::default()`; and the same scenario beyond the paper, with a
//! secondary objective or an obstacle (`track_with`, docs/redundancy.md).
//!
//! `cargo bench -p hyperarm --bench tracking`. Kept short (2 shared cores).

use criterion::{criterion_group, criterion_main, Criterion};
use hyperarm::nalgebra::Vector3;
use hyperarm::redundancy::objectives::Objectives;
use hyperarm::{
    paper_arc, track, track_with, Arm, Obstacle, Redundancy, SolverCoordinates, TrackOptions,
    Tracker,
};
use std::hint::black_box;
use std::time::Duration;

fn tracking(c: &mut Criterion) {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let mut g = c.benchmark_group("tracking");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));

    for (name, coordinates) in [
        ("step_joint_coordinates", SolverCoordinates::Joint),
        ("step_equivalent_coordinates", SolverCoordinates::Equivalent),
    ] {
        let options = TrackOptions {
            coordinates,
            ..TrackOptions::default()
        };
        let mut tracker = Tracker::new(&arm, options).expect("valid options");
        let mut x = tracker.initial_state();
        tracker.approach(&mut x, &nodes[0]).expect("valid state");
        // along the arc, 100 steps per node as in the paper's loop
        let mut i = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                let node = &nodes[(i / 100) % nodes.len()];
                tracker.step(black_box(&mut x), node).expect("valid state")
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("tracking_scenario");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    let options = TrackOptions::default();
    g.bench_function("paper_scenario", |b| {
        b.iter(|| track(&arm, black_box(&nodes), &options).expect("valid nodes"))
    });
    let objective = |o: Objectives| Redundancy {
        objectives: o,
        ..Default::default()
    };
    for (name, redundancy) in [
        (
            "manipulability_objective",
            objective(Objectives {
                manipulability: 0.5,
                ..Default::default()
            }),
        ),
        (
            "joint_limit_objective",
            objective(Objectives {
                joint_limits: 0.5,
                ..Default::default()
            }),
        ),
        (
            "sphere_obstacle",
            Redundancy {
                obstacles: vec![Obstacle::Sphere {
                    center: Vector3::new(0.25, 0.05, 0.25),
                    radius: 0.05,
                }],
                ..Default::default()
            },
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| track_with(&arm, black_box(&nodes), &options, &redundancy).expect("valid"))
        });
    }
    g.finish();
}

criterion_group!(benches, tracking);
criterion_main!(benches);
