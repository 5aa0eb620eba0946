//! No heap allocation on the hot paths: forward kinematics (equivalent and
//! full chain), both Jacobians, the mapping, one tracking step, and the step
//! loops of the approach and of the tracking of a node.
//!
//! With the counting global allocator of `common/counting.rs`, in its own
//! test binary so that it affects no other test.
#![allow(clippy::unwrap_used, clippy::type_complexity, missing_docs)]

use hyperarm::{paper_arc, Arm, TrackOptions, Tracker};
use std::hint::black_box;

#[path = "common/counting.rs"]
mod counting;
use counting::allocations;

/// Keeps `t` alive as far as the optimiser can tell, then drops it.
fn sink<T>(t: T) {
    black_box(t);
}

const Q: [f64; 10] = [0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2];

#[test]
fn the_counter_counts() {
    assert_eq!(allocations(|| sink(vec![1u8; 10])), 1);
    assert_eq!(allocations(|| ()), 0);
}

#[test]
fn kinematics_do_not_allocate() {
    let arm = Arm::paper();
    let theta = arm.joint_angles(&Q).unwrap();
    let angles = arm.expand(&theta).unwrap();
    let mut cols = vec![[0.0; 6]; arm.dof()];
    let mut th = vec![[0.0; 2]; arm.segment_count()];
    let mut q = vec![0.0; arm.dof()];
    // nine configurations: a block of eight lanes and one by the single call
    let theta_batch: Vec<[f64; 2]> = (0..9).flat_map(|_| theta.iter().copied()).collect();
    let cases: Vec<(
        &str,
        Box<dyn Fn(&mut [[f64; 6]], &mut [[f64; 2]], &mut [f64])>,
    )> = vec![
        (
            "fk_unchecked",
            Box::new(|_, _, _| sink(arm.fk_unchecked(&Q))),
        ),
        ("fk", Box::new(|_, _, _| sink(arm.fk(&Q).unwrap()))),
        (
            "fk_many",
            Box::new(|_, _, _| {
                let mut out = [hyperarm::Frame::identity(); 5];
                arm.fk_many([Q; 5].as_flattened(), &mut out).unwrap();
                sink(out)
            }),
        ),
        (
            "joint_jacobian_many",
            Box::new(|_, _, _| {
                let mut cols = [[0.0; 6]; 90];
                arm.joint_jacobian_many(&theta_batch, &mut cols).unwrap();
                sink(cols)
            }),
        ),
        (
            "jacobian_many",
            Box::new(|_, _, _| {
                let mut cols = [[0.0; 6]; 90];
                arm.jacobian_many([Q; 9].as_flattened(), &mut cols).unwrap();
                sink(cols)
            }),
        ),
        (
            "segment_transform",
            Box::new(|_, _, _| sink(hyperarm::segment_transform(6, 0.1, 0.3, 0.2))),
        ),
        (
            "bend_sums",
            Box::new(|_, _, _| sink(hyperarm::bend_sums(6, 0.2))),
        ),
        (
            "jacobian_into",
            Box::new(|c, _, _| arm.jacobian_into(&Q, c)),
        ),
        (
            "joint_jacobian_into",
            Box::new(|c, _, _| arm.joint_jacobian_into(&theta, c)),
        ),
        (
            "joint_angles_into",
            Box::new(|_, t, _| arm.joint_angles_into(&Q, t)),
        ),
        (
            "equivalent_into",
            Box::new(|_, _, q| arm.equivalent_into(&theta, q)),
        ),
        (
            "fk_joints",
            Box::new(|_, _, _| sink(arm.fk_joints(&theta).unwrap())),
        ),
        (
            "fk_joints_unchecked",
            Box::new(|_, _, _| sink(arm.fk_joints_unchecked(&theta))),
        ),
        (
            "fk_chain",
            Box::new(|_, _, _| sink(arm.fk_chain(&angles).unwrap())),
        ),
    ];
    for (name, f) in &cases {
        let n = allocations(|| {
            for _ in 0..100 {
                f(&mut cols, &mut th, &mut q);
            }
        });
        assert_eq!(n, 0, "{name} allocated {n} times in 100 calls");
    }
}

#[test]
fn one_tracking_step_does_not_allocate() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let mut tracker = Tracker::new(&arm, TrackOptions::default()).unwrap();
    let mut x = tracker.initial_state();
    // from the straight arm towards the first node, then along the arc
    tracker.step(&mut x, &nodes[0]).unwrap();
    let n = allocations(|| {
        for node in nodes.iter().cycle().take(2000) {
            black_box(tracker.step(&mut x, node).unwrap());
        }
    });
    assert_eq!(n, 0, "2000 tracking steps allocated {n} times");
    let n = allocations(|| {
        let (steps, _) = tracker.approach(&mut x, &nodes[50]).unwrap();
        black_box(steps);
    });
    assert_eq!(n, 0, "the approach allocated {n} times");
}

/// `Tracker::track` allocates for its results (per call and per node), not
/// per step: doubling the steps per node leaves the count unchanged, and so
/// does a wall-clock budget (its clock is read without allocating).
#[test]
fn the_tracking_loop_allocates_per_node_not_per_step() {
    let arm = Arm::paper();
    let nodes = &paper_arc()[..20];
    let count = |node_time: f64, time_limit: Option<f64>| {
        let options = TrackOptions {
            node_time,
            stop_at_tolerance: false,
            time_limit,
            ..TrackOptions::default()
        };
        let mut tracker = Tracker::new(&arm, options).unwrap();
        let mut steps = 0;
        let n = allocations(|| {
            let r = tracker.track(nodes).unwrap();
            steps = r.nodes.iter().map(|n| n.iterations).sum::<usize>();
            black_box(r);
        });
        (n, steps)
    };
    let (a1, s1) = count(0.1, None);
    let (a2, s2) = count(0.2, None);
    assert!(s2 >= s1 + 1900, "{s1} then {s2} steps");
    assert_eq!(a1, a2, "{a1} allocations for {s1} steps, {a2} for {s2}");
    for node_time in [0.1, 0.2] {
        let (a, s) = count(node_time, Some(1e6));
        assert_eq!(
            a, a1,
            "with a time limit: {a} allocations for {s} steps, {a1} without"
        );
    }
    eprintln!(
        "track: {a1} allocations for {} nodes ({s1} steps) and for {s2} steps",
        nodes.len()
    );
}
