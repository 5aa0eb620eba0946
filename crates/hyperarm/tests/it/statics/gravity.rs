//! Gravity torques against the gradient of the potential energy of bodies
//! placed by the existing kinematics, at both levels; virtual work; batches;
//! closed forms.

use super::reference::{contract, potential, potential_gradient, Level};
use crate::common::*;
use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::{Arm, Error, Frame, LinkMass, Payload, StaticsWorkspace};

/// Arms of several shapes with non-default masses, payloads and bases.
fn cases() -> Vec<(Arm, Payload)> {
    let paper = Arm::paper();
    let tilted = Frame::new(
        hyperarm::frame::rot_x(0.7) * hyperarm::frame::rot_z(0.3),
        Vector3::new(0.2, -0.1, 0.5),
    );
    let odd = uniform_arm(3, 5, 0.05).with_base(tilted).unwrap();
    let odd = odd
        .with_segment_mass(
            1,
            LinkMass {
                mass: 0.3,
                com: Vector3::new(0.004, -0.003, 0.02),
                inertia: Matrix3::new(2e-4, 1e-5, -2e-5, 1e-5, 3e-4, 3e-5, -2e-5, 3e-5, 1.5e-4),
            },
        )
        .unwrap()
        .with_gravity(Vector3::new(1.0, -2.0, -9.0))
        .unwrap();
    let payload = Payload {
        mass: 0.7,
        com: Vector3::new(0.01, 0.02, 0.03),
        inertia: Matrix3::new(1e-3, 1e-4, 0.0, 1e-4, 2e-3, 0.0, 0.0, 0.0, 1.5e-3),
    };
    vec![
        (paper.clone(), Payload::none()),
        (paper, Payload::point(0.5, Vector3::new(0.0, 0.03, 0.05))),
        (
            uniform_arm(1, 1, 0.1),
            Payload::point(1.0, Vector3::zeros()),
        ),
        (odd, payload),
        (uniform_arm(2, 4, 0.2), payload),
    ]
}

fn flat(theta: &[[f64; 2]]) -> Vec<f64> {
    theta.as_flattened().to_vec()
}

#[test]
fn active_torques_are_the_gradient_of_the_potential() {
    let mut rng = Rng(11);
    for (arm, payload) in cases() {
        for _ in 0..5 {
            let theta = random_theta(&mut rng, arm.segment_count(), 0.26);
            let tau = arm.gravity_torques(&theta, &payload).unwrap();
            let reference = potential_gradient(&arm, &payload, &flat(&theta), Level::Active);
            let scale = reference.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
            for (a, b) in tau.as_flattened().iter().zip(&reference) {
                assert!((a - b).abs() <= 1e-8 * scale, "{a} vs {b} (scale {scale})");
            }
        }
    }
}

#[test]
fn axis_torques_are_the_gradient_of_the_potential() {
    let mut rng = Rng(12);
    for (arm, payload) in cases() {
        for _ in 0..3 {
            let theta = random_theta(&mut rng, arm.segment_count(), 0.26);
            let tau = arm.axis_gravity_torques(&theta, &payload).unwrap();
            let q = arm.expand(&theta).unwrap();
            let reference = potential_gradient(&arm, &payload, &q, Level::Axes);
            let scale = reference.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
            for (a, b) in tau.iter().zip(&reference) {
                assert!((a - b).abs() <= 1e-8 * scale, "{a} vs {b}");
            }
        }
    }
}

#[test]
fn active_torques_are_the_coupling_transpose_of_the_axis_torques() {
    let mut rng = Rng(13);
    for (arm, payload) in cases() {
        let theta = random_theta(&mut rng, arm.segment_count(), 0.26);
        let axes = arm.axis_gravity_torques(&theta, &payload).unwrap();
        let active = arm.gravity_torques(&theta, &payload).unwrap();
        let scale = axes.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
        for (a, b) in active.as_flattened().iter().zip(contract(&arm, &axes)) {
            assert!((a - b).abs() <= 1e-13 * scale * arm.axis_count() as f64);
        }
    }
}

#[test]
fn the_potential_energy_and_centre_of_mass_match_the_placed_bodies() {
    let mut rng = Rng(14);
    for (arm, payload) in cases() {
        let theta = random_theta(&mut rng, arm.segment_count(), 0.26);
        let v = arm.potential_energy(&theta, &payload).unwrap();
        let reference = potential(&arm, &payload, &flat(&theta), Level::Active);
        assert!((v - reference).abs() <= 1e-12 * reference.abs().max(1.0));
        let c = arm.centre_of_mass(&theta, &payload).unwrap();
        let m = arm.total_mass(&payload);
        let g = arm.mass_model().gravity;
        assert!((-m * g.dot(&c) - reference).abs() <= 1e-12 * reference.abs().max(1.0));
    }
}

#[test]
fn a_point_payload_on_a_massless_arm_gives_the_lever_arm_torque() {
    // one joint, link L, a mass at the end: pitch by t holds m g L sin(t)
    // (gravity pulls the bent link further, so the holding torque opposes it)
    let l = 0.3;
    let arm = uniform_arm(1, 1, l)
        .with_segment_mass(0, LinkMass::massless())
        .unwrap();
    let (m, g) = (2.0, 9.81);
    for t in [-0.4, -0.1, 0.0, 0.2, 0.5] {
        let tau = arm
            .gravity_torques(&[[t, 0.0]], &Payload::point(m, Vector3::zeros()))
            .unwrap();
        assert!((tau[0][0] - (-m * g * l * t.sin())).abs() < 1e-12);
        assert!(tau[0][1].abs() < 1e-12);
    }
}

#[test]
fn straight_upright_arm_needs_no_torque_and_zero_gravity_none_anywhere() {
    let arm = Arm::paper();
    let p = Payload::point(1.0, Vector3::zeros());
    let tau = arm.gravity_torques(&[[0.0; 2]; 5], &p).unwrap();
    assert!(tau.as_flattened().iter().all(|t| t.abs() < 1e-12));
    let free = arm.with_gravity(Vector3::zeros()).unwrap();
    let mut rng = Rng(15);
    let theta = random_theta(&mut rng, 5, 0.26);
    let tau = free.gravity_torques(&theta, &p).unwrap();
    assert!(tau.as_flattened().iter().all(|&t| t == 0.0));
}

#[test]
fn torques_scale_with_gravity_and_do_not_depend_on_where_the_base_is() {
    let arm = Arm::paper();
    let mut rng = Rng(16);
    let theta = random_theta(&mut rng, 5, 0.26);
    let p = Payload::point(0.3, Vector3::new(0.01, 0.0, 0.0));
    let tau = arm.gravity_torques(&theta, &p).unwrap();
    let double = arm
        .with_gravity(arm.mass_model().gravity * 2.0)
        .unwrap()
        .gravity_torques(&theta, &p)
        .unwrap();
    let far = arm
        .with_base(Frame::new(
            Matrix3::identity(),
            Vector3::new(1e5, -3e5, 2e4),
        ))
        .unwrap()
        .gravity_torques(&theta, &p)
        .unwrap();
    for ((a, b), c) in tau
        .as_flattened()
        .iter()
        .zip(double.as_flattened())
        .zip(far.as_flattened())
    {
        assert!((2.0 * a - b).abs() <= 1e-12 * a.abs().max(1.0));
        assert!((a - c).abs() <= 1e-12 * a.abs().max(1.0));
    }
}

#[test]
fn the_batch_gives_the_single_calls_bit_for_bit_and_repeats() {
    let mut rng = Rng(17);
    for (arm, payload) in cases() {
        let n = arm.segment_count();
        let k = 37;
        let thetas: Vec<[f64; 2]> = (0..k)
            .flat_map(|_| random_theta(&mut rng, n, 0.26))
            .collect();
        let mut out = vec![[0.0; 2]; k * n];
        arm.gravity_torques_many(&thetas, &payload, &mut out)
            .unwrap();
        let mut axes = vec![0.0; k * arm.axis_count()];
        arm.axis_gravity_torques_many(&thetas, &payload, &mut axes)
            .unwrap();
        let mut ws = StaticsWorkspace::new(&arm);
        let mut one = vec![[0.0; 2]; n];
        for (i, t) in thetas.chunks_exact(n).enumerate() {
            arm.gravity_torques_into(t, &payload, &mut ws, &mut one)
                .unwrap();
            assert_eq!(one.as_slice(), &out[i * n..(i + 1) * n]);
            assert_eq!(one, arm.gravity_torques(t, &payload).unwrap());
            let a = arm.axis_gravity_torques(t, &payload).unwrap();
            assert_eq!(a.as_slice(), &axes[i * a.len()..(i + 1) * a.len()]);
        }
        let mut again = vec![[0.0; 2]; k * n];
        arm.gravity_torques_many(&thetas, &payload, &mut again)
            .unwrap();
        assert_eq!(out, again);
    }
}

#[test]
fn bad_inputs_name_the_field_the_value_and_the_rule() {
    let arm = Arm::paper();
    let theta = [[0.0; 2]; 5];
    let err = arm
        .gravity_torques(&theta[..4], &Payload::none())
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "theta"));
    let mut bad = theta;
    bad[2][1] = f64::NAN;
    let err = arm.gravity_torques(&bad, &Payload::none()).unwrap_err();
    assert!(matches!(err, Error::NonFinite { ref field, index: 5, .. } if field == "theta"));
    let err = arm
        .gravity_torques(&theta, &Payload::point(f64::INFINITY, Vector3::zeros()))
        .unwrap_err();
    assert!(
        err.to_string().starts_with("payload.mass must be finite"),
        "{err}"
    );
    let err = arm
        .gravity_torques(
            &theta,
            &Payload::point(1.0, Vector3::new(0.0, f64::NAN, 0.0)),
        )
        .unwrap_err();
    assert!(
        err.to_string().starts_with("payload.com[1] must be finite"),
        "{err}"
    );
    // a workspace of another arm, an output of the wrong size
    let mut ws = StaticsWorkspace::new(&uniform_arm(2, 3, 0.1));
    let mut out = [[0.0; 2]; 5];
    let err = arm
        .gravity_torques_into(&theta, &Payload::none(), &mut ws, &mut out)
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "workspace"));
    let mut ws = StaticsWorkspace::new(&arm);
    let mut out = [[0.0; 2]; 4];
    let err = arm
        .gravity_torques_into(&theta, &Payload::none(), &mut ws, &mut out)
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "out"));
    let mut out = vec![[0.0; 2]; 10];
    let err = arm
        .gravity_torques_many(&[[0.0; 2]; 7], &Payload::none(), &mut out)
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "theta"));
    let err = arm
        .gravity_torques_many(&[[0.0; 2]; 10], &Payload::none(), &mut out[..9])
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "out"));
}
