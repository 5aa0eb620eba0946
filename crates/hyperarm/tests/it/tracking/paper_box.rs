//! The paper's box of eq. 29: it lets real joints leave their limits, and
//! the report says so.

use super::*;
use hyperarm::tracking::{track, Limits, RateSolver, SolverCoordinates, TrackOptions};
use hyperarm::{paper_arc, Arm};
use nalgebra::Vector3;
use std::f64::consts::PI;

#[test]
fn eq29_box_lets_real_joints_leave_15_degrees_and_the_report_says_so() {
    // docs/tracking.md, "The paper scenario: figures": the paper's (beta, alpha) loop with the eq. 29 box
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
