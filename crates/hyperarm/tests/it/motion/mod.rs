//! Motion: one timed trajectory from the start pose through every node,
//! its smoothness, its accuracy between the nodes, its limits and its
//! errors.

mod errors;
mod limits;
mod paper;
mod rates;

use hyperarm::motion::{plan_motion, Motion, MotionOptions, TaskPath};
use hyperarm::{Arm, Redundancy, TrackOptions, TrackResult};
use std::sync::OnceLock;

/// The paper scenario (0.1 s per node, 1 kHz), planned once.
pub fn paper_motion() -> &'static (TrackResult, Motion) {
    static M: OnceLock<(TrackResult, Motion)> = OnceLock::new();
    M.get_or_init(|| plan(&MotionOptions::default()))
}

/// The paper scenario planned with `options`.
pub fn plan(options: &MotionOptions) -> (TrackResult, Motion) {
    plan_motion(
        &Arm::paper(),
        &TaskPath::paper(),
        &TrackOptions::default(),
        &Redundancy::default(),
        options,
    )
    .unwrap()
}

/// Largest `|x|` of a column of a flat `samples x width` array.
pub fn column_max(v: &[f64], width: usize, j: usize) -> f64 {
    v.iter()
        .skip(j)
        .step_by(width)
        .fold(0.0, |m, x| m.max(x.abs()))
}
