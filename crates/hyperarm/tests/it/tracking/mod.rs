//! Trajectory tracking (paper section IV, eqs. 13-19) and paths (section V,
//! eqs. 25-27): the paper's claim as a test, measured on the full chain.

mod claim;
mod failures;
mod nodes;
mod options;
mod paper_box;
mod timing;

use hyperarm::tracking::{angle_between, TrackOptions, TrackResult};
use hyperarm::Arm;

/// The paper's claim (section V.B): 0.01 mm and 0.001 deg.
pub(crate) const PAPER_POS: f64 = 1e-5;
pub(crate) const PAPER_DIR_DEG: f64 = 1e-3;

/// Checks a result against the full chain independently of the tracker:
/// every node's figures are recomputed from its theta by `Arm::fk_joints`,
/// `reached` and `ok` must agree with them, and q must map to theta.
pub(crate) fn check_honest(arm: &Arm, r: &TrackResult, opts: &TrackOptions) {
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

pub(crate) fn deg(x: f64) -> f64 {
    x.to_degrees()
}

pub(crate) fn err_text<T: std::fmt::Debug>(r: hyperarm::Result<T>) -> String {
    r.unwrap_err().to_string()
}
