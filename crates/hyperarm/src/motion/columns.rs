//! A motion sampled at a rate, column by column: [`MotionSamples`] owns
//! the columns, [`SampleColumns`] lends them (or a caller's buffers, such
//! as numpy arrays) to [`Motion::samples_into`](super::Motion::samples_into),
//! which writes every sample once.

use super::report::Phase;

/// A motion sampled at a rate, column by column; per-sample vectors are
/// flat row-major (`samples x width`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionSamples {
    /// N, the number of segments (active angles: 2N per sample).
    pub segments: usize,
    /// N k, the number of cables per sample.
    pub cables: usize,
    /// Times (s).
    pub t: Vec<f64>,
    /// Phases.
    pub phase: Vec<Phase>,
    /// The phase's path parameter.
    pub s: Vec<f64>,
    /// Active angles (rad), `samples x 2N`.
    pub theta: Vec<f64>,
    /// Their speeds (rad/s), `samples x 2N`.
    pub theta_dot: Vec<f64>,
    /// Their accelerations (rad/s^2), `samples x 2N`.
    pub theta_ddot: Vec<f64>,
    /// End positions, full chain (m).
    pub position: Vec<[f64; 3]>,
    /// End z-axes, full chain.
    pub direction: Vec<[f64; 3]>,
    /// Position deviations from the path (m; NaN on the approach).
    pub pos_deviation: Vec<f64>,
    /// Direction deviations from the path (rad; NaN on the approach).
    pub dir_deviation: Vec<f64>,
    /// Cable lengths (m), `samples x N k`.
    pub cable_lengths: Vec<f64>,
    /// Cable speeds (m/s), `samples x N k`.
    pub cable_speeds: Vec<f64>,
    /// Motor angles (rad), `samples x N k`.
    pub motor_angles: Vec<f64>,
    /// Motor speeds (rad/s), `samples x N k`.
    pub motor_speeds: Vec<f64>,
    /// Motor accelerations (rad/s^2), `samples x N k`.
    pub motor_accelerations: Vec<f64>,
    /// Clearance of the closest link-obstacle pair (m; empty without
    /// obstacles).
    pub clearance: Vec<f64>,
}

impl MotionSamples {
    /// Its columns, to be written by [`Motion::samples_into`].
    pub fn columns(&mut self) -> SampleColumns<'_> {
        SampleColumns {
            t: &mut self.t,
            phase: &mut self.phase,
            s: &mut self.s,
            theta: &mut self.theta,
            theta_dot: &mut self.theta_dot,
            theta_ddot: &mut self.theta_ddot,
            position: self.position.as_flattened_mut(),
            direction: self.direction.as_flattened_mut(),
            pos_deviation: &mut self.pos_deviation,
            dir_deviation: &mut self.dir_deviation,
            cable_lengths: &mut self.cable_lengths,
            cable_speeds: &mut self.cable_speeds,
            motor_angles: &mut self.motor_angles,
            motor_speeds: &mut self.motor_speeds,
            motor_accelerations: &mut self.motor_accelerations,
            clearance: &mut self.clearance,
        }
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// The widths of the columns of an arm's samples.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Widths {
    /// 2N, the active angles.
    pub(crate) dof: usize,
    /// N k, the cables.
    pub(crate) cables: usize,
    /// 1 with obstacles, else 0.
    pub(crate) clearance: usize,
}

/// What a column holds per sample.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Width {
    One,
    Dof,
    Three,
    Cables,
    Clearance,
}

impl Widths {
    pub(crate) fn of(&self, w: Width) -> usize {
        match w {
            Width::One => 1,
            Width::Dof => self.dof,
            Width::Three => 3,
            Width::Cables => self.cables,
            Width::Clearance => self.clearance,
        }
    }
}

/// The columns [`Motion::samples_into`](super::Motion::samples_into)
/// writes, samples first, row-major (the layout of [`MotionSamples`]).
#[derive(Debug)]
pub struct SampleColumns<'a> {
    /// Times (s).
    pub t: &'a mut [f64],
    /// Phases.
    pub phase: &'a mut [Phase],
    /// The phase's path parameter.
    pub s: &'a mut [f64],
    /// Active angles (rad), 2N per sample.
    pub theta: &'a mut [f64],
    /// Their speeds (rad/s).
    pub theta_dot: &'a mut [f64],
    /// Their accelerations (rad/s^2).
    pub theta_ddot: &'a mut [f64],
    /// End positions, full chain (m), 3 per sample.
    pub position: &'a mut [f64],
    /// End z-axes, full chain, 3 per sample.
    pub direction: &'a mut [f64],
    /// Position deviations from the path (m; NaN on the approach).
    pub pos_deviation: &'a mut [f64],
    /// Direction deviations from the path (rad; NaN on the approach).
    pub dir_deviation: &'a mut [f64],
    /// Cable lengths (m), N k per sample.
    pub cable_lengths: &'a mut [f64],
    /// Cable speeds (m/s).
    pub cable_speeds: &'a mut [f64],
    /// Motor angles (rad).
    pub motor_angles: &'a mut [f64],
    /// Motor speeds (rad/s).
    pub motor_speeds: &'a mut [f64],
    /// Motor accelerations (rad/s^2).
    pub motor_accelerations: &'a mut [f64],
    /// Clearance of the closest link-obstacle pair (m); empty without obstacles.
    pub clearance: &'a mut [f64],
}

/// `s` cut after `at` rows of `w` values.
fn cut<T>(s: &mut [T], at: usize, w: usize) -> (&mut [T], &mut [T]) {
    s.split_at_mut((at * w).min(s.len()))
}

impl SampleColumns<'_> {
    /// Every column's name, length and width kind.
    pub(crate) fn lengths(&self) -> [(&'static str, usize, Width); 16] {
        use Width::*;
        [
            ("t", self.t.len(), One),
            ("phase", self.phase.len(), One),
            ("s", self.s.len(), One),
            ("theta", self.theta.len(), Dof),
            ("theta_dot", self.theta_dot.len(), Dof),
            ("theta_ddot", self.theta_ddot.len(), Dof),
            ("position", self.position.len(), Three),
            ("direction", self.direction.len(), Three),
            ("pos_deviation", self.pos_deviation.len(), One),
            ("dir_deviation", self.dir_deviation.len(), One),
            ("cable_lengths", self.cable_lengths.len(), Cables),
            ("cable_speeds", self.cable_speeds.len(), Cables),
            ("motor_angles", self.motor_angles.len(), Cables),
            ("motor_speeds", self.motor_speeds.len(), Cables),
            (
                "motor_accelerations",
                self.motor_accelerations.len(),
                Cables,
            ),
            ("clearance", self.clearance.len(), Clearance),
        ]
    }

    /// The first `at` samples and the rest.
    pub(crate) fn split_at(self, at: usize, w: Widths) -> (Self, Self) {
        let (t, t2) = cut(self.t, at, 1);
        let (phase, phase2) = cut(self.phase, at, 1);
        let (s, s2) = cut(self.s, at, 1);
        let (theta, theta2) = cut(self.theta, at, w.dof);
        let (theta_dot, theta_dot2) = cut(self.theta_dot, at, w.dof);
        let (theta_ddot, theta_ddot2) = cut(self.theta_ddot, at, w.dof);
        let (position, position2) = cut(self.position, at, 3);
        let (direction, direction2) = cut(self.direction, at, 3);
        let (pos_deviation, pos_deviation2) = cut(self.pos_deviation, at, 1);
        let (dir_deviation, dir_deviation2) = cut(self.dir_deviation, at, 1);
        let (cable_lengths, cable_lengths2) = cut(self.cable_lengths, at, w.cables);
        let (cable_speeds, cable_speeds2) = cut(self.cable_speeds, at, w.cables);
        let (motor_angles, motor_angles2) = cut(self.motor_angles, at, w.cables);
        let (motor_speeds, motor_speeds2) = cut(self.motor_speeds, at, w.cables);
        let (motor_accelerations, motor_accelerations2) =
            cut(self.motor_accelerations, at, w.cables);
        let (clearance, clearance2) = cut(self.clearance, at, w.clearance);
        (
            SampleColumns {
                t,
                phase,
                s,
                theta,
                theta_dot,
                theta_ddot,
                position,
                direction,
                pos_deviation,
                dir_deviation,
                cable_lengths,
                cable_speeds,
                motor_angles,
                motor_speeds,
                motor_accelerations,
                clearance,
            },
            SampleColumns {
                t: t2,
                phase: phase2,
                s: s2,
                theta: theta2,
                theta_dot: theta_dot2,
                theta_ddot: theta_ddot2,
                position: position2,
                direction: direction2,
                pos_deviation: pos_deviation2,
                dir_deviation: dir_deviation2,
                cable_lengths: cable_lengths2,
                cable_speeds: cable_speeds2,
                motor_angles: motor_angles2,
                motor_speeds: motor_speeds2,
                motor_accelerations: motor_accelerations2,
                clearance: clearance2,
            },
        )
    }
}
