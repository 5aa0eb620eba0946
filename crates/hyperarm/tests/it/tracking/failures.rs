//! Failures that say why: out of reach, opposite directions, the
//! direction deviation at its edges.

use super::*;
use crate::common::*;
use hyperarm::paths::{rodrigues, Node};
use hyperarm::tracking::{
    angle_between, direction_deviation, orientation_deviation, perpendicular_axis, track,
    TrackOptions, Tracker,
};
use hyperarm::{paper_arc, Arm};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::time::{Duration, Instant};

#[test]
fn a_target_beyond_reach_by_less_than_the_tolerance_is_reached_and_ok() {
    // the straight arm ends 3 m up; a target 0.5 um further is within
    // tol_pos = 1 um of it: reached, and so no failure says otherwise
    let arm = Arm::paper();
    let opts = TrackOptions::default();
    for beyond in [0.0, 5e-7, 9e-7] {
        let node = Node::new(Vector3::new(0.0, 0.0, arm.reach() + beyond), Vector3::z()).unwrap();
        let r = track(&arm, &[node, node], &opts).unwrap();
        check_honest(&arm, &r, &opts);
        assert!(r.nodes.iter().all(|n| n.reached), "{beyond:e}");
        assert!(
            r.ok && r.failures.is_empty(),
            "{beyond:e}: {:?}",
            r.failures
        );
    }
}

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
