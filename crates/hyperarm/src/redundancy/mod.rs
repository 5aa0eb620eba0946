//! Beyond the paper: the redundancy of the arm put to use. Secondary
//! objectives descended in the null space of the task ([`objectives`]) and
//! obstacles the links keep their clearance from ([`obstacles`]), the cable
//! tensions kept within a maximum ([`tensions`]); the
//! tracking loop solves them by priority (`docs/redundancy.md`).

pub mod distance;
pub mod links;
pub mod objectives;
pub mod obstacles;
pub mod tensions;

use crate::arm::Arm;
use crate::error::Result;
use objectives::Objectives;
use obstacles::{validate_obstacles, Avoidance, Obstacle};

/// Secondary objectives and obstacles of a tracking run.
/// `Redundancy::default()` is the paper's loop.
///
/// The objectives and the distances are functions of the real active
/// angles: the tracker takes them in joint coordinates only.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Redundancy {
    /// Weights of the secondary objectives (all 0 by default).
    pub objectives: Objectives,
    /// Obstacles (none by default).
    pub obstacles: Vec<Obstacle>,
    /// Link radius, clearance and constraint settings.
    pub avoidance: Avoidance,
}

impl Redundancy {
    /// Whether any objective has a weight > 0 or any obstacle is given.
    pub fn is_active(&self) -> bool {
        self.objectives.is_active() || !self.obstacles.is_empty()
    }

    /// Checks every setting against `arm`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] or a shape error naming the
    /// objective, obstacle or avoidance field, its value and the rule.
    pub fn validate(&self, arm: &Arm) -> Result<()> {
        self.objectives.validate(arm)?;
        validate_obstacles(&self.obstacles)?;
        self.avoidance.validate()
    }
}
