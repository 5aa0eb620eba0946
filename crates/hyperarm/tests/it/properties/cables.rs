//! The cable model: rest lengths, the Jacobian, the coupling, the inverse,
//! and no panic on any routing.

use super::*;

use hyperarm::cables::{CableModel, CableRouting, CableSolveOptions, SegmentRouting};
use hyperarm::{Arm, Error};
use proptest::prelude::*;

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
