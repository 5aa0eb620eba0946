//! Time-optimal timing of a phase: its grid in `s`, the constraint rows of
//! the limits along `theta(s)`, the profile of [`super::topp`], the C2 time
//! law through it ([`super::blend`]), and the repair that keeps every
//! sample within the limits.
//!
//! The control `u_k` of grid interval `[s_k, s_{k+1}]` (length `h`) is
//! constrained at both its ends and at its midpoint, each in the state the
//! profile has there: `x_k`, `x_k + h u_k` and `x_k + 2 h u_k`. An
//! acceleration limit `|d1 u + d2 x| <= A` at the midpoint is then the row
//! `|(d1 + h d2) u + d2 x_k| <= A` of interval k, at its end `|(d1 + 2 h
//! d2) u + d2 x_k| <= A`; a speed limit `x <= (V / |d1|)^2` at the midpoint
//! the row `|h u + x_k| <= (V / |d1|)^2` (toppra's `Collocation` keeps the
//! first of the three only, and its profile breaks the limits between the
//! grid points). Along a joint path the acceleration is quadratic in `s`
//! on a grid interval, so three points hold it closely.
//!
//! The blended law can still exceed a limit at a sample, near a switch or
//! a rest: the repair lowers the limits at the grid points governing every
//! law interval whose samples exceed one, by the excess, and solves again
//! (at most [`MAX_REPAIRS`] times); what still exceeds then is removed by
//! slowing the phase uniformly (speeds divide by the factor, accelerations
//! by its square), a factor of a few parts in ten thousand.

use super::blend::{self, Blended};
use super::limits::Quantity;
use super::spline::CubicSpline;
use super::topp::{ToppProblem, ToppProfile};
use super::verify::PhaseCheck;
use crate::cables::CableModel;
use crate::error::Result;

/// Most re-solves of the repair.
pub const MAX_REPAIRS: usize = 16;
/// Most uniform slow-downs after the repair.
pub const MAX_SLOWDOWNS: usize = 4;
/// A uniform slow-down divides the time by the largest ratio and this much
/// more: the samples of the slowed phase fall elsewhere on the path, where
/// the peak may be a hair higher than at the samples before.
pub const SLOWDOWN_MARGIN: f64 = 1e-4;
/// The repair lowers a limit by the excess and this much more.
pub const REPAIR_MARGIN: f64 = 1e-3;

/// The grid: every knot interval divided into `per` equal parts (two at
/// least for a single interval: the law needs a moving grid point between
/// the two at rest).
pub(crate) fn grid(knots: &[f64], per: usize) -> Vec<f64> {
    let per = if knots.len() == 2 { per.max(2) } else { per };
    let mut g = Vec::with_capacity((knots.len() - 1) * per + 1);
    for w in knots.windows(2) {
        for j in 0..per {
            g.push(w[0] + (w[1] - w[0]) * (j as f64 / per as f64));
        }
    }
    g.push(knots[knots.len() - 1]);
    g
}

/// The path derivatives of every constrained quantity at the grid points
/// and the midpoints of the grid intervals: `d1` and `d2` (`(2 K + 1) x
/// quantities` row-major, grid point k at row `2 k`, the midpoint of
/// interval k at `2 k + 1`), in the quantity's own coordinate (rad or m)
/// per unit of `s`.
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
    let points = 2 * grid.len() - 1;
    let mut d1 = vec![0.0; points * nq];
    let mut d2 = vec![0.0; points * nq];
    for k in 0..points {
        let s = if k % 2 == 0 {
            grid[k / 2]
        } else {
            0.5 * (grid[k / 2] + grid[k / 2 + 1])
        };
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

/// The profile is solved for the limits lowered by this fraction: at the
/// limit, a sample's rounding would otherwise exceed it by a few parts in
/// 1e13.
pub const LIMIT_MARGIN: f64 = 1e-9;

/// Per grid point: the factors on the speed bound (on `x`) and on the
/// acceleration limits, 1 - [`LIMIT_MARGIN`] before any repair.
#[derive(Debug, Clone)]
pub(crate) struct Scales {
    pub(crate) speed: Vec<f64>,
    pub(crate) accel: Vec<f64>,
}

impl Scales {
    pub(crate) fn new(n: usize) -> Self {
        let f = 1.0 - LIMIT_MARGIN;
        Scales {
            speed: vec![f * f; n],
            accel: vec![f; n],
        }
    }

    /// Lowers the limits at the grid points governing every interval of
    /// the law (`governed_by`) whose samples exceed one; whether anything
    /// changed.
    pub(crate) fn repair(&mut self, check: &PhaseCheck, governed_by: &[[usize; 2]]) -> bool {
        let mut changed = false;
        for (r, g) in check.law_ratios.iter().zip(governed_by) {
            for (f, scale) in [(r[0] * r[0], &mut self.speed), (r[1], &mut self.accel)] {
                if f > 1.0 {
                    for v in &mut scale[g[0]..=g[1]] {
                        *v /= f * (1.0 + REPAIR_MARGIN);
                    }
                    changed = true;
                }
            }
        }
        changed
    }
}

/// The problem of `rows` with the limits of `quantities` lowered by
/// `scales`, at rest at the grid points where `stop` is true: per grid
/// interval the acceleration rows at its start, midpoint and end, then the
/// speed rows at its midpoint (module doc).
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
    let speed: Vec<usize> = (0..nq)
        .filter(|&j| quantities[j].speed.is_finite())
        .collect();
    let g = rows.grid.len();
    let m = 3 * accel.len() + speed.len();
    let (mut a, mut b, mut limit) = (vec![0.0; g * m], vec![0.0; g * m], vec![1.0; g * m]);
    let x_max: Vec<f64> = (0..g)
        .map(|k| {
            let sdot = speed_bound(rows, quantities, &speed, 2 * k);
            let stopped = stop.get(k).copied().unwrap_or(false);
            if stopped {
                0.0
            } else {
                sdot * scales.speed[k]
            }
        })
        .collect();
    for k in 0..g - 1 {
        let h = rows.grid[k + 1] - rows.grid[k];
        let at = |point: usize, j: usize| (rows.d1[point * nq + j], rows.d2[point * nq + j]);
        let row = k * m;
        for (r, &j) in accel.iter().enumerate() {
            let lim = quantities[j].accel;
            let (s_lim, e_lim) = (scales.accel[k], scales.accel[k + 1]);
            let cells = [
                (at(2 * k, j), 0.0, s_lim),
                (at(2 * k + 1, j), h, s_lim.min(e_lim)),
                (at(2 * k + 2, j), 2.0 * h, e_lim),
            ];
            for (c, ((d1, d2), dx, scale)) in cells.into_iter().enumerate() {
                let i = row + 3 * r + c;
                (a[i], b[i], limit[i]) = (d1 + dx * d2, d2, lim * scale);
            }
        }
        let mid = speed_bound(rows, quantities, &speed, 2 * k + 1)
            * scales.speed[k].min(scales.speed[k + 1]);
        if mid.is_finite() {
            let i = row + 3 * accel.len();
            (a[i], b[i], limit[i]) = (h, 1.0, mid);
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

/// The largest `x = sdot^2` the speed limits of `speed` allow at row
/// `point` of `rows` (infinite without one).
fn speed_bound(rows: &Rows, quantities: &[Quantity], speed: &[usize], point: usize) -> f64 {
    let nq = quantities.len();
    speed
        .iter()
        .map(|&j| {
            let d = rows.d1[point * nq + j].abs();
            if d > 0.0 {
                (quantities[j].speed / d).powi(2)
            } else {
                f64::INFINITY
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// The profile, its problem and its blended law for the current scales.
pub(crate) fn solve(
    rows: &Rows,
    quantities: &[Quantity],
    scales: &Scales,
    stop: &[bool],
) -> Result<(ToppProblem, ToppProfile, Blended)> {
    let pr = problem(rows, quantities, scales, stop);
    let profile = pr.solve()?;
    let l = blend::law(&rows.grid, &profile);
    Ok((pr, profile, l))
}
