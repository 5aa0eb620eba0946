//! A motion at one time, for a control loop ([`Motion::sample`], no
//! allocation), and at a control rate ([`Motion::samples`]).
//!
//! At time `t` in phase `p` with `(s, sdot, sddot) = s_p(t)`:
//! `theta = theta_p(s)`, `theta_dot = theta_p'(s) sdot`,
//! `theta_ddot = theta_p'(s) sddot + theta_p''(s) sdot^2`; the end pose by
//! the full chain ([`crate::Arm::fk_joints`]); on the path phase the
//! deviation from the task path at the same `s`; every cable's length,
//! speed and acceleration ([`crate::CableModel::cable_motion_into`]) and its
//! motor's angle, speed and acceleration (divided by the drum radius).

use super::columns::{Column, MotionSamples, SampleColumns, Widths};
use super::path::TaskPath;
use super::report::Phase;
use super::trajectory::{Motion, ObstacleCheck, PhasePlan};
use crate::arm::Arm;
use crate::cables::CableModel;
use crate::error::{Error, Result};
use crate::frame::angle_between;
use crate::redundancy::links::LinkGeometry;
use crate::redundancy::obstacles::Clearance;
use nalgebra::Vector3;

/// Samples per task of [`Motion::samples`] (a task costs far more than its
/// scheduling).
pub const SAMPLE_CHUNK: usize = 512;

/// The motion at one time. Make one with [`Motion::new_sample`]; then
/// [`Motion::sample`] fills it without allocating.
#[derive(Debug, Clone)]
pub struct MotionSample {
    /// Time (s).
    pub t: f64,
    /// The phase.
    pub phase: Phase,
    /// The phase's path parameter `s` and its first two time derivatives
    /// (1/s, 1/s^2 in node-index units on the path).
    pub s: [f64; 3],
    /// Active angles (rad), N pairs.
    pub theta: Vec<[f64; 2]>,
    /// Their speeds (rad/s).
    pub theta_dot: Vec<[f64; 2]>,
    /// Their accelerations (rad/s^2).
    pub theta_ddot: Vec<[f64; 2]>,
    /// End position, full chain (m).
    pub position: Vector3<f64>,
    /// End z-axis, full chain (unit).
    pub direction: Vector3<f64>,
    /// Distance from the path's position at `s` (m); NaN on the approach
    /// (no task path there).
    pub pos_deviation: f64,
    /// Angle from the path's direction at `s` (rad); NaN on the approach.
    pub dir_deviation: f64,
    /// Drive-cable lengths (m), (N, k) row-major.
    pub cable_lengths: Vec<f64>,
    /// Drive-cable speeds (m/s).
    pub cable_speeds: Vec<f64>,
    /// Drive-cable accelerations (m/s^2).
    pub cable_accelerations: Vec<f64>,
    /// Motor angles, displacement from rest / drum radius (rad).
    pub motor_angles: Vec<f64>,
    /// Motor speeds (rad/s).
    pub motor_speeds: Vec<f64>,
    /// Motor accelerations (rad/s^2).
    pub motor_accelerations: Vec<f64>,
    /// The closest link-obstacle pair (`None` without obstacles).
    pub clearance: Option<Clearance>,
    d1: Vec<f64>,
    d2: Vec<f64>,
    geometry: Option<LinkGeometry>,
}

impl MotionSample {
    /// The end pose and the deviations: `px, py, pz, ax, ay, az,
    /// pos_deviation, dir_deviation` (m, unit, m, rad).
    pub(crate) fn pose(&self) -> [f64; 8] {
        let (p, a) = (self.position, self.direction);
        [
            p.x,
            p.y,
            p.z,
            a.x,
            a.y,
            a.z,
            self.pos_deviation,
            self.dir_deviation,
        ]
    }

    /// Sets the end pose and the deviations from [`MotionSample::pose`].
    fn set_pose(&mut self, v: &[f64; 8]) {
        self.position = Vector3::new(v[0], v[1], v[2]);
        self.direction = Vector3::new(v[3], v[4], v[5]);
        (self.pos_deviation, self.dir_deviation) = (v[6], v[7]);
    }
}

/// What a sample evaluates beyond the angles and their rates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Parts {
    pub(crate) pose: bool,
    pub(crate) cables: bool,
    pub(crate) clearance: bool,
}

impl Parts {
    pub(crate) const ALL: Parts = Parts {
        pose: true,
        cables: true,
        clearance: true,
    };
}

/// What a sample needs besides the phase: the arm and its cables, the task
/// path and the obstacles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sampler<'a> {
    pub(crate) cables: &'a CableModel,
    pub(crate) path: &'a TaskPath,
    pub(crate) obstacles: Option<&'a ObstacleCheck>,
}

impl Motion {
    /// The sampler of this motion.
    pub(crate) fn sampler(&self) -> Sampler<'_> {
        Sampler {
            cables: &self.cables,
            path: &self.path,
            obstacles: self.obstacles.as_ref(),
        }
    }

    /// A sample buffer for this motion (its arm's shape, its cables).
    pub fn new_sample(&self) -> MotionSample {
        self.sampler().new_sample()
    }

    /// The motion at time `t` (s) into `out`, without allocating.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `t` for a time outside
    /// `[0, duration]` or not finite; [`Error::ShapeMismatch`] for a buffer
    /// made for another arm.
    pub fn sample(&self, t: f64, out: &mut MotionSample) -> Result<()> {
        self.check_time(t)?;
        let (n, nc) = (self.arm().segment_count(), self.cables.cable_count());
        if out.theta.len() != n || out.cable_lengths.len() != nc || out.d1.len() != 2 * n {
            return Err(Error::shape(
                "sample",
                format!("a buffer of Motion::new_sample ({n} segments, {nc} cables)"),
                format!(
                    "{} segments, {} cables",
                    out.theta.len(),
                    out.cable_lengths.len()
                ),
            ));
        }
        self.sample_parts(t, out, Parts::ALL);
        Ok(())
    }

    /// [`Motion::sample`] of the parts asked for, `t` in range, `out` of
    /// the right shape.
    pub(crate) fn sample_parts(&self, t: f64, out: &mut MotionSample, parts: Parts) {
        let (phase, plan) = self.phase_at(t);
        self.sampler().sample_phase(phase, plan, t, out, parts);
    }
    /// The sample times at `rate` (Hz): `k / rate` from 0 to the first
    /// multiple of the period at or after the end (within 1e-9 of a period).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `rate` for a rate that is not
    /// finite and positive, or one that gives more than
    /// [`super::options::MAX_MOTION_SAMPLES`] samples.
    pub fn sample_times(&self, rate: f64) -> Result<Vec<f64>> {
        let n = self.sample_count(rate)?;
        Ok((0..n).map(|k| k as f64 / rate).collect())
    }

    /// The number of [`Motion::sample_times`] at `rate` (Hz).
    ///
    /// # Errors
    /// As [`Motion::sample_times`].
    pub fn sample_count(&self, rate: f64) -> Result<usize> {
        sample_count(self.duration(), rate)
    }

    /// Whether the samples are checked against obstacles (they then have a
    /// clearance).
    pub fn has_obstacles(&self) -> bool {
        self.obstacles.is_some()
    }

    /// The motion at every `k / rate` ([`Motion::sample_times`]); a last
    /// sample after the end holds the end state (at rest).
    ///
    /// # Errors
    /// As [`Motion::sample_times`].
    pub fn samples(&self, rate: f64) -> Result<MotionSamples> {
        let len = self.sample_count(rate)?;
        let (dof, nc) = (self.arm().dof(), self.cables.cable_count());
        let v = |w: usize| vec![0.0; len * w];
        let mut out = MotionSamples {
            segments: self.arm().segment_count(),
            cables: nc,
            t: v(1),
            phase: vec![Phase::Approach; len],
            s: v(1),
            theta: v(dof),
            theta_dot: v(dof),
            theta_ddot: v(dof),
            position: vec![[0.0; 3]; len],
            direction: vec![[0.0; 3]; len],
            pos_deviation: v(1),
            dir_deviation: v(1),
            cable_lengths: v(nc),
            cable_speeds: v(nc),
            motor_angles: v(nc),
            motor_speeds: v(nc),
            motor_accelerations: v(nc),
            clearance: v(usize::from(self.obstacles.is_some())),
        };
        self.samples_into(rate, out.columns())?;
        Ok(out)
    }

    /// [`Motion::samples`] written into `out`, whose columns must hold
    /// [`Motion::sample_times`]`(rate).len()` rows each (the widths of
    /// [`SampleColumns`]): the samples are evaluated in chunks of
    /// [`SAMPLE_CHUNK`] on every core, each on its own (so the numbers are
    /// the serial ones bit for bit), and written once.
    ///
    /// # Errors
    /// As [`Motion::sample_times`]; [`Error::ShapeMismatch`] naming the
    /// column of another length.
    pub fn samples_into(&self, rate: f64, out: SampleColumns<'_>) -> Result<()> {
        let len = self.sample_count(rate)?;
        let widths = self.column_widths();
        for (name, have, width) in out.lengths(widths) {
            let want = len * width;
            if have != want {
                return Err(Error::shape(
                    name,
                    format!("{want} values ({len} samples)"),
                    format!("{have} values"),
                ));
            }
        }
        self.fill(0, len, rate, out, widths);
        Ok(())
    }

    /// The widths of a column kind.
    fn column_widths(&self) -> Widths {
        Widths {
            dof: self.arm().dof(),
            cables: self.cables.cable_count(),
            clearance: usize::from(self.obstacles.is_some()),
        }
    }

    /// Samples `first..first + len` at `rate` into `out`, halves on two
    /// cores down to [`SAMPLE_CHUNK`].
    fn fill(&self, first: usize, len: usize, rate: f64, out: SampleColumns<'_>, w: Widths) {
        if len > SAMPLE_CHUNK {
            let half = len.div_ceil(2 * SAMPLE_CHUNK) * SAMPLE_CHUNK;
            let (a, b) = out.split_at(half, w);
            rayon::join(
                || self.fill(first, half, rate, a, w),
                || self.fill(first + half, len - half, rate, b, w),
            );
            return;
        }
        let d = self.duration();
        let mut one = self.new_sample();
        let mut out = out;
        // the plan's check evaluated the full chain at these times already
        let checked = self.checked.as_ref().filter(|c| c.rate == rate);
        let parts = Parts {
            pose: checked.is_none(),
            ..Parts::ALL
        };
        for i in 0..len {
            let t = (first + i) as f64 / rate;
            self.sample_parts(t.min(d), &mut one, parts);
            if let Some(c) = checked {
                one.set_pose(&c.poses[first + i]);
            }
            one.t = t;
            out.write(i, &one, w);
        }
    }
}

impl Sampler<'_> {
    fn arm(&self) -> &Arm {
        self.cables.arm()
    }

    /// A sample buffer (the arm's shape, its cables).
    pub(crate) fn new_sample(&self) -> MotionSample {
        let (n, nc) = (self.arm().segment_count(), self.cables.cable_count());
        MotionSample {
            t: 0.0,
            phase: Phase::Approach,
            s: [0.0; 3],
            theta: vec![[0.0; 2]; n],
            theta_dot: vec![[0.0; 2]; n],
            theta_ddot: vec![[0.0; 2]; n],
            position: Vector3::zeros(),
            direction: Vector3::z(),
            pos_deviation: f64::NAN,
            dir_deviation: f64::NAN,
            cable_lengths: vec![0.0; nc],
            cable_speeds: vec![0.0; nc],
            cable_accelerations: vec![0.0; nc],
            motor_angles: vec![0.0; nc],
            motor_speeds: vec![0.0; nc],
            motor_accelerations: vec![0.0; nc],
            clearance: None,
            d1: vec![0.0; 2 * n],
            d2: vec![0.0; 2 * n],
            geometry: self.obstacles.map(|_| LinkGeometry::new(self.arm())),
        }
    }

    /// Phase `phase` planned as `plan` at the motion's time `t` (s) into
    /// `out`: the parts asked for.
    pub(crate) fn sample_phase(
        &self,
        phase: Phase,
        plan: &PhasePlan,
        t: f64,
        out: &mut MotionSample,
        parts: Parts,
    ) {
        let [s, sd, sdd] = plan.law.eval(t - plan.start);
        out.t = t;
        out.phase = phase;
        out.s = [s, sd, sdd];
        plan.spline
            .eval_into(s, out.theta.as_flattened_mut(), &mut out.d1, &mut out.d2);
        let rates = out.theta_dot.as_flattened_mut().iter_mut();
        let accs = out.theta_ddot.as_flattened_mut().iter_mut();
        for (((v, a), d1), d2) in rates.zip(accs).zip(&out.d1).zip(&out.d2) {
            *v = d1 * sd;
            *a = d1 * sdd + d2 * (sd * sd);
        }
        if parts.pose {
            let f = self.arm().fk_joints_unchecked(&out.theta);
            out.position = f.translation;
            out.direction = f.z_axis();
            (out.pos_deviation, out.dir_deviation) = match phase {
                Phase::Path => {
                    let (p, a) = self.path.pose(s);
                    ((out.position - p).norm(), angle_between(&out.direction, &a))
                }
                Phase::Approach => (f64::NAN, f64::NAN),
            };
        }
        if parts.cables {
            self.cables_into(out);
        }
        out.clearance = None;
        if let (true, Some(o), Some(g)) = (parts.clearance, self.obstacles, out.geometry.as_mut()) {
            g.update(self.arm(), &out.theta);
            out.clearance = g.closest(&o.obstacles, o.avoidance.link_radius);
        }
    }

    /// The cable and motor part of a sample whose angles and rates are set.
    fn cables_into(&self, out: &mut MotionSample) {
        self.cables.cable_motion_into(
            (&out.theta, &out.theta_dot, &out.theta_ddot),
            &mut out.cable_lengths,
            &mut out.cable_speeds,
            &mut out.cable_accelerations,
        );
        let k = self.cables.cables_per_segment();
        let rest = self.cables.rest_lengths();
        for (c, rest) in rest.iter().enumerate().take(self.cables.cable_count()) {
            let r = self.cables.routing().segments[c / k].drum_radius;
            out.motor_angles[c] = (out.cable_lengths[c] - rest) / r;
            out.motor_speeds[c] = out.cable_speeds[c] / r;
            out.motor_accelerations[c] = out.cable_accelerations[c] / r;
        }
    }
}

/// The number of samples at `rate` (Hz) covering `duration` (s).
pub(crate) fn sample_count(duration: f64, rate: f64) -> Result<usize> {
    use super::options::MAX_MOTION_SAMPLES;
    if !rate.is_finite() || rate <= 0.0 {
        return Err(Error::invalid(
            "rate",
            crate::error::short(rate),
            "finite and > 0 Hz",
        ));
    }
    let last = (duration * rate - 1e-9).ceil().max(0.0);
    if last.is_nan() || last >= MAX_MOTION_SAMPLES as f64 {
        return Err(Error::invalid(
            "rate",
            crate::error::short(rate),
            format!("such that at most {MAX_MOTION_SAMPLES} samples cover {duration} s"),
        ));
    }
    Ok(last as usize + 1)
}

impl SampleColumns<'_> {
    /// Writes `x` as row `i`.
    pub(crate) fn write(&mut self, i: usize, x: &MotionSample, w: Widths) {
        let p = x.pose();
        for (c, col) in Column::ALL.into_iter().zip(self.numbers.iter_mut()) {
            let v: &[f64] = match c {
                Column::T => &[x.t],
                Column::S => &x.s[..1],
                Column::Theta => x.theta.as_flattened(),
                Column::ThetaDot => x.theta_dot.as_flattened(),
                Column::ThetaDdot => x.theta_ddot.as_flattened(),
                Column::Position => &p[..3],
                Column::Direction => &p[3..6],
                Column::PosDeviation => &p[6..7],
                Column::DirDeviation => &p[7..],
                Column::CableLengths => &x.cable_lengths,
                Column::CableSpeeds => &x.cable_speeds,
                Column::MotorAngles => &x.motor_angles,
                Column::MotorSpeeds => &x.motor_speeds,
                Column::MotorAccelerations => &x.motor_accelerations,
            };
            let width = c.width(w);
            col[i * width..(i + 1) * width].copy_from_slice(v);
        }
        self.phase[i] = x.phase;
        if w.clearance == 1 {
            self.clearance[i] = x.clearance.map_or(f64::NAN, |c| c.distance);
        }
    }
}
