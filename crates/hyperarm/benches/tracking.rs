//! Tracking benchmarks on the paper's 5 x 6 arm: one resolved-rate step
//! (eqs. 13-19: equivalent FK, chain-rule Jacobian, damped least squares,
//! update, exact limits) and the whole paper scenario (approach from the
//! straight arm + 101 nodes of the arc of eq. 27, 100 steps each), with
//! `TrackOptions::default()`.
//!
//! `cargo bench -p hyperarm --bench tracking`. Kept short (2 shared cores).

use criterion::{criterion_group, criterion_main, Criterion};
use hyperarm::{paper_arc, track, Arm, SolverCoordinates, TrackOptions, Tracker};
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
    g.finish();
}

criterion_group!(benches, tracking);
criterion_main!(benches);
