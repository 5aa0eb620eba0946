//! Trajectory tracking (paper section IV, eqs. 13-19) and paths (section V,
//! eqs. 25-27): the paper's claim as a test, measured on the full chain.
#![allow(clippy::unwrap_used)]

mod common;
use common::*;
use hyperarm::paths::{self, arc, line, rodrigues, waypoints, Arc, DirectionRule, Node, MAX_NODES};
use hyperarm::timing::{resample, Profile};
use hyperarm::tracking::{
    angle_between, direction_deviation, orientation_deviation, perpendicular_axis, track,
    ApproachOptions, Gains, Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions,
    TrackResult, Tracker,
};
use hyperarm::{paper_arc, Arm, Error, Frame, JointLimits, Segment};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::time::{Duration, Instant};

// a step does not allocate: the counting allocator
#[path = "common/counting.rs"]
mod counting;
use counting::count as allocations;

/// The paper's claim (section V.B): 0.01 mm and 0.001 deg.
const PAPER_POS: f64 = 1e-5;
const PAPER_DIR_DEG: f64 = 1e-3;

/// Checks a result against the full chain independently of the tracker:
/// every node's figures are recomputed from its theta by `Arm::fk_joints`,
/// `reached` and `ok` must agree with them, and q must map to theta.
fn check_honest(arm: &Arm, r: &TrackResult, opts: &TrackOptions) {
    let mut all = true;
    for (i, n) in r.nodes.iter().enumerate() {
        let f = arm.fk_joints(&n.theta).unwrap();
        let pos = (f.translation - n.target.position).norm();
        let dir = angle_between(&f.z_axis(), &n.target.direction);
        assert!(
            (pos - n.pos_err).abs() <= 1e-15,
            "node {i}: pos_err {} vs {pos}",
            n.pos_err
        );
        assert!((dir - n.dir_err).abs() <= 1e-15, "node {i}");
        assert!((f.translation - n.position).norm() == 0.0);
        let reached = pos <= opts.tol_pos && dir <= opts.tol_dir;
        assert_eq!(n.reached, reached, "node {i}");
        let within = n.theta.iter().zip(arm.segments()).all(|(t, s)| {
            (0..2).all(|k| t[k] >= s.limits.lower[k] - 1e-12 && t[k] <= s.limits.upper[k] + 1e-12)
        });
        assert_eq!(n.within_limits, within, "node {i}");
        let failed = r.failures.iter().any(|f| f.node == i);
        if !reached || !within {
            assert!(failed, "node {i} missed but is not listed as a failure");
        }
        all &= reached && within;
        let th = arm.joint_angles(&n.q).unwrap();
        for (a, b) in th.iter().flatten().zip(n.theta.iter().flatten()) {
            assert!((a - b).abs() < 1e-9, "node {i}: q does not map to theta");
        }
    }
    assert_eq!(r.ok, r.failures.is_empty());
    if r.ok {
        assert!(all);
    }
    assert_eq!(
        r.limit_violations,
        r.nodes.iter().filter(|n| !n.within_limits).count()
    );
    assert_eq!(r.all_within_limits, r.limit_violations == 0);
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

// ---------------------------------------------------------------- the claim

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

// ------------------------------------------------------------- convergence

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
    // NOTES.md section 6 saw the (beta, alpha) loop stall from a near-straight
    // start with clamping; with the exact limits enforced as constraints on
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

// ------------------------------------------------------------------ failure

#[test]
fn target_out_of_reach_fails_clearly_and_quickly() {
    let arm = Arm::paper();
    let mut nodes = paper_arc()[..3].to_vec();
    nodes[1].position = Vector3::new(2.5, 2.5, 1.0); // 3.7 m > 3 m
    let opts = TrackOptions::default();
    let t0 = Instant::now();
    let r = track(&arm, &nodes, &opts).unwrap();
    assert!(t0.elapsed() < Duration::from_secs(20));
    check_honest(&arm, &r, &opts);
    assert!(!r.ok);
    let f = r.failures.iter().find(|f| f.node == 1).unwrap();
    assert!(f.reason.contains("out of reach"), "{}", f.reason);
    assert!(f.reason.contains("> arm reach 3.000000 m"), "{}", f.reason);
    // no advice of a longer node_time for a target no time reaches
    assert!(!f.reason.contains("node_time"), "{}", f.reason);
    assert!(f.pos_err > 0.5);
    assert!(f.to_string().starts_with("node 1: position error"));
    assert!(!r.nodes[1].reached);

    // out of reach from the start: the approach gives up by itself
    let far = [Node::new(Vector3::new(0.0, 0.0, 3.5), Vector3::z()).unwrap()];
    let t0 = Instant::now();
    let r = track(&arm, &far, &opts).unwrap();
    assert!(t0.elapsed() < Duration::from_secs(20));
    assert!(!r.ok && !r.approach_converged);
    assert!(r.approach_iterations < opts.approach.max_iterations);
    assert!(r.failures[0].reason.contains("out of reach"));
    assert!(
        (r.nodes[0].pos_err - 0.5).abs() < 1e-9,
        "{}",
        r.nodes[0].pos_err
    );
}

#[test]
fn phi_equal_pi_gives_finite_numbers_and_converges() {
    let z = Vector3::z();
    let (d_o, phi) = orientation_deviation(&z, &-z);
    assert_eq!(phi, PI);
    assert!(d_o.iter().all(|v| v.is_finite()));
    assert!((d_o - Vector3::y() * PI).norm() < 1e-15, "{d_o}");
    // straight arm: a_e = +z exactly; target direction -z exactly
    let arm = Arm::paper();
    let target = Node::new(Vector3::new(1.0, 0.0, 1.5), -z).unwrap();
    let mut tr = Tracker::new(&arm, TrackOptions::default()).unwrap();
    let mut x = tr.initial_state();
    let e0 = tr.step(&mut x, &target).unwrap();
    assert_eq!(e0.dir_err, PI);
    assert!(x.iter().all(|v| v.is_finite()) && x.iter().any(|v| *v != 0.0));
    let e1 = tr.measure(&x, &target).unwrap();
    assert!(e1.dir_err < PI && e1.pos_err.is_finite());
    let r = track(&arm, &[target], &TrackOptions::default()).unwrap();
    assert!(r.ok, "{:?}", r.failures);
}

#[test]
fn orientation_deviation_is_robust() {
    let a = Vector3::new(0.3, -0.4, 0.5).normalize();
    let (d, phi) = orientation_deviation(&a, &a);
    assert_eq!(phi, 0.0);
    assert_eq!(d, Vector3::zeros());
    // a tiny angle: acos would return 0 or noise, atan2 is exact
    let b = rodrigues(&perpendicular_axis(&a), 1e-9) * a;
    let (d, phi) = orientation_deviation(&a, &b);
    assert!((phi - 1e-9).abs() < 1e-16, "{phi}");
    assert!((d.norm() - 1e-9).abs() < 1e-16);
    assert!(d.dot(&a).abs() < 1e-15, "{}", d.dot(&a));
    let acos = a.dot(&b).clamp(-1.0, 1.0).acos();
    assert!(
        (acos - 1e-9).abs() > 1e-10,
        "eq. 16 as printed would be as accurate: {acos}"
    );
    // opposite, any direction: perpendicular to a_e, length pi, deterministic
    let mut rng = Rng(3);
    for _ in 0..100 {
        let v = rng.unit_vector();
        let (d, phi) = orientation_deviation(&v, &-v);
        assert!((phi - PI).abs() < 1e-15);
        assert!(d.iter().all(|x| x.is_finite()));
        assert!((d.norm() - PI).abs() < 1e-12 && d.dot(&v).abs() < 1e-12);
        assert_eq!(orientation_deviation(&v, &-v), (d, phi));
        let p = perpendicular_axis(&v);
        assert!((p.norm() - 1.0).abs() < 1e-15 && p.dot(&v).abs() < 1e-15);
    }
}

/// Below 2^-9 rad the deviation vector comes from a series instead of atan2:
/// within a few ulps of `(a_e x a_t) atan2(s, d) / s`, on both sides of the
/// switch, and its length is the angle.
#[test]
fn the_small_angle_deviation_is_the_atan2_one() {
    let mut rng = Rng(17);
    let mut worst: f64 = 0.0;
    for i in 0..4000 {
        let a = rng.unit_vector();
        // angles from 1e-12 rad to 0.02 rad (the switch is at 2^-9 = 0.00195)
        let phi = 10f64.powf(-12.0 + 10.3 * (i as f64 / 4000.0));
        let b = rodrigues(&perpendicular_axis(&a), phi) * a;
        let c = a.cross(&b);
        let s = c.norm();
        let reference = c * (s.atan2(a.dot(&b)) / s);
        let d = direction_deviation(&a, &b);
        let rel = (d - reference).norm() / reference.norm();
        worst = worst.max(rel);
        assert!(rel < 1e-15, "phi {phi:e}: {d} vs {reference} ({rel:e})");
        let (d2, angle) = orientation_deviation(&a, &b);
        assert_eq!(d2, d);
        assert_eq!(angle, angle_between(&a, &b));
        let len = (d.norm() - angle).abs() / angle;
        assert!(
            len < 1e-15,
            "phi {phi:e}: |dO| {} vs {angle} ({len:e})",
            d.norm()
        );
    }
    assert!(worst > 0.0);
}

// ------------------------------------------------------------------ eq. 29

#[test]
fn eq29_box_lets_real_joints_leave_15_degrees_and_the_report_says_so() {
    // NOTES.md section 5: the paper's (beta, alpha) loop with the eq. 29 box
    // and a_t = +x tracks the arc closely with real joints beyond 15 deg.
    let arm = Arm::paper();
    let nodes = paper_arc();
    assert_eq!(nodes[0].direction, Vector3::x());
    let opts = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        limits: Limits::PaperBox,
        solver: RateSolver::PseudoInverse,
        ..Default::default()
    };
    let r = track(&arm, &nodes[..12], &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(r.limit_violations > 0, "no violation reported");
    assert!(!r.all_within_limits && !r.ok);
    assert!(r.max_pos_err() < PAPER_POS, "{}", r.max_pos_err());
    let worst = r
        .nodes
        .iter()
        .flat_map(|n| n.theta.iter().flatten())
        .fold(0.0f64, |m, t| m.max(t.abs()));
    assert!(
        worst > 15f64.to_radians() && worst <= arm.segments()[0].limits.paper_alpha_max() + 1e-9
    );
    let f = r
        .failures
        .iter()
        .find(|f| f.reason.contains("outside its limit"))
        .unwrap();
    assert!(f.reason.contains("eq. 28"), "{}", f.reason);
    // every q stays inside the eq. 29 box
    let amax = arm.segments()[0].limits.paper_alpha_max();
    assert!((deg(amax) - 21.09).abs() < 0.01);
    for n in &r.nodes {
        for qi in n.q.chunks(2) {
            assert!(qi[1] >= 0.0 && qi[1] <= amax && qi[0].abs() <= PI);
        }
    }
    // the exact limits of eq. 28: no violation (the paper-claim test runs
    // the full arc; a part suffices here)
    let exact = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        ..Default::default()
    };
    let r = track(&arm, &nodes[..12], &exact).unwrap();
    assert_eq!(r.limit_violations, 0);
    assert!(r.all_within_limits);
}

#[test]
fn eq29_in_joint_coordinates_is_reported_too() {
    let arm = Arm::paper();
    let opts = TrackOptions {
        limits: Limits::PaperBox,
        ..Default::default()
    };
    let r = track(&arm, &paper_arc()[..4], &opts).unwrap();
    check_honest(&arm, &r, &opts);
    assert!(r.limit_violations > 0 && !r.ok);
}

// -------------------------------------------------------------------- paths

#[test]
fn paper_arc_matches_eqs_25_to_27() {
    let a = Arc::paper();
    let oc = Vector3::new(0.35, -0.05, 1.45);
    let r0 = Vector3::new(0.0, 0.3, 0.0);
    let nc = Vector3::z();
    let nodes = paper_arc();
    assert_eq!(nodes.len(), 101);
    assert_eq!(nodes, a.nodes(&paths::paper_direction_rule()).unwrap());
    assert!((nodes[0].position - (oc + r0)).norm() < 1e-15);
    // eta = 90 deg at node 90
    assert!((a.eta(90) - PI / 2.0).abs() < 1e-15);
    assert!((nodes[90].position - (oc + nc.cross(&r0))).norm() < 1e-15);
    assert!((nodes[90].position - Vector3::new(0.05, -0.05, 1.45)).norm() < 1e-15);
    // eta = 100 deg at the last node
    let e = 100f64.to_radians();
    let last = oc + Vector3::new(-0.3 * e.sin(), 0.3 * e.cos(), 0.0);
    assert!((nodes[100].position - last).norm() < 1e-15);
    for n in &nodes {
        assert!((n.position - oc).norm() - 0.3 < 1e-15 && (n.position.z - 1.45).abs() < 1e-15);
        assert_eq!(n.direction, Vector3::x());
    }
    // equal spacing: chord 2 R sin(0.5 deg)
    let chord = 2.0 * 0.3 * (0.5f64.to_radians()).sin();
    for w in nodes.windows(2) {
        assert!(((w[1].position - w[0].position).norm() - chord).abs() < 1e-15);
    }
}

#[test]
fn arc_tangent_is_unit_perpendicular_and_along_travel() {
    let a = Arc {
        centre: Vector3::new(0.1, 0.2, 0.3),
        normal: Vector3::new(1.0, 1.0, 1.0) * 3.0, // normalised by the arc
        radius: Vector3::new(0.2, -0.2, 0.0),
        eta_start: 0.3,
        eta_end: -1.2, // backwards
        nodes: 40,
    };
    let nodes = a.nodes(&DirectionRule::Tangent).unwrap();
    let n = Vector3::new(1.0, 1.0, 1.0).normalize();
    for (i, node) in nodes.iter().enumerate() {
        let radial = node.position - a.centre;
        assert!((radial.norm() - a.radius.norm()).abs() < 1e-15);
        assert!(radial.dot(&n).abs() < 1e-15);
        assert!((node.direction.norm() - 1.0).abs() < 1e-15);
        assert!(node.direction.dot(&radial).abs() < 1e-15);
        assert!(node.direction.dot(&n).abs() < 1e-15);
        assert!((a.tangent(a.eta(i)) - node.direction).norm() < 1e-15);
        if i + 1 < nodes.len() {
            let step = nodes[i + 1].position - node.position;
            assert!(
                step.dot(&node.direction) > 0.0,
                "tangent against the travel at node {i}"
            );
        }
    }
    // R is a rotation
    let r = rodrigues(&n, 0.7);
    assert!(
        (r.transpose() * r - nalgebra::Matrix3::identity())
            .abs()
            .max()
            < 1e-15
    );
    assert!((r.determinant() - 1.0).abs() < 1e-15);
    assert!((r * n - n).norm() < 1e-15);
}

#[test]
fn line_and_waypoints() {
    let p0 = Vector3::new(0.5, 0.1, 2.0);
    let p1 = Vector3::new(0.7, -0.3, 1.6);
    let nodes = line(p0, p1, 5, &DirectionRule::Tangent).unwrap();
    assert_eq!(nodes.len(), 5);
    assert_eq!(nodes[0].position, p0);
    assert_eq!(nodes[4].position, p1);
    assert!((nodes[2].position - (p0 + p1) / 2.0).norm() < 1e-15);
    let t = (p1 - p0).normalize();
    assert!(nodes.iter().all(|n| (n.direction - t).norm() < 1e-15));
    let fixed = line(
        p0,
        p1,
        2,
        &DirectionRule::Fixed(Vector3::new(0.0, 0.0, -2.0)),
    )
    .unwrap();
    assert!(fixed.iter().all(|n| n.direction == -Vector3::z()));

    let pts = [
        Vector3::zeros(),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.0),
    ];
    let w = waypoints(&pts, &DirectionRule::Tangent).unwrap();
    assert_eq!(w[0].direction, Vector3::x());
    assert!((w[1].direction - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() < 1e-15);
    assert_eq!(w[2].direction, Vector3::y());
    let dirs = vec![
        Vector3::new(0.0, 0.0, 5.0),
        Vector3::x(),
        Vector3::new(0.0, -1.0, 1.0),
    ];
    let w = waypoints(&pts, &DirectionRule::PerNode(dirs)).unwrap();
    assert_eq!(w[0].direction, Vector3::z());
    assert!((w[2].direction.norm() - 1.0).abs() < 1e-15);
    // a waypoint path tracked end to end
    let arm = Arm::paper();
    let pts = [
        Vector3::new(0.4, 0.2, 2.0),
        Vector3::new(0.45, 0.2, 2.0),
        Vector3::new(0.5, 0.22, 1.98),
    ];
    let path = waypoints(&pts, &DirectionRule::Tangent).unwrap();
    // 5 cm and 20 deg between nodes: 0.1 s at K_p = 100 leaves 1.4e-6 m;
    // twice the time per node reaches the default tolerance
    let r = track(&arm, &path, &TrackOptions::default()).unwrap();
    let why = &r.failures[0].reason;
    assert!(!r.ok && why.contains("not reached in 100 steps"), "{why}");
    // nothing held the node back, so the reason says what would reach it
    assert!(why.contains("a node_time longer than 0.1 s"), "{why}");
    let slower = TrackOptions {
        node_time: 0.2,
        ..Default::default()
    };
    let r = track(&arm, &path, &slower).unwrap();
    assert!(r.ok, "{:?}", r.failures);
}

fn err_text<T: std::fmt::Debug>(r: hyperarm::Result<T>) -> String {
    r.unwrap_err().to_string()
}

#[test]
fn path_validation_names_field_value_and_rule() {
    let ok = Arc::paper();
    let rule = DirectionRule::Tangent;
    let e = err_text(
        Arc {
            normal: Vector3::zeros(),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(
        e.contains("arc.normal must be a non-zero finite vector, got [0, 0, 0]"),
        "{e}"
    );
    let e = err_text(
        Arc {
            normal: Vector3::new(0.0, 1.0, 1.0),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(
        e.contains("arc.normal must be perpendicular to arc.radius"),
        "{e}"
    );
    let e = err_text(
        Arc {
            radius: Vector3::zeros(),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(
        e.contains("arc.radius must be a non-zero finite vector"),
        "{e}"
    );
    let e = err_text(Arc { nodes: 1, ..ok }.nodes(&rule));
    assert_eq!(e, "arc.nodes must be >= 2, got 1");
    let e = err_text(
        Arc {
            nodes: MAX_NODES + 1,
            ..ok
        }
        .nodes(&rule),
    );
    assert_eq!(
        e,
        format!("arc.nodes must be <= {MAX_NODES}, got {}", MAX_NODES + 1)
    );
    let e = err_text(Arc { eta_end: 0.0, ..ok }.nodes(&rule));
    assert!(
        e.contains("arc.eta_end must be different from arc.eta_start"),
        "{e}"
    );
    let e = err_text(
        Arc {
            eta_end: f64::NAN,
            ..ok
        }
        .nodes(&rule),
    );
    assert!(
        e.contains("arc.eta_end must be finite (rad), got NaN"),
        "{e}"
    );
    let e = err_text(
        Arc {
            centre: Vector3::new(0.0, f64::INFINITY, 0.0),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(e.contains("arc.centre[1] must be finite, got inf"), "{e}");
    let e = err_text(ok.nodes(&DirectionRule::Fixed(Vector3::zeros())));
    assert!(
        e.contains("direction rule Fixed must be a non-zero finite vector"),
        "{e}"
    );
    let e = err_text(ok.nodes(&DirectionRule::PerNode(vec![Vector3::x(); 3])));
    assert!(
        e.contains("direction rule PerNode: expected 101 directions"),
        "{e}"
    );
    let mut ds = vec![Vector3::x(); 101];
    ds[7] = Vector3::new(f64::NAN, 0.0, 0.0);
    let e = err_text(ok.nodes(&DirectionRule::PerNode(ds)));
    assert!(e.contains("directions[7]"), "{e}");
    let p = Vector3::new(0.1, 0.2, 0.3);
    let e = err_text(line(p, p, 3, &rule));
    assert!(
        e.contains("line.end must be a finite point different from line.start"),
        "{e}"
    );
    let e = err_text(line(p, -p, 0, &rule));
    assert_eq!(e, "line.nodes must be >= 2, got 0");
    let e = err_text(waypoints(&[p, p, -p], &rule));
    assert!(
        e.contains("waypoints.positions[1] must be different from waypoints.positions[0]"),
        "{e}"
    );
    let e = err_text(waypoints(&[p], &rule));
    assert!(e.contains("must be >= 2, got 1"), "{e}");
    let e = err_text(Node::new(p, Vector3::zeros()));
    assert!(
        e.contains("node.direction must be a non-zero finite vector"),
        "{e}"
    );
    // the normal need not be unit
    let n = arc(ok.centre, Vector3::z() * 7.0, ok.radius, 0.0, 1.0, 3, &rule).unwrap();
    assert!((n[0].position - (ok.centre + ok.radius)).norm() < 1e-15);
}

#[test]
fn option_validation_names_field_value_and_rule() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let d = TrackOptions::default();
    let cases: Vec<(TrackOptions, &str)> = vec![
        (
            TrackOptions {
                dt: 0.0,
                ..d.clone()
            },
            "dt must be finite and > 0 s, got 0",
        ),
        (
            TrackOptions {
                dt: f64::NAN,
                ..d.clone()
            },
            "dt must be finite and > 0 s, got NaN",
        ),
        (
            TrackOptions {
                node_time: 1e-4,
                ..d.clone()
            },
            "node_time must be finite and >= dt = 0.001 s, got 0.0001",
        ),
        (
            TrackOptions {
                node_time: 1e6,
                ..d.clone()
            },
            "node_time must be <= 10000000 * dt",
        ),
        (
            TrackOptions {
                gains: Gains::uniform(-1.0),
                ..d.clone()
            },
            "gains.position must be finite and > 0 1/s, got -1",
        ),
        (
            TrackOptions {
                gains: Gains {
                    position: 1.0,
                    direction: f64::INFINITY,
                },
                ..d.clone()
            },
            "gains.direction must be finite and > 0 1/s, got inf",
        ),
        (
            TrackOptions {
                gains: Gains::uniform(1.7e308),
                ..d.clone()
            },
            "gains.position must be finite, > 0 and < 2 / dt = 2000 1/s, got 1.7e308",
        ),
        (
            TrackOptions {
                gains: Gains {
                    position: 100.0,
                    direction: 2000.0,
                },
                ..d.clone()
            },
            "gains.direction must be finite, > 0 and < 2 / dt = 2000 1/s, got 2000",
        ),
        (
            TrackOptions {
                gains: Gains::uniform(50.0),
                dt: 0.05,
                node_time: 0.1,
                ..d.clone()
            },
            "gains.position must be finite, > 0 and < 2 / dt = 40 1/s, got 50",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    gains: Gains::uniform(200.0),
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.gains.position must be finite, > 0 and < 2 / approach.dt = 200 1/s, got 200",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    gains: Gains {
                        position: 5.0,
                        direction: f64::MAX,
                    },
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.gains.direction must be finite, > 0 and < 2 / approach.dt = 200 1/s, got 1.7976931348623157e308",
        ),
        (
            TrackOptions {
                time_limit: Some(0.0),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got 0",
        ),
        (
            TrackOptions {
                time_limit: Some(-1.0),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got -1",
        ),
        (
            TrackOptions {
                time_limit: Some(f64::NAN),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got NaN",
        ),
        (
            TrackOptions {
                time_limit: Some(f64::INFINITY),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got inf",
        ),
        (
            TrackOptions {
                tol_pos: 0.0,
                ..d.clone()
            },
            "tol_pos must be finite and > 0 m, got 0",
        ),
        (
            TrackOptions {
                tol_dir: f64::NAN,
                ..d.clone()
            },
            "tol_dir must be finite and > 0 rad, got NaN",
        ),
        (
            TrackOptions {
                solver: RateSolver::DampedLeastSquares { damping: -0.1 },
                ..d.clone()
            },
            "solver.damping must be finite and >= 0, got -0.1",
        ),
        (
            TrackOptions {
                solver: RateSolver::AdaptiveDamping {
                    max_damping: 0.1,
                    threshold: 0.0,
                },
                ..d.clone()
            },
            "solver.threshold must be finite and > 0",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    max_iterations: 0,
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.max_iterations must be in 1..=10000000, got 0",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    restarts: 5000,
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.restarts must be <= 1000, got 5000",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    dt: -1.0,
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.dt must be finite and > 0 s, got -1",
        ),
        (
            TrackOptions {
                start: Some(vec![[0.0, 0.0], [0.5, 0.0], [0.0; 2], [0.0; 2], [0.0; 2]]),
                ..d.clone()
            },
            "start[1][0] = 0.5 rad is outside the joint limit",
        ),
        (
            TrackOptions {
                start: Some(vec![[0.0; 2]; 4]),
                ..d.clone()
            },
            "start: expected (5, 2)",
        ),
        (
            TrackOptions {
                start: Some(vec![
                    [0.0, f64::NAN],
                    [0.0; 2],
                    [0.0; 2],
                    [0.0; 2],
                    [0.0; 2],
                ]),
                ..d.clone()
            },
            "start[1] must be finite, got NaN",
        ),
    ];
    for (opts, fragment) in cases {
        let e = err_text(track(&arm, &nodes, &opts));
        assert!(e.contains(fragment), "{e:?} lacks {fragment:?}");
        assert!(Tracker::new(&arm, opts).is_err());
    }
    // nodes
    let e = err_text(track(&arm, &[], &d));
    assert_eq!(e, "nodes (count) must be >= 1, got 0");
    let mut bad = nodes[..3].to_vec();
    bad[2].direction = Vector3::zeros();
    let e = err_text(track(&arm, &bad, &d));
    assert!(
        e.contains("nodes[2].direction must be a non-zero finite vector"),
        "{e}"
    );
    bad[2] = nodes[2];
    bad[1].position[0] = f64::NAN;
    assert!(matches!(
        track(&arm, &bad, &d),
        Err(Error::NonFinite { index: 0, .. })
    ));
    // a non-unit target direction is normalised, not rejected
    let mut scaled = nodes[..2].to_vec();
    scaled[1].direction *= 3.0;
    assert!(track(&arm, &scaled, &d).unwrap().ok);
    // the step API checks the state size
    let mut tr = Tracker::new(&arm, d).unwrap();
    let e = err_text(tr.step(&mut [0.0; 9], &nodes[0]));
    assert!(e.contains("state: expected 10 values"), "{e}");
}

#[test]
fn a_time_limit_stops_the_run_with_a_typed_error() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let tiny = TrackOptions {
        time_limit: Some(1e-9),
        ..Default::default()
    };
    // the clock is read after the first 64 steps of the approach (284 steps
    // from the straight arm), long after 1 ns
    match track(&arm, &nodes, &tiny) {
        Err(Error::TimeLimit {
            field,
            limit,
            elapsed,
            nodes_done,
            nodes: total,
        }) => {
            assert_eq!(field, "time_limit");
            assert_eq!(limit, 1e-9);
            assert!(elapsed > limit, "{elapsed}");
            assert_eq!((nodes_done, total), (0, 101));
        }
        other => panic!("expected Error::TimeLimit, got {other:?}"),
    }
    let e = err_text(track(&arm, &nodes, &tiny));
    assert!(
        e.starts_with("time_limit exceeded: ")
            && e.ends_with(" s elapsed > time_limit = 0.000000001 s, after 0 of 101 nodes"),
        "{e}"
    );
    // the same from a Tracker, which stays usable
    let mut tr = Tracker::new(&arm, tiny).unwrap();
    assert!(matches!(
        tr.track(&nodes[..2]),
        Err(Error::TimeLimit { nodes: 2, .. })
    ));
    let mut x = tr.initial_state();
    tr.approach(&mut x, &nodes[0]).unwrap();
    // no limit and a generous one give the result of the run without it
    let few = &nodes[..12];
    let plain = track(&arm, few, &TrackOptions::default()).unwrap();
    assert!(plain.ok);
    for limit in [None, Some(1e6), Some(f64::MAX)] {
        let opts = TrackOptions {
            time_limit: limit,
            ..Default::default()
        };
        assert_eq!(track(&arm, few, &opts).unwrap(), plain, "{limit:?}");
    }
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
        let before = allocations();
        let mut last = f64::INFINITY;
        for node in &nodes[..3] {
            for _ in 0..100 {
                last = tr.step(&mut x, node).unwrap().pos_err;
            }
        }
        assert_eq!(allocations(), before, "{opts:?}: a step allocated");
        assert!(last < 1e-5, "{opts:?}: {last}");
    }
}

#[test]
fn steps_per_node_rounds_the_paper_budget() {
    let d = TrackOptions::default();
    assert_eq!(d.steps_per_node(), 100); // 0.1 / 0.001 = 100.00000000000001
    assert_eq!(
        TrackOptions {
            node_time: 0.1,
            dt: 0.03,
            ..d.clone()
        }
        .steps_per_node(),
        4
    );
    assert_eq!(
        TrackOptions {
            node_time: 0.3,
            dt: 0.1,
            ..d
        }
        .steps_per_node(),
        3
    );
}

// ------------------------------------------------------------------- timing

#[test]
fn time_scaling_passes_through_the_nodes() {
    let rows = vec![vec![0.0, 1.0], vec![0.2, 0.5], vec![-0.1, 0.5]];
    for profile in [
        Profile::Linear,
        Profile::Trapezoidal {
            accel_fraction: 0.25,
        },
        Profile::Quintic,
    ] {
        let s = resample(&rows, 0.1, 1000.0, profile).unwrap();
        assert_eq!(s.t.len(), 201, "{profile:?}");
        assert_eq!(s.values[0], rows[0]);
        assert_eq!(s.values[100], rows[1]);
        assert_eq!(s.values[200], rows[2]);
        assert!((s.t[200] - 0.2).abs() < 1e-15);
        // within the box of the nodes
        for v in &s.values {
            assert!(
                v[0] >= -0.1 - 1e-15
                    && v[0] <= 0.2 + 1e-15
                    && v[1] >= 0.5 - 1e-15
                    && v[1] <= 1.0 + 1e-15
            );
        }
        // rates integrate to the displacement
        let integral: f64 = s.rates[..100].iter().map(|r| r[0] * 1e-3).sum();
        assert!((integral - 0.2).abs() < 1e-2, "{profile:?}: {integral}");
        if profile != Profile::Linear {
            assert!(
                s.rates[0][0].abs() < 1e-12 && s.rates[100][0].abs() < 1e-12,
                "{profile:?}"
            );
        }
    }
    // quintic: zero acceleration at the nodes
    let (_, d0) = Profile::Quintic.eval(1e-4);
    assert!(d0 < 1e-6);
    let (s, ds) = Profile::Trapezoidal {
        accel_fraction: 0.5,
    }
    .eval(0.5);
    assert!((s - 0.5).abs() < 1e-15 && (ds - 2.0).abs() < 1e-15);
    // a tracked trajectory: every sample within the joint limits
    let arm = Arm::paper();
    let r = track(&arm, &paper_arc()[..5], &TrackOptions::default()).unwrap();
    let s = resample(&r.theta_rows(), r.node_time, 500.0, Profile::Quintic).unwrap();
    assert_eq!(s.values.len(), 201);
    assert!(s
        .values
        .iter()
        .flatten()
        .all(|t| t.abs() <= 15f64.to_radians()));
    // validation
    let e = err_text(resample(&rows, 0.1, 0.0, Profile::Linear));
    assert_eq!(e, "rate must be finite and > 0 Hz, got 0");
    let e = err_text(resample(&rows, -0.1, 10.0, Profile::Linear));
    assert_eq!(e, "node_time must be finite and > 0 s, got -0.1");
    let e = err_text(resample(
        &rows,
        0.1,
        10.0,
        Profile::Trapezoidal {
            accel_fraction: 0.7,
        },
    ));
    assert!(
        e.contains("profile.accel_fraction must be finite, in (0, 0.5], got 0.7"),
        "{e}"
    );
    let e = err_text(resample(
        &[vec![0.0], vec![0.0, 1.0]],
        0.1,
        10.0,
        Profile::Linear,
    ));
    assert!(e.contains("nodes[1]: expected 1 values"), "{e}");
    let e = err_text(resample(&rows, 1e6, 1e6, Profile::Linear));
    assert!(e.contains("samples"), "{e}");
    let e = err_text(resample(&[], 0.1, 10.0, Profile::Linear));
    assert!(e.contains(">= 1"), "{e}");
}
