//! One local solve: Levenberg-Marquardt on the real active angles with the
//! exact joint limits of eq. 28 as a box, from one seed, on preallocated
//! buffers.
//!
//! The residual is `r = [p_t - p_e; s e_o]` (3, 5 or 6 rows): the position
//! error, and the orientation error `e_o` weighted by a length `s` (m/rad):
//! for a pointing target the deviation `dO` of eqs. 15-16 in the two
//! directions perpendicular to the end axis (the roll is free), for a pose
//! the rotation vector of `R_t R_e^T`. The Jacobian is the chain-rule
//! Jacobian of the real arm ([`Arm::fk_joint_jacobian_into`]: the end frame
//! and the 6 x 2N columns in one walk), its angular rows projected or
//! weighted the same way.
//!
//! A step solves `(J_f J_f^T + mu I) y = r`, `dtheta_f = J_f^T y` over the
//! free coordinates `f` (the Levenberg-Marquardt step in its dual, task-sized
//! form: 3 to 6 unknowns whatever the number of joints), where a coordinate
//! at a bound that the step drives further out is taken out and the step
//! solved again; every coordinate at a bound that the step drives inwards
//! stays free, so a joint pinned at its limit is released as soon as the
//! task pulls it back. The step is then projected onto the box, and kept
//! when it lowers `|r|^2` (`mu` / 3), else `mu` x 4 and retried.
//! `docs/reach.md` has the choices and the figures.

use super::target::{IkTarget, Orientation};
use crate::arm::model::Arm;
use crate::frame::{angle_between, direction_deviation, perpendicular_axis, Frame};
use crate::math::linalg::{gram, gram_remove, ldl_solve, rates_of};
use crate::tracking::budget::Budget;
use nalgebra::{Rotation3, Vector3};

/// The initial `mu` relative to the largest diagonal entry of `J J^T`.
const MU_INITIAL: f64 = 1e-3;
/// `mu` never falls below this fraction of the largest diagonal entry.
const MU_FLOOR: f64 = 1e-14;
/// Beyond this `mu` (relative) no step lowers the cost: a local minimum.
const MU_STALL: f64 = 1e8;
/// Iterations over which an attempt must halve its cost or give up.
const STALL_WINDOW: usize = 12;

/// What a local solve minimises: the target, its rows (3: position only,
/// whatever the target's orientation; 5: pointing; 6: pose) and the weight
/// `scale` (m/rad) of the orientation rows.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Task<'a> {
    pub(crate) target: &'a IkTarget,
    pub(crate) rows: usize,
    pub(crate) scale: f64,
}

/// The errors of a configuration against a task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Errors {
    /// `|p_t - p_e|` (m).
    pub(crate) pos: f64,
    /// The direction angle or the rotation angle (rad); 0 for 3 rows.
    pub(crate) dir: f64,
}

impl Errors {
    /// Whether both errors are within `factor` times the tolerances.
    pub(crate) fn within(&self, tol: [f64; 2], factor: f64) -> bool {
        self.pos <= factor * tol[0] && self.dir <= factor * tol[1]
    }
}

/// Why a local solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    /// The model errors are within half the tolerances.
    Converged,
    /// No step lowers the cost, or too slowly: a local minimum.
    Stalled,
    /// The iteration budget of the attempt ran out.
    Iterations,
    /// The wall-clock budget of the solve ran out.
    Time,
}

/// The end of a local solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Outcome {
    pub(crate) iterations: usize,
    pub(crate) stop: Stop,
    /// The final `|r|^2`.
    pub(crate) cost: f64,
}

/// The residual of `task` at the end frame `frame`, and its errors.
fn residual(task: &Task, frame: &Frame) -> ([f64; 6], Errors) {
    let dp = task.target.position() - frame.translation;
    let mut r = [dp[0], dp[1], dp[2], 0.0, 0.0, 0.0];
    let s = task.scale;
    let dir = match (task.rows, task.target.orientation()) {
        (5, Orientation::Direction(a_t)) => {
            let a_e = frame.z_axis();
            let d_o = direction_deviation(&a_e, a_t);
            let b1 = perpendicular_axis(&a_e);
            let b2 = a_e.cross(&b1);
            r[3] = s * b1.dot(&d_o);
            r[4] = s * b2.dot(&d_o);
            angle_between(&a_e, a_t)
        }
        (6, Orientation::Rotation(r_t)) => {
            let rv = rotation_vector(&(r_t * frame.rotation.transpose()));
            for k in 0..3 {
                r[3 + k] = s * rv[k];
            }
            rv.norm()
        }
        _ => 0.0,
    };
    let pos = dp.norm();
    (r, Errors { pos, dir })
}

/// The rotation vector (axis times angle, rad) of a rotation matrix.
fn rotation_vector(m: &nalgebra::Matrix3<f64>) -> Vector3<f64> {
    Rotation3::from_matrix_unchecked(*m).scaled_axis()
}

/// The errors of the real arm's full chain ([`Arm::fk_joints_unchecked`])
/// at `theta` against every row of `target`.
pub(crate) fn measure(arm: &Arm, target: &IkTarget, theta: &[[f64; 2]]) -> (Errors, Frame) {
    let frame = arm.fk_joints_unchecked(theta);
    let task = Task {
        target,
        rows: target.rows(),
        scale: 1.0,
    };
    (residual(&task, &frame).1, frame)
}

/// The task columns (first `task.rows` entries) of the Jacobian columns
/// `cols` at `frame`.
fn task_columns(task: &Task, frame: &Frame, cols: &[[f64; 6]], tcols: &mut [[f64; 6]]) {
    let s = task.scale;
    match task.rows {
        5 => {
            let a_e = frame.z_axis();
            let b1 = perpendicular_axis(&a_e) * s;
            let b2 = a_e.cross(&b1);
            for (t, c) in tcols.iter_mut().zip(cols) {
                let w = Vector3::new(c[3], c[4], c[5]);
                *t = [c[0], c[1], c[2], b1.dot(&w), b2.dot(&w), 0.0];
            }
        }
        6 => {
            for (t, c) in tcols.iter_mut().zip(cols) {
                *t = [c[0], c[1], c[2], s * c[3], s * c[4], s * c[5]];
            }
        }
        _ => {
            for (t, c) in tcols.iter_mut().zip(cols) {
                *t = [c[0], c[1], c[2], 0.0, 0.0, 0.0];
            }
        }
    }
}

fn squared(r: &[f64; 6]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// The buffers of the local solve, sized for one arm (2N coordinates).
#[derive(Debug, Clone)]
pub(crate) struct Local {
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// The configuration: the seed on entry, the result on exit.
    pub(crate) theta: Vec<[f64; 2]>,
    trial: Vec<[f64; 2]>,
    cols: Vec<[f64; 6]>,
    trial_cols: Vec<[f64; 6]>,
    tcols: Vec<[f64; 6]>,
    free: Vec<bool>,
    step: Vec<f64>,
}

impl Local {
    /// The buffers and the joint box of `arm`.
    pub(crate) fn new(arm: &Arm) -> Self {
        let (n, dof) = (arm.segment_count(), arm.dof());
        let bound = |upper: bool| -> Vec<f64> {
            arm.segments()
                .iter()
                .flat_map(|s| {
                    if upper {
                        s.limits.upper
                    } else {
                        s.limits.lower
                    }
                })
                .collect()
        };
        Local {
            lower: bound(false),
            upper: bound(true),
            theta: vec![[0.0; 2]; n],
            trial: vec![[0.0; 2]; n],
            cols: vec![[0.0; 6]; dof],
            trial_cols: vec![[0.0; 6]; dof],
            tcols: vec![[0.0; 6]; dof],
            free: vec![true; dof],
            step: vec![0.0; dof],
        }
    }

    /// Sets the configuration to `seed`, clamped into the joint box.
    pub(crate) fn start_from(&mut self, seed: &[[f64; 2]]) {
        for (k, (x, v)) in self
            .theta
            .as_flattened_mut()
            .iter_mut()
            .zip(seed.as_flattened())
            .enumerate()
        {
            *x = v.clamp(self.lower[k], self.upper[k]);
        }
    }

    /// Runs the local solve of `task` from `self.theta` for at most
    /// `max_iterations` steps (each one evaluation of the end frame and the
    /// Jacobian); `self.theta` holds the configuration reached, within the box.
    pub(crate) fn run(
        &mut self,
        arm: &Arm,
        task: &Task,
        tol: [f64; 2],
        max_iterations: usize,
        budget: &mut Budget,
    ) -> Outcome {
        match task.rows {
            3 => self.run_rows::<3>(arm, task, tol, max_iterations, budget),
            5 => self.run_rows::<5>(arm, task, tol, max_iterations, budget),
            _ => self.run_rows::<6>(arm, task, tol, max_iterations, budget),
        }
    }

    /// [`Local::run`] for `M` task rows.
    fn run_rows<const M: usize>(
        &mut self,
        arm: &Arm,
        task: &Task,
        tol: [f64; 2],
        max_iterations: usize,
        budget: &mut Budget,
    ) -> Outcome {
        let frame = arm.fk_joint_jacobian_into(&self.theta, &mut self.cols);
        let (mut r, mut err) = residual(task, &frame);
        let mut cost = squared(&r);
        task_columns(task, &frame, &self.cols, &mut self.tcols);
        self.free.fill(true);
        let mut a = gram::<M>(&self.tcols, &self.free);
        let scale = (0..M).map(|i| a[i][i]).fold(f64::MIN_POSITIVE, f64::max);
        let mut mu = MU_INITIAL * scale;
        let mut window = cost;
        let outcome = |iterations, stop, cost| Outcome {
            iterations,
            stop,
            cost,
        };
        for it in 0..max_iterations {
            if err.within(tol, 0.5) {
                return outcome(it, Stop::Converged, cost);
            }
            if budget.step() {
                return outcome(it, Stop::Time, cost);
            }
            if it > 0 && it % STALL_WINDOW == 0 {
                if cost > 0.5 * window {
                    return outcome(it, Stop::Stalled, cost);
                }
                window = cost;
            }
            self.box_step::<M>(&a, mu, &r);
            let frame = arm.fk_joint_jacobian_into(&self.trial, &mut self.trial_cols);
            let (r_t, err_t) = residual(task, &frame);
            let cost_t = squared(&r_t);
            if cost_t < cost {
                std::mem::swap(&mut self.theta, &mut self.trial);
                std::mem::swap(&mut self.cols, &mut self.trial_cols);
                (r, err, cost) = (r_t, err_t, cost_t);
                task_columns(task, &frame, &self.cols, &mut self.tcols);
                self.free.fill(true);
                a = gram::<M>(&self.tcols, &self.free);
                mu = (mu / 3.0).max(MU_FLOOR * scale);
            } else {
                mu *= 4.0;
                if mu > MU_STALL * scale {
                    return outcome(it + 1, Stop::Stalled, cost);
                }
            }
        }
        let stop = if err.within(tol, 0.5) {
            Stop::Converged
        } else {
            Stop::Iterations
        };
        outcome(max_iterations, stop, cost)
    }

    /// The step of the free coordinates for `mu` into `self.trial`
    /// (projected onto the box): the coordinates at a bound that the step
    /// drives out are taken out one pass at a time (`a` is `J J^T` of all
    /// columns, lower triangle).
    fn box_step<const M: usize>(&mut self, a: &[[f64; M]; M], mu: f64, r: &[f64; 6]) {
        let mut a = *a;
        self.free.fill(true);
        let x = self.theta.as_flattened();
        for _ in 0..=x.len() {
            let Some(y) = ldl_solve::<M>(&a, mu, r) else {
                // not positive definite: only rounding at a huge mu; no step
                self.step.fill(0.0);
                break;
            };
            rates_of(&y, &self.tcols, &self.free, &mut self.step);
            let mut changed = false;
            for (k, &s) in self.step.iter().enumerate() {
                let out = (x[k] >= self.upper[k] && s > 0.0) || (x[k] <= self.lower[k] && s < 0.0);
                if self.free[k] && out {
                    self.free[k] = false;
                    gram_remove(&mut a, &self.tcols[k]);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        for (k, t) in self.trial.as_flattened_mut().iter_mut().enumerate() {
            let v = if self.free[k] {
                x[k] + self.step[k]
            } else {
                x[k]
            };
            *t = v.clamp(self.lower[k], self.upper[k]);
        }
    }
}
