//! The prioritised step, beyond the paper: (1) the active obstacle
//! constraints, (2) the task in their null space, (3) the secondary
//! objectives in the null space of both; joints that would cross a limit
//! within the step are saturated and the rest re-solved (saturation in the
//! null space). See `docs/redundancy.md`.

use super::constraints::Constraints;
use super::options::{Phase, TaskRows};
use super::rates::{solve_rates, TaskRates};
use super::saturation::LimitBox;
use crate::arm::Arm;
use crate::math::linalg::{orthonormalize, project_columns, project_out5, project_out6};
use crate::redundancy::objectives::{self, Manipulability};
use crate::redundancy::obstacles::Clearance;
use crate::redundancy::tensions::TensionPenalty;
use crate::redundancy::Redundancy;

/// Largest Euclidean norm (rad) of the null-space motion of the secondary
/// objectives in one Euler step: `|theta_dot_0| dt` is scaled down to this,
/// so a steep gradient cannot throw the arm about.
pub const MAX_NULL_STEP: f64 = 0.01;

/// With obstacles, how often the rates of a step that would end a pair
/// closer than the clearance are solved again with the second-order loss of
/// the distance added to the constraints.
pub const MAX_CORRECTIONS: usize = 3;

/// With obstacles, how often such a step is then halved before it is
/// dropped.
pub const MAX_STEP_HALVINGS: usize = 16;

/// What held the arm back: the steps in which obstacle constraints were
/// active, the closest link-obstacle pair in them, and how many constraints
/// were active in the last step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HoldBack {
    /// Steps with an active obstacle constraint.
    pub steps: usize,
    /// The closest pair in those steps.
    pub closest: Option<Clearance>,
    /// Active constraints in the last step.
    pub last_active: usize,
}

/// What a prioritised step reads besides its own workspace.
pub(crate) struct Context<'a> {
    pub(crate) arm: &'a Arm,
    pub(crate) bounds: &'a LimitBox,
    pub(crate) rows: TaskRows,
    pub(crate) phase: &'a Phase,
    /// Factor of the objectives' rates (0: objectives off).
    pub(crate) objectives_scale: f64,
}

/// The workspace of the prioritised step.
#[derive(Debug, Clone)]
pub(crate) struct Prioritised {
    pub(crate) spec: Redundancy,
    objectives_on: bool,
    manip: Manipulability,
    /// The tension objective's buffers (with that objective only).
    tension: Option<TensionPenalty>,
    /// Null-space rates of the objectives, scratch for gradients.
    objective_rate: Vec<f64>,
    grad: Vec<f64>,
    /// The `motion` objective's reference (flat theta).
    pub(crate) reference: Vec<f64>,
    pub(crate) constraints: Constraints,
    /// Active constraints (indices into the candidates).
    active: Vec<usize>,
    /// Orthonormal rows spanning the active constraints, the coordinates of
    /// the constrained rates along them, and the constrained rates.
    basis: Vec<f64>,
    coef: Vec<f64>,
    constraint_rate: Vec<f64>,
    row: Vec<f64>,
    /// Rates of the joints taken out of the solve (saturated).
    fixed: Vec<f64>,
    /// The rates of the full solve while those of the constraints alone are
    /// found.
    full: Vec<f64>,
    pub(crate) hold: HoldBack,
}

impl Prioritised {
    /// The workspace of `spec` for `arm`.
    pub(crate) fn new(arm: &Arm, spec: Redundancy) -> Self {
        let dof = arm.dof();
        Prioritised {
            objectives_on: spec.objectives.is_active(),
            manip: Manipulability::new(arm),
            tension: spec
                .objectives
                .tensions
                .as_ref()
                .map(|t| TensionPenalty::new(&t.model)),
            objective_rate: vec![0.0; dof],
            grad: vec![0.0; dof],
            reference: vec![0.0; dof],
            constraints: Constraints::new(arm, &spec),
            active: Vec::with_capacity(dof),
            basis: vec![0.0; dof * dof],
            coef: vec![0.0; dof],
            constraint_rate: vec![0.0; dof],
            row: vec![0.0; dof],
            fixed: vec![0.0; dof],
            full: vec![0.0; dof],
            hold: HoldBack::default(),
            spec,
        }
    }

    /// One step from `x` (joint coordinates, active angles `theta`) with the
    /// task velocity `e`; `theta` and `q` are then scratch of the clamp.
    pub(crate) fn step(
        &mut self,
        cx: &Context<'_>,
        rates: &mut TaskRates,
        (theta, q): (&mut [[f64; 2]], &mut [f64]),
        x: &mut [f64],
        e: &[f64; 6],
    ) {
        let dt = cx.phase.dt;
        self.objective_rates(cx.arm, theta, dt, cx.objectives_scale);
        self.constraints.collect(cx.arm, theta);
        let mut k = self.rates(cx, rates, x, e);
        if self.hold.last_active > 0 {
            self.hold.steps += 1;
            if let Some(c) = self.constraints.closest {
                if self.hold.closest.is_none_or(|b| c.distance < b.distance) {
                    self.hold.closest = Some(c);
                }
            }
        }
        if self.constraints.any() {
            // the constraints are linear, the distances are not: the step
            // (after the clamp) is measured; where it would end a pair
            // closer than the clearance the constraints ask in addition for
            // what the curvature lost and the rates are solved again, then
            // the step is halved; no step at all if none is accepted
            let (mut corrections, mut halvings) = (0, 0);
            loop {
                let c = &mut self.constraints;
                for ((t, xk), r) in c
                    .trial
                    .as_flattened_mut()
                    .iter_mut()
                    .zip(x.iter())
                    .zip(&rates.rate)
                {
                    *t = xk + k * r * dt;
                }
                cx.bounds
                    .apply(cx.arm, c.trial.as_flattened_mut(), theta, q);
                if c.keeps_clearance(cx.arm) {
                    x.copy_from_slice(c.trial.as_flattened());
                    c.accept_trial();
                    return;
                }
                if corrections < MAX_CORRECTIONS && k > 0.0 && c.correct(&rates.rate, k * dt) {
                    corrections += 1;
                    k = self.rates(cx, rates, x, e);
                } else if halvings < MAX_STEP_HALVINGS {
                    halvings += 1;
                    k *= 0.5;
                } else {
                    k = 0.0;
                    break;
                }
            }
        }
        for (xk, r) in x.iter_mut().zip(&rates.rate) {
            *xk += k * r * dt;
        }
        cx.bounds.apply(cx.arm, x, theta, q);
    }

    /// `z = -sum weight grad h` of the objectives at `theta`, times `scale`,
    /// scaled to at most [`MAX_NULL_STEP`] per step of `dt`.
    fn objective_rates(&mut self, arm: &Arm, theta: &[[f64; 2]], dt: f64, scale: f64) {
        let z = &mut self.objective_rate;
        z.fill(0.0);
        if !self.objectives_on || scale == 0.0 {
            return;
        }
        let flat = theta.as_flattened();
        let o = &self.spec.objectives;
        if o.joint_limits > 0.0 {
            objectives::joint_limit_gradient(arm, flat, &mut self.grad);
            for (z, g) in z.iter_mut().zip(&self.grad) {
                *z -= o.joint_limits * g;
            }
        }
        if let Some((w, post)) = &o.posture {
            if *w > 0.0 {
                for ((z, t), p) in z.iter_mut().zip(flat).zip(post.as_flattened()) {
                    *z -= w * (t - p);
                }
            }
        }
        if o.manipulability > 0.0 {
            self.manip.evaluate(arm, theta, Some(&mut self.grad));
            for (z, g) in z.iter_mut().zip(&self.grad) {
                *z += o.manipulability * g;
            }
        }
        if o.motion > 0.0 {
            for ((z, t), r) in z.iter_mut().zip(flat).zip(&self.reference) {
                *z -= o.motion * (t - r);
            }
        }
        if let (Some(t), Some(pen)) = (&o.tensions, &mut self.tension) {
            if t.weight > 0.0 {
                pen.gradient(t, theta, &mut self.grad);
                for (z, g) in z.iter_mut().zip(&self.grad) {
                    *z -= t.weight * g;
                }
            }
        }
        for z in z.iter_mut() {
            *z *= scale;
        }
        let n = z.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !n.is_finite() {
            z.fill(0.0);
        } else if n * dt > MAX_NULL_STEP {
            let k = MAX_NULL_STEP / (n * dt);
            for z in z.iter_mut() {
                *z *= k;
            }
        }
    }

    /// The rates of a step into `rates.rate`, and the factor (<= 1,
    /// [`Constraints::step_scale`]) the step is scaled by.
    fn rates(&mut self, cx: &Context<'_>, rates: &mut TaskRates, x: &[f64], e: &[f64; 6]) -> f64 {
        let dt = cx.phase.dt;
        self.constrained_rates(cx, rates, x, e, true);
        // a step that will be scaled down is scaled in the task first and
        // solved again: the joints saturate, and the constraints are met,
        // at the step actually taken
        let k = self.constraints.step_scale(&rates.rate, dt);
        if k < 1.0 {
            let ek = e.map(|v| v * k);
            self.constrained_rates(cx, rates, x, &ek, true);
        }
        self.hold.last_active = self.active.len();
        if self.constraints.violates(&rates.rate) {
            // the saturated joints left too few free ones for the
            // constraints (or a dependent active row was dropped): blend
            // towards the rates of the constraints alone, as far as every
            // candidate holds (task scaling)
            self.full.copy_from_slice(&rates.rate);
            self.constrained_rates(cx, rates, x, e, false);
            let s = self.constraints.blend_factor(&rates.rate, &self.full);
            for (r, f) in rates.rate.iter_mut().zip(&self.full) {
                *r += s * (f - *r);
            }
        }
        self.constraints.step_scale(&rates.rate, dt)
    }

    /// The active-set loop: the prioritised rates into `rates.rate`, with
    /// the joints that would cross a limit in this step saturated and the
    /// violated candidates added one at a time. Without `task`, the rates of
    /// the constraints (and the saturated joints) alone.
    fn constrained_rates(
        &mut self,
        cx: &Context<'_>,
        rates: &mut TaskRates,
        x: &[f64],
        e: &[f64; 6],
        task: bool,
    ) {
        let dof = x.len();
        rates.free.fill(true);
        self.fixed.fill(0.0);
        self.active.clear();
        for _ in 0..2 * dof + 2 {
            self.solve(cx, rates, e, task);
            let mut changed = cx.bounds.saturable && self.saturate(cx, rates, x);
            if !changed && self.active.len() < dof {
                changed = self.activate_worst(&rates.rate);
            }
            if !changed {
                break;
            }
        }
    }

    /// Saturation in the null space: a free joint whose rate would take it
    /// beyond its bound within the step is given the rate that reaches the
    /// bound (0 at the bound); whether any was.
    fn saturate(&mut self, cx: &Context<'_>, rates: &mut TaskRates, x: &[f64]) -> bool {
        let dt = cx.phase.dt;
        let mut changed = false;
        let bounds = cx.bounds.lower.iter().zip(&cx.bounds.upper);
        for ((((f, fx), &r), &xk), (&lo, &hi)) in rates
            .free
            .iter_mut()
            .zip(self.fixed.iter_mut())
            .zip(&rates.rate)
            .zip(x.iter())
            .zip(bounds)
        {
            let (rlo, rhi) = ((lo - xk) / dt, (hi - xk) / dt);
            if *f && (r > rhi || r < rlo) {
                *f = false;
                *fx = if r > rhi { rhi.max(0.0) } else { rlo.min(0.0) };
                changed = true;
            }
        }
        changed
    }

    /// Adds the most violated inactive candidate to the active set; whether
    /// there was one.
    fn activate_worst(&mut self, rate: &[f64]) -> bool {
        let c = &self.constraints;
        let mut worst: Option<usize> = None;
        let mut worst_v = 0.0;
        for k in 0..c.count {
            if self.active.contains(&k) {
                continue;
            }
            let v = c.shortfall(k, rate);
            if v > 1e-12 * (1.0 + c.row(k).1.abs()) && v > worst_v {
                worst_v = v;
                worst = Some(k);
            }
        }
        if let Some(k) = worst {
            self.active.push(k);
        }
        worst.is_some()
    }

    /// The prioritised rates for the current free set and active
    /// constraints into `rates.rate`.
    fn solve(&mut self, cx: &Context<'_>, rates: &mut TaskRates, e: &[f64; 6], task: bool) {
        let rank = self.constraint_basis(rates);
        let dof = rates.rate.len();
        // (2) the task in the null space of the constraints: columns of J P
        // with P = I - U^T U, and what the constrained rates already do
        project_columns(
            &rates.task_cols,
            &self.basis[..rank * dof],
            &mut rates.projected_cols,
        );
        let mut e2 = *e;
        for ((t, &f), &fx) in rates.task_cols.iter().zip(&rates.free).zip(&self.fixed) {
            if !f && fx != 0.0 {
                for r in 0..6 {
                    e2[r] -= t[r] * fx;
                }
            }
        }
        if rank > 0 {
            for (t, rc) in rates.task_cols.iter().zip(&self.constraint_rate) {
                for r in 0..6 {
                    e2[r] -= t[r] * rc;
                }
            }
        }
        if task {
            let TaskRates {
                projected_cols,
                free,
                rate,
                ..
            } = &mut *rates;
            solve_rates(cx.rows, projected_cols, free, &e2, &cx.phase.solver, rate);
        } else {
            rates.rate.fill(0.0);
        }
        if task && self.objectives_on && cx.objectives_scale != 0.0 {
            self.add_objectives(cx.rows, rates, rank);
        }
        if rank > 0 {
            for (r, c) in rates.rate.iter_mut().zip(&self.constraint_rate) {
                *r += c;
            }
        }
        for ((r, &f), &fx) in rates.rate.iter_mut().zip(&rates.free).zip(&self.fixed) {
            if !f {
                *r = fx;
            }
        }
    }

    /// (1) An orthonormal basis of the active rows (free columns) and the
    /// least-norm rates that meet them, `g_i . rate_c = b_i` less what the
    /// saturated joints already do; its rank.
    fn constraint_basis(&mut self, rates: &TaskRates) -> usize {
        let dof = rates.rate.len();
        let mut rank = 0;
        for &c in &self.active {
            let (g, b) = self.constraints.row(c);
            let mut rhs = b;
            for ((r, &gk), (&f, &fx)) in self
                .row
                .iter_mut()
                .zip(g)
                .zip(rates.free.iter().zip(&self.fixed))
            {
                *r = if f { gk } else { 0.0 };
                if !f {
                    rhs -= gk * fx;
                }
            }
            let coef = &self.coef;
            let independent = orthonormalize(&mut self.row, &self.basis[..rank * dof], |j, d| {
                rhs -= d * coef[j];
            });
            if let Some(norm) = independent {
                self.basis[rank * dof..(rank + 1) * dof].copy_from_slice(&self.row);
                self.coef[rank] = rhs / norm;
                rank += 1;
            }
        }
        self.constraint_rate.fill(0.0);
        for j in 0..rank {
            let u = &self.basis[j * dof..(j + 1) * dof];
            for (r, uv) in self.constraint_rate.iter_mut().zip(u) {
                *r += self.coef[j] * uv;
            }
        }
        rank
    }

    /// (3) The objectives' rates in the null space of the constraints (the
    /// `rank` basis rows) and of the task, added to `rates.rate`.
    fn add_objectives(&mut self, rows: TaskRows, rates: &mut TaskRates, rank: usize) {
        let dof = rates.rate.len();
        self.row.copy_from_slice(&self.objective_rate);
        for b in self.basis[..rank * dof].chunks_exact(dof) {
            let d: f64 = b
                .iter()
                .zip(&self.row)
                .zip(&rates.free)
                .map(|((u, z), f)| if *f { u * z } else { 0.0 })
                .sum();
            for (z, u) in self.row.iter_mut().zip(b) {
                *z -= d * u;
            }
        }
        match rows {
            TaskRows::Pointing => project_out5(&rates.projected_cols, &rates.free, &mut self.row),
            TaskRows::Full => project_out6(&rates.projected_cols, &rates.free, &mut self.row),
        }
        for (r, z) in rates.rate.iter_mut().zip(&self.row) {
            *r += z;
        }
    }
}
