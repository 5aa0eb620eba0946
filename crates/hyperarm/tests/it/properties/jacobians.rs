//! Both Jacobians: finite for any finite input, equal to central
//! differences.

use super::*;

use hyperarm::math::trig::wrap_angle;
use hyperarm::{Arm, Error, Frame, JointLimits, Segment};
use nalgebra::Vector3;
use proptest::prelude::*;
use std::f64::consts::PI;

proptest! {
    #![proptest_config(config(128))]

    /// The equivalent Jacobian matches central differences of fk.
    #[test]
    fn equivalent_jacobian_matches_differences((arm, q) in arm_and_q(6, -3.1..3.1)) {
        let cols = arm.jacobian(&q).unwrap();
        prop_assert_eq!(cols.len(), arm.dof());
        let (err, scale) = jacobian_error(&cols, &q, 1e-6, |x| arm.fk(x).unwrap());
        prop_assert!(err < 1e-6 * scale, "error {err:e} (scale {scale:e})");
    }

    /// The joint Jacobian matches central differences of fk_joints.
    #[test]
    fn joint_jacobian_matches_differences((arm, theta) in arm_and_theta(6, 1.5)) {
        let cols = arm.joint_jacobian(&theta).unwrap();
        let x = flat(&theta);
        let (err, scale) =
            jacobian_error(&cols, &x, 1e-6, |x| arm.fk_joints(&pairs(x)).unwrap());
        prop_assert!(err < 1e-6 * scale, "error {err:e} (scale {scale:e})");
    }

    /// Within the joint limits' box, the two Jacobians move the end point
    /// alike: J_theta = J_q dq/dtheta on the linear rows (chain rule through
    /// the mapping), checked by differences of the mapping.
    #[test]
    fn jacobians_agree_through_the_mapping((arm, theta) in arm_and_theta(5, 0.4)) {
        let q = arm.equivalent(&theta).unwrap();
        // skip near-straight segments, where dq/dtheta is singular
        prop_assume!(q.chunks_exact(2).all(|c| c[1] > 1e-2));
        let jt = arm.joint_jacobian(&theta).unwrap();
        let jq = arm.jacobian(&q).unwrap();
        let h = 1e-7;
        let x = flat(&theta);
        for (c, colt) in jt.iter().enumerate() {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += h;
            xm[c] -= h;
            let qp = arm.equivalent(&pairs(&xp)).unwrap();
            let qm = arm.equivalent(&pairs(&xm)).unwrap();
            let dq: Vec<f64> = qp.iter().zip(&qm).map(|(a, b)| wrap_angle(a - b) / (2.0 * h)).collect();
            for r in 0..3 {
                let v: f64 = jq.iter().zip(&dq).map(|(col, d)| col[r] * d).sum();
                prop_assert!((v - colt[r]).abs() < 1e-5 * (1.0 + colt[r].abs()),
                    "row {r} col {c}: {v} vs {}", colt[r]);
            }
        }
    }

    /// Both Jacobians, fk and the mapping are finite for every finite input
    /// (no panic, no NaN, whatever the magnitude).
    #[test]
    fn finite_inputs_give_finite_outputs(
        arm in arm(4),
        raw in prop::collection::vec(finite(), 16),
    ) {
        let m = arm.dof();
        let x: Vec<f64> = raw.iter().cycle().take(m).copied().collect();
        let f = arm.fk(&x).unwrap();
        prop_assert!(f.rotation.iter().chain(f.translation.iter()).all(|v| v.is_finite()));
        for col in arm.jacobian(&x).unwrap() {
            prop_assert!(col.iter().all(|v| v.is_finite()), "jacobian {col:?} at {x:?}");
        }
        let theta = pairs(&x);
        for col in arm.joint_jacobian(&theta).unwrap() {
            prop_assert!(col.iter().all(|v| v.is_finite()), "joint jacobian {col:?}");
        }
        let t = arm.joint_angles(&x).unwrap();
        prop_assert!(t.as_flattened().iter().all(|v| v.is_finite()));
        let q = arm.equivalent(&theta).unwrap();
        prop_assert!(q.iter().all(|v| v.is_finite() && v.abs() <= PI + 1e-12), "{q:?}");
        let r = arm.fk_joints(&theta).unwrap();
        prop_assert!(r.translation.iter().all(|v| v.is_finite()));
    }

    /// Non-finite or wrongly sized inputs give the matching typed error,
    /// never a panic.
    #[test]
    fn bad_inputs_give_typed_errors(
        arm in arm(4),
        raw in prop::collection::vec(any_float(), 0..12),
    ) {
        let m = arm.dof();
        let res = arm.fk(&raw);
        if raw.len() != m {
            prop_assert!(matches!(res, Err(Error::ShapeMismatch { .. })), "{res:?}");
        } else if let Some(i) = raw.iter().position(|v| !v.is_finite()) {
            prop_assert!(matches!(res, Err(Error::NonFinite { index, .. }) if index == i), "{res:?}");
        } else {
            prop_assert!(res.is_ok());
        }
        for r in [arm.jacobian(&raw).map(|_| ()), arm.joint_angles(&raw).map(|_| ()),
                  arm.segment_frames(&raw).map(|_| ()), arm.fk_chain(&raw).map(|_| ())] {
            if let Err(e) = r {
                prop_assert!(matches!(e, Error::ShapeMismatch { .. } | Error::NonFinite { .. }), "{:?}", e);
                prop_assert!(!e.to_string().is_empty());
            }
        }
        let theta = pairs(&raw);
        for r in [arm.joint_jacobian(&theta).map(|_| ()), arm.equivalent(&theta).map(|_| ()),
                  arm.fk_joints(&theta).map(|_| ()), arm.joint_frames(&theta).map(|_| ()),
                  arm.real_segment_frames(&theta).map(|_| ()), arm.expand(&theta).map(|_| ())] {
            if let Err(e) = r {
                prop_assert!(matches!(e, Error::ShapeMismatch { .. } | Error::NonFinite { .. }), "{:?}", e);
            }
        }
        if theta.len() == arm.segment_count() && theta.as_flattened().iter().all(|v| v.is_finite()) {
            let ok = theta.iter().zip(arm.segments()).all(|(t, s)| s.limits.contains(*t));
            let res = arm.check_limits(&theta);
            prop_assert_eq!(res.is_ok(), ok);
            if let Err(e) = res {
                prop_assert!(matches!(e, Error::JointLimit { .. }), "{:?}", e);
            }
        }
    }

    /// Arm construction from arbitrary floats and sizes: a valid arm or an
    /// InvalidParameter error naming a field, never a panic.
    #[test]
    fn arm_construction_never_panics(
        sizes in prop::collection::vec(0usize..300, 0..6),
        floats in prop::collection::vec(any_float(), 5),
        rot in prop::collection::vec(any_float(), 9),
        identity in any::<bool>(),
    ) {
        let segs: Vec<Segment> = sizes.iter().map(|&n| Segment {
            subsegments: n,
            link_length: floats[0],
            limits: JointLimits { lower: [floats[1], floats[2]], upper: [floats[3], floats[4]] },
        }).collect();
        let base = if identity {
            Frame::identity()
        } else {
            Frame::new(nalgebra::Matrix3::from_row_slice(&rot), Vector3::new(rot[0], rot[4], rot[8]))
        };
        match Arm::new(segs.clone(), base) {
            Ok(arm) => {
                prop_assert!(!segs.is_empty());
                prop_assert_eq!(arm.segment_count(), segs.len());
                prop_assert!(arm.reach().is_finite() || floats[0] > 1e300);
                let f = arm.fk(&vec![0.0; arm.dof()]).unwrap();
                prop_assert!(f.rotation.iter().all(|v| v.is_finite()));
            }
            Err(e) => {
                prop_assert!(matches!(e, Error::InvalidParameter { .. }), "{e:?}");
                prop_assert!(!e.to_string().is_empty());
            }
        }
    }
}
