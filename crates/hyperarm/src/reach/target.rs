//! What an inverse-kinematics solve is asked for: an end position, an end
//! position and a pointing direction (the paper's task), or a full end pose.

use crate::arm::model::check_rotation;
use crate::error::{check_finite, Result};
use crate::frame::Frame;
use crate::paths::{unit, Node};
use nalgebra::{Matrix3, Vector3};

/// What the end frame must match besides its position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Nothing: any end orientation (3 task rows).
    Free,
    /// The end z-axis `a_t` (unit, world frame); the roll about it is free
    /// (5 task rows, the task of the paper's section IV).
    Direction(Vector3<f64>),
    /// The whole end rotation (a proper rotation, world frame; 6 task rows).
    Rotation(Matrix3<f64>),
}

/// A validated target of [`crate::reach::IkSolver::solve`]: a finite end
/// position (m, world frame) and what the end orientation must be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    position: Vector3<f64>,
    orientation: Orientation,
}

impl IkTarget {
    /// The end position `p_t` alone (m, world frame).
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] naming `target.position`.
    pub fn position_only(position: Vector3<f64>) -> Result<Self> {
        check_finite("target.position", position.as_slice())?;
        Ok(IkTarget {
            position,
            orientation: Orientation::Free,
        })
    }

    /// The end position `p_t` (m) and the end z-axis direction `a_t`
    /// (normalised here; the roll about it is free), world frame.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] for a non-finite position or direction,
    /// [`crate::Error::InvalidParameter`] for a zero direction, naming
    /// `target.position` or `target.direction`.
    pub fn pointing(position: Vector3<f64>, direction: Vector3<f64>) -> Result<Self> {
        check_finite("target.position", position.as_slice())?;
        let a = unit("target.direction", &direction)?;
        Ok(IkTarget {
            position,
            orientation: Orientation::Direction(a),
        })
    }

    /// The full end pose: position and rotation (world frame).
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] naming `target.position` or
    /// `target.rotation`; [`crate::Error::InvalidParameter`] when the
    /// rotation is not proper (`|R^T R - I| <= 1e-9`, `det R = +1`).
    pub fn pose(frame: &Frame) -> Result<Self> {
        check_finite("target.position", frame.translation.as_slice())?;
        check_finite("target.rotation", frame.rotation.as_slice())?;
        check_rotation("target.rotation", &frame.rotation)?;
        Ok(IkTarget {
            position: frame.translation,
            orientation: Orientation::Rotation(frame.rotation),
        })
    }

    /// The pointing target of a path node (its position and direction).
    ///
    /// # Errors
    /// As [`IkTarget::pointing`].
    pub fn from_node(node: &Node) -> Result<Self> {
        IkTarget::pointing(node.position, node.direction)
    }

    /// The target end position (m, world frame).
    pub fn position(&self) -> &Vector3<f64> {
        &self.position
    }

    /// What the end orientation must be.
    pub fn orientation(&self) -> &Orientation {
        &self.orientation
    }

    /// The number of task rows: 3 (position), 5 (pointing) or 6 (pose).
    pub fn rows(&self) -> usize {
        match self.orientation {
            Orientation::Free => 3,
            Orientation::Direction(_) => 5,
            Orientation::Rotation(_) => 6,
        }
    }

    /// The same position with the orientation left free.
    pub(crate) fn without_orientation(&self) -> IkTarget {
        IkTarget {
            position: self.position,
            orientation: Orientation::Free,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn targets_are_checked_and_directions_normalised() {
        let t =
            IkTarget::pointing(Vector3::new(0.1, 0.2, 1.0), Vector3::new(0.0, 0.0, 2.0)).unwrap();
        assert_eq!(t.orientation(), &Orientation::Direction(Vector3::z()));
        assert_eq!(t.rows(), 5);
        let e = IkTarget::position_only(Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err();
        assert!(e.to_string().contains("target.position"), "{e}");
        let e = IkTarget::pointing(Vector3::zeros(), Vector3::zeros()).unwrap_err();
        assert!(e.to_string().contains("target.direction"), "{e}");
        let mut f = Frame::identity();
        f.rotation[(0, 0)] = 2.0;
        let e = IkTarget::pose(&f).unwrap_err();
        assert!(e.to_string().contains("target.rotation"), "{e}");
        f.rotation = -Matrix3::identity();
        assert!(IkTarget::pose(&f).is_err(), "det -1 accepted");
        assert_eq!(IkTarget::pose(&Frame::identity()).unwrap().rows(), 6);
    }
}
