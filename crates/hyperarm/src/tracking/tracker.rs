//! One step of the resolved-rate loop (eqs. 13-19) and the tracker that
//! keeps its buffers: build it once; [`Tracker::step`] then runs without
//! allocating.

use super::options::{Phase, SolverCoordinates, TaskRows, TrackOptions};
use super::prioritised::{Context, HoldBack, Prioritised};
use super::rates::{solve_gram5, solve_gram6, TaskRates};
use super::result::StepErrors;
use super::saturation::{LimitBox, Saturation};
use crate::arm::Arm;
use crate::error::{check_vector, Error, Result};
use crate::frame::{angle_between, direction_deviation, Frame};
use crate::math::simd::fused_fn;
use crate::paths::Node;
use crate::redundancy::Redundancy;
use nalgebra::Vector3;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// The resolved-rate loop with its buffers, for one arm and one set of
/// options. It owns a copy of its arm.
#[derive(Debug, Clone)]
pub struct Tracker {
    pub(crate) arm: Arm,
    pub(crate) options: TrackOptions,
    pub(crate) bounds: LimitBox,
    pub(crate) saturation: Saturation,
    pub(crate) rates: TaskRates,
    /// Jacobian columns in the solver's coordinates.
    cols: Vec<[f64; 6]>,
    /// The real active angles of the last evaluation (and scratch).
    pub(crate) theta: Vec<[f64; 2]>,
    /// Equivalent coordinates (scratch).
    q: Vec<f64>,
    /// End frame of the last evaluation.
    frame: Frame,
    /// The direction deviation `dO` of the last evaluation (eqs. 15-16).
    dir_deviation: Vector3<f64>,
    /// Secondary objectives and obstacles (`None`: the paper's loop).
    prioritised: Option<Box<Prioritised>>,
    /// Factor of the objectives' null-space rates (1 on, 0 off).
    objectives_scale: f64,
    /// Raised from another thread to stop a long call.
    pub(crate) stop: StopFlag,
}

/// The flag that stops a tracker's long calls; a clone of the tracker gets
/// a flag of its own.
#[derive(Debug, Default)]
pub(crate) struct StopFlag(Arc<AtomicBool>);

impl Clone for StopFlag {
    fn clone(&self) -> Self {
        StopFlag::default()
    }
}

impl StopFlag {
    /// The shared flag.
    pub(crate) fn flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.0)
    }
}

impl Tracker {
    /// Validates `options` against `arm` and allocates the buffers.
    ///
    /// # Errors
    /// The errors of [`TrackOptions::validate`].
    pub fn new(arm: &Arm, options: TrackOptions) -> Result<Self> {
        options.validate(arm)?;
        let (n, dof) = (arm.segment_count(), arm.dof());
        Ok(Tracker {
            bounds: LimitBox::new(arm, &options),
            saturation: Saturation::new(arm),
            rates: TaskRates::new(dof),
            cols: vec![[0.0; 6]; dof],
            theta: vec![[0.0; 2]; n],
            q: vec![0.0; dof],
            frame: Frame::identity(),
            dir_deviation: Vector3::zeros(),
            prioritised: None,
            objectives_scale: 1.0,
            stop: StopFlag::default(),
            arm: arm.clone(),
            options,
        })
    }

    /// [`Tracker::new`] with secondary objectives and obstacles; with an
    /// inactive `redundancy` (no weight, no obstacle) the same as
    /// [`Tracker::new`].
    ///
    /// # Errors
    /// The errors of [`TrackOptions::validate`] and [`Redundancy::validate`];
    /// [`Error::InvalidParameter`] for an active `redundancy` with
    /// [`SolverCoordinates::Equivalent`] (its objectives and distances are
    /// functions of the real active angles).
    pub fn with_redundancy(
        arm: &Arm,
        options: TrackOptions,
        redundancy: Redundancy,
    ) -> Result<Self> {
        let mut t = Tracker::new(arm, options)?;
        redundancy.validate(arm)?;
        if redundancy.is_active() && t.options.coordinates != SolverCoordinates::Joint {
            return Err(Error::invalid(
                "coordinates",
                "equivalent",
                "joint when secondary objectives or obstacles are given",
            ));
        }
        if redundancy.is_active() {
            t.prioritised = Some(Box::new(Prioritised::new(arm, redundancy)));
        }
        Ok(t)
    }

    /// The secondary objectives and obstacles (`None` for the paper's loop).
    pub fn redundancy(&self) -> Option<&Redundancy> {
        self.prioritised.as_ref().map(|p| &p.spec)
    }

    /// Sets the state (in the solver's coordinates) the `motion` objective
    /// pulls towards; [`Tracker::track`] sets it to each node's start.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::NonFinite`] for a bad state.
    pub fn set_motion_reference(&mut self, x: &[f64]) -> Result<()> {
        self.check_state(x)?;
        if let Some(p) = self.prioritised.as_mut() {
            p.reference.copy_from_slice(x);
        }
        Ok(())
    }

    /// Turns the secondary objectives on or off for the following steps (on
    /// from [`Tracker::new`]); obstacles are avoided either way.
    pub fn set_objectives_active(&mut self, on: bool) {
        self.objectives_scale = if on { 1.0 } else { 0.0 };
    }

    /// Whether the secondary objectives act in the following steps.
    pub fn objectives_active(&self) -> bool {
        self.objectives_scale != 0.0
    }

    /// What the obstacle constraints did since the last call (or since the
    /// tracker was built), and starts counting anew.
    pub fn take_hold_back(&mut self) -> HoldBack {
        match self.prioritised.as_mut() {
            Some(p) => std::mem::take(&mut p.hold),
            None => HoldBack::default(),
        }
    }

    /// The flag that stops [`Tracker::track`] and the approaches of this
    /// tracker from another thread (an interrupt): raise it and the running
    /// call returns [`Error::Interrupted`] within [`super::TIME_CHECK_STEPS`]
    /// steps, lowering the flag.
    pub fn stop_flag(&self) -> Arc<AtomicBool> {
        self.stop.flag()
    }

    /// The options.
    pub fn options(&self) -> &TrackOptions {
        &self.options
    }

    /// The arm.
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// The start state in the solver's coordinates: [`TrackOptions::start`]
    /// (or the straight arm), mapped by [`Arm::equivalent`] for
    /// [`SolverCoordinates::Equivalent`].
    pub fn initial_state(&self) -> Vec<f64> {
        let theta = self
            .options
            .start
            .clone()
            .unwrap_or_else(|| vec![[0.0; 2]; self.arm.segment_count()]);
        self.state_of(&theta)
    }

    /// The state in the solver's coordinates of the active angles `theta`.
    pub(crate) fn state_of(&self, theta: &[[f64; 2]]) -> Vec<f64> {
        let mut x = vec![0.0; self.arm.dof()];
        self.state_into(theta, &mut x);
        x
    }

    /// [`Tracker::state_of`] into `x`.
    pub(crate) fn state_into(&self, theta: &[[f64; 2]], x: &mut [f64]) {
        match self.options.coordinates {
            SolverCoordinates::Joint => x.copy_from_slice(theta.as_flattened()),
            SolverCoordinates::Equivalent => self.arm.equivalent_into(theta, x),
        }
    }

    /// Checks a state: 2N finite values.
    pub(crate) fn check_state(&self, x: &[f64]) -> Result<()> {
        let what = match self.options.coordinates {
            SolverCoordinates::Joint => "theta flattened: theta_1_1, theta_1_2, ...",
            SolverCoordinates::Equivalent => "q: beta_1, alpha_1, ...",
        };
        check_vector("state", x, self.arm.dof(), what)
    }

    /// The real active angles of a state.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::NonFinite`] for a bad state.
    pub fn theta_of(&mut self, x: &[f64]) -> Result<Vec<[f64; 2]>> {
        self.check_state(x)?;
        self.load_theta(x);
        Ok(self.theta.clone())
    }

    /// The equivalent coordinates of a state.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::NonFinite`] for a bad state.
    pub fn q_of(&mut self, x: &[f64]) -> Result<Vec<f64>> {
        self.check_state(x)?;
        match self.options.coordinates {
            SolverCoordinates::Joint => {
                self.load_theta(x);
                self.arm.equivalent_into(&self.theta, &mut self.q);
                Ok(self.q.clone())
            }
            SolverCoordinates::Equivalent => Ok(x.to_vec()),
        }
    }

    /// `self.theta` from a state.
    pub(crate) fn load_theta(&mut self, x: &[f64]) {
        match self.options.coordinates {
            SolverCoordinates::Joint => {
                for (t, c) in self.theta.iter_mut().zip(x.chunks_exact(2)) {
                    *t = [c[0], c[1]];
                }
            }
            SolverCoordinates::Equivalent => self.arm.joint_angles_into(x, &mut self.theta),
        }
    }

    /// The model at `x`: the end frame and the Jacobian in the solver's
    /// coordinates from one pass ([`Arm::fk_joint_jacobian_into`], whose end
    /// position and axis are those of the equivalent arm, or eqs. 6-12,
    /// [`Arm::fk_jacobian_into`]), and the direction deviation of eqs. 15-16.
    pub(crate) fn evaluate(&mut self, x: &[f64], target: &Node) {
        self.frame = match self.options.coordinates {
            SolverCoordinates::Joint => {
                self.load_theta(x);
                self.arm.fk_joint_jacobian_into(&self.theta, &mut self.cols)
            }
            SolverCoordinates::Equivalent => self.arm.fk_jacobian_into(x, &mut self.cols),
        };
        self.dir_deviation = direction_deviation(&self.frame.z_axis(), &target.direction);
    }

    /// The errors of the last evaluation against `target`.
    pub(crate) fn errors(&self, target: &Node) -> StepErrors {
        StepErrors {
            pos_err: (target.position - self.frame.translation).norm(),
            dir_err: angle_between(&self.frame.z_axis(), &target.direction),
        }
    }

    /// [`Tracker::evaluate`], then [`Tracker::errors`].
    pub(crate) fn evaluate_errors(&mut self, x: &[f64], target: &Node) -> StepErrors {
        self.evaluate(x, target);
        self.errors(target)
    }

    /// The model errors of state `x` against `target`, no step.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::NonFinite`] for a bad state.
    pub fn measure(&mut self, x: &[f64], target: &Node) -> Result<StepErrors> {
        self.check_state(x)?;
        Ok(self.evaluate_errors(x, target))
    }

    /// One Euler step of eq. 19 towards `target` (a unit direction) with the
    /// tracking gains, step and solver: returns the equivalent-model errors
    /// at `x` before the step and updates `x` in place. No allocation.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::NonFinite`] for a bad state.
    pub fn step(&mut self, x: &mut [f64], target: &Node) -> Result<StepErrors> {
        self.check_state(x)?;
        let phase = self.options.tracking_phase();
        let e = self.evaluate_errors(x, target);
        self.update(x, target, &phase);
        Ok(e)
    }

    /// Eqs. 13-19 from the last evaluation at `x`: the paper's loop, or the
    /// prioritised step when an objective acts or there are obstacles.
    pub(crate) fn update(&mut self, x: &mut [f64], target: &Node, phase: &Phase) {
        let prioritised = self
            .prioritised
            .as_ref()
            .is_some_and(|p| p.constraints.any() || self.objectives_scale != 0.0);
        if !prioritised {
            return step_unconstrained_fused(self, x, target, phase);
        }
        let e = self.load_task(target, phase);
        let Some(p) = self.prioritised.as_mut() else {
            return;
        };
        let cx = Context {
            arm: &self.arm,
            bounds: &self.bounds,
            rows: self.options.task,
            phase,
            objectives_scale: self.objectives_scale,
        };
        p.step(&cx, &mut self.rates, (&mut self.theta, &mut self.q), x, &e);
    }

    /// The task columns and velocity of the last evaluation (eqs. 13-17).
    #[inline(always)]
    fn load_task(&mut self, target: &Node, phase: &Phase) -> [f64; 6] {
        let model = (&self.cols[..], &self.frame, &self.dir_deviation);
        self.rates
            .load(self.options.task, model, target, &phase.gains)
    }

    /// The paper's loop: the saturating solve of eq. 18, the constraints of
    /// the saturated real angles in equivalent coordinates with the exact
    /// limits, the Euler step of eq. 19 and the clamp.
    #[inline(always)]
    fn step_unconstrained(&mut self, x: &mut [f64], target: &Node, phase: &Phase) {
        let e = self.load_task(target, phase);
        self.rates.free.fill(true);
        let solve = (&e, &phase.solver);
        match self.options.task {
            TaskRows::Pointing => {
                self.saturation
                    .solve::<5>(&self.bounds, &mut self.rates, x, solve, solve_gram5)
            }
            TaskRows::Full => {
                self.saturation
                    .solve::<6>(&self.bounds, &mut self.rates, x, solve, solve_gram6)
            }
        }
        if self.bounds.constrain {
            self.saturation
                .constrain(&self.arm, &mut self.rates, x, solve, self.options.task);
        }
        for (xk, r) in x.iter_mut().zip(&self.rates.rate) {
            *xk += r * phase.dt;
        }
        self.bounds
            .apply(&self.arm, x, &mut self.theta, &mut self.q);
    }
}

fused_fn! {
    /// [`Tracker::step_unconstrained`] compiled for the widest instructions
    /// the CPU has (the same operations; its `mul_add`s become FMA
    /// instructions).
    fn step_unconstrained_fused(t: &mut Tracker, x: &mut [f64], target: &Node, phase: &Phase) {
        t.step_unconstrained(x, target, phase)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::linalg::{gram, gram_remove, rates_of};
    use crate::tracking::rates::GramSolve;

    /// The rates of the paper's loop the long way: every rate computed in
    /// every pass, every coordinate checked.
    fn reference_rates(t: &mut Tracker, x: &[f64], node: &Node) -> Vec<f64> {
        t.evaluate(x, node);
        let phase = t.options.tracking_phase();
        let e = t.load_task(node, &phase);
        match t.options.task {
            TaskRows::Pointing => reference_passes::<5>(t, x, &e, &phase, solve_gram5),
            TaskRows::Full => reference_passes::<6>(t, x, &e, &phase, solve_gram6),
        }
    }

    fn reference_passes<const M: usize>(
        t: &Tracker,
        x: &[f64],
        e: &[f64; 6],
        phase: &Phase,
        solve: GramSolve<M>,
    ) -> Vec<f64> {
        let dof = x.len();
        let mut free = vec![true; dof];
        let mut rate = vec![0.0; dof];
        let mut a = gram::<M>(&t.rates.task_cols, &free);
        for _ in 0..=dof {
            rates_of(
                &solve(&a, e, &phase.solver),
                &t.rates.task_cols,
                &free,
                &mut rate,
            );
            let mut changed = false;
            for k in 0..dof {
                let out = (x[k] >= t.bounds.upper[k] && rate[k] > 0.0)
                    || (x[k] <= t.bounds.lower[k] && rate[k] < 0.0);
                if free[k] && out {
                    free[k] = false;
                    gram_remove(&mut a, &t.rates.task_cols[k]);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        rate
    }

    /// One step of `t` from `x` towards `node`: its rates are those of
    /// [`reference_rates`] bit for bit. Leaves `t` and `x` stepped.
    fn check_saturating_step(t: &mut Tracker, x: &mut [f64], node: &Node, what: &str) {
        let reference = reference_rates(&mut t.clone(), x, node);
        t.step(x, node).expect("valid state");
        let bits = |v: &[f64]| v.iter().map(|r| r.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&t.rates.rate),
            bits(&reference),
            "{what}: not the long way's rates"
        );
    }

    #[test]
    fn the_saturating_solve_is_the_long_way() {
        let arm = Arm::paper();
        let nodes = crate::paper_arc();
        for task in [TaskRows::Pointing, TaskRows::Full] {
            let options = TrackOptions {
                task,
                ..TrackOptions::default()
            };
            let mut t = Tracker::new(&arm, options).expect("valid options");
            let mut x = t.initial_state();
            t.approach(&mut x, &nodes[0]).expect("valid state");
            let mut saturated = 0;
            for i in 0..1500 {
                let node = &nodes[(i / 100) % nodes.len()];
                check_saturating_step(&mut t, &mut x, node, &format!("{task:?}, step {i}"));
                if t.rates.free.contains(&false) {
                    saturated += 1;
                }
            }
            // the loop does saturate
            assert!(saturated > 500, "{task:?}: {saturated}");
            // states with many coordinates at a limit, some driven inwards
            let mut next = crate::math::simd::test_numbers(0x0005_eed0_fa11);
            for trial in 0..300 {
                for (xk, (&lo, &hi)) in x.iter_mut().zip(t.bounds.lower.iter().zip(&t.bounds.upper))
                {
                    let u = next();
                    *xk = if u < -0.3 {
                        lo
                    } else if u > 0.3 {
                        hi
                    } else {
                        0.5 * (lo + hi) + u * (hi - lo)
                    };
                }
                let node = &nodes[(trial * 7) % nodes.len()];
                check_saturating_step(&mut t, &mut x, node, &format!("{task:?}, trial {trial}"));
            }
            // one coordinate at a limit, taken out in the last step: the
            // solve without it first, kept if the coordinate is still driven
            // out, else the long way
            let (mut kept, mut released) = (0, 0);
            for trial in 0..300 {
                let k = trial % x.len();
                for (xk, (&lo, &hi)) in x.iter_mut().zip(t.bounds.lower.iter().zip(&t.bounds.upper))
                {
                    *xk = 0.5 * (lo + hi) + 0.4 * next() * (hi - lo);
                }
                x[k] = if trial % 3 == 0 {
                    t.bounds.lower[k]
                } else {
                    t.bounds.upper[k]
                };
                t.saturation.last_fixed = Some(k);
                let node = &nodes[(trial * 13) % nodes.len()];
                check_saturating_step(
                    &mut t,
                    &mut x,
                    node,
                    &format!("{task:?}, one at a limit, trial {trial}"),
                );
                if t.rates.free[k] {
                    released += 1;
                } else {
                    kept += 1;
                }
            }
            assert!(
                kept > 50 && released > 50,
                "{task:?}: {kept} kept, {released} released"
            );
        }
    }
}
