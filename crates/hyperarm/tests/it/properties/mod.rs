//! Property tests: random arms (N, n_i, link lengths, limits, base),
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

mod cables;
mod jacobians;
mod mapping;
mod redundancy;
mod tracking;

use crate::common::*;
use hyperarm::math::trig::wrap_angle;
use hyperarm::{Arm, Frame, JointLimits, Segment};
use nalgebra::{Rotation3, Unit, Vector3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Default seed of the runs (fixed for reproducible CI).
const SEED: u64 = 0x6879_7065_7261_726d;

pub(crate) fn config(cases: u32) -> ProptestConfig {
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

pub(crate) fn limits() -> impl Strategy<Value = JointLimits> {
    let axis = (-1.5f64..1.5, -1.5f64..1.5).prop_map(|(a, b)| (a.min(b), a.max(b)));
    (axis.clone(), axis).prop_map(|((l0, u0), (l1, u1))| JointLimits {
        lower: [l0, l1],
        upper: [u0, u1],
    })
}

pub(crate) fn segment() -> impl Strategy<Value = Segment> {
    (1usize..=9, 0.01f64..1.0, limits()).prop_map(|(subsegments, link_length, limits)| Segment {
        subsegments,
        link_length,
        limits,
    })
}

pub(crate) fn base() -> impl Strategy<Value = Frame> {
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
pub(crate) fn arm(max_segments: usize) -> impl Strategy<Value = Arm> {
    (prop::collection::vec(segment(), 1..=max_segments), base())
        .prop_map(|(segs, base)| Arm::new(segs, base).unwrap())
}

/// An arm with `2N` equivalent coordinates: beta in (-pi, pi), alpha in `alpha`.
pub(crate) fn arm_and_q(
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
pub(crate) fn arm_and_theta(
    max_segments: usize,
    bound: f64,
) -> impl Strategy<Value = (Arm, Vec<[f64; 2]>)> {
    arm(max_segments).prop_flat_map(move |arm| {
        let n = arm.segment_count();
        let theta =
            prop::collection::vec((-bound..bound, -bound..bound).prop_map(|(a, b)| [a, b]), n);
        (Just(arm), theta)
    })
}

/// Any finite double, with the special ones (0, -0, subnormals, extremes)
/// over-represented.
pub(crate) fn finite() -> impl Strategy<Value = f64> {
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
pub(crate) fn any_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => finite(),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

// ------------------------------------------------------------------ helpers

pub(crate) fn reach_scale(arm: &Arm) -> f64 {
    1.0 + arm.reach() + arm.base().translation.norm()
}

pub(crate) fn angle_diff(a: f64, b: f64) -> f64 {
    wrap_angle(a - b).abs()
}

/// Largest |jac - central difference| over all entries, with step `h`.
pub(crate) fn jacobian_error(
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

pub(crate) fn flat(theta: &[[f64; 2]]) -> Vec<f64> {
    theta.as_flattened().to_vec()
}

pub(crate) fn pairs(x: &[f64]) -> Vec<[f64; 2]> {
    x.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
}
