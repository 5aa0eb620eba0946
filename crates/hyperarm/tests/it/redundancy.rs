//! Tracking with secondary objectives and obstacles: the task is
//! still met at every node, each objective improves on the paper's loop, the
//! joint limits stay hard, the clearance holds at every node (checked from the
//! exported angles through the full chain with a distance computed here), the
//! plain loop collides where the aware one does not, and a path through an
//! obstacle fails clearly. A step allocates nothing.
#![allow(clippy::unwrap_used, missing_docs)]

use crate::common::*;
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::Node;
use hyperarm::redundancy::objectives::Objectives;
use hyperarm::{
    paper_arc, track, track_with, Arm, Avoidance, Obstacle, Redundancy, TrackOptions, TrackResult,
    Tracker,
};

/// Every 5th node of the paper's arc (21 nodes, 5 deg apart).
fn arc21() -> Vec<Node> {
    paper_arc().into_iter().step_by(5).collect()
}

fn mean(r: &TrackResult, f: impl Fn(&hyperarm::NodeResult) -> f64) -> f64 {
    r.nodes.iter().map(f).sum::<f64>() / r.nodes.len() as f64
}

fn with_objectives(o: Objectives) -> Redundancy {
    Redundancy {
        objectives: o,
        ..Default::default()
    }
}

/// The task is met at every node and every joint is within eq. 28 exactly.
fn check_task_and_limits(arm: &Arm, r: &TrackResult, opts: &TrackOptions, what: &str) {
    assert!(r.ok, "{what}: {:?}", r.failures);
    for (i, n) in r.nodes.iter().enumerate() {
        let f = arm.fk_joints(&n.theta).unwrap();
        let pos = (f.translation - n.target.position).norm();
        let dir = hyperarm::tracking::angle_between(&f.z_axis(), &n.target.direction);
        assert!(
            pos <= opts.tol_pos && dir <= opts.tol_dir,
            "{what} node {i}: {pos} {dir}"
        );
        for (t, s) in n.theta.iter().zip(arm.segments()) {
            for (k, v) in t.iter().enumerate() {
                assert!(
                    *v >= s.limits.lower[k] && *v <= s.limits.upper[k],
                    "{what} node {i}"
                );
            }
        }
    }
}

#[test]
fn no_objective_no_obstacle_is_the_paper_loop() {
    let arm = Arm::paper();
    let nodes = &paper_arc()[..6];
    let opts = TrackOptions::default();
    let plain = track(&arm, nodes, &opts).unwrap();
    let same = track_with(&arm, nodes, &opts, &Redundancy::default()).unwrap();
    assert_eq!(plain, same);
    // zero weights are off too
    let zero = with_objectives(Objectives {
        posture: Some((0.0, vec![[0.1; 2]; 5])),
        ..Default::default()
    });
    assert_eq!(plain, track_with(&arm, nodes, &opts, &zero).unwrap());
    assert!(plain.min_clearance.is_none() && plain.nodes[0].clearance.is_none());
}

#[test]
fn each_objective_improves_on_the_paper_loop_and_keeps_the_task() {
    let arm = Arm::paper();
    let nodes = arc21();
    let opts = TrackOptions::default();
    let plain = track(&arm, &nodes, &opts).unwrap();
    check_task_and_limits(&arm, &plain, &opts, "plain");
    let run = |o: Objectives, what: &str| {
        let r = track_with(&arm, &nodes, &opts, &with_objectives(o)).unwrap();
        check_task_and_limits(&arm, &r, &opts, what);
        r
    };
    // joint limits: further from the limits on average
    let r = run(
        Objectives {
            joint_limits: 1.0,
            ..Default::default()
        },
        "joint_limits",
    );
    let (a, b) = (
        mean(&plain, |n| n.objectives.joint_limits),
        mean(&r, |n| n.objectives.joint_limits),
    );
    assert!(b < a, "joint limits {b} vs plain {a}");
    // posture: closer to a preferred posture
    let preferred = vec![[-0.1, 0.0], [0.0, 0.0], [0.2, 0.0], [0.2, 0.0], [0.0, 0.0]];
    let post = |r: &TrackResult| {
        mean(r, |n| {
            hyperarm::redundancy::objectives::rms_difference(
                n.theta.as_flattened(),
                preferred.as_flattened(),
            )
        })
    };
    let r = run(
        Objectives {
            posture: Some((2.0, preferred.clone())),
            ..Default::default()
        },
        "posture",
    );
    assert!(
        post(&r) < post(&plain),
        "posture {} vs plain {}",
        post(&r),
        post(&plain)
    );
    assert!((r.nodes[3].objectives.posture - post(&r)).abs() < 0.05);
    // manipulability: larger
    let r = run(
        Objectives {
            manipulability: 0.5,
            ..Default::default()
        },
        "manipulability",
    );
    let (a, b) = (
        mean(&plain, |n| n.objectives.manipulability),
        mean(&r, |n| n.objectives.manipulability),
    );
    assert!(b > 1.05 * a, "manipulability {b} vs plain {a}");
    // motion: the least-norm rates of the paper's loop already move the
    // joints least to first order; what the motion objective buys is less
    // motion when other objectives move the arm in the null space
    let moved = |r: &TrackResult| mean(r, |n| n.objectives.motion);
    let jl = run(
        Objectives {
            joint_limits: 1.0,
            ..Default::default()
        },
        "joint_limits",
    );
    let both = run(
        Objectives {
            joint_limits: 1.0,
            motion: 5.0,
            ..Default::default()
        },
        "joint_limits + motion",
    );
    assert!(
        moved(&both) < moved(&jl),
        "{} vs {}",
        moved(&both),
        moved(&jl)
    );
    let only = run(
        Objectives {
            motion: 5.0,
            ..Default::default()
        },
        "motion",
    );
    assert!(
        moved(&only) <= 1.001 * moved(&plain),
        "{} vs {}",
        moved(&only),
        moved(&plain)
    );
}

#[test]
fn strong_objectives_never_leave_the_joint_box() {
    let arm = Arm::paper();
    let nodes = &arc21()[..6];
    let opts = TrackOptions::default();
    // the manipulability pushes joints towards their limits; a posture far
    // outside the box pulls them beyond: the limits stay hard
    let red = with_objectives(Objectives {
        manipulability: 5.0,
        posture: Some((50.0, vec![[0.6, -0.6]; 5])),
        ..Default::default()
    });
    let r = track_with(&arm, nodes, &opts, &red).unwrap();
    assert!(r.all_within_limits);
    for n in &r.nodes {
        for (t, s) in n.theta.iter().zip(arm.segments()) {
            for (k, v) in t.iter().enumerate() {
                assert!(*v >= s.limits.lower[k] && *v <= s.limits.upper[k]);
            }
        }
    }
}

#[test]
fn the_plain_loop_hits_the_wall_the_aware_one_keeps_its_clearance() {
    let arm = Arm::paper();
    let (nodes, red) = slot();
    let opts = TrackOptions::default();
    let plain = track(&arm, &nodes, &opts).unwrap();
    assert!(plain.ok);
    let worst_plain = plain
        .nodes
        .iter()
        .map(|n| independent_clearance(&arm, &n.theta, &red))
        .fold(f64::INFINITY, f64::min);
    assert!(worst_plain < 0.0, "the plain loop collides: {worst_plain}");
    let aware = track_with(&arm, &nodes, &opts, &red).unwrap();
    check_task_and_limits(&arm, &aware, &opts, "aware");
    for (i, n) in aware.nodes.iter().enumerate() {
        let d = independent_clearance(&arm, &n.theta, &red);
        assert!(d >= red.avoidance.clearance, "node {i}: {d}");
        let c = n.clearance.unwrap();
        assert!(
            (c.distance - d).abs() < 1e-9,
            "node {i}: {} vs {d}",
            c.distance
        );
    }
    let m = aware.min_clearance.unwrap();
    assert!(m.distance >= 0.02 && m.distance < 0.03, "{m:?}");
}

/// A far-away sphere and a ball of `radius` at `center`; links 0.02 m thick,
/// 0.01 m clearance.
fn ball_around(center: Vector3<f64>, radius: f64) -> Redundancy {
    Redundancy {
        obstacles: vec![
            Obstacle::sphere([3.0, 3.0, 3.0], 0.1),
            Obstacle::Sphere { center, radius },
        ],
        avoidance: Avoidance {
            link_radius: 0.02,
            clearance: 0.01,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn a_path_through_an_obstacle_fails_with_the_link_and_the_obstacle() {
    let arm = Arm::paper();
    let nodes: Vec<Node> = paper_arc().into_iter().step_by(10).take(6).collect();
    // a ball around node 3's target: the end cannot get there
    let red = ball_around(nodes[3].position, 0.05);
    let r = track_with(&arm, &nodes, &TrackOptions::default(), &red).unwrap();
    assert!(!r.ok);
    let f = r
        .failures
        .iter()
        .find(|f| f.node == 3)
        .expect("node 3 fails");
    let c = f.contact.expect("with the pair");
    assert_eq!(c.obstacle, 1);
    assert!(c.link >= 25, "a distal link: {}", c.link);
    assert!(f.reason.contains("obstacle 1 (sphere)"), "{}", f.reason);
    assert!(
        f.reason.contains(&format!("link {}", c.link)),
        "{}",
        f.reason
    );
    assert!(f.pos_err > 0.01, "held away from the target: {}", f.pos_err);
    // the clearance still holds at every node
    for n in &r.nodes {
        assert!(n.clearance.unwrap().distance >= 0.01 - 1e-9);
    }
}

/// The path of the test above with the ball moved or resized by round-off
/// sized amounts (and a few larger changes): the run depends on the last
/// bits, the clearance at the nodes must not.
#[test]
fn the_clearance_holds_at_every_node_whatever_the_round_off() {
    let arm = Arm::paper();
    let nodes: Vec<Node> = paper_arc().into_iter().step_by(10).take(6).collect();
    let c = nodes[3].position;
    let mut cases: Vec<(Vector3<f64>, f64)> =
        (0..=20).map(|k| (c, 0.05 + 1e-7 * k as f64)).collect();
    for d in [
        [1e-7, 0.0, 0.0],
        [0.0, 1e-7, 0.0],
        [0.0, 0.0, 1e-7],
        [-1e-6, 2e-6, 0.0],
        [1e-4, 0.0, -1e-4],
        [0.0, 0.0, 0.01],
    ] {
        cases.push((c + Vector3::from(d), 0.05));
    }
    cases.push((c, 0.06));
    for (center, radius) in cases {
        let red = ball_around(center, radius);
        let r = track_with(&arm, &nodes, &TrackOptions::default(), &red).unwrap();
        assert!(
            r.failures
                .iter()
                .any(|f| f.node == 3 && f.contact.is_some()),
            "{center:?} {radius}: node 3 fails"
        );
        for (i, n) in r.nodes.iter().enumerate() {
            let d = n.clearance.unwrap().distance;
            assert!(d >= 0.01 - 1e-9, "{center:?} {radius}: node {i} at {d}");
        }
        assert!(
            r.failures.iter().all(|f| !f.reason.contains("contact")),
            "{center:?} {radius}: {:?}",
            r.failures
        );
    }
}

/// `Tracker::step` with `track_with`'s schedule (the objectives off for the
/// approach and on for the first `OBJECTIVE_FRACTION` of each node's steps,
/// the motion reference at each node's start) gives its node angles bit for
/// bit: what a control loop written over the step API relies on.
#[test]
fn a_loop_of_steps_with_the_schedule_is_track_bit_for_bit() {
    use hyperarm::tracking::OBJECTIVE_FRACTION;
    let arm = Arm::paper();
    let nodes = arc21();
    let red = Redundancy {
        obstacles: vec![Obstacle::Sphere {
            center: Vector3::new(0.25, 0.05, 0.25),
            radius: 0.05,
        }],
        ..with_objectives(Objectives {
            joint_limits: 1.0,
            motion: 0.5,
            ..Default::default()
        })
    };
    let options = TrackOptions::default();
    let want = track_with(&arm, &nodes, &options, &red).unwrap();
    let mut tr = Tracker::with_redundancy(&arm, options.clone(), red).unwrap();
    assert!(tr.objectives_active());
    let mut x = tr.initial_state();
    tr.set_motion_reference(&x).unwrap();
    tr.set_objectives_active(false);
    let (steps, converged) = tr.approach(&mut x, &nodes[0]).unwrap();
    assert_eq!((steps, converged), (want.approach_iterations, true));
    let per_node = options.steps_per_node();
    let on = (OBJECTIVE_FRACTION * per_node as f64).ceil() as usize;
    for (node, r) in nodes.iter().zip(&want.nodes) {
        tr.set_motion_reference(&x).unwrap();
        for k in 0..per_node {
            tr.set_objectives_active(k < on);
            tr.step(&mut x, node).unwrap();
        }
        assert_eq!(tr.theta_of(&x).unwrap(), r.theta);
    }
}
