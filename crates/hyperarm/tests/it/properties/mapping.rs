//! The mapping round trips and the agreement of the two arms.

use super::*;

use hyperarm::math::trig::wrap_angle;
use proptest::prelude::*;
use std::f64::consts::PI;

proptest! {
    #![proptest_config(config(256))]

    /// q -> theta -> q gives back q (beta modulo 2 pi) away from straight
    /// segments, where beta is defined.
    #[test]
    fn round_trip_q_theta_q((arm, q) in arm_and_q(8, 0.01..3.1)) {
        let theta = arm.joint_angles(&q).unwrap();
        let q2 = arm.equivalent(&theta).unwrap();
        for (i, (a, b)) in q.chunks_exact(2).zip(q2.chunks_exact(2)).enumerate() {
            // beta is conditioned like 1 / sin(alpha)
            let tol = 1e-12 * (1.0 + 1.0 / a[1].sin()) * (i + 1) as f64;
            prop_assert!(angle_diff(a[0], b[0]) < tol, "beta_{i}: {} vs {}", a[0], b[0]);
            prop_assert!((a[1] - b[1]).abs() < 1e-12, "alpha_{i}: {} vs {}", a[1], b[1]);
        }
    }

    /// q -> theta -> q keeps every segment frame of the equivalent arm, for
    /// any alpha in [0, pi), straight segments included.
    #[test]
    fn round_trip_q_theta_q_keeps_the_pose((arm, q) in arm_and_q(8, 0.0..3.1)) {
        let q2 = arm.equivalent(&arm.joint_angles(&q).unwrap()).unwrap();
        let a = arm.segment_frames(&q).unwrap();
        let b = arm.segment_frames(&q2).unwrap();
        let s = reach_scale(&arm);
        for (fa, fb) in a.iter().zip(&b) {
            prop_assert!((fa.translation - fb.translation).norm() < 1e-11 * s);
            prop_assert!((fa.z_axis() - fb.z_axis()).norm() < 1e-11);
        }
    }

    /// theta -> q -> theta gives back theta for active angles in (-pi/2, pi/2).
    #[test]
    fn round_trip_theta_q_theta((arm, theta) in arm_and_theta(8, 1.55)) {
        let q = arm.equivalent(&theta).unwrap();
        for qi in q.chunks_exact(2) {
            prop_assert!(qi[0] > -PI && qi[0] <= PI, "beta {} outside (-pi, pi]", qi[0]);
            prop_assert!((0.0..PI).contains(&qi[1]), "alpha {} outside [0, pi)", qi[1]);
        }
        let t2 = arm.joint_angles(&q).unwrap();
        for (i, (a, b)) in theta.iter().zip(&t2).enumerate() {
            for k in 0..2 {
                // theta_2 = asin(.) loses digits near +-pi/2
                let tol = 1e-11 / (1e-3 + theta[i][1].cos());
                prop_assert!((a[k] - b[k]).abs() < tol, "theta[{i}][{k}]: {} vs {}", a[k], b[k]);
            }
        }
    }

    /// The mapped real arm equals the equivalent arm at every segment end
    /// (position and end z-axis), from q.
    #[test]
    fn equivalence_at_every_segment_end_from_q((arm, q) in arm_and_q(8, 0.0..1.5)) {
        let theta = arm.joint_angles(&q).unwrap();
        let eq = arm.segment_frames(&q).unwrap();
        let real = arm.real_segment_frames(&theta).unwrap();
        prop_assert_eq!(eq.len(), arm.segment_count() + 1);
        prop_assert_eq!(real.len(), eq.len());
        let s = reach_scale(&arm);
        for (i, (e, r)) in eq.iter().zip(&real).enumerate() {
            let dp = (e.translation - r.translation).norm();
            let dz = (e.z_axis() - r.z_axis()).norm();
            prop_assert!(dp < 1e-11 * s, "segment end {i}: position differs by {dp:e} m");
            prop_assert!(dz < 1e-11, "segment end {i}: z-axis differs by {dz:e}");
        }
        let fe = arm.fk(&q).unwrap();
        let fr = arm.fk_joints(&theta).unwrap();
        prop_assert!((fe.translation - fr.translation).norm() < 1e-11 * s);
    }

    /// The same from random active angles (q = equivalent(theta)).
    #[test]
    fn equivalence_at_every_segment_end_from_theta((arm, theta) in arm_and_theta(8, 1.5)) {
        let q = arm.equivalent(&theta).unwrap();
        let eq = arm.segment_frames(&q).unwrap();
        let real = arm.real_segment_frames(&theta).unwrap();
        let s = reach_scale(&arm);
        for (i, (e, r)) in eq.iter().zip(&real).enumerate() {
            let dp = (e.translation - r.translation).norm();
            let dz = (e.z_axis() - r.z_axis()).norm();
            prop_assert!(dp < 1e-11 * s, "segment end {i}: position differs by {dp:e} m");
            prop_assert!(dz < 1e-11, "segment end {i}: z-axis differs by {dz:e}");
        }
    }

    /// The three real-arm forward kinematics agree: elementary rotations,
    /// the DH product and the frames of every link; the last link frame is
    /// the end frame.
    #[test]
    fn full_chain_paths_agree((arm, theta) in arm_and_theta(5, 1.5)) {
        let angles = arm.expand(&theta).unwrap();
        prop_assert_eq!(angles.len(), arm.axis_count());
        let a = arm.fk_chain(&angles).unwrap();
        let b = arm.fk_chain_dh(&angles).unwrap();
        let frames = arm.joint_frames(&theta).unwrap();
        prop_assert_eq!(frames.len(), 1 + arm.axis_count() / 2);
        let s = reach_scale(&arm);
        let d = pose_diff(&a, &b);
        prop_assert!(d.iter().all(|x| x.abs() < 1e-11 * s), "fk_chain vs DH: {d:?}");
        prop_assert_eq!(*frames.last().unwrap(), a);
    }

    /// wrap_angle lands in (-pi, pi] and keeps the angle, for every finite input.
    #[test]
    fn wrap_angle_range(x in finite()) {
        let w = wrap_angle(x);
        prop_assert!(w > -PI && w <= PI, "wrap_angle({x:e}) = {w:e}");
        if x.abs() < 1e6 {
            prop_assert!((w.sin() - x.sin()).abs() < 1e-9 && (w.cos() - x.cos()).abs() < 1e-9);
        }
    }
}
