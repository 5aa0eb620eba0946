//! The plan of a motion: from a tracking run's node angles to one timed,
//! checked trajectory from the start pose through every node.
//!
//! 1. the path phase's knots are the nodes (`s = i`), refined until the
//!    spline through them keeps the check points on the task path
//!    ([`super::refine`]);
//! 2. the approach runs from the start pose (through the via poses) to
//!    node 0, straight in the active angles;
//! 3. both phases are timed ([`super::fixed`] or [`super::optimal`]) and
//!    checked at every sample of the control rate ([`super::verify`]); a
//!    knot interval with a sample off the path, beyond the joint limits or
//!    too near an obstacle is refined and the path phase timed again, as
//!    long as rounds remain;
//! 4. the report: the largest deviation over the samples beside the node
//!    errors, the limits (with fixed timing: which one breaks, where, by
//!    how much, and the node time that would keep it), joint limits and
//!    clearance.

use super::fixed;
use super::limits::Quantity;
use super::optimal::{self, Scales, MAX_REPAIRS, MAX_SLOWDOWNS, SLOWDOWN_MARGIN};
use super::options::{MotionOptions, Timing};
use super::path::TaskPath;
use super::refine::{Knots, Refiner};
use super::report::{Deviation, LimitReport, MotionReport, Phase};
use super::sample::{sample_count, Sampler};
use super::spline::CubicSpline;
use super::trajectory::{CheckedPoses, Motion, ObstacleCheck, PhasePlan};
use super::verify::{check_phase, PhaseCheck, Tolerances};
use crate::arm::Arm;
use crate::cables::{CableModel, CableRouting};
use crate::error::{Error, Result};
use crate::redundancy::links::LinkGeometry;
use crate::redundancy::Redundancy;
use crate::tracking::{Gains, SolverCoordinates, TrackOptions, TrackResult, Tracker};

/// Plans motions for one arm, tracking options, redundancy and motion
/// options; keeps its corrector and buffers.
#[derive(Debug, Clone)]
pub struct Planner {
    cables: CableModel,
    track: TrackOptions,
    redundancy: Redundancy,
    options: MotionOptions,
    quantities: Vec<Quantity>,
    corrector: Tracker,
}

impl Planner {
    /// A planner for `arm` tracked with `track` and `redundancy` (the
    /// obstacles are also kept between the nodes), planned with `options`.
    ///
    /// # Errors
    /// The errors of [`TrackOptions::validate`], [`Redundancy::validate`],
    /// [`MotionOptions::validate`] and [`CableModel::new`].
    pub fn new(
        arm: &Arm,
        track: TrackOptions,
        redundancy: Redundancy,
        options: MotionOptions,
    ) -> Result<Self> {
        track.validate(arm)?;
        redundancy.validate(arm)?;
        options.validate(arm)?;
        let routing = options
            .routing
            .clone()
            .unwrap_or_else(|| CableRouting::default_for(arm));
        let cables = CableModel::new(arm, routing)?;
        // Gauss-Newton steps of the tracker's own solve, in the active
        // angles; the obstacles constrain them, no objective acts
        let correct = TrackOptions {
            coordinates: SolverCoordinates::Joint,
            gains: Gains::uniform(1.0 / track.dt),
            ..track.clone()
        };
        let mut corrector = Tracker::with_redundancy(arm, correct, redundancy.clone())?;
        corrector.set_objectives_active(false);
        Ok(Planner {
            quantities: options.limits.quantities(&cables),
            cables,
            track,
            redundancy,
            options,
            corrector,
        })
    }

    /// The options.
    pub fn options(&self) -> &MotionOptions {
        &self.options
    }

    /// The flag that stops [`Planner::plan_nodes`] from another thread (an
    /// interrupt): raise it and the plan returns [`Error::Interrupted`] at
    /// its next check (between refinement rounds and phases), lowering it.
    pub fn stop_flag(&self) -> std::sync::Arc<std::sync::atomic::AtomicBool> {
        self.corrector.stop_flag()
    }

    fn stopped(&self) -> Result<()> {
        let flag = self.corrector.stop_flag();
        if flag.swap(false, std::sync::atomic::Ordering::Relaxed) {
            return Err(Error::Interrupted {
                nodes_done: 0,
                nodes: 0,
            });
        }
        Ok(())
    }

    /// Tracks `path`'s nodes ([`Tracker::track`] with the planner's tracking
    /// options and redundancy), then plans the motion.
    ///
    /// # Errors
    /// The errors of the tracking and of [`Planner::plan`].
    pub fn track_and_plan(&mut self, path: &TaskPath) -> Result<(TrackResult, Motion)> {
        let arm = self.cables.arm().clone();
        let mut t = Tracker::with_redundancy(&arm, self.track.clone(), self.redundancy.clone())?;
        let result = t.track(path.nodes())?;
        let motion = self.plan(path, &result)?;
        Ok((result, motion))
    }

    /// The motion through the nodes of `result`, a run that tracked `path`'s
    /// nodes with this planner's arm and start pose.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::InvalidParameter`] for a result
    /// of other nodes or another arm; with fixed timing and
    /// [`MotionOptions::fail_on_limit`], [`Error::InvalidParameter`] naming
    /// `node_time` (or `approach_time`), its value, the time that keeps every
    /// limit and the binding limit.
    pub fn plan(&mut self, path: &TaskPath, result: &TrackResult) -> Result<Motion> {
        self.check_result(path, result)?;
        let theta: Vec<Vec<[f64; 2]>> = result.nodes.iter().map(|n| n.theta.clone()).collect();
        self.plan_nodes(path, &theta)
    }

    /// The motion through the node angles `theta` (one N-pair pose per node
    /// of `path`, e.g. a tracking run's), from the planner's start pose: the
    /// core call of a controller (plan once, then [`Motion::sample`] at
    /// every tick). The node errors of the report are measured here, on the
    /// full chain.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] for a count other than the path's nodes or
    /// poses of another arm; [`Error::NonFinite`] for a non-finite angle;
    /// [`Error::Interrupted`] when [`Planner::stop_flag`] was raised; with
    /// fixed timing and [`MotionOptions::fail_on_limit`],
    /// [`Error::InvalidParameter`] naming `node_time` (or `approach_time`),
    /// its value, the time that keeps every limit and the binding limit.
    pub fn plan_nodes(&mut self, path: &TaskPath, theta: &[Vec<[f64; 2]>]) -> Result<Motion> {
        let arm = self.cables.arm();
        if theta.len() != path.node_count() {
            return Err(Error::shape(
                "theta (nodes)",
                format!("{} poses (the nodes of the path)", path.node_count()),
                theta.len().to_string(),
            ));
        }
        for (i, t) in theta.iter().enumerate() {
            arm.check_theta(t)
                .map_err(|e| e.renamed("theta", &format!("theta[{i}]")))?;
        }
        let dof = arm.dof();
        let node_err = node_errors(arm, path, theta);
        let mut knots = Knots {
            s: (0..path.node_count()).map(|i| i as f64).collect(),
            theta: theta
                .iter()
                .flat_map(|t| t.as_flattened().to_vec())
                .collect(),
            is_node: vec![true; path.node_count()],
        };
        let obstacles = (!self.redundancy.obstacles.is_empty()).then(|| ObstacleCheck {
            obstacles: self.redundancy.obstacles.clone(),
            avoidance: self.redundancy.avoidance,
        });
        let (mut rounds, mut inserted) = self.refine(path, obstacles.as_ref(), &mut knots)?;
        let max = self.options.max_refinements;
        let sampler = Sampler {
            cables: &self.cables,
            path,
            obstacles: obstacles.as_ref(),
        };
        let per_node = largest_node_change(&knots, dof);
        self.stopped()?;
        let (approach, a_check) = self.approach(&sampler, &theta[0], per_node)?;
        let (path_phase, p_check) = loop {
            let (plan, check) = self.path_phase(&sampler, &knots, approach.duration())?;
            if check.bad_intervals.is_empty() || rounds >= max {
                break (plan, check);
            }
            let added = refiner(
                &self.cables,
                &mut self.corrector,
                &self.options,
                (path, obstacles.as_ref()),
            )
            .split(&mut knots, &check.bad_intervals)?;
            rounds += 1;
            inserted += added;
            if added == 0 {
                break (plan, check);
            }
        };
        let report = self.report(
            node_err,
            (&approach, &a_check),
            (&path_phase, &p_check),
            (rounds, inserted),
        )?;
        let mut poses = a_check.poses;
        poses.extend(p_check.poses);
        let rate = self.options.rate;
        let duration = path_phase.start + path_phase.duration();
        let checked =
            (sample_count(duration, rate)? == poses.len()).then_some(CheckedPoses { rate, poses });
        Ok(Motion {
            cables: self.cables.clone(),
            path: path.clone(),
            approach,
            path_phase,
            obstacles,
            report,
            checked,
        })
    }

    /// Refines the knots until the spline's check points keep the
    /// tolerances (at most `max_refinements` rounds): (rounds, knots
    /// inserted).
    fn refine(
        &mut self,
        path: &TaskPath,
        obstacles: Option<&ObstacleCheck>,
        knots: &mut Knots,
    ) -> Result<(usize, usize)> {
        let dof = self.cables.arm().dof();
        let (mut rounds, mut inserted) = (0, 0);
        while rounds < self.options.max_refinements {
            self.stopped()?;
            let mut r = refiner(
                &self.cables,
                &mut self.corrector,
                &self.options,
                (path, obstacles),
            );
            let bad = r.failing(&knots.spline(dof)?);
            if bad.is_empty() {
                break;
            }
            let added = r.split(knots, &bad)?;
            rounds += 1;
            inserted += added;
            if added == 0 {
                break;
            }
        }
        Ok((rounds, inserted))
    }

    fn check_result(&self, path: &TaskPath, result: &TrackResult) -> Result<()> {
        let arm = self.cables.arm();
        if result.nodes.len() != path.node_count() {
            return Err(Error::shape(
                "result.nodes",
                format!("{} nodes (those of the path)", path.node_count()),
                result.nodes.len().to_string(),
            ));
        }
        for (i, (r, n)) in result.nodes.iter().zip(path.nodes()).enumerate() {
            arm.check_theta(&r.theta)
                .map_err(|e| e.renamed("theta", &format!("result.nodes[{i}].theta")))?;
            let off =
                (r.target.position - n.position).norm() + (r.target.direction - n.direction).norm();
            if off.is_nan() || off > 1e-12 {
                return Err(Error::invalid(
                    format!("result.nodes[{i}].target"),
                    format!("{:?}", r.target.position.as_slice()),
                    format!(
                        "node {i} of the path, {:?} (track the path's nodes)",
                        n.position.as_slice()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Grid intervals per knot interval of the path phase (two at least
    /// with stops: a node at rest, a moving grid point between).
    fn path_grid_per_interval(&self) -> usize {
        self.options
            .grid_per_interval
            .max(if self.options.stops { 2 } else { 1 })
    }

    fn tolerances(&self, path: bool) -> Tolerances {
        Tolerances {
            pos: self.options.tol_pos,
            dir: self.options.tol_dir,
            limit: self.options.limit_tolerance,
            path,
        }
    }

    /// The approach: straight (through the vias) from the start pose to
    /// node 0, timed, and its check.
    fn approach(
        &self,
        sampler: &Sampler<'_>,
        node0: &[[f64; 2]],
        per_node: f64,
    ) -> Result<(PhasePlan, PhaseCheck)> {
        let arm = self.cables.arm();
        let dof = arm.dof();
        let start = self
            .track
            .start
            .clone()
            .unwrap_or_else(|| vec![[0.0; 2]; arm.segment_count()]);
        let mut poses = vec![start];
        poses.extend(self.options.approach_via.iter().cloned());
        poses.push(node0.to_vec());
        let travel = (0..dof)
            .map(|j| {
                poses
                    .windows(2)
                    .map(|w| (w[1].as_flattened()[j] - w[0].as_flattened()[j]).abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        let spline = CubicSpline::new(
            (0..poses.len()).map(|i| i as f64).collect(),
            poses
                .iter()
                .flat_map(|p| p.as_flattened().to_vec())
                .collect(),
            dof,
        )?;
        let length = (poses.len() - 1) as f64;
        let is_node = vec![true; poses.len()];
        let fixed = |duration: f64| PhasePlan {
            spline: spline.clone(),
            law: fixed::rest_to_rest(length, duration),
            start: 0.0,
            is_node: is_node.clone(),
            topp: None,
        };
        let (plan, check) = match (self.options.approach_time, self.options.timing) {
            _ if travel == 0.0 => (fixed(0.0), None),
            (Some(t), _) => (fixed(t), None),
            (None, Timing::NodeTime(t)) => {
                let (v, a) = self.options.limits.smallest_joint_limits();
                let v = v.min(fixed::DEFAULT_APPROACH_SPEED);
                (fixed(fixed::approach_duration(travel, v, a, t)), None)
            }
            (None, Timing::TimeOptimal) => {
                // as many grid intervals as the path phase has per node
                // change of the active angles
                let nodes = (travel / per_node.max(1e-300)).ceil().clamp(1.0, 1e5) as usize;
                let legs = poses.len() - 1;
                let per = (self.options.grid_per_interval * nodes).div_ceil(legs);
                let grid = optimal::grid(spline.knots(), per);
                let (p, c) = self.time_optimal(
                    sampler,
                    (spline.clone(), is_node.clone()),
                    grid,
                    Phase::Approach,
                    0.0,
                )?;
                (p, Some(c))
            }
        };
        let check = match check {
            Some(c) => c,
            None => self.check(sampler, Phase::Approach, &plan, true)?,
        };
        Ok((plan, check))
    }

    /// The path phase from `start` (s), timed, and its check.
    fn path_phase(
        &self,
        sampler: &Sampler<'_>,
        knots: &Knots,
        start: f64,
    ) -> Result<(PhasePlan, PhaseCheck)> {
        let spline = knots.spline(self.cables.arm().dof())?;
        match self.options.timing {
            Timing::NodeTime(t) => {
                let law = fixed::node_time_law(sampler.path.node_count(), t, self.options.stops);
                let plan = PhasePlan {
                    spline,
                    law,
                    start,
                    is_node: knots.is_node.clone(),
                    topp: None,
                };
                let check = self.check(sampler, Phase::Path, &plan, true)?;
                Ok((plan, check))
            }
            Timing::TimeOptimal => {
                let grid = optimal::grid(&knots.s, self.path_grid_per_interval());
                self.time_optimal(
                    sampler,
                    (spline, knots.is_node.clone()),
                    grid,
                    Phase::Path,
                    start,
                )
            }
        }
    }

    /// The time-optimal timing of a phase with the repair and, last, the
    /// uniform slow-down; its check.
    fn time_optimal(
        &self,
        sampler: &Sampler<'_>,
        (spline, is_node): (CubicSpline, Vec<bool>),
        grid: Vec<f64>,
        phase: Phase,
        start: f64,
    ) -> Result<(PhasePlan, PhaseCheck)> {
        let stop: Vec<bool> = if self.options.stops && phase == Phase::Path {
            grid.iter()
                .map(|s| {
                    spline
                        .knots()
                        .iter()
                        .zip(&is_node)
                        .any(|(k, n)| *n && k == s)
                })
                .collect()
        } else {
            Vec::new()
        };
        let rows = optimal::rows(&self.cables, &spline, grid, &self.quantities);
        let mut scales = Scales::new(rows.grid.len());
        let mut plan = PhasePlan {
            spline,
            law: fixed::rest_to_rest(0.0, 0.0),
            start,
            is_node,
            topp: None,
        };
        // the repair lowers the limits where a sample exceeds one, checking
        // the rate limits alone; the best plan (the shortest once the
        // uniform slow-down makes it feasible) is kept and checked whole
        let needed = |p: &PhasePlan, c: &PhaseCheck| {
            p.duration() * c.speed_ratio.max(c.accel_ratio.sqrt()).max(1.0)
        };
        let mut best: Option<(PhasePlan, PhaseCheck, f64)> = None;
        for _ in 0..=MAX_REPAIRS {
            let (problem, profile, blended) =
                optimal::solve(&rows, &self.quantities, &scales, &stop)?;
            plan.law = blended.law;
            plan.topp = Some((problem, profile));
            let check = self.check(sampler, phase, &plan, false)?;
            let d = needed(&plan, &check);
            let again = scales.repair(&check, &blended.governed_by);
            if best.as_ref().is_none_or(|b| d < b.2) {
                best = Some((plan.clone(), check, d));
            }
            if !again {
                break;
            }
        }
        let Some((mut plan, mut check, _)) = best else {
            return Err(Error::invalid("timing", "optimal", "a phase to time"));
        };
        for _ in 0..MAX_SLOWDOWNS {
            let f = check.speed_ratio.max(check.accel_ratio.sqrt());
            if f <= 1.0 {
                break;
            }
            plan.law = plan.law.slowed(f * (1.0 + SLOWDOWN_MARGIN));
            check = self.check(sampler, phase, &plan, false)?;
        }
        let check = self.check(sampler, phase, &plan, true)?;
        Ok((plan, check))
    }

    /// The check of a phase at the samples of the rate that fall in it.
    fn check(
        &self,
        sampler: &Sampler<'_>,
        phase: Phase,
        plan: &PhasePlan,
        path: bool,
    ) -> Result<PhaseCheck> {
        let rate = self.options.rate;
        let (t0, t1) = (plan.start, plan.start + plan.duration());
        let first = (t0 * rate - 1e-9).ceil().max(0.0) as usize;
        let count = sample_count(t1, rate)?;
        let times: Vec<f64> = (first..count)
            .map(|k| k as f64 / rate)
            .filter(|&t| match phase {
                Phase::Approach => t < t1,
                Phase::Path => t >= t0,
            })
            .map(|t| t.min(t1))
            .collect();
        Ok(check_phase(
            sampler,
            (phase, plan),
            &times,
            &self.quantities,
            self.tolerances(path),
        ))
    }

    /// The report of the two checked phases.
    fn report(
        &self,
        node_err: (f64, f64),
        (approach, a): (&PhasePlan, &PhaseCheck),
        (path, p): (&PhasePlan, &PhaseCheck),
        (rounds, inserted): (usize, usize),
    ) -> Result<MotionReport> {
        let limits = self.limit_report(approach, a, p)?;
        let joint = if a.limit_excess.0 > p.limit_excess.0 {
            a
        } else {
            p
        };
        let clearance = [a.clearance, p.clearance]
            .into_iter()
            .flatten()
            .min_by(|x, y| x.0.distance.total_cmp(&y.0.distance));
        let law_t = path.law.knot_times();
        let node_times = match self.options.timing {
            Timing::NodeTime(_) => law_t.iter().map(|t| path.start + t).collect(),
            Timing::TimeOptimal => {
                let knots = path.spline.knots().iter().zip(&path.is_node);
                let nodes = knots.filter(|(_, n)| **n);
                nodes
                    .map(|(s, _)| path.start + path.law.time_of_knot(*s))
                    .collect()
            }
        };
        let deviation = Deviation {
            position: p.pos.0,
            position_at: p.pos.1,
            direction: p.dir.0,
            direction_at: p.dir.1,
        };
        Ok(MotionReport {
            duration: path.start + path.duration(),
            approach_duration: approach.duration(),
            node_times,
            rate: self.options.rate,
            samples: a.samples + p.samples,
            within_tolerance: deviation.position <= self.options.tol_pos
                && deviation.direction <= self.options.tol_dir,
            deviation,
            node_pos_err: node_err.0,
            node_dir_err: node_err.1,
            tol_pos: self.options.tol_pos,
            tol_dir: self.options.tol_dir,
            inserted_knots: inserted,
            refinement_rounds: rounds,
            limits,
            joint_limit_excess: joint.limit_excess.0,
            joint_limit_at: joint.limit_excess.1,
            min_clearance: clearance,
            clearance_violations: a.clearance_violations + p.clearance_violations,
        })
    }

    /// The limits over both phases; with fixed timing the times that keep
    /// them, and the error when the user asked to fail.
    fn limit_report(
        &self,
        approach: &PhasePlan,
        a: &PhaseCheck,
        p: &PhaseCheck,
    ) -> Result<LimitReport> {
        let mut excesses: Vec<_> = a.excesses.iter().chain(&p.excesses).copied().collect();
        excesses.sort_by(|x, y| y.ratio.total_cmp(&x.ratio).then(x.index.cmp(&y.index)));
        let factor = |c: &PhaseCheck| c.speed_ratio.max(c.accel_ratio.sqrt()).max(1.0);
        let (node_time, approach_time) = match self.options.timing {
            Timing::NodeTime(t) => (Some(t * factor(p)), Some(approach.duration() * factor(a))),
            Timing::TimeOptimal => (None, None),
        };
        let report = LimitReport {
            max_ratio: a
                .speed_ratio
                .max(a.accel_ratio)
                .max(p.speed_ratio)
                .max(p.accel_ratio),
            excesses,
            required_node_time: node_time,
            required_approach_time: approach_time,
        };
        if let (true, Timing::NodeTime(t), Some(worst)) = (
            self.options.fail_on_limit,
            self.options.timing,
            report.excesses.first(),
        ) {
            let k = self.cables.cables_per_segment();
            let (field, value, needed) = match worst.at.phase {
                Phase::Path => ("node_time", t, node_time),
                Phase::Approach => ("approach_time", approach.duration(), approach_time),
            };
            return Err(Error::invalid(
                field,
                value,
                format!(
                    ">= {:.6} s to keep the limits: {}",
                    needed.unwrap_or(f64::NAN),
                    worst.describe(k)
                ),
            ));
        }
        Ok(report)
    }
}

/// The refiner of a planner's fields (borrowed one by one, so that the
/// cable model can be shared while the corrector steps).
fn refiner<'a>(
    cables: &'a CableModel,
    corrector: &'a mut Tracker,
    options: &MotionOptions,
    (path, obstacles): (&'a TaskPath, Option<&'a ObstacleCheck>),
) -> Refiner<'a> {
    let arm = cables.arm();
    Refiner {
        arm,
        path,
        geometry: LinkGeometry::new(arm),
        corrector,
        obstacles,
        tol: [options.tol_pos, options.tol_dir, options.limit_tolerance],
        checks: options.checks_per_interval,
    }
}

/// The largest full-chain position (m) and direction (rad) errors of the
/// node poses `theta` against `path`'s nodes.
fn node_errors(arm: &Arm, path: &TaskPath, theta: &[Vec<[f64; 2]>]) -> (f64, f64) {
    theta
        .iter()
        .zip(path.nodes())
        .fold((0.0, 0.0), |(p, d), (t, n)| {
            let f = arm.fk_joints_unchecked(t);
            (
                p.max((f.translation - n.position).norm()),
                d.max(crate::frame::angle_between(&f.z_axis(), &n.direction)),
            )
        })
}

/// The largest change of an active angle between two neighbouring nodes.
fn largest_node_change(knots: &Knots, dof: usize) -> f64 {
    let nodes: Vec<&[f64]> = knots
        .is_node
        .iter()
        .enumerate()
        .filter(|(_, n)| **n)
        .map(|(i, _)| &knots.theta[i * dof..(i + 1) * dof])
        .collect();
    nodes
        .windows(2)
        .flat_map(|w| w[0].iter().zip(w[1]).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max)
}

impl MotionOptions {
    /// Checks the options as [`MotionOptions::validate`] does, and what a
    /// path of `nodes` nodes already rules out before it is tracked: with
    /// [`Timing::NodeTime`] the path phase lasts as its time law says
    /// (plus `approach_time` when given), so a `rate` that would need more
    /// than [`super::MAX_MOTION_SAMPLES`] samples over it is refused here rather
    /// than after the tracking run.
    ///
    /// # Errors
    /// The errors of [`MotionOptions::validate`]; [`Error::InvalidParameter`]
    /// naming `rate`, its value and the sample bound.
    pub fn validate_for_nodes(&self, arm: &Arm, nodes: usize) -> Result<()> {
        self.validate(arm)?;
        if let Timing::NodeTime(t) = self.timing {
            let path = fixed::node_time_law(nodes.max(2), t, self.stops).duration();
            sample_count(path + self.approach_time.unwrap_or(0.0), self.rate)?;
        }
        Ok(())
    }
}
