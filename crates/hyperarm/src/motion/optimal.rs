//! Time-optimal timing of a phase: its grid in `s`, the constraint rows of
//! the limits along `theta(s)` at the grid points, the profile of
//! [`super::topp`], the C2 time law through it, and the repair that keeps
//! every sample within the limits.
//!
//! The time law's knots are the grid points with the profile's speeds
//! `sqrt(x_k)` and, as acceleration, the mean of the two neighbouring
//! controls (0 at rest), so the law is C2 where the profile's acceleration
//! jumps. Between the grid points, and where the smoothing rounds a jump,
//! a sample can exceed a limit the grid points keep: the repair lowers the
//! limits at the two grid points of every time-law interval whose samples
//! exceed one, by the excess, and solves again (at most
//! [`MAX_REPAIRS`] times); what still exceeds then is removed by slowing
//! the whole phase uniformly (speeds divide by the factor, accelerations by
//! its square).

use super::limits::Quantity;
use super::spline::CubicSpline;
use super::timelaw::TimeLaw;
use super::topp::{ToppProblem, ToppProfile};
use super::verify::PhaseCheck;
use crate::cables::CableModel;
use crate::error::Result;

/// Most re-solves of the repair.
pub const MAX_REPAIRS: usize = 8;
/// Most uniform slow-downs after the repair.
pub const MAX_SLOWDOWNS: usize = 4;
/// The repair lowers a limit by the excess and this much more.
pub const REPAIR_MARGIN: f64 = 1e-3;

/// The grid: every knot interval divided into `per` equal parts.
pub(crate) fn grid(knots: &[f64], per: usize) -> Vec<f64> {
    let mut g = Vec::with_capacity((knots.len() - 1) * per + 1);
    for w in knots.windows(2) {
        for j in 0..per {
            g.push(w[0] + (w[1] - w[0]) * (j as f64 / per as f64));
        }
    }
    g.push(knots[knots.len() - 1]);
    g
}

/// The path derivatives of every constrained quantity at the grid points:
/// `d1` and `d2` (`grid x quantities` row-major), in the quantity's own
/// coordinate (rad or m) per unit of `s`.
pub(crate) struct Rows {
    pub(crate) grid: Vec<f64>,
    pub(crate) d1: Vec<f64>,
    pub(crate) d2: Vec<f64>,
}

/// The [`Rows`] of `quantities` along `spline` at `grid`.
pub(crate) fn rows(
    cables: &CableModel,
    spline: &CubicSpline,
    grid: Vec<f64>,
    quantities: &[Quantity],
) -> Rows {
    let (n, nc, nq) = (
        cables.arm().segment_count(),
        cables.cable_count(),
        quantities.len(),
    );
    let (mut theta, mut t1, mut t2) = (vec![[0.0; 2]; n], vec![[0.0; 2]; n], vec![[0.0; 2]; n]);
    let (mut l, mut l1, mut l2) = (vec![0.0; nc], vec![0.0; nc], vec![0.0; nc]);
    let any_cable = quantities.iter().any(|q| q.cable);
    let mut d1 = vec![0.0; grid.len() * nq];
    let mut d2 = vec![0.0; grid.len() * nq];
    for (k, &s) in grid.iter().enumerate() {
        spline.eval_into(
            s,
            theta.as_flattened_mut(),
            t1.as_flattened_mut(),
            t2.as_flattened_mut(),
        );
        if any_cable {
            // with theta_dot = theta' and theta_ddot = theta'', the cable's
            // speed and acceleration are l' and l''
            cables.cable_motion_into((&theta, &t1, &t2), &mut l, &mut l1, &mut l2);
        }
        for (j, q) in quantities.iter().enumerate() {
            let (a, b) = if q.cable {
                (l1[q.index], l2[q.index])
            } else {
                (t1.as_flattened()[q.index], t2.as_flattened()[q.index])
            };
            d1[k * nq + j] = a;
            d2[k * nq + j] = b;
        }
    }
    Rows { grid, d1, d2 }
}

/// Per grid point: the factors on the speed bound (on `x`) and on the
/// acceleration limits, 1 before any repair.
#[derive(Debug, Clone)]
pub(crate) struct Scales {
    pub(crate) speed: Vec<f64>,
    pub(crate) accel: Vec<f64>,
}

impl Scales {
    pub(crate) fn ones(n: usize) -> Self {
        Scales {
            speed: vec![1.0; n],
            accel: vec![1.0; n],
        }
    }

    /// Lowers the limits at both ends of every time-law interval (= grid
    /// interval) whose samples exceed one; whether anything changed.
    pub(crate) fn repair(&mut self, check: &PhaseCheck) -> bool {
        let mut changed = false;
        for (k, r) in check.law_ratios.iter().enumerate() {
            for (f, scale) in [(r[0] * r[0], &mut self.speed), (r[1], &mut self.accel)] {
                if f > 1.0 {
                    for j in [k, k + 1] {
                        if let Some(v) = scale.get_mut(j) {
                            *v /= f * (1.0 + REPAIR_MARGIN);
                        }
                    }
                    changed = true;
                }
            }
        }
        changed
    }
}

/// The problem of `rows` with the limits of `quantities` lowered by
/// `scales`, at rest at the grid points where `stop` is true.
pub(crate) fn problem(
    rows: &Rows,
    quantities: &[Quantity],
    scales: &Scales,
    stop: &[bool],
) -> ToppProblem {
    let nq = quantities.len();
    let accel: Vec<usize> = (0..nq)
        .filter(|&j| quantities[j].accel.is_finite())
        .collect();
    let g = rows.grid.len();
    let m = accel.len();
    let (mut a, mut b, mut limit) = (vec![0.0; g * m], vec![0.0; g * m], vec![0.0; g * m]);
    let mut x_max = vec![f64::INFINITY; g];
    for k in 0..g {
        for (r, &j) in accel.iter().enumerate() {
            a[k * m + r] = rows.d1[k * nq + j];
            b[k * m + r] = rows.d2[k * nq + j];
            limit[k * m + r] = quantities[j].accel * scales.accel[k];
        }
        for (j, q) in quantities.iter().enumerate() {
            let d = rows.d1[k * nq + j].abs();
            if q.speed.is_finite() && d > 0.0 {
                x_max[k] = x_max[k].min((q.speed / d).powi(2));
            }
        }
        x_max[k] *= scales.speed[k];
        if stop.get(k).copied().unwrap_or(false) {
            x_max[k] = 0.0;
        }
    }
    ToppProblem {
        grid: rows.grid.clone(),
        x_max,
        rows: m,
        a,
        b,
        limit,
    }
}

/// The C2 time law through the profile: knots at the grid points, speeds
/// `sqrt(x_k)`, accelerations the mean of the neighbouring controls (0 at
/// rest and at the ends).
pub(crate) fn law(grid: &[f64], p: &ToppProfile) -> TimeLaw {
    let n = grid.len();
    let mut knots = Vec::with_capacity(n);
    let mut t = 0.0;
    for k in 0..n {
        let v = p.x[k].max(0.0).sqrt();
        if k > 0 {
            let vp = p.x[k - 1].max(0.0).sqrt();
            t += 2.0 * (grid[k] - grid[k - 1]) / (v + vp);
        }
        let a = if v == 0.0 || k == 0 || k == n - 1 {
            0.0
        } else {
            0.5 * (p.u[k - 1] + p.u[k])
        };
        knots.push([t, grid[k], v, a]);
    }
    TimeLaw::new(&knots)
}

/// The profile, its problem and its law for the current scales.
pub(crate) fn solve(
    rows: &Rows,
    quantities: &[Quantity],
    scales: &Scales,
    stop: &[bool],
) -> Result<(ToppProblem, ToppProfile, TimeLaw)> {
    let pr = problem(rows, quantities, scales, stop);
    let profile = pr.solve()?;
    let l = law(&rows.grid, &profile);
    Ok((pr, profile, l))
}
