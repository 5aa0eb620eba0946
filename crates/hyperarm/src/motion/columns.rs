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
            numbers: [
                &mut self.t,
                &mut self.s,
                &mut self.theta,
                &mut self.theta_dot,
                &mut self.theta_ddot,
                self.position.as_flattened_mut(),
                self.direction.as_flattened_mut(),
                &mut self.pos_deviation,
                &mut self.dir_deviation,
                &mut self.cable_lengths,
                &mut self.cable_speeds,
                &mut self.motor_angles,
                &mut self.motor_speeds,
                &mut self.motor_accelerations,
            ],
            phase: &mut self.phase,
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

/// A column of numbers of the samples, in the order of
/// [`SampleColumns::numbers`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// Times (s).
    T,
    /// The phase's path parameter.
    S,
    /// Active angles (rad), 2N per sample.
    Theta,
    /// Their speeds (rad/s).
    ThetaDot,
    /// Their accelerations (rad/s^2).
    ThetaDdot,
    /// End positions, full chain (m), 3 per sample.
    Position,
    /// End z-axes, full chain, 3 per sample.
    Direction,
    /// Position deviations from the path (m; NaN on the approach).
    PosDeviation,
    /// Direction deviations from the path (rad; NaN on the approach).
    DirDeviation,
    /// Cable lengths (m), N k per sample.
    CableLengths,
    /// Cable speeds (m/s).
    CableSpeeds,
    /// Motor angles (rad).
    MotorAngles,
    /// Motor speeds (rad/s).
    MotorSpeeds,
    /// Motor accelerations (rad/s^2).
    MotorAccelerations,
}

/// The number of [`Column`]s.
pub const COLUMNS: usize = 14;

impl Column {
    /// Every column, in order.
    pub const ALL: [Column; COLUMNS] = [
        Column::T,
        Column::S,
        Column::Theta,
        Column::ThetaDot,
        Column::ThetaDdot,
        Column::Position,
        Column::Direction,
        Column::PosDeviation,
        Column::DirDeviation,
        Column::CableLengths,
        Column::CableSpeeds,
        Column::MotorAngles,
        Column::MotorSpeeds,
        Column::MotorAccelerations,
    ];

    /// Its name (that of its field in [`MotionSamples`]).
    pub fn name(self) -> &'static str {
        [
            "t",
            "s",
            "theta",
            "theta_dot",
            "theta_ddot",
            "position",
            "direction",
            "pos_deviation",
            "dir_deviation",
            "cable_lengths",
            "cable_speeds",
            "motor_angles",
            "motor_speeds",
            "motor_accelerations",
        ][self as usize]
    }

    /// The shape of the column for `len` samples of an arm of `segments`
    /// segments with `k` cables each: `(len)`, `(len, N, 2)`, `(len, 3)` or
    /// `(len, N, k)`.
    pub fn shape(self, len: usize, segments: usize, k: usize) -> Vec<usize> {
        use Column::*;
        match self {
            T | S | PosDeviation | DirDeviation => vec![len],
            Theta | ThetaDot | ThetaDdot => vec![len, segments, 2],
            Position | Direction => vec![len, 3],
            CableLengths | CableSpeeds | MotorAngles | MotorSpeeds | MotorAccelerations => {
                vec![len, segments, k]
            }
        }
    }

    /// Its numbers per sample.
    pub(crate) fn width(self, w: Widths) -> usize {
        use Column::*;
        match self {
            T | S | PosDeviation | DirDeviation => 1,
            Theta | ThetaDot | ThetaDdot => w.dof,
            Position | Direction => 3,
            CableLengths | CableSpeeds | MotorAngles | MotorSpeeds | MotorAccelerations => w.cables,
        }
    }
}

/// The columns [`Motion::samples_into`](super::Motion::samples_into)
/// writes, samples first, row-major (the layout of [`MotionSamples`]).
#[derive(Debug)]
pub struct SampleColumns<'a> {
    /// The columns of numbers, in the order of [`Column::ALL`].
    pub numbers: [&'a mut [f64]; COLUMNS],
    /// The phases.
    pub phase: &'a mut [Phase],
    /// Clearance of the closest link-obstacle pair (m); empty without
    /// obstacles.
    pub clearance: &'a mut [f64],
}

/// `s` cut after `at` rows of `w` values.
fn cut<T>(s: &mut [T], at: usize, w: usize) -> (&mut [T], &mut [T]) {
    s.split_at_mut((at * w).min(s.len()))
}

impl<'a> SampleColumns<'a> {
    /// Every column's name, length and width.
    pub(crate) fn lengths(
        &self,
        w: Widths,
    ) -> impl Iterator<Item = (&'static str, usize, usize)> + '_ {
        let numbers = Column::ALL
            .iter()
            .zip(&self.numbers)
            .map(move |(c, v)| (c.name(), v.len(), c.width(w)));
        numbers.chain([
            ("phase", self.phase.len(), 1),
            ("clearance", self.clearance.len(), w.clearance),
        ])
    }

    /// The first `at` samples and the rest.
    pub(crate) fn split_at(self, at: usize, w: Widths) -> (Self, Self) {
        let mut first: [&'a mut [f64]; COLUMNS] = Default::default();
        let mut rest: [&'a mut [f64]; COLUMNS] = Default::default();
        let parts = self.numbers.into_iter().zip(Column::ALL);
        for ((v, c), (a, b)) in parts.zip(first.iter_mut().zip(rest.iter_mut())) {
            (*a, *b) = cut(v, at, c.width(w));
        }
        let (phase, phase2) = cut(self.phase, at, 1);
        let (clearance, clearance2) = cut(self.clearance, at, w.clearance);
        (
            SampleColumns {
                numbers: first,
                phase,
                clearance,
            },
            SampleColumns {
                numbers: rest,
                phase: phase2,
                clearance: clearance2,
            },
        )
    }
}
