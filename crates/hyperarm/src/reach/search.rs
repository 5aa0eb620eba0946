//! The global search of a solve: local solves from a sequence of seeds
//! (the warm start, the table poses nearest the target, then further
//! points of the low-discrepancy sequence), each answer checked on the full
//! chain, the best configuration kept.

use super::local::{measure, Errors, Local, Stop, Task};
use super::options::IkOptions;
use super::seeds::{Nearest, SeedTable};
use super::target::IkTarget;
use crate::arm::model::Arm;
use crate::tracking::budget::Budget;
use std::sync::Arc;

/// The state of a search: the arm, the options, the seed table (shared by
/// the clones of a solver) and the buffers.
#[derive(Debug, Clone)]
pub(crate) struct Search {
    pub(crate) arm: Arm,
    pub(crate) options: IkOptions,
    pub(crate) seeds: Arc<SeedTable>,
    /// The weight of the orientation rows (m/rad): the mean segment length.
    pub(crate) scale: f64,
    pub(crate) local: Local,
    /// The best configuration of the last [`Search::attempts`] (the
    /// solution when it succeeded).
    pub(crate) best: Vec<[f64; 2]>,
    /// Its cost `|r|^2`.
    pub(crate) best_cost: f64,
    /// Scratch configurations of the diagnosis.
    pub(crate) scratch: [Vec<[f64; 2]>; 2],
    nearest: Nearest,
    /// Iterations spent since the solve began.
    pub(crate) iterations: usize,
    /// The wall-clock budget ran out.
    pub(crate) timed_out: bool,
}

impl Search {
    /// The search of `arm` with `options` (already validated) and `seeds`.
    pub(crate) fn new(arm: &Arm, options: IkOptions, seeds: Arc<SeedTable>) -> Self {
        let n = arm.segment_count();
        Search {
            scale: arm.reach() / n as f64,
            local: Local::new(arm),
            best: vec![[0.0; 2]; n],
            best_cost: f64::INFINITY,
            scratch: [vec![[0.0; 2]; n], vec![[0.0; 2]; n]],
            nearest: Nearest::new(),
            iterations: 0,
            timed_out: false,
            seeds,
            arm: arm.clone(),
            options,
        }
    }

    /// The tolerances `[tol_pos, tol_dir]`.
    pub(crate) fn tol(&self) -> [f64; 2] {
        [self.options.tol_pos, self.options.tol_dir]
    }

    /// The task of `target` in `rows` rows with the orientation weight `scale`.
    pub(crate) fn task<'a>(&self, target: &'a IkTarget, rows: usize, scale: f64) -> Task<'a> {
        Task {
            target,
            rows,
            scale,
        }
    }

    /// One local solve of `task` from `start` (clamped into the limits);
    /// the configuration reached is left in `self.local.theta`. Returns the
    /// stop and the cost.
    pub(crate) fn descend(
        &mut self,
        task: &Task,
        start: Option<&[[f64; 2]]>,
        budget: &mut Budget,
    ) -> (Stop, f64) {
        if let Some(s) = start {
            self.local.start_from(s);
        }
        let o = self.local.run(
            &self.arm,
            task,
            self.tol(),
            self.options.max_iterations,
            budget,
        );
        self.iterations += o.iterations;
        self.timed_out |= o.stop == Stop::Time;
        (o.stop, o.cost)
    }

    /// The full-chain errors of `self.local.theta` against the rows of
    /// `task` (its orientation ignored for 3 rows).
    pub(crate) fn verify(&self, task: &Task) -> Errors {
        if task.rows == 3 {
            let t = task.target.without_orientation();
            measure(&self.arm, &t, &self.local.theta).0
        } else {
            measure(&self.arm, task.target, &self.local.theta).0
        }
    }

    /// Up to `attempts` local solves of `task` from `first` (when given),
    /// then the table poses nearest the target, then points of the
    /// sequence after the table's. True, with the solution in `self.best`,
    /// once one is within the tolerances on the full chain; false, with the
    /// lowest-cost configuration in `self.best`, when none is or the clock
    /// ran out. Returns the attempts made as well.
    pub(crate) fn attempts(
        &mut self,
        task: &Task,
        first: Option<&[[f64; 2]]>,
        attempts: usize,
        budget: &mut Budget,
    ) -> (bool, usize) {
        self.best_cost = f64::INFINITY;
        self.seeds
            .nearest(task.target, task.rows, self.scale, &mut self.nearest);
        let seeds = Arc::clone(&self.seeds);
        let near = self.nearest;
        let offset = usize::from(first.is_some());
        for a in 0..attempts {
            match (a, first) {
                (0, Some(f)) => self.local.start_from(f),
                _ => match near.indices().get(a - offset) {
                    Some(&k) => self.local.start_from(seeds.pose(k)),
                    None => {
                        let k = seeds.len() + a - offset - near.indices().len();
                        seeds.sequence_into(k as u64, &mut self.local.theta);
                    }
                },
            }
            let (stop, cost) = self.descend(task, None, budget);
            let solved = stop == Stop::Converged && self.verify(task).within(self.tol(), 1.0);
            if solved || cost < self.best_cost {
                self.best_cost = cost;
                self.best.copy_from_slice(&self.local.theta);
            }
            if solved {
                return (true, a + 1);
            }
            if self.timed_out {
                return (false, a + 1);
            }
        }
        (false, attempts)
    }
}
