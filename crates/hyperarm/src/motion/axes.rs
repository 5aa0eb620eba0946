//! The motion as all `2 sum(n_i)` axis angles of the real arm (eq. 1: every
//! joint of a segment carries its active pair, odd joints
//! `[theta_i1, theta_i2]`, even joints `[theta_i2, theta_i1]`), in the order
//! of [`crate::Arm::dh_table`]: what a joint trajectory of the full chain
//! (a ROS `JointTrajectory` of the URDF export) carries. Eq. 1 is linear, so
//! the axis speeds and accelerations expand the same way.

use super::columns::MotionSamples;
use super::trajectory::Motion;
use crate::error::Result;

/// A motion sampled as axis angles; per-sample rows are flat row-major
/// (`samples x axes`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisTrajectory {
    /// Number of axes, `2 sum(n_i)` (rows of [`crate::Arm::dh_table`]).
    pub axes: usize,
    /// Times (s).
    pub t: Vec<f64>,
    /// Axis angles (rad).
    pub positions: Vec<f64>,
    /// Axis speeds (rad/s).
    pub velocities: Vec<f64>,
    /// Axis accelerations (rad/s^2).
    pub accelerations: Vec<f64>,
}

impl MotionSamples {
    /// These samples as axis angles of `motion`'s arm (eq. 1).
    ///
    /// # Errors
    /// [`crate::Error::ShapeMismatch`] for samples of another arm.
    pub fn axis_trajectory(&self, motion: &Motion) -> Result<AxisTrajectory> {
        let arm = motion.arm();
        let dof = arm.dof();
        let mut out = AxisTrajectory {
            axes: arm.axis_count(),
            t: self.t.clone(),
            ..Default::default()
        };
        if self.segments != arm.segment_count() || self.theta.len() != self.len() * dof {
            return Err(crate::error::Error::shape(
                "samples",
                format!("samples of an arm of {} segments", arm.segment_count()),
                format!("{} segments", self.segments),
            ));
        }
        for (src, dst) in [
            (&self.theta, &mut out.positions),
            (&self.theta_dot, &mut out.velocities),
            (&self.theta_ddot, &mut out.accelerations),
        ] {
            dst.reserve(self.len() * out.axes);
            for row in src.chunks_exact(dof) {
                arm.expand_onto(row, dst);
            }
        }
        Ok(out)
    }
}

impl Motion {
    /// The motion at `rate` (Hz) as axis angles ([`Motion::samples`], then
    /// eq. 1).
    ///
    /// # Errors
    /// As [`Motion::samples`].
    pub fn axis_trajectory(&self, rate: f64) -> Result<AxisTrajectory> {
        self.samples(rate)?.axis_trajectory(self)
    }
}
