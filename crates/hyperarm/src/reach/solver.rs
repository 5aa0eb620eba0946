//! The inverse-kinematics solver: built once per arm and options (the seed
//! table, the buffers), then one solve per target without allocating.

use super::diagnosis::{beyond_reach, diagnose, Verdict};
use super::local::measure;
use super::options::IkOptions;
use super::result::{IkFailure, IkResult};
use super::search::Search;
use super::seeds::SeedTable;
use super::target::IkTarget;
use super::workspace::Workspace;
use crate::arm::model::Arm;
use crate::error::{Error, Result};
use crate::tracking::budget::Budget;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// The stop flag of a single solve's budget: never raised (a solve is
/// short; [`IkSolver::solve_many_until`] checks its own flag between
/// targets).
static NEVER: AtomicBool = AtomicBool::new(false);

/// The solver of one arm with one set of options (Pinocchio's Model/Data
/// split: the arm, the options and the seed table never change; the
/// buffers are filled by each solve). A clone shares the seed table and
/// the workspace map.
#[derive(Debug, Clone)]
pub struct IkSolver {
    search: Search,
    workspace: Option<Arc<Workspace>>,
}

impl IkSolver {
    /// Checks `options` against `arm`, builds the seed table
    /// ([`IkOptions::seed_poses`] full-chain evaluations) and the buffers.
    ///
    /// # Errors
    /// The errors of [`IkOptions::validate`].
    pub fn new(arm: &Arm, options: IkOptions) -> Result<Self> {
        options.validate(arm)?;
        let seeds = Arc::new(SeedTable::new(arm, options.seed_poses));
        Ok(IkSolver {
            search: Search::new(arm, options, seeds),
            workspace: None,
        })
    }

    /// Gives the diagnosis of failed solves a workspace map of the arm (or
    /// takes it away): a target the map holds is reported as not converged
    /// rather than outside the workspace, and the nearest reached voxel
    /// bounds the distance of one it does not hold.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the map was built for another arm.
    pub fn set_workspace(&mut self, workspace: Option<Arc<Workspace>>) -> Result<()> {
        if let Some(w) = &workspace {
            if !w.matches(&self.search.arm) {
                return Err(Error::invalid(
                    "workspace",
                    "a map of another arm",
                    "the map of this arm (same segments, limits and base)",
                ));
            }
        }
        self.workspace = workspace;
        Ok(())
    }

    /// The workspace map of the diagnosis, if any.
    pub fn workspace(&self) -> Option<&Workspace> {
        self.workspace.as_deref()
    }

    /// The arm.
    pub fn arm(&self) -> &Arm {
        &self.search.arm
    }

    /// The options.
    pub fn options(&self) -> &IkOptions {
        &self.search.options
    }

    /// Solves `target` from [`IkOptions::seed`] (or the seed table). The
    /// result's vectors are its only allocations.
    pub fn solve(&mut self, target: &IkTarget) -> IkResult {
        let mut out = IkResult::empty();
        let seed = self.search.options.seed.take();
        self.run(target, seed.as_deref(), &mut out);
        self.search.options.seed = seed;
        out
    }

    /// Solves `target` with `seed` (N pairs of active angles, clamped into
    /// the limits) as the first attempt's start: a warm start from the
    /// solution of a nearby target.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::NonFinite`] naming `seed`.
    pub fn solve_from(&mut self, target: &IkTarget, seed: &[[f64; 2]]) -> Result<IkResult> {
        let mut out = IkResult::empty();
        self.solve_into(target, Some(seed), &mut out)?;
        Ok(out)
    }

    /// [`IkSolver::solve`] (with `seed`, or [`IkOptions::seed`] when
    /// `None`) into `out`, reusing its vectors: no allocation once they
    /// have the arm's sizes.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] or [`Error::NonFinite`] naming `seed`.
    pub fn solve_into(
        &mut self,
        target: &IkTarget,
        seed: Option<&[[f64; 2]]>,
        out: &mut IkResult,
    ) -> Result<()> {
        match seed {
            Some(s) => {
                if s.len() != self.search.arm.segment_count()
                    || !s.as_flattened().iter().all(|v| v.is_finite())
                {
                    self.search
                        .arm
                        .check_theta(s)
                        .map_err(|e| e.renamed("theta", "seed"))?;
                }
                self.run(target, Some(s), out);
            }
            None => {
                let own = self.search.options.seed.take();
                self.run(target, own.as_deref(), out);
                self.search.options.seed = own;
            }
        }
        Ok(())
    }

    /// [`IkSolver::solve`] of every target, on all cores; each result is
    /// the one [`IkSolver::solve`] gives (but for its `time`).
    pub fn solve_many(&self, targets: &[IkTarget]) -> Vec<IkResult> {
        targets
            .par_iter()
            .map_init(|| self.clone(), |s, t| s.solve(t))
            .collect()
    }

    /// [`IkSolver::solve_many`] that another thread can stop (an
    /// interrupt) by raising `stop`: the targets not yet started are
    /// skipped once it is raised (a started solve runs to its end).
    ///
    /// # Errors
    /// [`Error::Interrupted`] with the number of targets solved, once
    /// `stop` was raised.
    pub fn solve_many_until(
        &self,
        targets: &[IkTarget],
        stop: &AtomicBool,
    ) -> Result<Vec<IkResult>> {
        let out: Vec<Option<IkResult>> = targets
            .par_iter()
            .map_init(
                || self.clone(),
                |s, t| (!stop.load(Ordering::Relaxed)).then(|| s.solve(t)),
            )
            .collect();
        let done = out.iter().filter(|r| r.is_some()).count();
        if done < targets.len() {
            return Err(Error::Interrupted {
                nodes_done: done,
                nodes: targets.len(),
            });
        }
        Ok(out.into_iter().flatten().collect())
    }

    /// The solve: the search, then the diagnosis of a failure, then the
    /// result measured on the full chain.
    fn run(&mut self, target: &IkTarget, seed: Option<&[[f64; 2]]>, out: &mut IkResult) {
        let t0 = Instant::now();
        let s = &mut self.search;
        s.iterations = 0;
        s.timed_out = false;
        let mut budget = Budget::new(s.options.time_limit, &NEVER);
        let attempts = 1 + s.options.max_restarts;
        let distance = (target.position() - s.arm.base().translation).norm();
        let (restarts, reason) = if distance > s.arm.reach() + s.options.tol_pos {
            (0, Some(beyond_reach(s, target, distance, &mut budget)))
        } else {
            let task = s.task(target, target.rows(), s.scale);
            let (found, made) = s.attempts(&task, seed, attempts, &mut budget);
            let reason = if found {
                None
            } else if s.timed_out || !s.options.diagnose {
                Some(self_failure(s, target, made))
            } else {
                match diagnose(s, target, self.workspace.as_deref(), &mut budget) {
                    Verdict::Solved => None,
                    Verdict::Failed(_) if s.timed_out => Some(self_failure(s, target, made)),
                    Verdict::Failed(f) => Some(f),
                }
            };
            (made - 1, reason)
        };
        fill(s, target, restarts, reason, out);
        out.time = t0.elapsed().as_secs_f64();
    }
}

/// The failure of a search cut short (time) or not diagnosed.
fn self_failure(s: &Search, target: &IkTarget, attempts: usize) -> IkFailure {
    let e = measure(&s.arm, target, &s.best).0;
    match (s.timed_out, s.options.time_limit) {
        (true, Some(limit)) => IkFailure::TimeLimit {
            limit,
            pos_err: e.pos,
            dir_err: e.dir,
        },
        _ => IkFailure::NotConverged {
            pos_err: e.pos,
            dir_err: e.dir,
            attempts,
        },
    }
}

/// The result of `search.best`, measured on the full chain. `ok` only when
/// no failure was found and the full chain is within the tolerances and
/// the joint limits.
fn fill(
    s: &Search,
    target: &IkTarget,
    restarts: usize,
    reason: Option<IkFailure>,
    out: &mut IkResult,
) {
    let (n, dof) = (s.arm.segment_count(), s.arm.dof());
    out.theta.clear();
    out.theta.extend_from_slice(&s.best);
    out.q.resize(dof, 0.0);
    s.arm.equivalent_into(&out.theta, &mut out.q);
    let e = measure(&s.arm, target, &out.theta).0;
    let within_limits = out
        .theta
        .iter()
        .zip(s.arm.segments())
        .all(|(t, seg)| seg.limits.contains(*t));
    let verified = e.within([s.options.tol_pos, s.options.tol_dir], 1.0) && within_limits;
    out.ok = reason.is_none() && verified && out.theta.len() == n;
    out.reason = match reason {
        None if !out.ok => Some(IkFailure::NotConverged {
            pos_err: e.pos,
            dir_err: e.dir,
            attempts: restarts + 1,
        }),
        r => r,
    };
    out.pos_err = e.pos;
    out.dir_err = e.dir;
    out.iterations = s.iterations;
    out.restarts = restarts;
}
