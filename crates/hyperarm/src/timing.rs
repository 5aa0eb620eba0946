//! Time scaling of a per-node joint trajectory, so that it can be sent to a
//! controller at a fixed rate.
//!
//! The tracker gives one joint vector per node, node i at `t_i = i *
//! node_time` (the paper: 0.1 s per node). Between two nodes every joint moves
//! from its value at node i to its value at node i+1 along
//! `x(t) = x_i + s(tau) (x_{i+1} - x_i)`, `tau = (t - t_i) / node_time`, with a
//! [`Profile`] `s` from 0 to 1. Each sample is a convex combination of two
//! nodes, so a box of joint limits that holds at the nodes holds everywhere.

use crate::error::{check_finite, Error, Result};

/// Largest number of samples [`resample`] produces.
pub const MAX_SAMPLES: usize = 10_000_000;

/// The names of the [`Profile`]s, as [`Profile::from_name`] reads them.
pub const PROFILE_NAMES: [&str; 3] = ["linear", "trapezoidal", "quintic"];

/// The profile a resampling uses when none is named: the arm stops at every
/// node, which keeps each joint inside the box of its node values.
pub const DEFAULT_PROFILE: &str = "quintic";

/// The trapezoidal profile's acceleration fraction when none is given.
pub const DEFAULT_ACCEL_FRACTION: f64 = 0.25;

/// The shape `s(tau)`, `tau` in [0, 1], of the motion between two nodes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Profile {
    /// `s = tau`: constant velocity between nodes (velocity jumps at nodes).
    #[default]
    Linear,
    /// Trapezoidal velocity: constant acceleration for the first
    /// `accel_fraction` of the interval, constant velocity, constant
    /// deceleration for the last `accel_fraction`; zero velocity at the nodes.
    Trapezoidal {
        /// Fraction of the interval spent accelerating (and decelerating),
        /// in (0, 0.5].
        accel_fraction: f64,
    },
    /// `s = 10 tau^3 - 15 tau^4 + 6 tau^5`: zero velocity and acceleration at
    /// the nodes.
    Quintic,
}

impl Profile {
    /// The profile called `name` (one of [`PROFILE_NAMES`]); `accel_fraction`
    /// is used by the trapezoidal one only.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `profile` when `name` is not one of
    /// [`PROFILE_NAMES`].
    pub fn from_name(name: &str, accel_fraction: f64) -> Result<Profile> {
        match name {
            "linear" => Ok(Profile::Linear),
            "trapezoidal" => Ok(Profile::Trapezoidal { accel_fraction }),
            "quintic" => Ok(Profile::Quintic),
            _ => Err(Error::invalid(
                "profile",
                format!("{name:?}"),
                format!("one of {PROFILE_NAMES:?}"),
            )),
        }
    }

    /// `(s(tau), ds/dtau)` for `tau` in [0, 1] (clamped).
    pub fn eval(&self, tau: f64) -> (f64, f64) {
        let t = tau.clamp(0.0, 1.0);
        match *self {
            Profile::Linear => (t, 1.0),
            Profile::Quintic => {
                let t2 = t * t;
                (
                    t2 * t * (10.0 + t * (-15.0 + 6.0 * t)),
                    30.0 * t2 * (1.0 - t) * (1.0 - t),
                )
            }
            Profile::Trapezoidal { accel_fraction: f } => {
                let v = 1.0 / (1.0 - f);
                if t < f {
                    (0.5 * v * t * t / f, v * t / f)
                } else if t <= 1.0 - f {
                    (v * (t - 0.5 * f), v)
                } else {
                    let u = 1.0 - t;
                    (1.0 - 0.5 * v * u * u / f, v * u / f)
                }
            }
        }
    }

    fn validate(&self) -> Result<()> {
        if let Profile::Trapezoidal { accel_fraction } = *self {
            if !accel_fraction.is_finite() || accel_fraction <= 0.0 || accel_fraction > 0.5 {
                return Err(Error::invalid(
                    "profile.accel_fraction",
                    accel_fraction,
                    "finite, in (0, 0.5]",
                ));
            }
        }
        Ok(())
    }
}

/// A trajectory sampled at a fixed rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// Sample times (s), `k / rate` from 0 to the last node's time.
    pub t: Vec<f64>,
    /// Joint values per sample (same layout as the node rows).
    pub values: Vec<Vec<f64>>,
    /// Joint velocities per sample (units per s).
    pub rates: Vec<Vec<f64>>,
}

/// The number of samples [`resample`] gives for `nodes` nodes (>= 1),
/// `node_time` (s) apart, at `rate` Hz with `profile`: its checks of the
/// timing without the rows, so that they can be made before the rows
/// exist (before a tracking run).
///
/// Errors: `node_time` or `rate` not finite and > 0, a trapezoidal
/// fraction outside (0, 0.5], more than [`MAX_SAMPLES`] samples (naming
/// `rate`).
pub fn sample_count(nodes: usize, node_time: f64, rate: f64, profile: &Profile) -> Result<usize> {
    if !node_time.is_finite() || node_time <= 0.0 {
        return Err(Error::invalid("node_time", node_time, "finite and > 0 s"));
    }
    if !rate.is_finite() || rate <= 0.0 {
        return Err(Error::invalid("rate", rate, "finite and > 0 Hz"));
    }
    profile.validate()?;
    let duration = (nodes.max(1) - 1) as f64 * node_time;
    let last = (duration * rate * (1.0 + 1e-12) + 1e-9).floor();
    if last.is_nan() || last >= MAX_SAMPLES as f64 {
        return Err(Error::invalid(
            "rate",
            rate,
            format!("such that at most {MAX_SAMPLES} samples cover {duration} s"),
        ));
    }
    Ok(last as usize + 1)
}

/// Samples the per-node rows `nodes` (one row of joint values per node, all
/// of the same length, node i at `i * node_time` s) at `rate` Hz with the
/// profile between nodes. The samples are at `k / rate` for every k with
/// `k / rate <= (nodes - 1) * node_time` (plus a rounding tolerance of 1e-9
/// of a period), so the last node is included when the duration is a
/// multiple of the period. At a node shared by two intervals the velocity is
/// that of the later interval.
///
/// Errors: no nodes, rows of different lengths or not finite, `node_time` or
/// `rate` not finite and > 0, a trapezoidal fraction outside (0, 0.5], more
/// than [`MAX_SAMPLES`] samples.
pub fn resample(
    nodes: &[Vec<f64>],
    node_time: f64,
    rate: f64,
    profile: Profile,
) -> Result<Samples> {
    if nodes.is_empty() {
        return Err(Error::invalid("nodes (count)", 0, ">= 1"));
    }
    let width = nodes[0].len();
    for (i, row) in nodes.iter().enumerate() {
        if row.len() != width {
            return Err(Error::shape(
                format!("nodes[{i}]"),
                format!("{width} values (as nodes[0])"),
                format!("{}", row.len()),
            ));
        }
        check_finite(&format!("nodes[{i}]"), row)?;
    }
    let count = sample_count(nodes.len(), node_time, rate, &profile)?;
    let mut out = Samples {
        t: Vec::with_capacity(count),
        values: Vec::with_capacity(count),
        rates: Vec::with_capacity(count),
    };
    let intervals = nodes.len() - 1;
    for k in 0..count {
        let t = k as f64 / rate;
        let (i, tau) = if intervals == 0 {
            (0, 0.0)
        } else {
            let u = t / node_time;
            let i = (u.floor() as usize).min(intervals - 1);
            (i, (u - i as f64).clamp(0.0, 1.0))
        };
        let (s, ds) = profile.eval(tau);
        let a = &nodes[i];
        let b = &nodes[(i + 1).min(intervals)];
        out.t.push(t);
        out.values.push(
            a.iter()
                .zip(b)
                .map(|(x, y)| if s == 1.0 { *y } else { x + s * (y - x) })
                .collect(),
        );
        out.rates.push(
            a.iter()
                .zip(b)
                .map(|(x, y)| ds * (y - x) / node_time)
                .collect(),
        );
    }
    Ok(out)
}
