//! The paper's claim on the full chain, and convergence from other starts,
//! coordinates and solvers.

use super::*;
use crate::common::*;
use hyperarm::paths::Node;
use hyperarm::tracking::{
    track, ApproachOptions, RateSolver, SolverCoordinates, TaskRows, TrackOptions,
};
use hyperarm::{paper_arc, Arm, Frame, JointLimits, Segment};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::time::{Duration, Instant};

#[test]
fn paper_claim_every_node_within_tolerance_on_the_full_chain() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    assert_eq!(nodes.len(), 101);
    let opts = TrackOptions::default();
    let r = track(&arm, &nodes, &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(
        r.ok,
        "failures: {:?}",
        r.failures.iter().map(|f| f.to_string()).collect::<Vec<_>>()
    );
    assert!(
        r.approach_converged,
        "approach from the straight pose did not converge"
    );
    assert!(
        r.approach_iterations > 0 && r.approach_iterations < 2000,
        "{}",
        r.approach_iterations
    );
    assert_eq!(r.nodes.len(), 101);
    let lim = 15f64.to_radians();
    for (i, n) in r.nodes.iter().enumerate() {
        assert!(n.pos_err < PAPER_POS, "node {i}: {} mm", n.pos_err * 1e3);
        assert!(
            deg(n.dir_err) < PAPER_DIR_DEG,
            "node {i}: {} deg",
            deg(n.dir_err)
        );
        assert!(
            n.theta.iter().flatten().all(|t| t.abs() <= lim),
            "node {i}: joint beyond 15 deg"
        );
        // eq. 1 copies the active angles to every joint: all 60 axes
        let axes = arm.expand(&n.theta).unwrap();
        assert_eq!(axes.len(), 60);
        assert!(axes.iter().all(|a| a.abs() <= lim), "node {i}");
        assert_eq!(n.iterations, 100, "node {i}: 0.1 s per node at dt = 1 ms");
    }
    assert_eq!(r.limit_violations, 0);
    assert!(r.all_within_limits);
    // the margin: measured 1.4e-4 mm and 3e-7 deg; keep an order of magnitude
    assert!(r.max_pos_err() < 1e-6, "{}", r.max_pos_err());
    assert!(deg(r.max_dir_err()) < 1e-5, "{}", deg(r.max_dir_err()));
}

#[test]
fn converges_from_seeded_random_starts_within_limits() {
    // joint coordinates, default (tight) tolerance; measured in release: 100
    // of 100 seeded starts (with the approach's restarts)
    let arm = Arm::paper();
    let nodes = paper_arc();
    let mut rng = Rng(7);
    let lim = 15f64.to_radians();
    for trial in 0..6 {
        let start = random_theta(&mut rng, 5, lim);
        let opts = TrackOptions {
            start: Some(start.clone()),
            ..Default::default()
        };
        let r = track(&arm, &nodes[..2], &opts).unwrap();
        check_honest(&arm, &r, &opts);
        assert!(r.ok, "trial {trial} from {start:?}: {:?}", r.failures);
        assert!(r.approach_converged);
    }
    // equivalent coordinates: slower at the limits (99 of 100 seeded starts
    // within the paper's tolerance over 5 nodes, 26 of 30 within the default)
    for trial in 0..3 {
        let start = random_theta(&mut rng, 5, lim);
        let opts = TrackOptions {
            coordinates: SolverCoordinates::Equivalent,
            start: Some(start.clone()),
            tol_pos: PAPER_POS,
            tol_dir: PAPER_DIR_DEG.to_radians(),
            ..Default::default()
        };
        let r = track(&arm, &nodes[..2], &opts).unwrap();
        check_honest(&arm, &r, &opts);
        assert!(
            r.ok,
            "equivalent trial {trial} from {start:?}: {:?}",
            r.failures
        );
    }
}

#[test]
fn a_stalled_approach_is_reported_and_a_restart_recovers() {
    // From this start resolved rates stall with seven active angles at their
    // limits, 0.39 m from the first node (a local minimum of the clamped
    // flow). Without restarts that is a failure naming the approach; the
    // default restart from the straight arm converges.
    let arm = Arm::paper();
    let nodes = paper_arc();
    let start: Vec<[f64; 2]> = [
        [-13.8f64, -11.52],
        [-2.22, -13.31],
        [-11.34, 5.13],
        [-6.25, -9.87],
        [-8.86, -5.69],
    ]
    .iter()
    .map(|t| [t[0].to_radians(), t[1].to_radians()])
    .collect();
    let no_restart = TrackOptions {
        start: Some(start.clone()),
        approach: ApproachOptions {
            restarts: 0,
            ..Default::default()
        },
        ..Default::default()
    };
    let t0 = Instant::now();
    let r = track(&arm, &nodes[..2], &no_restart).unwrap();
    assert!(t0.elapsed() < Duration::from_secs(20));
    check_honest(&arm, &r, &no_restart);
    assert!(!r.ok && !r.approach_converged && r.approach_restarts == 0);
    let f = &r.failures[0];
    assert_eq!(f.node, 0);
    assert!(
        f.reason.contains("approach did not converge"),
        "{}",
        f.reason
    );
    assert!(f.reason.contains("at their limits"), "{}", f.reason);
    let opts = TrackOptions {
        start: Some(start),
        ..Default::default()
    };
    let r = track(&arm, &nodes[..2], &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(r.ok && r.approach_converged, "{:?}", r.failures);
    assert!(r.approach_restarts >= 1);
}

#[test]
fn restarts_stay_within_limits_that_exclude_the_straight_arm() {
    // (a fuzz finding) one segment whose first active angle is pinned at
    // 83.9 deg: the straight arm is outside the limits, so the first restart
    // must not start from it; with the tolerances this loose any state
    // "converges" at once, and a restart from the straight arm left the
    // node outside the limits
    let limits = JointLimits {
        lower: [1.4647058823529413, -1.347794118301895],
        upper: [1.4647058823529413, 1.4646627909887264],
    };
    let seg = Segment {
        subsegments: 1,
        link_length: 0.9862264476102374,
        limits,
    };
    let arm = Arm::new(vec![seg], Frame::identity()).unwrap();
    let node = Node::new(
        Vector3::new(
            0.21619630753495017,
            0.21619630753495017,
            0.21619630753495017,
        ),
        Vector3::new(
            0.16862745098039222,
            -0.5344975491833168,
            0.16862745098039222,
        ),
    )
    .unwrap();
    for coordinates in [SolverCoordinates::Equivalent, SolverCoordinates::Joint] {
        // the approach from the start stalls (a huge damping); the first
        // restart then "converges" wherever it starts (tolerances of pi)
        let opts = TrackOptions {
            coordinates,
            task: TaskRows::Full,
            tol_pos: PI,
            tol_dir: PI,
            node_time: 2.0 * TrackOptions::default().dt,
            stop_at_tolerance: true,
            start: Some(vec![[1.4647058823529413, -0.9898176409771549]]),
            approach: ApproachOptions {
                max_iterations: 43,
                solver: RateSolver::DampedLeastSquares { damping: PI },
                restarts: 1,
                ..Default::default()
            },
            ..Default::default()
        };
        let r = track(&arm, &[node], &opts).unwrap();
        check_honest(&arm, &r, &opts);
        let n = &r.nodes[0];
        assert!(
            n.within_limits,
            "{coordinates:?}: {:?} ({:?})",
            n.theta, r.failures
        );
    }
}

#[test]
fn equivalent_coordinates_reach_the_arc_from_the_straight_pose() {
    // The (beta, alpha) loop with clamping stalls from a near-straight start
    // (the straight arm is singular in beta, docs/tracking.md); with the exact limits enforced as constraints on
    // theta(q) it reaches the arc (the beta columns revive once the arm bends).
    let arm = Arm::paper();
    let nodes = paper_arc();
    let opts = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        ..Default::default()
    };
    let r = track(&arm, &nodes[..12], &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(r.ok, "{:?}", r.failures);
    assert!(r.approach_converged);
    assert!(r.max_pos_err() < PAPER_POS && deg(r.max_dir_err()) < PAPER_DIR_DEG);
}

#[test]
fn equivalent_coordinates_from_a_bent_start() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let opts = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        start: Some(vec![[0.1, 0.05]; 5]),
        ..Default::default()
    };
    let r = track(&arm, &nodes[..5], &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(r.ok, "{:?}", r.failures);
}

#[test]
fn equivalent_coordinates_stall_at_the_straight_pose_in_its_bending_plane() {
    // At the straight pose every beta column vanishes and every alpha bends
    // about x: a target in the x-z plane is out of the (beta, alpha) loop's
    // reach from there. Without restarts the loop must say so, quickly; a
    // restart from a bent pose reaches it, and so do the joint coordinates
    // (regular at the straight pose) from the straight pose itself.
    let arm = Arm::paper();
    let target = [Node::new(Vector3::new(1.0, 0.0, 1.5), -Vector3::z()).unwrap()];
    let opts = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        approach: ApproachOptions {
            restarts: 0,
            ..Default::default()
        },
        ..Default::default()
    };
    let t0 = Instant::now();
    let r = track(&arm, &target, &opts).unwrap();
    assert!(t0.elapsed() < Duration::from_secs(20));
    check_honest(&arm, &r, &opts);
    assert!(!r.ok && !r.approach_converged);
    assert!(r.approach_iterations < 1000, "{}", r.approach_iterations);
    assert!(
        r.failures[0].reason.contains("approach"),
        "{}",
        r.failures[0].reason
    );
    assert!((deg(r.nodes[0].dir_err) - 180.0).abs() < 1e-6);
    let opts = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        ..Default::default()
    };
    let r = track(&arm, &target, &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(r.ok && r.approach_restarts >= 1, "{:?}", r.failures);
    let r = track(&arm, &target, &TrackOptions::default()).unwrap();
    assert!(r.ok && r.approach_restarts == 0, "{:?}", r.failures);
}

#[test]
fn pseudo_inverse_dls_adaptive_and_both_tasks_track_the_arc() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let solvers = [
        RateSolver::PseudoInverse,
        RateSolver::DampedLeastSquares { damping: 1e-3 },
        RateSolver::AdaptiveDamping {
            max_damping: 0.05,
            threshold: 0.05,
        },
    ];
    for solver in solvers {
        for task in [TaskRows::Pointing, TaskRows::Full] {
            let opts = TrackOptions {
                solver,
                task,
                approach: ApproachOptions {
                    solver,
                    ..Default::default()
                },
                ..Default::default()
            };
            let r = track(&arm, &nodes[..3], &opts).unwrap();
            check_honest(&arm, &r, &opts);
            assert!(r.ok, "{solver:?} {task:?}: {:?}", r.failures);
            assert!(r.max_pos_err() < PAPER_POS && deg(r.max_dir_err()) < PAPER_DIR_DEG);
        }
    }
}

#[test]
fn clamping_alone_stalls_at_the_limits_and_releasing_fixes_it() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let clamp_only = TrackOptions {
        release_saturated: false,
        ..Default::default()
    };
    let r = track(&arm, &nodes[..8], &clamp_only).unwrap();
    check_honest(&arm, &r, &clamp_only);
    assert!(!r.ok);
    assert!(r
        .failures
        .iter()
        .any(|f| f.reason.contains("at their limits")));
    assert_eq!(r.limit_violations, 0);
    let r = track(&arm, &nodes[..8], &TrackOptions::default()).unwrap();
    assert!(r.ok);
}

#[test]
fn stop_at_tolerance_spends_fewer_steps() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let opts = TrackOptions {
        stop_at_tolerance: true,
        ..Default::default()
    };
    let r = track(&arm, &nodes[..6], &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(r.ok);
    assert!(r.nodes[1..]
        .iter()
        .all(|n| n.iterations > 0 && n.iterations < 100));
    assert_eq!(
        r.total_iterations,
        r.approach_iterations + r.nodes.iter().map(|n| n.iterations).sum::<usize>()
    );
}
