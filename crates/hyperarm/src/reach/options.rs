//! What can be set for an inverse-kinematics solve, the defaults and their
//! checks.

use crate::arm::model::Arm;
use crate::error::{Error, Result};

/// Largest [`IkOptions::max_iterations`].
pub const MAX_IK_ITERATIONS: usize = 1_000_000;
/// Largest [`IkOptions::max_restarts`].
pub const MAX_IK_RESTARTS: usize = 1_000_000;
/// Largest [`IkOptions::seed_poses`].
pub const MAX_SEED_POSES: usize = 1 << 20;

/// The options of [`crate::reach::IkSolver`] (and of [`Arm::ik`]).
///
/// The defaults: the tracking tolerances (1e-6 m, 1e-4 deg), 100
/// Levenberg-Marquardt iterations per attempt, 100 restarts, no wall-clock
/// limit, no warm start, 2048 seed poses, failures diagnosed.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// A solve succeeds when the full-chain position error is at most this
    /// (m, finite, > 0; default 1e-6).
    pub tol_pos: f64,
    /// ... and the full-chain direction error (pointing task) or rotation
    /// angle error (pose task) at most this (rad, finite, > 0; default
    /// 1e-4 deg).
    pub tol_dir: f64,
    /// Iterations of one local solve (one attempt from one seed), in
    /// 1..=[`MAX_IK_ITERATIONS`] (default 100).
    pub max_iterations: usize,
    /// Attempts after the first, each from another seed, in
    /// 0..=[`MAX_IK_RESTARTS`] (default 100).
    pub max_restarts: usize,
    /// Wall-clock budget of one solve, diagnosis included (s, finite and
    /// positive; default `None`: only the iteration and restart budgets). A solve
    /// cut short by it depends on the machine's speed, so it is not
    /// reproducible.
    pub time_limit: Option<f64>,
    /// Warm start: the active angles (N pairs) of the first attempt, e.g.
    /// the solution of a nearby target; clamped into the joint limits
    /// (default `None`: the seed pose nearest the target).
    pub seed: Option<Vec<[f64; 2]>>,
    /// Poses in the seed table built with the solver, in
    /// 1..=[`MAX_SEED_POSES`] (default 2048): the attempts start from the
    /// ones whose end frames are nearest the target.
    pub seed_poses: usize,
    /// Find out why a failed target is out of reach (default true); false:
    /// a failure is reported as [`crate::reach::IkFailure::BeyondReach`] or
    /// [`crate::reach::IkFailure::NotConverged`] at once.
    pub diagnose: bool,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            tol_pos: 1e-6,
            tol_dir: 1e-4f64.to_radians(),
            max_iterations: 100,
            max_restarts: 100,
            time_limit: None,
            seed: None,
            seed_poses: 2048,
            diagnose: true,
        }
    }
}

impl IkOptions {
    /// Checks every option against `arm`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option, the value and the
    /// rule; [`Error::ShapeMismatch`] or [`Error::NonFinite`] for a bad
    /// `seed`.
    pub fn validate(&self, arm: &Arm) -> Result<()> {
        positive("tol_pos", self.tol_pos, "m")?;
        positive("tol_dir", self.tol_dir, "rad")?;
        in_range("max_iterations", self.max_iterations, 1, MAX_IK_ITERATIONS)?;
        in_range("max_restarts", self.max_restarts, 0, MAX_IK_RESTARTS)?;
        in_range("seed_poses", self.seed_poses, 1, MAX_SEED_POSES)?;
        if let Some(t) = self.time_limit {
            positive("time_limit", t, "s")?;
        }
        if let Some(seed) = &self.seed {
            arm.check_theta(seed)
                .map_err(|e| e.renamed("theta", "seed"))?;
        }
        Ok(())
    }
}

fn positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if !v.is_finite() || v <= 0.0 {
        return Err(Error::invalid(field, v, format!("finite and > 0 {unit}")));
    }
    Ok(())
}

fn in_range(field: &str, v: usize, lo: usize, hi: usize) -> Result<()> {
    if v < lo || v > hi {
        return Err(Error::invalid(field, v, format!("in {lo}..={hi}")));
    }
    Ok(())
}
