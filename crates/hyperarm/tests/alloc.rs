//! No heap allocation on the hot paths: forward kinematics (equivalent and
//! full chain), both Jacobians, the mapping, one tracking step, and the step
//! loops of the approach and of the tracking of a node.
//!
//! With the counting global allocator of `common/counting.rs`, in its own
//! test binary so that it affects no other test.
#![allow(clippy::unwrap_used, clippy::type_complexity, missing_docs)]

use common::{independent_clearance, slot};
use hyperarm::tracking::{Limits, RateSolver, SolverCoordinates, TaskRows};
use hyperarm::{paper_arc, track_with, Arm, Objectives, TrackOptions, Tracker};
use std::hint::black_box;

#[path = "common/mod.rs"]
mod common;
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

#[test]
fn a_step_does_not_allocate() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let configs = [
        TrackOptions::default(),
        TrackOptions {
            solver: RateSolver::PseudoInverse,
            task: TaskRows::Full,
            ..Default::default()
        },
        TrackOptions {
            solver: RateSolver::AdaptiveDamping {
                max_damping: 0.05,
                threshold: 0.05,
            },
            ..Default::default()
        },
        TrackOptions {
            coordinates: SolverCoordinates::Equivalent,
            ..Default::default()
        },
        TrackOptions {
            coordinates: SolverCoordinates::Equivalent,
            limits: Limits::PaperBox,
            ..Default::default()
        },
    ];
    for opts in configs {
        let mut tr = Tracker::new(&arm, opts.clone()).unwrap();
        let mut x = tr.initial_state();
        tr.approach(&mut x, &nodes[0]).unwrap();
        let before = counting::count();
        let mut last = f64::INFINITY;
        for node in &nodes[..3] {
            for _ in 0..100 {
                last = tr.step(&mut x, node).unwrap().pos_err;
            }
        }
        assert_eq!(counting::count(), before, "{opts:?}: a step allocated");
        assert!(last < 1e-5, "{opts:?}: {last}");
    }
}

#[test]
fn a_step_with_objectives_and_obstacles_does_not_allocate() {
    let arm = Arm::paper();
    let (nodes, mut redundancy) = slot();
    let clearance = redundancy.avoidance.clearance;
    // start at node 0 as the run of the slot reaches it (from the straight
    // arm alone the approach stops at the wall above the slot, a local
    // minimum), so that every step below can keep the clearance
    let start = track_with(&arm, &nodes[..1], &TrackOptions::default(), &redundancy).unwrap();
    assert!(start.ok, "{:?}", start.failures);
    let d0 = independent_clearance(&arm, &start.nodes[0].theta, &redundancy);
    assert!(d0 >= clearance - 1e-9, "start at {d0}");
    // every objective on; the joint-limit weight stays at 0.1: from 0.3 on,
    // with the walls this close, the rates of some steps (task in the null
    // space of the constraints, joints saturated) move the end by up to
    // 2.5 cm in one step
    redundancy.objectives = Objectives {
        joint_limits: 0.1,
        posture: Some((1.0, vec![[0.0; 2]; 5])),
        manipulability: 0.1,
        motion: 1.0,
        // a maximum low enough for the penalty to act at every step (its
        // gradient solves the tensions 2N + 1 times), a weight small enough
        // for the steep penalty not to throw the arm about
        tensions: Some(Box::new(hyperarm::redundancy::tensions::TensionObjective {
            weight: 1e-12,
            model: hyperarm::CableModel::default_for(&arm).unwrap(),
            payload: hyperarm::Payload::point(0.1, hyperarm::nalgebra::Vector3::zeros()),
            limits: hyperarm::TensionLimits::new(5.0, 100.0).unwrap(),
        })),
    };
    let check = redundancy.clone();
    let mut tr = Tracker::with_redundancy(&arm, TrackOptions::default(), redundancy).unwrap();
    let mut x = start.nodes[0].theta.as_flattened().to_vec();
    let dof = x.len();
    tr.set_motion_reference(&x).unwrap();
    const STEPS: usize = 60;
    let used = &nodes[..3];
    // every state reached, to check the clearance after the counted part
    let mut states = vec![0.0; used.len() * STEPS * dof];
    let mut errs = vec![f64::INFINITY; used.len()];
    let before = counting::count();
    for (i, node) in used.iter().enumerate() {
        for s in 0..STEPS {
            errs[i] = tr.step(&mut x, node).unwrap().pos_err;
            let at = (i * STEPS + s) * dof;
            states[at..at + dof].copy_from_slice(&x);
        }
    }
    assert_eq!(counting::count(), before, "a step allocated");
    for (k, s) in states.chunks_exact(dof).enumerate() {
        let theta: Vec<[f64; 2]> = s.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        let d = independent_clearance(&arm, &theta, &check);
        assert!(d >= clearance - 1e-9, "step {k}: clearance {d}");
    }
    // the error before the last step of each node
    for (i, e) in errs.iter().enumerate() {
        assert!(*e < 1e-3, "node {i}: {e}");
    }
}

#[test]
fn sampling_a_motion_does_not_allocate() {
    use hyperarm::motion::{plan_motion, MotionOptions, TaskPath};
    let arm = Arm::paper();
    let (_, m) = plan_motion(
        &arm,
        &TaskPath::paper(),
        &TrackOptions::default(),
        &hyperarm::Redundancy::default(),
        &MotionOptions::default(),
    )
    .unwrap();
    let mut x = m.new_sample();
    let d = m.duration();
    // the approach, a node, between nodes, the end
    for t in [
        0.0,
        0.3 * m.report().approach_duration,
        m.report().node_times[7],
        0.77 * d,
        d,
    ] {
        assert_eq!(allocations(|| m.sample(t, &mut x).unwrap()), 0, "t = {t}");
        sink(x.theta[0]);
    }
}
