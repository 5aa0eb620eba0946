//! What a motion plan can be asked for, its defaults (the paper scenario at
//! 1 kHz) and their checks.

use super::limits::MotionLimits;
use crate::arm::Arm;
use crate::cables::CableRouting;
use crate::error::{short, Error, Result};

/// Largest control rate (Hz).
pub const MAX_RATE: f64 = 1e6;
/// Largest number of samples of a motion at its rate.
pub const MAX_MOTION_SAMPLES: usize = 50_000_000;
/// Largest `grid_per_interval` and `checks_per_interval`.
pub const MAX_SUBDIVISIONS: usize = 1000;
/// Largest `max_refinements`.
pub const MAX_REFINEMENTS: usize = 30;

/// How the motion is timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Timing {
    /// As fast as the limits allow: the time-optimal parameterisation of
    /// every phase along its path parameter ([`super::topp`]). Needs an
    /// acceleration limit.
    TimeOptimal,
    /// A fixed time per node (s, > 0; the paper's 0.1 s): node i + 1 at
    /// `(i + 2) node_time` after the start of the path phase for the inner
    /// nodes, the first and the last interval two node times each (from
    /// rest and to rest); every limit is checked and reported.
    NodeTime(f64),
}

/// The kinds of [`Timing`] by the names the `timing` option takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimingKind {
    /// [`Timing::NodeTime`].
    NodeTime,
    /// [`Timing::TimeOptimal`].
    Optimal,
}

impl crate::tracking::Choice for TimingKind {
    const OPTION: &'static str = "timing";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("node_time", TimingKind::NodeTime),
        ("optimal", TimingKind::Optimal),
    ];
}

impl Default for Timing {
    /// The paper's 0.1 s per node.
    fn default() -> Self {
        Timing::NodeTime(0.1)
    }
}

/// The settings of a motion plan; `MotionOptions::default()` is the paper
/// scenario (0.1 s per node, no stop, no limit) sampled at 1 kHz to the
/// paper's accuracy (0.01 mm, 0.001 deg).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionOptions {
    /// The control rate the motion is sampled and checked at (Hz, finite,
    /// in (0, [`MAX_RATE`]]; default 1000).
    pub rate: f64,
    /// The timing (default [`Timing::NodeTime`] 0.1 s).
    pub timing: Timing,
    /// Stop at every node (default false: through the nodes without
    /// stopping, speed and acceleration continuous).
    pub stops: bool,
    /// Speed and acceleration limits (default none).
    pub limits: MotionLimits,
    /// With fixed timing, fail with an error instead of reporting when a
    /// limit is exceeded (default false).
    pub fail_on_limit: bool,
    /// The approach's duration (s, finite and > 0). `None` (default): the
    /// time-optimal approach with [`Timing::TimeOptimal`]; with
    /// [`Timing::NodeTime`] the shortest whole number of node times (at
    /// least two) in which its peak active-angle speed is at most the
    /// smallest joint speed limit and [`super::DEFAULT_APPROACH_SPEED`], and
    /// its peak acceleration at most the smallest joint acceleration limit.
    pub approach_time: Option<f64>,
    /// Poses the approach passes through on its way from the start pose to
    /// node 0 (N active pairs each, within eq. 28; default none: straight in
    /// the active angles).
    pub approach_via: Vec<Vec<[f64; 2]>>,
    /// Largest deviation of the end point from the task path at any sample
    /// (m, > 0; default 1e-5, the paper's 0.01 mm).
    pub tol_pos: f64,
    /// Largest deviation of the end direction from the path's (rad, > 0;
    /// default 0.001 deg, the paper's).
    pub tol_dir: f64,
    /// Largest excess of an active angle beyond eq. 28 between the knots
    /// (rad, >= 0; default 0.001 deg, the paper's angular tolerance): the
    /// spline through knots where the tracked angles run into a joint limit
    /// rounds that corner and bulges beyond the limit, refinement brings it
    /// back within this.
    pub limit_tolerance: f64,
    /// The cable routing for cable and motor commands (default
    /// [`CableRouting::default_for`] the arm).
    pub routing: Option<CableRouting>,
    /// Grid points of the time-optimal parameterisation per knot interval
    /// (1..=[`MAX_SUBDIVISIONS`], default 4).
    pub grid_per_interval: usize,
    /// Points per knot interval where the deviation, the joint limits and
    /// the clearance are checked while refining (1..=[`MAX_SUBDIVISIONS`],
    /// default 8); every sample at `rate` is checked at the end.
    pub checks_per_interval: usize,
    /// Rounds of refinement (0..=[`MAX_REFINEMENTS`], default 12); each
    /// halves the knot intervals that leave the tolerance.
    pub max_refinements: usize,
}

impl Default for MotionOptions {
    fn default() -> Self {
        MotionOptions {
            rate: 1000.0,
            timing: Timing::default(),
            stops: false,
            limits: MotionLimits::default(),
            fail_on_limit: false,
            approach_time: None,
            approach_via: Vec::new(),
            tol_pos: 1e-5,
            tol_dir: 1e-3f64.to_radians(),
            limit_tolerance: 1e-3f64.to_radians(),
            routing: None,
            grid_per_interval: 4,
            checks_per_interval: 8,
            max_refinements: 12,
        }
    }
}

fn positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if !v.is_finite() || v <= 0.0 {
        return Err(Error::invalid(
            field,
            short(v),
            format!("finite and > 0 {unit}"),
        ));
    }
    Ok(())
}

fn count(field: &str, v: usize, lo: usize, hi: usize) -> Result<()> {
    if v < lo || v > hi {
        return Err(Error::invalid(field, v, format!("in {lo}..={hi}")));
    }
    Ok(())
}

impl MotionOptions {
    /// Checks every option against `arm` (the routing, when given, by
    /// [`CableRouting::validate`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`], [`Error::ShapeMismatch`],
    /// [`Error::NonFinite`] or [`Error::JointLimit`] naming the option, the
    /// value and the rule (`rate must be finite and > 0 Hz, got 0`).
    pub fn validate(&self, arm: &Arm) -> Result<()> {
        positive("rate", self.rate, "Hz")?;
        if self.rate > MAX_RATE {
            return Err(Error::invalid(
                "rate",
                short(self.rate),
                format!("<= {MAX_RATE:e} Hz"),
            ));
        }
        match self.timing {
            Timing::NodeTime(t) => positive("node_time", t, "s")?,
            Timing::TimeOptimal => {
                if !self.limits.has_acceleration() {
                    return Err(Error::invalid(
                        "limits.acceleration",
                        "none",
                        "set (or limits.motor_acceleration) for the time-optimal timing: without an acceleration limit the fastest motion is not finite",
                    ));
                }
            }
        }
        if let Some(t) = self.approach_time {
            positive("approach_time", t, "s")?;
        }
        for (i, via) in self.approach_via.iter().enumerate() {
            arm.check_theta(via)
                .and_then(|_| arm.check_limits(via))
                .map_err(|e| e.renamed("theta", &format!("approach_via[{i}]")))?;
        }
        positive("tol_pos", self.tol_pos, "m")?;
        positive("tol_dir", self.tol_dir, "rad")?;
        if !self.limit_tolerance.is_finite() || self.limit_tolerance < 0.0 {
            return Err(Error::invalid(
                "limit_tolerance",
                short(self.limit_tolerance),
                "finite and >= 0 rad",
            ));
        }
        count(
            "grid_per_interval",
            self.grid_per_interval,
            1,
            MAX_SUBDIVISIONS,
        )?;
        count(
            "checks_per_interval",
            self.checks_per_interval,
            1,
            MAX_SUBDIVISIONS,
        )?;
        count("max_refinements", self.max_refinements, 0, MAX_REFINEMENTS)?;
        let k = match &self.routing {
            Some(r) => {
                r.validate(arm)?;
                r.cables
            }
            None => crate::cables::DEFAULT_CABLES,
        };
        self.limits.validate(arm, k)
    }
}
