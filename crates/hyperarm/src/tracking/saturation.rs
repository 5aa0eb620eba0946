//! The joint limits of a step: the box in the solver's coordinates, the
//! clamp after each step (eq. 28, or the paper's box of eq. 29), and the
//! saturating solve that takes a coordinate at its limit out of the task
//! instead of letting the clamp stall the loop.

use super::options::{Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions};
use super::rates::{solve_rates, GramSolve, TaskRates};
use crate::arm::Arm;
use crate::math::linalg::{gram, gram_remove, orthonormalize, project_columns, rate_of, rates_of};
use crate::math::trig::wrap_angle;
use std::f64::consts::PI;

/// The limits of one tracker: which box, and its bounds in the solver's
/// coordinates (set once from the arm and the options).
#[derive(Debug, Clone)]
pub(crate) struct LimitBox {
    coordinates: SolverCoordinates,
    limits: Limits,
    /// Bounds of each solver coordinate used to release saturated ones
    /// (infinite where the box is not in the solver's coordinates).
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
    /// Whether a coordinate at a bound can be taken out of the solve.
    pub(crate) saturable: bool,
    /// Equivalent coordinates with the exact limits: the saturated real
    /// angles become constraints on the rates ([`Saturation::constrain`]).
    pub(crate) constrain: bool,
    /// The largest `alpha` of eq. 29 per segment (rad).
    alpha_max: Vec<f64>,
}

impl LimitBox {
    /// The box of `options` for `arm`.
    pub(crate) fn new(arm: &Arm, options: &TrackOptions) -> Self {
        let dof = arm.dof();
        let mut lower = vec![f64::NEG_INFINITY; dof];
        let mut upper = vec![f64::INFINITY; dof];
        let alpha_max: Vec<f64> = arm
            .segments()
            .iter()
            .map(|s| s.limits.paper_alpha_max())
            .collect();
        let saturable = match (options.coordinates, options.limits) {
            (SolverCoordinates::Joint, Limits::Exact) => {
                for (i, s) in arm.segments().iter().enumerate() {
                    for k in 0..2 {
                        lower[2 * i + k] = s.limits.lower[k];
                        upper[2 * i + k] = s.limits.upper[k];
                    }
                }
                true
            }
            (SolverCoordinates::Equivalent, Limits::PaperBox) => {
                for (i, a) in alpha_max.iter().enumerate() {
                    upper[2 * i + 1] = *a;
                }
                true
            }
            _ => false,
        } && options.release_saturated;
        let constrain = options.release_saturated
            && options.coordinates == SolverCoordinates::Equivalent
            && options.limits == Limits::Exact;
        LimitBox {
            coordinates: options.coordinates,
            limits: options.limits,
            lower,
            upper,
            saturable,
            constrain,
            alpha_max,
        }
    }

    /// Whether the rate `r` drives coordinate `k`, at one of its bounds,
    /// further out.
    #[inline(always)]
    pub(crate) fn driven_out(&self, x: &[f64], k: usize, r: f64) -> bool {
        (x[k] >= self.upper[k] && r > 0.0) || (x[k] <= self.lower[k] && r < 0.0)
    }

    /// Enforces the limits on a state after a step; `theta` and `q` are
    /// scratch of the arm's sizes.
    pub(crate) fn apply(&self, arm: &Arm, x: &mut [f64], theta: &mut [[f64; 2]], q: &mut [f64]) {
        match (self.coordinates, self.limits) {
            (SolverCoordinates::Joint, Limits::Exact) => {
                for (c, s) in x.chunks_exact_mut(2).zip(arm.segments()) {
                    let t = s.limits.clamp([c[0], c[1]]);
                    c.copy_from_slice(&t);
                }
            }
            (SolverCoordinates::Equivalent, Limits::Exact) => {
                arm.joint_angles_into(x, theta);
                for (t, s) in theta.iter_mut().zip(arm.segments()) {
                    *t = s.limits.clamp(*t);
                }
                arm.equivalent_into(theta, x);
            }
            (SolverCoordinates::Joint, Limits::PaperBox) => {
                for (t, c) in theta.iter_mut().zip(x.chunks_exact(2)) {
                    *t = [c[0], c[1]];
                }
                arm.equivalent_into(theta, q);
                for (qi, amax) in q.chunks_exact_mut(2).zip(&self.alpha_max) {
                    qi[1] = qi[1].min(*amax);
                }
                arm.joint_angles_into(q, theta);
                x.copy_from_slice(theta.as_flattened());
            }
            (SolverCoordinates::Equivalent, Limits::PaperBox) => self.reflect_and_clamp(x),
        }
    }

    /// The box of eq. 29 in equivalent coordinates: a negative `alpha_i` is
    /// reflected (`Rz(b) S(-a) = Rz(b + pi) S(a) Rz(-pi)`: the same arm),
    /// then `alpha_i` is clamped and every `beta_i` wrapped into (-pi, pi].
    fn reflect_and_clamp(&self, x: &mut [f64]) {
        let n = self.alpha_max.len();
        for i in 0..n {
            if x[2 * i + 1] < 0.0 {
                x[2 * i + 1] = -x[2 * i + 1];
                x[2 * i] += PI;
                if i + 1 < n {
                    x[2 * i + 2] -= PI;
                }
            }
            x[2 * i + 1] = x[2 * i + 1].min(self.alpha_max[i]);
        }
        for i in 0..n {
            x[2 * i] = wrap_angle(x[2 * i]);
        }
    }
}

/// The saturated coordinates of a step and the scratch of the solves that
/// take them out.
#[derive(Debug, Clone)]
pub(crate) struct Saturation {
    /// The coordinates at a bound in this step (capacity 2N).
    at_limit: Vec<usize>,
    /// The coordinate the last solve took out, if it took out exactly one.
    pub(crate) last_fixed: Option<usize>,
    /// Equivalent coordinates with exact limits: `d theta / d q` (2N x 2N,
    /// row major), orthonormal rows spanning the gradients of the saturated
    /// real angles, and scratch for the differences.
    dtheta: Vec<f64>,
    basis: Vec<f64>,
    q_probe: Vec<f64>,
    theta_probe: Vec<[f64; 2]>,
    theta_now: Vec<[f64; 2]>,
    saturated: Vec<bool>,
}

impl Saturation {
    /// Buffers for `arm`.
    pub(crate) fn new(arm: &Arm) -> Self {
        let (n, dof) = (arm.segment_count(), arm.dof());
        Saturation {
            at_limit: Vec::with_capacity(dof),
            last_fixed: None,
            dtheta: vec![0.0; dof * dof],
            basis: vec![0.0; dof * dof],
            q_probe: vec![0.0; dof],
            theta_probe: vec![[0.0; 2]; n],
            theta_now: vec![[0.0; 2]; n],
            saturated: vec![false; dof],
        }
    }

    /// The rates of the task `e` into `rates.rate`: solved with every free
    /// column, then, while a coordinate at its bound is driven further out,
    /// re-solved without it (its column's share taken out of `A`, not `A`
    /// rebuilt).
    ///
    /// When the only coordinate at a bound is the one the last step took
    /// out, the solve without it comes first, and the one with every column
    /// only if that coordinate turns out to be released: by Sherman-Morrison
    /// both give its rate the same sign.
    #[inline(always)]
    pub(crate) fn solve<const M: usize>(
        &mut self,
        bounds: &LimitBox,
        rates: &mut TaskRates,
        x: &[f64],
        (e, solver): (&[f64; 6], &RateSolver),
        solve: GramSolve<M>,
    ) {
        let mut a = gram::<M>(&rates.task_cols, &rates.free);
        if !bounds.saturable {
            let y = solve(&a, e, solver);
            rates_of(&y, &rates.task_cols, &rates.free, &mut rates.rate);
            return;
        }
        self.at_limit.clear();
        let limits = bounds.lower.iter().zip(&bounds.upper);
        for (k, (&xk, (&lo, &hi))) in x.iter().zip(limits).enumerate() {
            if xk >= hi || xk <= lo {
                self.at_limit.push(k);
            }
        }
        let damped = matches!(*solver, RateSolver::DampedLeastSquares { damping } if damping > 0.0);
        let guess = match self.at_limit.as_slice() {
            &[k] if damped && self.last_fixed == Some(k) => Some(k),
            _ => None,
        };
        if let Some(k) = guess {
            // with B = A - t t^T + d2 I positive definite and u = B^-1 t, the
            // rate of k with every column is r / (1 + t . u), t . u >= 0,
            // where r is its rate without it
            let mut a_k = a;
            gram_remove(&mut a_k, &rates.task_cols[k]);
            let y = solve(&a_k, e, solver);
            if bounds.driven_out(x, k, rate_of(&rates.task_cols[k], &y)) {
                rates.free[k] = false;
                rates_of(&y, &rates.task_cols, &rates.free, &mut rates.rate);
                return;
            }
        }
        let mut y = solve(&a, e, solver);
        // at most one pass per coordinate, each checked
        let mut pass = 1;
        while self.fix_saturated(bounds, rates, x, &y, &mut a) && pass <= rates.free.len() {
            y = solve(&a, e, solver);
            pass += 1;
        }
        let mut fixed = self.at_limit.iter().filter(|&&k| !rates.free[k]);
        self.last_fixed = match (fixed.next(), fixed.next()) {
            (Some(&k), None) => Some(k),
            _ => None,
        };
        rates_of(&y, &rates.task_cols, &rates.free, &mut rates.rate);
    }

    /// One pass of [`Saturation::solve`]: fixes the free coordinates at a
    /// bound that the rates of the solve's `y` drive further out, taking
    /// their columns out of `a`; whether there were any.
    #[inline(always)]
    fn fix_saturated<const M: usize>(
        &self,
        bounds: &LimitBox,
        rates: &mut TaskRates,
        x: &[f64],
        y: &[f64; M],
        a: &mut [[f64; M]; M],
    ) -> bool {
        let mut changed = false;
        for &k in &self.at_limit {
            if rates.free[k] && bounds.driven_out(x, k, rate_of(&rates.task_cols[k], y)) {
                rates.free[k] = false;
                gram_remove(a, &rates.task_cols[k]);
                changed = true;
            }
        }
        changed
    }

    /// Equivalent coordinates with exact limits: a real angle `theta_k(q)`
    /// at its limit is the constraint `d theta_k / d q . q_dot = 0`. While
    /// the rates drive a real angle at a limit further out, its gradient (by
    /// central differences) joins the constraints and the task is re-solved
    /// in their null space: `q_dot = (J P)^+ e`, `P = I - U^T U` with `U` an
    /// orthonormal basis of the gradients.
    pub(crate) fn constrain(
        &mut self,
        arm: &Arm,
        rates: &mut TaskRates,
        x: &[f64],
        (e, solver): (&[f64; 6], &RateSolver),
        rows: TaskRows,
    ) {
        const AT_LIMIT: f64 = 1e-9;
        let dof = x.len();
        arm.joint_angles_into(x, &mut self.theta_now);
        let at = |t: &[[f64; 2]], k: usize| -> (bool, bool) {
            let s = &arm.segments()[k / 2].limits;
            let v = t[k / 2][k % 2];
            (
                v >= s.upper[k % 2] - AT_LIMIT,
                v <= s.lower[k % 2] + AT_LIMIT,
            )
        };
        if !(0..dof).any(|k| {
            let (hi, lo) = at(&self.theta_now, k);
            hi || lo
        }) {
            return;
        }
        self.angle_gradients(arm, x);
        self.saturated.fill(false);
        let mut rank = 0;
        for _ in 0..dof {
            let mut added = false;
            for k in 0..dof {
                if self.saturated[k] {
                    continue;
                }
                let (hi, lo) = at(&self.theta_now, k);
                if !(hi || lo) {
                    continue;
                }
                let row = &self.dtheta[k * dof..(k + 1) * dof];
                let td: f64 = row.iter().zip(&rates.rate).map(|(a, b)| a * b).sum();
                if !((hi && td > 0.0) || (lo && td < 0.0)) {
                    continue;
                }
                self.saturated[k] = true;
                if self.add_to_basis(k, rank, dof) {
                    rank += 1;
                    added = true;
                }
            }
            if !added {
                break;
            }
            project_columns(
                &rates.task_cols,
                &self.basis[..rank * dof],
                &mut rates.projected_cols,
            );
            rates.free.fill(true);
            let TaskRates {
                projected_cols,
                free,
                rate,
                ..
            } = rates;
            solve_rates(rows, projected_cols, free, e, solver, rate);
        }
    }

    /// `d theta / d q` by central differences, row k = `d theta_k / d q`.
    fn angle_gradients(&mut self, arm: &Arm, x: &[f64]) {
        const H: f64 = 1e-7;
        let dof = x.len();
        for j in 0..dof {
            self.q_probe.copy_from_slice(x);
            self.q_probe[j] = x[j] + H;
            arm.joint_angles_into(&self.q_probe, &mut self.theta_probe);
            for k in 0..dof {
                self.dtheta[k * dof + j] = self.theta_probe[k / 2][k % 2];
            }
            self.q_probe[j] = x[j] - H;
            arm.joint_angles_into(&self.q_probe, &mut self.theta_probe);
            for k in 0..dof {
                let d = self.dtheta[k * dof + j] - self.theta_probe[k / 2][k % 2];
                // theta is continuous; a jump of the wrap is not a rate
                self.dtheta[k * dof + j] = wrap_angle(d) / (2.0 * H);
            }
        }
    }

    /// Gradient row `k` orthonormalised against the `rank` basis rows so
    /// far, stored as row `rank`; whether it is independent of them.
    fn add_to_basis(&mut self, k: usize, rank: usize, dof: usize) -> bool {
        let (done, rest) = self.basis.split_at_mut(rank * dof);
        let u = &mut rest[..dof];
        u.copy_from_slice(&self.dtheta[k * dof..(k + 1) * dof]);
        orthonormalize(u, done, |_, _| {}).is_some()
    }
}
