//! Inverse dynamics against the Lagrangian of bodies placed by the existing
//! kinematics (mass matrix from difference Jacobians, its derivatives by
//! differences), at both levels; rest = gravity; virtual work.

use super::reference::{contract, expand, lagrange_torques, mass_matrix, Level};
use crate::common::*;
use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::{Arm, Error, Frame, LinkMass, Payload, StaticsWorkspace};

fn payload() -> Payload {
    Payload {
        mass: 0.4,
        com: Vector3::new(0.01, -0.02, 0.03),
        inertia: Matrix3::new(1e-3, 2e-4, 0.0, 2e-4, 2e-3, -1e-4, 0.0, -1e-4, 1.5e-3),
    }
}

/// Small arms (the references cost O(d^3) kinematics calls) with off-axis
/// centres and full inertias, a tilted base and a sideways gravity.
fn cases() -> Vec<Arm> {
    let link = LinkMass {
        mass: 0.25,
        com: Vector3::new(0.003, -0.004, 0.06),
        inertia: Matrix3::new(3e-4, 1e-5, 2e-5, 1e-5, 2.5e-4, -3e-5, 2e-5, -3e-5, 1e-4),
    };
    let tilted = Frame::new(
        hyperarm::frame::rot_y(0.5) * hyperarm::frame::rot_x(-0.2),
        Vector3::new(0.0, 0.3, 0.1),
    );
    vec![
        uniform_arm(2, 3, 0.1),
        uniform_arm(3, 2, 0.12)
            .with_segment_mass(1, link)
            .unwrap()
            .with_base(tilted)
            .unwrap()
            .with_gravity(Vector3::new(0.5, 2.0, -9.0))
            .unwrap(),
        uniform_arm(1, 1, 0.2).with_segment_mass(0, link).unwrap(),
    ]
}

fn pairs(rng: &mut Rng, n: usize, s: f64) -> Vec<[f64; 2]> {
    random_theta(rng, n, s)
}

fn close(a: &[f64], b: &[f64], rel: f64) {
    let scale = b.iter().fold(1e-6, |m: f64, x| m.max(x.abs()));
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= rel * scale, "{x} vs {y} (scale {scale})");
    }
}

#[test]
fn active_inverse_dynamics_is_the_lagrangian_of_the_coupled_chain() {
    let mut rng = Rng(21);
    for arm in cases() {
        let n = arm.segment_count();
        for _ in 0..2 {
            let (t, td, tdd) = (
                pairs(&mut rng, n, 0.3),
                pairs(&mut rng, n, 2.0),
                pairs(&mut rng, n, 5.0),
            );
            let tau = arm.inverse_dynamics(&t, &td, &tdd, &payload()).unwrap();
            let reference = lagrange_torques(
                &arm,
                &payload(),
                t.as_flattened(),
                td.as_flattened(),
                tdd.as_flattened(),
                Level::Active,
            );
            close(tau.as_flattened(), &reference, 1e-6);
        }
    }
}

#[test]
fn axis_inverse_dynamics_is_the_lagrangian_of_the_full_chain() {
    let mut rng = Rng(22);
    for arm in cases() {
        let n = arm.segment_count();
        let (t, td, tdd) = (
            pairs(&mut rng, n, 0.3),
            pairs(&mut rng, n, 2.0),
            pairs(&mut rng, n, 5.0),
        );
        let tau = arm
            .axis_inverse_dynamics(&t, &td, &tdd, &payload())
            .unwrap();
        let q = arm.expand(&t).unwrap();
        let reference = lagrange_torques(
            &arm,
            &payload(),
            &q,
            &expand(&arm, td.as_flattened()),
            &expand(&arm, tdd.as_flattened()),
            Level::Axes,
        );
        close(&tau, &reference, 1e-6);
        // virtual work: the active torques are C^T of the axis torques
        let active = arm.inverse_dynamics(&t, &td, &tdd, &payload()).unwrap();
        close(active.as_flattened(), &contract(&arm, &tau), 1e-13);
    }
}

#[test]
fn at_rest_inverse_dynamics_is_the_holding_torque_and_accelerations_are_the_mass_matrix() {
    let mut rng = Rng(23);
    let mut arms = cases();
    arms.push(Arm::paper());
    for arm in arms {
        let n = arm.segment_count();
        let t = pairs(&mut rng, n, 0.26);
        let zero = vec![[0.0; 2]; n];
        let p = payload();
        let rest = arm.inverse_dynamics(&t, &zero, &zero, &p).unwrap();
        let g = arm.gravity_torques(&t, &p).unwrap();
        close(rest.as_flattened(), g.as_flattened(), 1e-12);
        let axes = arm.axis_inverse_dynamics(&t, &zero, &zero, &p).unwrap();
        close(&axes, &arm.axis_gravity_torques(&t, &p).unwrap(), 1e-12);
        if n > 3 {
            continue;
        }
        // tau(theta, 0, e_j) - g = column j of M
        let m = mass_matrix(&arm, &p, t.as_flattened(), Level::Active);
        let d = 2 * n;
        for j in 0..d {
            let mut e = vec![[0.0; 2]; n];
            e[j / 2][j % 2] = 1.0;
            let tau = arm.inverse_dynamics(&t, &zero, &e, &p).unwrap();
            let col: Vec<f64> = tau
                .as_flattened()
                .iter()
                .zip(g.as_flattened())
                .map(|(a, b)| a - b)
                .collect();
            let reference: Vec<f64> = (0..d).map(|i| m[i * d + j]).collect();
            close(&col, &reference, 1e-8);
        }
    }
}

#[test]
fn the_workspace_path_repeats_the_allocating_one_bit_for_bit() {
    let arm = Arm::paper();
    let mut rng = Rng(24);
    let mut ws = StaticsWorkspace::new(&arm);
    let mut out = vec![[0.0; 2]; 5];
    let mut axes = vec![0.0; arm.axis_count()];
    for _ in 0..5 {
        let (t, td, tdd) = (
            pairs(&mut rng, 5, 0.26),
            pairs(&mut rng, 5, 1.0),
            pairs(&mut rng, 5, 3.0),
        );
        arm.inverse_dynamics_into(&t, &td, &tdd, &payload(), &mut ws, &mut out)
            .unwrap();
        assert_eq!(
            out,
            arm.inverse_dynamics(&t, &td, &tdd, &payload()).unwrap()
        );
        arm.axis_inverse_dynamics_into(&t, &td, &tdd, &payload(), &mut ws, &mut axes)
            .unwrap();
        assert_eq!(
            axes,
            arm.axis_inverse_dynamics(&t, &td, &tdd, &payload())
                .unwrap()
        );
    }
}

#[test]
fn bad_rates_name_their_field() {
    let arm = Arm::paper();
    let t = [[0.0; 2]; 5];
    let err = arm
        .inverse_dynamics(&t, &t[..3], &t, &Payload::none())
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "theta_dot"));
    let mut bad = t;
    bad[4][0] = f64::INFINITY;
    let err = arm
        .inverse_dynamics(&t, &t, &bad, &Payload::none())
        .unwrap_err();
    assert!(matches!(err, Error::NonFinite { ref field, index: 8, .. } if field == "theta_ddot"));
}
