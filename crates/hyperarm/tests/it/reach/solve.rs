//! Inverse kinematics of reachable targets: targets made from random joint
//! angles within the limits, solved and verified on the full chain.

use crate::common::{random_theta, uniform_arm, Rng};
use hyperarm::reach::{IkOptions, IkSolver, IkTarget};
use hyperarm::{ik_many, Arm, Frame};

const LIMIT: f64 = 0.261_799_387_799_149_4; // 15 deg

/// `count` targets of `rows` rows from random angles of `arm`.
fn targets(arm: &Arm, rows: usize, count: usize, seed: u64) -> Vec<IkTarget> {
    let mut rng = Rng(seed);
    (0..count)
        .map(|_| {
            let th = random_theta(&mut rng, arm.segment_count(), LIMIT);
            let f = arm.fk_joints(&th).unwrap();
            match rows {
                3 => IkTarget::position_only(f.translation).unwrap(),
                5 => IkTarget::pointing(f.translation, f.z_axis()).unwrap(),
                _ => IkTarget::pose(&f).unwrap(),
            }
        })
        .collect()
}

/// Checks a solution on the full chain, independently of the result's
/// own figures.
fn check(arm: &Arm, t: &IkTarget, theta: &[[f64; 2]], o: &IkOptions) {
    for (th, s) in theta.iter().zip(arm.segments()) {
        assert!(s.limits.contains(*th), "outside the limits: {th:?}");
    }
    let f: Frame = arm.fk_joints(theta).unwrap();
    assert!((f.translation - t.position()).norm() <= o.tol_pos);
    match t.orientation() {
        hyperarm::reach::Orientation::Direction(a) => {
            let c = f.z_axis().dot(a).clamp(-1.0, 1.0);
            assert!(c.acos() <= o.tol_dir * 1.000_001, "{}", c.acos());
        }
        hyperarm::reach::Orientation::Rotation(r) => {
            let d = r * f.rotation.transpose();
            let c = ((d.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
            assert!(c.acos() <= o.tol_dir * 1.01, "{}", c.acos());
        }
        hyperarm::reach::Orientation::Free => {}
    }
}

/// Solve rate of `arm` on `count` targets of `rows` rows; every `ok`
/// checked.
fn rate(arm: &Arm, rows: usize, count: usize, seed: u64) -> f64 {
    let o = IkOptions::default();
    let ts = targets(arm, rows, count, seed);
    let rs = ik_many(arm, &ts, &o).unwrap();
    let mut ok = 0;
    for (t, r) in ts.iter().zip(&rs) {
        if r.ok {
            ok += 1;
            assert!(r.reason.is_none());
            check(arm, t, &r.theta, &o);
        } else {
            assert!(r.reason.is_some());
        }
    }
    ok as f64 / count as f64
}

#[test]
fn the_fifty_random_targets_of_the_paper_arm_are_all_solved() {
    let arm = Arm::paper();
    for rows in [3, 5] {
        assert_eq!(rate(&arm, rows, 50, 0x50_0001), 1.0, "rows {rows}");
    }
}

#[test]
fn the_paper_arm_solves_at_least_99_percent_of_a_larger_set() {
    let arm = Arm::paper();
    for rows in [3, 5, 6] {
        let r = rate(&arm, rows, 400, 0x5eed_0002 + rows as u64);
        assert!(r >= 0.99, "rows {rows}: {r}");
    }
}

#[test]
fn short_and_long_arms_are_solved() {
    for (arm, rows) in [
        (uniform_arm(3, 4, 0.1), 3),
        (uniform_arm(3, 4, 0.1), 5),
        (uniform_arm(10, 6, 0.05), 5),
    ] {
        let r = rate(&arm, rows, 200, 0x5eed_0003);
        assert!(
            r >= 0.99,
            "{} segments rows {rows}: {r}",
            arm.segment_count()
        );
    }
}

#[test]
fn solves_are_deterministic_and_match_ik_many() {
    let arm = Arm::paper();
    let o = IkOptions::default();
    let ts = targets(&arm, 5, 24, 0x5eed_0004);
    let many = ik_many(&arm, &ts, &o).unwrap();
    let mut solver = IkSolver::new(&arm, o.clone()).unwrap();
    for (t, m) in ts.iter().zip(&many) {
        let a = solver.solve(t);
        let b = arm.ik(t, &o).unwrap();
        for r in [&a, &b] {
            assert_eq!(r.theta, m.theta);
            assert_eq!(r.ok, m.ok);
            assert_eq!(r.iterations, m.iterations);
            assert_eq!(r.restarts, m.restarts);
        }
    }
}

#[test]
fn a_warm_start_at_the_solution_takes_no_iteration() {
    let arm = Arm::paper();
    let mut rng = Rng(0x5eed_0005);
    let th = random_theta(&mut rng, 5, LIMIT);
    let f = arm.fk_joints(&th).unwrap();
    let t = IkTarget::pointing(f.translation, f.z_axis()).unwrap();
    let mut solver = IkSolver::new(&arm, IkOptions::default()).unwrap();
    let r = solver.solve_from(&t, &th).unwrap();
    assert!(r.ok);
    assert_eq!(r.iterations, 0);
    assert_eq!(r.restarts, 0);
    // the same seed through the options
    let o = IkOptions {
        seed: Some(th.clone()),
        ..IkOptions::default()
    };
    let r = arm.ik(&t, &o).unwrap();
    assert!(r.ok && r.iterations == 0);
}

#[test]
fn equivalent_coordinates_match_theta() {
    let arm = Arm::paper();
    let t = targets(&arm, 5, 1, 0x5eed_0006)[0];
    let r = arm.ik(&t, &IkOptions::default()).unwrap();
    assert!(r.ok);
    assert_eq!(r.q, arm.equivalent(&r.theta).unwrap());
}
