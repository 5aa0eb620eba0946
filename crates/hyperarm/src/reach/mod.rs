//! Reach, beyond the paper: inverse kinematics for any end position,
//! pointing direction or pose, the arm's workspace, and why a target is out
//! of reach.
//!
//! - [`target`]: what is asked ([`IkTarget`]: 3, 5 or 6 task rows);
//! - [`options`], [`result`]: what can be set, what a solve gives
//!   ([`IkResult`], [`IkFailure`]);
//! - [`solver`]: [`IkSolver`], built once, then one solve per target
//!   without allocating; [`Arm::ik`] and [`ik_many`] on top;
//! - `search`, `local`, `seeds`: the global search (restarts from seeds
//!   spread over the joint box, the nearest first), the box-constrained
//!   Levenberg-Marquardt of one attempt, and the seeds;
//! - `diagnosis`: why a failed target is out of reach;
//! - [`workspace`], `sampling`, `flood`, `mirrors`, `directions`, `file`:
//!   the workspace voxel map with its dexterity, how it is built (the
//!   samples, the flood fill, the mirror symmetries it uses), the direction
//!   bins, and its file format.
//!
//! Every answer is measured on the real arm's full chain before it counts.
//! `docs/reach.md` has the method, the failure reasons and the figures.
//!
//! ```
//! use hyperarm::nalgebra::Vector3;
//! use hyperarm::reach::{IkOptions, IkTarget};
//! use hyperarm::Arm;
//! let arm = Arm::paper();
//! let target = IkTarget::pointing(Vector3::new(0.35, 0.25, 1.45), Vector3::x()).unwrap();
//! let r = arm.ik(&target, &IkOptions::default()).unwrap();
//! assert!(r.ok && r.pos_err <= 1e-6);
//! let far = IkTarget::position_only(Vector3::new(0.0, 0.0, 4.0)).unwrap();
//! let r = arm.ik(&far, &IkOptions::default()).unwrap();
//! assert_eq!(r.reason.map(|f| f.kind()), Some("beyond_reach"));
//! ```

mod diagnosis;
mod directions;
mod file;
mod flood;
mod local;
mod mirrors;
pub mod options;
pub mod result;
mod sampling;
mod search;
mod seeds;
pub mod solver;
pub mod target;
pub mod workspace;

pub use directions::MAX_DIRECTION_BINS;
pub use file::{MAX_FILE_VOXELS, WORKSPACE_FILE_VERSION};
pub use options::{IkOptions, MAX_IK_ITERATIONS, MAX_IK_RESTARTS, MAX_SEED_POSES};
pub use result::{IkFailure, IkResult};
pub use sampling::{dexterity_cell, WorkspaceOptions, FLOOD_SEEDS, SAMPLES_PER_CELL};
pub use solver::IkSolver;
pub use target::{IkTarget, Orientation};
pub use workspace::{Workspace, WorkspaceSlice};

use crate::arm::model::Arm;
use crate::error::Result;

impl Arm {
    /// Inverse kinematics of one target: [`IkSolver::new`] then
    /// [`IkSolver::solve`] (build a solver to solve many targets: its seed
    /// table is built once).
    ///
    /// # Errors
    /// The errors of [`IkOptions::validate`].
    pub fn ik(&self, target: &IkTarget, options: &IkOptions) -> Result<IkResult> {
        Ok(IkSolver::new(self, options.clone())?.solve(target))
    }
}

/// Inverse kinematics of many targets on all cores: each result is the one
/// [`Arm::ik`] gives (but for its `time`).
///
/// # Errors
/// The errors of [`IkOptions::validate`].
pub fn ik_many(arm: &Arm, targets: &[IkTarget], options: &IkOptions) -> Result<Vec<IkResult>> {
    Ok(IkSolver::new(arm, options.clone())?.solve_many(targets))
}
