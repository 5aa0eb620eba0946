//! Property tests (issue 7): random arms (N, n_i, link lengths, limits, base),
//! random configurations, and arbitrary floats.
//!
//! - the mapping round trips `q -> theta -> q` and `theta -> q -> theta`;
//! - the equivalent and the real arm agree at every segment end;
//! - both Jacobians are finite for any finite input and match central
//!   differences;
//! - the cable model: rest lengths, the Jacobian, the coupling structure, the
//!   inverse, and no panic on any routing;
//! - no panic, and a typed error or a finite result, on arbitrary floats.
//!
//! The case count is modest for the default run; `PROPTEST_CASES=N` raises
//! it and `PROPTEST_RNG_SEED=S` explores other seeds (default: a fixed seed,
//! so that CI is reproducible). See docs/errors.md.
#![allow(clippy::unwrap_used)]

use hyperarm::cables::{CableModel, CableRouting, CableSolveOptions, SegmentRouting};
use hyperarm::math::trig::wrap_angle;
use hyperarm::{Arm, Error, Frame, JointLimits, Segment};
use nalgebra::{Rotation3, Unit, Vector3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Default seed of the runs (fixed for reproducible CI).
const SEED: u64 = 0x6879_7065_7261_726d;

fn config(cases: u32) -> ProptestConfig {
    let env_cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok());
    let rng_seed = match std::env::var("PROPTEST_RNG_SEED") {
        Ok(s) if s == "random" => RngSeed::Random,
        Ok(s) => s
            .parse()
            .map(RngSeed::Fixed)
            .unwrap_or(RngSeed::Fixed(SEED)),
        Err(_) => RngSeed::Fixed(SEED),
    };
    ProptestConfig {
        cases: env_cases.unwrap_or(cases),
        failure_persistence: None,
        rng_seed,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------- strategies

fn limits() -> impl Strategy<Value = JointLimits> {
    let axis = (-1.5f64..1.5, -1.5f64..1.5).prop_map(|(a, b)| (a.min(b), a.max(b)));
    (axis.clone(), axis).prop_map(|((l0, u0), (l1, u1))| JointLimits {
        lower: [l0, l1],
        upper: [u0, u1],
    })
}

fn segment() -> impl Strategy<Value = Segment> {
    (1usize..=9, 0.01f64..1.0, limits()).prop_map(|(subsegments, link_length, limits)| Segment {
        subsegments,
        link_length,
        limits,
    })
}

fn base() -> impl Strategy<Value = Frame> {
    let v = || -1.0f64..1.0;
    (
        (v(), v(), v()),
        -PI..PI,
        (-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0),
        any::<bool>(),
    )
        .prop_map(|((x, y, z), angle, (tx, ty, tz), identity)| {
            if identity {
                return Frame::identity();
            }
            let axis = Vector3::new(x, y, z);
            let axis = if axis.norm() < 1e-3 {
                Vector3::z_axis()
            } else {
                Unit::new_normalize(axis)
            };
            Frame::new(
                Rotation3::from_axis_angle(&axis, angle).into_inner(),
                Vector3::new(tx, ty, tz),
            )
        })
}

/// A random valid arm of 1..=max_segments segments.
fn arm(max_segments: usize) -> impl Strategy<Value = Arm> {
    (prop::collection::vec(segment(), 1..=max_segments), base())
        .prop_map(|(segs, base)| Arm::new(segs, base).unwrap())
}

/// An arm with `2N` equivalent coordinates: beta in (-pi, pi), alpha in `alpha`.
fn arm_and_q(
    max_segments: usize,
    alpha: std::ops::Range<f64>,
) -> impl Strategy<Value = (Arm, Vec<f64>)> {
    arm(max_segments).prop_flat_map(move |arm| {
        let n = arm.segment_count();
        let q = prop::collection::vec((-PI..PI, alpha.clone()), n).prop_map(|v| {
            v.into_iter()
                .flat_map(|(b, a)| [b, a])
                .collect::<Vec<f64>>()
        });
        (Just(arm), q)
    })
}

/// An arm with N active pairs in (-bound, bound).
fn arm_and_theta(max_segments: usize, bound: f64) -> impl Strategy<Value = (Arm, Vec<[f64; 2]>)> {
    arm(max_segments).prop_flat_map(move |arm| {
        let n = arm.segment_count();
        let theta =
            prop::collection::vec((-bound..bound, -bound..bound).prop_map(|(a, b)| [a, b]), n);
        (Just(arm), theta)
    })
}

/// Any finite double, with the special ones (0, -0, subnormals, extremes)
/// over-represented.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => prop::num::f64::NORMAL | prop::num::f64::ZERO | prop::num::f64::SUBNORMAL,
        2 => -10.0f64..10.0,
        1 => prop::sample::select(vec![
            0.0, -0.0, PI, -PI, TAU, -TAU, FRAC_PI_2, -FRAC_PI_2, 1e-300, f64::MAX,
            f64::MIN, f64::EPSILON, 1e15, -1e15, 2.0 * TAU, 100.0 * TAU,
        ]),
    ]
}

/// Any double at all: finite, NaN or infinite.
fn any_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => finite(),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

// ------------------------------------------------------------------ helpers

fn reach_scale(arm: &Arm) -> f64 {
    1.0 + arm.reach() + arm.base().translation.norm()
}

fn angle_diff(a: f64, b: f64) -> f64 {
    wrap_angle(a - b).abs()
}

/// Position and rotation difference of two frames (rotation as the
/// axis-angle vector of `a R_b^T`, small-angle form).
fn pose_diff(a: &Frame, b: &Frame) -> [f64; 6] {
    let dp = a.translation - b.translation;
    let dr = a.rotation * b.rotation.transpose();
    [
        dp[0],
        dp[1],
        dp[2],
        0.5 * (dr[(2, 1)] - dr[(1, 2)]),
        0.5 * (dr[(0, 2)] - dr[(2, 0)]),
        0.5 * (dr[(1, 0)] - dr[(0, 1)]),
    ]
}

/// Largest |jac - central difference| over all entries, with step `h`.
fn jacobian_error(
    cols: &[[f64; 6]],
    x: &[f64],
    h: f64,
    fk: impl Fn(&[f64]) -> Frame,
) -> (f64, f64) {
    let mut worst = 0.0f64;
    let mut scale = 1.0f64;
    for (c, col) in cols.iter().enumerate() {
        let mut xp = x.to_vec();
        let mut xm = x.to_vec();
        xp[c] += h;
        xm[c] -= h;
        let d = pose_diff(&fk(&xp), &fk(&xm));
        for r in 0..6 {
            worst = worst.max((col[r] - d[r] / (2.0 * h)).abs());
            scale = scale.max(col[r].abs());
        }
    }
    (worst, scale)
}

fn flat(theta: &[[f64; 2]]) -> Vec<f64> {
    theta.as_flattened().to_vec()
}

fn pairs(x: &[f64]) -> Vec<[f64; 2]> {
    x.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
}

// ----------------------------------------------------------------- mapping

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

// ---------------------------------------------------------------- Jacobians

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

// ------------------------------------------------------------------- cables

fn routing_for(arm: &Arm, k: usize, r: f64, h: (f64, f64), spread: bool) -> CableRouting {
    let mut routing = CableRouting::with_cables(arm, k);
    let lmin = arm
        .segments()
        .iter()
        .map(|s| s.link_length)
        .fold(f64::INFINITY, f64::min);
    for s in routing.segments.iter_mut() {
        s.hole_radius = r * lmin;
        s.h1 = h.0 * lmin;
        s.h2 = h.1 * lmin;
    }
    if !spread {
        // every segment with its own radius instead of its own angle
        for (i, s) in routing.segments.iter_mut().enumerate() {
            s.offset = 0.0;
            s.hole_radius = r * lmin * (1.0 + 0.1 * i as f64);
        }
    }
    routing
}

fn cable_model(max_segments: usize) -> impl Strategy<Value = CableModel> {
    (
        arm(max_segments),
        3usize..=6,
        0.05f64..0.4,
        0.02f64..0.2,
        0.02f64..0.2,
        any::<bool>(),
    )
        .prop_map(|(arm, k, r, h1, h2, spread)| {
            CableModel::new(&arm, routing_for(&arm, k, r, (h1, h2), spread)).unwrap()
        })
}

fn model_and_theta(bound: f64) -> impl Strategy<Value = (CableModel, Vec<[f64; 2]>)> {
    cable_model(5).prop_flat_map(move |m| {
        let n = m.arm().segment_count();
        let theta =
            prop::collection::vec((-bound..bound, -bound..bound).prop_map(|(a, b)| [a, b]), n);
        (Just(m), theta)
    })
}

proptest! {
    #![proptest_config(config(128))]

    /// At the straight pose every cable has its rest length, which is
    /// `h1_0 + sum_{s < i} n_s L_s + h2_i`.
    #[test]
    fn cables_rest_lengths(model in cable_model(5)) {
        let arm = model.arm();
        let n = arm.segment_count();
        let k = model.cables_per_segment();
        let l = model.cable_lengths(&vec![[0.0; 2]; n]).unwrap();
        let r = model.routing();
        let mut run = 0.0;
        for (i, seg) in arm.segments().iter().enumerate() {
            let want = r.segments[0].h1 + run + r.segments[i].h2;
            for m in 0..k {
                prop_assert!((l[i * k + m] - want).abs() < 1e-12 * (1.0 + want));
                prop_assert!((model.rest_lengths()[i * k + m] - want).abs() < 1e-12 * (1.0 + want));
            }
            run += seg.subsegments as f64 * seg.link_length;
        }
        let d = model.cable_displacements(&vec![[0.0; 2]; n]).unwrap();
        prop_assert!(d.iter().all(|x| x.abs() < 1e-12));
    }

    /// The cable Jacobian matches central differences and is lower block
    /// triangular: cables of segment i do not depend on segments > i, and
    /// moving such a segment leaves them bit for bit unchanged.
    #[test]
    fn cables_jacobian_and_coupling((model, theta) in model_and_theta(0.6)) {
        let n = model.arm().segment_count();
        let k = model.cables_per_segment();
        let dof = 2 * n;
        let l = model.cable_lengths(&theta).unwrap();
        prop_assert!(l.iter().all(|v| v.is_finite() && *v > 0.0));
        let j = model.cable_jacobian(&theta).unwrap();
        prop_assert_eq!(j.len(), n * k * dof);
        let h = 1e-6;
        let x = flat(&theta);
        for c in 0..dof {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += h;
            xm[c] -= h;
            let lp = model.cable_lengths(&pairs(&xp)).unwrap();
            let lm = model.cable_lengths(&pairs(&xm)).unwrap();
            for row in 0..n * k {
                let fd = (lp[row] - lm[row]) / (2.0 * h);
                let got = j[row * dof + c];
                prop_assert!((fd - got).abs() < 1e-6 * (1.0 + got.abs()), "d l[{row}] / d x[{c}]: {got} vs {fd}");
                if c / 2 > row / k {
                    prop_assert_eq!(got, 0.0);
                    prop_assert_eq!(lp[row], l[row]);
                    prop_assert_eq!(lm[row], l[row]);
                }
            }
        }
    }

    /// Velocities are J theta_dot, motor angles and speeds are displacement
    /// and velocity over the drum radius.
    #[test]
    fn cables_state_is_consistent(
        (model, theta) in model_and_theta(0.5),
        rates in prop::collection::vec(-2.0f64..2.0, 16),
    ) {
        let n = model.arm().segment_count();
        let k = model.cables_per_segment();
        let td = pairs(&rates[..2 * n]);
        let st = model.cable_state(&theta, &td).unwrap();
        let j = model.cable_jacobian(&theta).unwrap();
        for c in 0..n * k {
            let v: f64 = (0..2 * n).map(|p| j[c * 2 * n + p] * rates[p]).sum();
            prop_assert!((v - st.velocities[c]).abs() < 1e-12 * (1.0 + v.abs()));
            let drum = model.routing().segments[c / k].drum_radius;
            prop_assert!((st.motor_angles[c] - st.displacements[c] / drum).abs() < 1e-12);
            prop_assert!((st.motor_speeds[c] - st.velocities[c] / drum).abs() < 1e-12);
            prop_assert!((st.lengths[c] - st.displacements[c] - model.rest_lengths()[c]).abs() < 1e-12);
        }
    }

    /// The inverse: on arms of up to 3 segments, within +-15 deg and within
    /// 0.8 of the fold angle `2 atan(h / r)` (beyond it a piece can fold to
    /// zero length and the map stops being one-to-one, docs/cables.md), the
    /// angles come back from exact lengths.
    #[test]
    fn cables_inverse_round_trip(
        model in cable_model(3),
        unit in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 3),
    ) {
        let r = model.routing();
        let h = r.segments.iter().map(|s| s.h1.min(s.h2)).fold(f64::INFINITY, f64::min);
        let rmax = r.segments.iter().map(|s| s.hole_radius).fold(0.0, f64::max);
        let bound = (15f64.to_radians()).min(0.8 * 2.0 * (h / rmax).atan());
        let n = model.arm().segment_count();
        let theta: Vec<[f64; 2]> = unit[..n].iter().map(|(a, b)| [a * bound, b * bound]).collect();
        let l = model.cable_lengths(&theta).unwrap();
        let fit = model.joint_angles_from_cables(&l).unwrap();
        prop_assert!(fit.residual <= 1e-9);
        for (a, b) in fit.theta.iter().zip(&theta) {
            prop_assert!((a[0] - b[0]).abs() < 1e-7 && (a[1] - b[1]).abs() < 1e-7,
                "{a:?} vs {b:?}");
        }
    }

    /// The inverse of arbitrary lengths (any magnitude, inconsistent, NaN):
    /// a fit within the tolerance or a typed error, bounded in iterations.
    #[test]
    fn cables_inverse_of_arbitrary_lengths(
        model in cable_model(5),
        raw in prop::collection::vec(any_float(), 1..8),
        tol in prop_oneof![Just(1e-9), Just(1e-3), any_float()],
    ) {
        let nc = model.cable_count();
        let lengths: Vec<f64> = raw.iter().cycle().take(nc).copied().collect();
        let options = CableSolveOptions { tolerance: tol, max_iterations: 50 };
        match model.joint_angles_from_cables_with(&lengths, &options) {
            Ok(fit) => {
                prop_assert!(fit.residual <= tol);
                prop_assert!(fit.theta.as_flattened().iter().all(|v| v.is_finite()));
                // 2 stages of at most 50 each per segment, plus two full fits
                prop_assert!(fit.iterations <= 50 * (model.arm().segment_count() + 2));
            }
            Err(e) => prop_assert!(matches!(e,
                Error::NonFinite { .. } | Error::InvalidParameter { .. }), "{e:?}"),
        }
    }

    /// Arbitrary routings: a model or an InvalidParameter error, never a panic.
    #[test]
    fn cables_arbitrary_routing_never_panics(
        arm in arm(3),
        k in 0usize..300,
        vals in prop::collection::vec(any_float(), 5),
    ) {
        let routing = CableRouting {
            cables: k,
            segments: vec![SegmentRouting {
                hole_radius: vals[0], offset: vals[1], h1: vals[2], h2: vals[3], drum_radius: vals[4],
            }; arm.segment_count()],
        };
        match CableModel::new(&arm, routing) {
            Ok(m) => {
                let l = m.cable_lengths(&vec![[0.1, -0.1]; arm.segment_count()]).unwrap();
                prop_assert!(l.iter().all(|v| v.is_finite()));
            }
            Err(e) => prop_assert!(matches!(e, Error::InvalidParameter { .. }), "{e:?}"),
        }
    }
}

// ----------------------------------------------------------------- tracking

use hyperarm::paths::Node;
use hyperarm::tracking::{
    track, ApproachOptions, Gains, Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions,
    LIMIT_TOLERANCE,
};

fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| {
        let v = Vector3::new(x, y, z);
        if v.norm() < 1e-3 {
            Vector3::z()
        } else {
            v.normalize()
        }
    })
}

fn rate_solver() -> impl Strategy<Value = RateSolver> {
    prop_oneof![
        Just(RateSolver::PseudoInverse),
        (0.0f64..0.1).prop_map(|damping| RateSolver::DampedLeastSquares { damping }),
        (0.0f64..0.1, 1e-4f64..0.5).prop_map(|(max_damping, threshold)| {
            RateSolver::AdaptiveDamping {
                max_damping,
                threshold,
            }
        }),
    ]
}

/// Small, cheap, valid tracking options covering every switch.
fn track_options() -> impl Strategy<Value = TrackOptions> {
    (
        (
            prop_oneof![
                Just(SolverCoordinates::Joint),
                Just(SolverCoordinates::Equivalent)
            ],
            prop_oneof![Just(TaskRows::Pointing), Just(TaskRows::Full)],
            rate_solver(),
            prop_oneof![Just(Limits::Exact), Just(Limits::PaperBox)],
            (1.0f64..300.0, 1.0f64..300.0),
            1e-4f64..2e-2,
            1usize..15,
        ),
        (
            any::<bool>(),
            1e-9f64..1e-2,
            1e-9f64..1e-2,
            (
                1.0f64..20.0,
                1e-3f64..5e-2,
                1usize..200,
                rate_solver(),
                0usize..3,
            ),
            any::<bool>(),
        ),
    )
        .prop_map(
            |(
                (coordinates, task, solver, limits, (gp, gd), dt, steps),
                (stop_at_tolerance, tol_pos, tol_dir, (ag, adt, ait, asolver, restarts), release),
            )| TrackOptions {
                coordinates,
                task,
                solver,
                limits,
                // within the gain bound K dt < 2 (MAX_GAIN_STEP)
                gains: Gains {
                    position: gp.min(1.9 / dt),
                    direction: gd.min(1.9 / dt),
                },
                dt,
                node_time: dt * steps as f64,
                stop_at_tolerance,
                tol_pos,
                tol_dir,
                start: None,
                approach: ApproachOptions {
                    gains: Gains::uniform(ag),
                    dt: adt,
                    max_iterations: ait,
                    solver: asolver,
                    restarts,
                },
                release_saturated: release,
                time_limit: None,
            },
        )
}

/// An arm of up to 3 small segments, options, a start pose within the
/// limits (or none) and 1..5 nodes, some of them out of reach.
fn tracking_case() -> impl Strategy<Value = (Arm, TrackOptions, Vec<Node>)> {
    (arm(3), track_options()).prop_flat_map(|(arm, opts)| {
        let n = arm.segment_count();
        let reach = arm.reach();
        let origin = arm.base().translation;
        let start = prop::option::of(prop::collection::vec((0.0f64..=1.0, 0.0f64..=1.0), n..=n));
        let nodes = prop::collection::vec(
            (unit_vector(), 0.0f64..1.3, unit_vector()).prop_map(move |(d, r, a)| Node {
                position: origin + d * (r * reach),
                direction: a,
            }),
            1..5,
        );
        (Just(arm), Just(opts), start, nodes).prop_map(|(arm, mut opts, start, nodes)| {
            opts.start = start.map(|s| {
                s.iter()
                    .zip(arm.segments())
                    .map(|((u, v), seg)| {
                        let l = &seg.limits;
                        [
                            l.lower[0] + u * (l.upper[0] - l.lower[0]),
                            l.lower[1] + v * (l.upper[1] - l.lower[1]),
                        ]
                    })
                    .collect()
            });
            (arm, opts, nodes)
        })
    })
}

proptest! {
    #![proptest_config(config(48))]

    /// Tracking with valid input always returns a result; no node's error is
    /// NaN; with the exact limits no real joint ever leaves them; the flags
    /// and failures agree with the figures; the iterations stay bounded.
    #[test]
    fn tracking_stays_within_limits_and_finite((arm, opts, nodes) in tracking_case()) {
        let r = track(&arm, &nodes, &opts).unwrap();
        prop_assert_eq!(r.nodes.len(), nodes.len());
        for (i, n) in r.nodes.iter().enumerate() {
            prop_assert!(n.pos_err.is_finite() && n.pos_err >= 0.0, "node {i}: pos_err {}", n.pos_err);
            prop_assert!(n.dir_err.is_finite() && n.dir_err >= 0.0, "node {i}: dir_err {}", n.dir_err);
            prop_assert!(n.theta.as_flattened().iter().all(|v| v.is_finite()), "node {i}: theta");
            prop_assert!(n.q.iter().all(|v| v.is_finite()), "node {i}: q");
            let within = n.theta.iter().zip(arm.segments()).all(|(t, s)| {
                (0..2).all(|k| {
                    t[k] >= s.limits.lower[k] - LIMIT_TOLERANCE
                        && t[k] <= s.limits.upper[k] + LIMIT_TOLERANCE
                })
            });
            prop_assert_eq!(n.within_limits, within, "node {}", i);
            if opts.limits == Limits::Exact {
                prop_assert!(within, "node {i}: theta {:?} outside the limits", n.theta);
            }
            let f = arm.fk_joints(&n.theta).unwrap();
            prop_assert!((f.translation - n.target.position).norm() - n.pos_err <= 1e-12);
            let reached = n.pos_err <= opts.tol_pos && n.dir_err <= opts.tol_dir;
            prop_assert_eq!(n.reached, reached);
            if !(reached && within) {
                prop_assert!(r.failures.iter().any(|f| f.node == i), "node {i} not listed");
            }
        }
        prop_assert_eq!(r.ok, r.failures.is_empty());
        if opts.limits == Limits::Exact {
            prop_assert!(r.all_within_limits);
            prop_assert_eq!(r.limit_violations, 0);
        }
        let bound = (opts.approach.restarts + 1) * opts.approach.max_iterations
            + nodes.len() * opts.steps_per_node();
        prop_assert!(r.total_iterations <= bound, "{} > {bound}", r.total_iterations);
    }

    /// Tracking with arbitrary floats in the options and nodes: a result or a
    /// typed error naming the field, never a panic.
    #[test]
    fn tracking_with_arbitrary_floats_never_panics(
        arm in arm(2),
        f in prop::collection::vec(any_float(), 12),
        nodes_raw in prop::collection::vec(any_float(), 6..18),
        coordinates in prop_oneof![Just(SolverCoordinates::Joint), Just(SolverCoordinates::Equivalent)],
        limits in prop_oneof![Just(Limits::Exact), Just(Limits::PaperBox)],
        start in prop::option::of(prop::collection::vec(any_float(), 0..6)),
    ) {
        let opts = TrackOptions {
            coordinates,
            limits,
            solver: RateSolver::AdaptiveDamping { max_damping: f[0], threshold: f[1] },
            gains: Gains { position: f[2], direction: f[3] },
            dt: f[4],
            // keep a valid run cheap: at most 20 steps per node
            node_time: if f[5] / f[4] > 20.0 { 20.0 * f[4] } else { f[5] },
            tol_pos: f[6],
            tol_dir: f[7],
            start: start.map(|s| pairs(&s)),
            approach: ApproachOptions {
                gains: Gains::uniform(f[8]),
                dt: f[9],
                max_iterations: 50,
                solver: RateSolver::DampedLeastSquares { damping: f[10] },
                restarts: 1,
            },
            ..TrackOptions::default()
        };
        let nodes: Vec<Node> = nodes_raw
            .chunks_exact(6)
            .map(|c| Node {
                position: Vector3::new(c[0], c[1], c[2]),
                direction: Vector3::new(c[3], c[4], c[5]),
            })
            .collect();
        match track(&arm, &nodes, &opts) {
            Ok(r) => {
                for n in &r.nodes {
                    prop_assert!(n.pos_err.is_finite() || n.target.position.iter().any(|v| v.abs() > 1e150),
                        "pos_err {} for target {:?}", n.pos_err, n.target.position);
                    prop_assert!(!n.dir_err.is_nan());
                    prop_assert!(n.theta.as_flattened().iter().all(|v| v.is_finite()));
                }
            }
            Err(e) => {
                prop_assert!(
                    matches!(e, Error::InvalidParameter { .. } | Error::NonFinite { .. }
                        | Error::ShapeMismatch { .. } | Error::JointLimit { .. }),
                    "{e:?}"
                );
                prop_assert!(!e.to_string().is_empty());
            }
        }
    }
}

// ------------------------------------------------- tracking with redundancy

use hyperarm::tracking::{track_with, Redundancy};
use hyperarm::{Avoidance, Objectives, Obstacle};

fn redundancy_for(arm: &Arm) -> impl Strategy<Value = Redundancy> {
    let origin = arm.base().translation;
    let reach = arm.reach();
    let n = arm.segment_count();
    let p = move || {
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
            .prop_map(move |(x, y, z)| origin + Vector3::new(x, y, z) * reach)
    };
    let obstacle = prop_oneof![
        (p(), 0.01f64..0.3).prop_map(|(center, radius)| Obstacle::Sphere { center, radius }),
        (p(), p(), 0.01f64..0.3).prop_map(|(a, b, radius)| Obstacle::Capsule { a, b, radius }),
        (p(), (0.01f64..0.5, 0.01f64..0.5, 0.01f64..0.5)).prop_map(|(min, (x, y, z))| {
            Obstacle::Box {
                min,
                max: min + Vector3::new(x, y, z),
            }
        }),
    ];
    (
        (
            0.0f64..2.0,
            prop::option::of((
                0.0f64..2.0,
                prop::collection::vec((-0.2f64..0.2, -0.2f64..0.2), n..=n),
            )),
            0.0f64..1.0,
            0.0f64..2.0,
        ),
        prop::collection::vec(obstacle, 0..3),
        (
            0.0f64..0.02,
            0.0f64..0.02,
            0.0f64..0.01,
            0.001f64..0.1,
            1.0f64..50.0,
        ),
    )
        .prop_map(
            |((joint_limits, posture, manipulability, motion), obstacles, (lr, cl, mg, ac, g))| {
                Redundancy {
                    objectives: Objectives {
                        joint_limits,
                        posture: posture
                            .map(|(w, p)| (w, p.into_iter().map(|(a, b)| [a, b]).collect())),
                        manipulability,
                        motion,
                    },
                    obstacles,
                    avoidance: Avoidance {
                        link_radius: lr,
                        clearance: cl,
                        margin: mg,
                        activation: ac,
                        gain: g,
                    },
                }
            },
        )
}

proptest! {
    #![proptest_config(config(32))]

    /// With secondary objectives and obstacles (joint coordinates, exact
    /// limits): a result, no NaN error, no joint beyond its limits when the
    /// start is inside them, `ok` agreeing with the failures.
    #[test]
    fn tracking_with_redundancy_stays_within_limits(
        (arm, mut opts, nodes, red) in tracking_case().prop_flat_map(|(arm, opts, nodes)| {
            let r = redundancy_for(&arm);
            (Just(arm), Just(opts), Just(nodes), r)
        })
    ) {
        opts.coordinates = SolverCoordinates::Joint;
        opts.limits = Limits::Exact;
        let r = track_with(&arm, &nodes, &opts, &red).unwrap();
        let inside = opts.start.is_some()
            || arm.segments().iter().all(|s| s.limits.contains([0.0, 0.0]));
        for (i, n) in r.nodes.iter().enumerate() {
            prop_assert!(n.pos_err.is_finite() && n.dir_err.is_finite(), "node {i}");
            prop_assert!(n.theta.as_flattened().iter().all(|v| v.is_finite()));
            if inside {
                prop_assert!(n.within_limits, "node {i}: {:?}", n.theta);
            }
            if !(n.reached && n.within_limits) {
                prop_assert!(r.failures.iter().any(|f| f.node == i));
            }
        }
        prop_assert_eq!(r.ok, r.failures.is_empty());
    }
}
