//! The cable model with arbitrary routings, angles, rates and measured
//! lengths: validation, lengths, Jacobian, motor commands and the inverse.
//!
//! Checks: no panic; routing errors are `InvalidParameter`; a valid model
//! gives finite lengths, Jacobian and motor commands for finite angles; the
//! inverse returns a fit within its tolerance or a typed error, in bounded
//! iterations.
use crate::common::*;
use arbitrary::Unstructured;
use hyperarm::cables::{CableModel, CableRouting, CableSolveOptions, SegmentRouting};
use hyperarm::Error;

/// One input of the `cables` fuzz target (and of the replay test): decodes
/// `data`, runs the calls and checks the results; panics on a finding.
pub fn run(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let Some(arm) = arm(&mut u, 4, 8) else {
        return;
    };
    let n = arm.segment_count();
    let routing = match u.int_in_range(0u8..=3).unwrap_or(0) {
        0 => CableRouting::default_for(&arm),
        1 => CableRouting::with_cables(&arm, u.int_in_range(3..=8).unwrap_or(3)),
        _ => {
            let k = size(&mut u, 8).min(1000);
            let per_segment = u.arbitrary::<bool>().unwrap_or(false);
            let mut one = || {
                let v = floats(&mut u, 5);
                SegmentRouting {
                    hole_radius: v[0],
                    offset: v[1],
                    h1: v[2],
                    h2: v[3],
                    drum_radius: v[4],
                }
            };
            let segments = if per_segment {
                (0..n).map(|_| one()).collect()
            } else {
                vec![one(); n]
            };
            CableRouting {
                cables: k,
                segments,
            }
        }
    };
    let model = match CableModel::new(&arm, routing) {
        Ok(m) => m,
        Err(e) => {
            assert!(matches!(e, Error::InvalidParameter { .. }), "{e:?}");
            return;
        }
    };
    let nc = model.cable_count();
    let x: Vec<f64> = (0..2 * n)
        .map(|_| {
            if u.arbitrary::<bool>().unwrap_or(true) {
                moderate(&mut u, 1.5)
            } else {
                float(&mut u)
            }
        })
        .collect();
    let theta = pairs(&x);
    let rates = pairs(&floats(&mut u, 2 * n));
    let finite = x.iter().all(|v| v.is_finite());
    match model.cable_lengths(&theta) {
        Ok(l) => {
            assert!(finite);
            if moderate_arm(&arm) {
                assert!(
                    l.iter().all(|v| v.is_finite()),
                    "lengths {l:?} at {theta:?}"
                );
                let j = model.cable_jacobian(&theta).unwrap();
                assert!(j.iter().all(|v| v.is_finite()));
                let m = model.motor_angles(&theta).unwrap();
                assert!(m.iter().all(|v| v.is_finite()), "motor angles {m:?}");
            }
        }
        Err(e) => {
            assert!(!finite);
            assert!(matches!(e, Error::NonFinite { .. }), "{e:?}");
        }
    }
    match model.cable_state(&theta, &rates) {
        Ok(s) => {
            assert!(finite && rates.as_flattened().iter().all(|v| v.is_finite()));
            assert_eq!(s.lengths.len(), nc);
        }
        Err(e) => assert!(matches!(e, Error::NonFinite { .. }), "{e:?}"),
    }
    // the inverse, of exact lengths or of arbitrary ones
    let lengths: Vec<f64> = match (u.int_in_range(0u8..=2).unwrap_or(0), finite) {
        (0, true) => model.cable_lengths(&theta).unwrap(),
        _ => {
            let len = if u.int_in_range(0u8..=7).unwrap_or(0) == 0 {
                size(&mut u, nc + 1).min(4096)
            } else {
                nc
            };
            floats(&mut u, len)
        }
    };
    let options = CableSolveOptions {
        tolerance: if u.arbitrary::<bool>().unwrap_or(true) {
            1e-9
        } else {
            float(&mut u)
        },
        max_iterations: u.int_in_range(0..=60).unwrap_or(20),
    };
    match model.joint_angles_from_cables_with(&lengths, &options) {
        Ok(fit) => {
            assert!(fit.residual <= options.tolerance);
            assert!(fit.theta.as_flattened().iter().all(|v| v.is_finite()));
            assert!(fit.iterations <= options.max_iterations * (n + 2));
        }
        Err(e) => assert!(
            matches!(
                e,
                Error::NonFinite { .. }
                    | Error::InvalidParameter { .. }
                    | Error::ShapeMismatch { .. }
            ),
            "{e:?}"
        ),
    }
}
