//! Targets out of reach come back `ok = false` with the reason a user can
//! act on, and bad input is refused with the argument named.

use crate::common::uniform_arm;
use hyperarm::nalgebra::Vector3;
use hyperarm::reach::{IkFailure, IkOptions, IkTarget, Workspace, WorkspaceOptions};
use hyperarm::{ik_many, Arm, IkSolver};
use std::sync::Arc;

#[test]
fn a_target_beyond_the_reach_says_how_far_it_is() {
    let arm = Arm::paper();
    let t = IkTarget::pointing(Vector3::new(0.0, 1.0, 3.5), Vector3::z()).unwrap();
    let r = arm.ik(&t, &IkOptions::default()).unwrap();
    assert!(!r.ok);
    let Some(IkFailure::BeyondReach { distance, reach }) = r.reason else {
        panic!("{:?}", r.reason);
    };
    assert!((distance - (1.0f64 + 3.5 * 3.5).sqrt()).abs() < 1e-12);
    assert!((reach - arm.reach()).abs() < 1e-12);
    assert!(r.reason.unwrap().to_string().contains("beyond reach"));
    // the configuration reported is within the limits
    for (th, s) in r.theta.iter().zip(arm.segments()) {
        assert!(s.limits.contains(*th));
    }
}

#[test]
fn a_target_within_the_reach_but_outside_the_limits_gives_the_nearest_point() {
    // below the base of a short arm: within its 1.2 m but beyond what
    // 4 x 15 deg per segment can bend to
    let arm = uniform_arm(3, 4, 0.1);
    let p = Vector3::new(0.0, 0.0, -0.6);
    let t = IkTarget::position_only(p).unwrap();
    let r = arm.ik(&t, &IkOptions::default()).unwrap();
    assert!(!r.ok);
    let Some(IkFailure::OutsideWorkspace { distance, nearest }) = r.reason else {
        panic!("{:?}", r.reason);
    };
    let nearest = Vector3::from(nearest);
    assert!((nearest - p).norm() - distance < 1e-9);
    assert!(distance > 0.1, "{distance}");
    // the nearest point is the end of the reported configuration
    let f = arm.fk_joints(&r.theta).unwrap();
    assert!((f.translation - nearest).norm() < 1e-9);
    // a map of the arm does not hold the target and agrees on the reason
    let w = Workspace::build(
        &arm,
        0.02,
        &WorkspaceOptions {
            samples: 1 << 20,
            ..WorkspaceOptions::default()
        },
    )
    .unwrap();
    assert!(!w.contains(&p));
    let mut solver = IkSolver::new(&arm, IkOptions::default()).unwrap();
    solver.set_workspace(Some(Arc::new(w))).unwrap();
    let r2 = solver.solve(&t);
    let Some(IkFailure::OutsideWorkspace { distance: d2, .. }) = r2.reason else {
        panic!("{:?}", r2.reason);
    };
    assert!(d2 <= distance + 1e-12);
}

#[test]
fn a_reachable_position_with_an_unreachable_direction_gives_the_closest() {
    // near the end of the straight arm the arm is nearly straight: pointing
    // sideways there is impossible
    let arm = Arm::paper();
    let p = Vector3::new(0.0, 0.0, 0.999 * arm.reach());
    for t in [
        IkTarget::pointing(p, Vector3::x()).unwrap(),
        IkTarget::pose(&hyperarm::Frame::new(
            *hyperarm::nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), 1.2).matrix(),
            p,
        ))
        .unwrap(),
    ] {
        let o = IkOptions::default();
        let r = arm.ik(&t, &o).unwrap();
        assert!(!r.ok);
        let Some(IkFailure::DirectionUnreachable { angle, pose }) = r.reason else {
            panic!("{:?}", r.reason);
        };
        assert_eq!(pose, t.rows() == 6);
        // the configuration reported reaches the position, at that angle
        assert!(r.pos_err <= o.tol_pos, "{}", r.pos_err);
        assert!((r.dir_err - angle).abs() < 1e-9);
        assert!(angle > 0.5, "{angle}");
    }
}

#[test]
fn unreachable_targets_never_come_back_ok() {
    let arm = Arm::paper();
    let far = [4.0, 5.0, 10.0].map(|z| IkTarget::position_only(Vector3::new(0.0, 0.0, z)).unwrap());
    for r in ik_many(&arm, &far, &IkOptions::default()).unwrap() {
        assert!(!r.ok);
        assert_eq!(r.reason.unwrap().kind(), "beyond_reach");
    }
}

#[test]
fn the_diagnosis_can_be_turned_off() {
    let arm = uniform_arm(3, 4, 0.1);
    let t = IkTarget::position_only(Vector3::new(0.0, 0.0, -0.6)).unwrap();
    let o = IkOptions {
        diagnose: false,
        max_restarts: 3,
        ..IkOptions::default()
    };
    let r = arm.ik(&t, &o).unwrap();
    let Some(IkFailure::NotConverged { attempts, .. }) = r.reason else {
        panic!("{:?}", r.reason);
    };
    assert_eq!(attempts, 4);
    assert_eq!(r.restarts, 3);
}

#[test]
fn bad_options_and_targets_name_the_argument() {
    let arm = Arm::paper();
    let cases: Vec<(IkOptions, &str)> = vec![
        (
            IkOptions {
                tol_pos: 0.0,
                ..IkOptions::default()
            },
            "tol_pos",
        ),
        (
            IkOptions {
                tol_dir: f64::NAN,
                ..IkOptions::default()
            },
            "tol_dir",
        ),
        (
            IkOptions {
                max_iterations: 0,
                ..IkOptions::default()
            },
            "max_iterations",
        ),
        (
            IkOptions {
                seed_poses: 0,
                ..IkOptions::default()
            },
            "seed_poses",
        ),
        (
            IkOptions {
                time_limit: Some(-1.0),
                ..IkOptions::default()
            },
            "time_limit",
        ),
        (
            IkOptions {
                seed: Some(vec![[0.0; 2]; 3]),
                ..IkOptions::default()
            },
            "seed",
        ),
        (
            IkOptions {
                seed: Some(vec![[f64::INFINITY, 0.0]; 5]),
                ..IkOptions::default()
            },
            "seed",
        ),
    ];
    let t = IkTarget::position_only(Vector3::new(0.1, 0.0, 2.0)).unwrap();
    for (o, name) in cases {
        let e = arm.ik(&t, &o).unwrap_err().to_string();
        assert!(e.contains(name), "{name}: {e}");
    }
    let mut solver = IkSolver::new(&arm, IkOptions::default()).unwrap();
    let e = solver
        .solve_from(&t, &[[0.0; 2]; 2])
        .unwrap_err()
        .to_string();
    assert!(e.contains("seed"), "{e}");
    for e in [
        IkTarget::position_only(Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err(),
        IkTarget::pointing(Vector3::zeros(), Vector3::zeros()).unwrap_err(),
        IkTarget::pointing(Vector3::zeros(), Vector3::new(0.0, f64::INFINITY, 0.0)).unwrap_err(),
    ] {
        assert!(e.to_string().contains("target."), "{e}");
    }
}

#[test]
fn a_map_of_another_arm_is_refused() {
    let w = Workspace::build(
        &uniform_arm(2, 3, 0.1),
        0.05,
        &WorkspaceOptions {
            samples: 1 << 16,
            ..WorkspaceOptions::default()
        },
    )
    .unwrap();
    let mut solver = IkSolver::new(&Arm::paper(), IkOptions::default()).unwrap();
    let e = solver
        .set_workspace(Some(Arc::new(w)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("workspace"), "{e}");
}

#[test]
fn a_raised_stop_flag_interrupts_before_any_work() {
    use std::sync::atomic::AtomicBool;
    let arm = Arm::paper();
    let solver = IkSolver::new(&arm, IkOptions::default()).unwrap();
    let t = [IkTarget::position_only(Vector3::new(0.1, 0.0, 2.0)).unwrap(); 4];
    let stop = AtomicBool::new(true);
    let e = solver.solve_many_until(&t, &stop).unwrap_err();
    assert!(
        matches!(
            e,
            hyperarm::Error::Interrupted {
                nodes_done: 0,
                nodes: 4
            }
        ),
        "{e}"
    );
    let ok = solver
        .solve_many_until(&t, &AtomicBool::new(false))
        .unwrap();
    assert!(ok.iter().all(|r| r.ok));
    let w = Workspace::build_until(&arm, 0.1, &WorkspaceOptions::default(), &stop);
    assert!(matches!(
        w,
        Err(hyperarm::Error::Interrupted { nodes_done: 0, .. })
    ));
}
