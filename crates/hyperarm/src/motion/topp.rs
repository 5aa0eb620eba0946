//! Time-optimal path parameterisation by reachability analysis (TOPP-RA,
//! Pham and Pham 2018) on a grid in the path parameter `s`.
//!
//! The state at grid point `s_k` is `x_k = sdot^2`, the control on
//! `[s_k, s_{k+1}]` the path acceleration `u_k = sddot`, constant there, so
//! `x_{k+1} = x_k + 2 (s_{k+1} - s_k) u_k`. The constraints are those of
//! [`super::limits`] collocated at `s_k` (toppra's `Collocation`
//! discretisation):
//!
//! - `0 <= x_k <= x_max_k` (the speed limits and the acceleration rows whose
//!   `a` vanishes there);
//! - `|a_kr u_k + b_kr x_k| <= limit_kr` for every acceleration row r.
//!
//! The backward pass computes the controllable sets `K_k = [0, c_k]`: the
//! states at `s_k` from which an admissible control sequence reaches the
//! end state (rest, `c_K = 0`); `c_k` is the largest `x` for which the
//! interval of admissible `u` that also lands in `K_{k+1}` is not empty, a
//! two-variable linear programme solved exactly (its feasibility margin is
//! a concave piecewise-linear function of `x`, whose largest root Newton's
//! method finds from the right in a few steps). The forward pass starts at
//! rest and takes at every `s_k` the largest admissible `u_k` that keeps
//! `x_{k+1}` in `K_{k+1}`. The result is the time-optimal profile of the
//! discretised problem: at every grid point either an acceleration row is
//! at its bound (the largest `u`, or the smallest one on the boundary of
//! `K`), or the speed is at `x_max`.

use crate::error::{Error, Result};

/// The discretised problem: grid, speed bounds and acceleration rows.
#[derive(Debug, Clone, PartialEq)]
pub struct ToppProblem {
    /// The grid `s_0 < ... < s_K` (K + 1 points).
    pub grid: Vec<f64>,
    /// `x_max_k`, the largest `sdot^2` at each grid point (may be infinite).
    pub x_max: Vec<f64>,
    /// Number of acceleration rows per grid point.
    pub rows: usize,
    /// `a_kr`, `(K + 1) x rows` row-major.
    pub a: Vec<f64>,
    /// `b_kr`, `(K + 1) x rows` row-major.
    pub b: Vec<f64>,
    /// `limit_kr > 0`, `(K + 1) x rows` row-major.
    pub limit: Vec<f64>,
}

/// The profile along the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ToppProfile {
    /// `x_k = sdot^2` at the grid points (K + 1 values, 0 at both ends).
    pub x: Vec<f64>,
    /// `u_k = sddot` on each interval (K values).
    pub u: Vec<f64>,
    /// `c_k`, the largest controllable `x` at each grid point (K + 1).
    pub controllable: Vec<f64>,
}

impl ToppProblem {
    fn check(&self) -> Result<()> {
        let n = self.grid.len();
        if n < 2 {
            return Err(Error::invalid("topp.grid (count)", n, ">= 2"));
        }
        if self.x_max.len() != n
            || [&self.a, &self.b, &self.limit]
                .iter()
                .any(|v| v.len() != n * self.rows)
        {
            return Err(Error::shape(
                "topp",
                format!("x_max of {n} values and a, b, limit of {n} x rows"),
                "other lengths",
            ));
        }
        let increasing = |i: usize| self.grid[i] > self.grid[i - 1] && self.grid[i].is_finite();
        if let Some(i) = (1..n).find(|&i| !increasing(i)) {
            return Err(Error::invalid(
                format!("topp.grid[{i}]"),
                self.grid[i],
                format!("> topp.grid[{}]", i - 1),
            ));
        }
        Ok(())
    }

    /// The bounds `(lo, hi)` on `u` at grid point `k` for the state `x` from
    /// the acceleration rows alone (`(-inf, inf)` without rows).
    pub fn u_bounds(&self, k: usize, x: f64) -> (f64, f64) {
        let r = self.rows;
        let (a, b, l) = (
            &self.a[k * r..(k + 1) * r],
            &self.b[k * r..(k + 1) * r],
            &self.limit[k * r..(k + 1) * r],
        );
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for ((&a, &b), &l) in a.iter().zip(b).zip(l) {
            if a == 0.0 {
                continue;
            }
            let (p, q) = ((l - b * x) / a, (-l - b * x) / a);
            let (lo_r, hi_r) = if a > 0.0 { (q, p) } else { (p, q) };
            lo = lo.max(lo_r);
            hi = hi.min(hi_r);
        }
        (lo, hi)
    }

    /// The speed bound at `k`: `x_max_k` and the rows whose `a` vanishes
    /// (`|b x| <= limit`).
    fn speed_bound(&self, k: usize) -> f64 {
        let r = self.rows;
        let mut m = self.x_max[k];
        for j in k * r..(k + 1) * r {
            if self.a[j] == 0.0 && self.b[j] != 0.0 {
                m = m.min(self.limit[j] / self.b[j].abs());
            }
        }
        m.max(0.0)
    }

    /// The feasibility margin at `k` for the state `x` and the next set
    /// `[0, c]`: `hi(x) - lo(x)` of the admissible `u`, and its slope in `x`.
    fn margin(&self, k: usize, x: f64, c: f64) -> (f64, f64) {
        let r = self.rows;
        let d2 = 2.0 * (self.grid[k + 1] - self.grid[k]);
        // the next set: 0 <= x + d2 u <= c
        let (mut lo, mut lo_slope) = (-x / d2, -1.0 / d2);
        let (mut hi, mut hi_slope) = ((c - x) / d2, -1.0 / d2);
        for j in k * r..(k + 1) * r {
            let (a, b, l) = (self.a[j], self.b[j], self.limit[j]);
            if a == 0.0 {
                continue;
            }
            let slope = -b / a;
            let (p, q) = ((l - b * x) / a, (-l - b * x) / a);
            let (lo_r, hi_r) = if a > 0.0 { (q, p) } else { (p, q) };
            if lo_r > lo {
                (lo, lo_slope) = (lo_r, slope);
            }
            if hi_r < hi {
                (hi, hi_slope) = (hi_r, slope);
            }
        }
        (hi - lo, hi_slope - lo_slope)
    }

    /// `c_k`: the largest `x` in `[0, speed bound]` with a non-empty margin
    /// towards `[0, c]` (0 is always controllable: at rest `u = 0` admits
    /// every row).
    fn controllable(&self, k: usize, c: f64) -> f64 {
        let mut x = self.speed_bound(k);
        if !x.is_finite() {
            // no speed bound: the largest state that can still brake into
            // [0, c], found by Newton from a state beyond it
            x = c.max(1.0);
            while self.margin(k, x, c).0 >= 0.0 && x < f64::MAX / 4.0 {
                x *= 4.0;
            }
        }
        for _ in 0..64 {
            let (f, slope) = self.margin(k, x, c);
            if f >= 0.0 {
                return x;
            }
            if slope >= 0.0 || !slope.is_finite() {
                break;
            }
            let next = x - f / slope;
            if next.is_nan() || next >= x {
                break;
            }
            x = next.max(0.0);
        }
        // rounding: the last iterate by a hair (relative 1e-15, growing
        // eightfold), never by more than the rounding needs
        let mut hair = 1e-15;
        while hair < 1.0 {
            let y = x * (1.0 - hair);
            if self.margin(k, y, c).0 >= 0.0 {
                return y;
            }
            hair *= 8.0;
        }
        0.0
    }

    /// The time-optimal profile: backward controllable sets, then the
    /// greedy forward pass from rest to rest.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] or [`Error::ShapeMismatch`] for a grid
    /// that is not strictly increasing or arrays of the wrong lengths.
    pub fn solve(&self) -> Result<ToppProfile> {
        self.check()?;
        let n = self.grid.len();
        let mut c = vec![0.0; n];
        for k in (0..n - 1).rev() {
            c[k] = self.controllable(k, c[k + 1]);
        }
        let mut x = vec![0.0; n];
        let mut u = vec![0.0; n - 1];
        for k in 0..n - 1 {
            let d2 = 2.0 * (self.grid[k + 1] - self.grid[k]);
            let (_, hi) = self.u_bounds(k, x[k]);
            let uk = hi.min((c[k + 1] - x[k]) / d2);
            let next = (x[k] + d2 * uk).clamp(0.0, c[k + 1]);
            u[k] = (next - x[k]) / d2;
            x[k + 1] = next;
        }
        x[n - 1] = 0.0;
        u[n - 2] = -x[n - 2] / (2.0 * (self.grid[n - 1] - self.grid[n - 2]));
        Ok(ToppProfile {
            x,
            u,
            controllable: c,
        })
    }
}
