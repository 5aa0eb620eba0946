//! The check of a planned phase at every sample of the control rate: the
//! deviation from the task path (full chain), the joint limits of eq. 28,
//! the clearance, and every speed and acceleration limit, with the worst
//! sample of each and, per interval of the time law and per knot interval,
//! what failed (for the repair of the timing and the refinement).

use super::limits::Quantity;
use super::report::{At, LimitExcess, Phase};
use super::sample::{MotionSample, Parts, Sampler, SAMPLE_CHUNK};
use super::trajectory::PhasePlan;
use crate::arm::Arm;
use crate::redundancy::obstacles::Clearance;
use rayon::prelude::*;

/// What to check against.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tolerances {
    pub(crate) pos: f64,
    pub(crate) dir: f64,
    pub(crate) limit: f64,
    /// Whether the path is checked (deviation, eq. 28, clearance), else
    /// the speed and acceleration limits alone.
    pub(crate) path: bool,
}

/// What the samples of one phase showed.
#[derive(Debug, Clone, Default)]
pub(crate) struct PhaseCheck {
    pub(crate) samples: usize,
    /// Largest position and direction deviations, and where.
    pub(crate) pos: (f64, At),
    pub(crate) dir: (f64, At),
    /// Largest excess beyond eq. 28, where and which active angle.
    pub(crate) limit_excess: (f64, Option<(At, usize)>),
    pub(crate) clearance: Option<(Clearance, At)>,
    pub(crate) clearance_violations: usize,
    /// Knot intervals with a sample beyond a tolerance, the joint limits or
    /// the clearance (sorted, unique).
    pub(crate) bad_intervals: Vec<usize>,
    /// The worst sample of every quantity beyond a limit.
    pub(crate) excesses: Vec<LimitExcess>,
    /// Largest speed and acceleration ratio over all quantities.
    pub(crate) speed_ratio: f64,
    pub(crate) accel_ratio: f64,
    /// Per interval of the time law: the largest speed and acceleration
    /// ratio of its samples.
    pub(crate) law_ratios: Vec<[f64; 2]>,
    /// The end pose and deviations of every sample, in order, when the
    /// path was checked ([`MotionSample::pose`]).
    pub(crate) poses: Vec<[f64; 8]>,
}

/// A part of a check: the check of some samples and the worst sample of
/// every quantity beyond a limit (speed then acceleration per quantity).
struct Part {
    check: PhaseCheck,
    worst: Vec<Option<LimitExcess>>,
}

impl Part {
    fn new(intervals: usize, quantities: usize) -> Self {
        Part {
            check: PhaseCheck {
                law_ratios: vec![[0.0; 2]; intervals],
                ..Default::default()
            },
            worst: vec![None; 2 * quantities],
        }
    }

    /// Adds the part of the samples that follow (the result is that of
    /// one pass over both).
    fn merge(&mut self, b: Part) {
        let (a, c) = (&mut self.check, b.check);
        a.samples += c.samples;
        if c.pos.0 > a.pos.0 {
            a.pos = c.pos;
        }
        if c.dir.0 > a.dir.0 {
            a.dir = c.dir;
        }
        if c.limit_excess.0 > a.limit_excess.0 {
            a.limit_excess = c.limit_excess;
        }
        if let Some(x) = c.clearance {
            if a.clearance.is_none_or(|(y, _)| x.0.distance < y.distance) {
                a.clearance = Some(x);
            }
        }
        a.clearance_violations += c.clearance_violations;
        a.bad_intervals.extend(c.bad_intervals);
        a.speed_ratio = a.speed_ratio.max(c.speed_ratio);
        a.accel_ratio = a.accel_ratio.max(c.accel_ratio);
        for (x, y) in a.law_ratios.iter_mut().zip(c.law_ratios) {
            *x = [x[0].max(y[0]), x[1].max(y[1])];
        }
        a.poses.extend(c.poses);
        for (x, y) in self.worst.iter_mut().zip(b.worst) {
            let Some(y) = y else { continue };
            let samples = x.map_or(0, |w| w.samples) + y.samples;
            if x.is_none_or(|w| y.ratio > w.ratio) {
                *x = Some(y);
            }
            if let Some(w) = x.as_mut() {
                w.samples = samples;
            }
        }
    }
}

/// Checks phase `phase` planned as `plan` at the motion's sample `times`
/// (s, within the phase), the limits of `quantities`; the path too
/// (deviation, eq. 28, clearance, and the poses kept) when `tol.path`. The
/// samples are checked in chunks of [`SAMPLE_CHUNK`] on every core, and the
/// parts merged in order: the result of one pass.
pub(crate) fn check_phase(
    sampler: &Sampler<'_>,
    (phase, plan): (Phase, &PhasePlan),
    times: &[f64],
    quantities: &[Quantity],
    tol: Tolerances,
) -> PhaseCheck {
    let parts = Parts {
        pose: tol.path,
        cables: quantities.iter().any(|q| q.cable),
        clearance: tol.path && sampler.obstacles.is_some(),
    };
    let intervals = plan.law.knot_times().len().saturating_sub(1);
    let chunks: Vec<Part> = times
        .par_chunks(SAMPLE_CHUNK)
        .map(|chunk| {
            let mut part = Part::new(intervals, quantities.len());
            let mut sample = sampler.new_sample();
            for &t in chunk {
                sampler.sample_phase(phase, plan, t, &mut sample, parts);
                check_sample(
                    &mut part,
                    sampler,
                    (phase, plan),
                    (quantities, &sample),
                    tol,
                );
            }
            part
        })
        .collect();
    let mut all = Part::new(intervals, quantities.len());
    for part in chunks {
        all.merge(part);
    }
    let mut c = all.check;
    if c.limit_excess.0 <= tol.limit {
        c.limit_excess.1 = None;
    }
    c.bad_intervals.sort_unstable();
    c.bad_intervals.dedup();
    c.excesses = all.worst.into_iter().flatten().collect();
    c.excesses
        .sort_by(|a, b| b.ratio.total_cmp(&a.ratio).then(a.index.cmp(&b.index)));
    c
}

/// The check of one sample into `part`.
fn check_sample(
    part: &mut Part,
    sampler: &Sampler<'_>,
    (phase, plan): (Phase, &PhasePlan),
    (quantities, sample): (&[Quantity], &MotionSample),
    tol: Tolerances,
) {
    let c = &mut part.check;
    c.samples += 1;
    let at = At {
        t: sample.t,
        phase,
        s: sample.s[0],
    };
    if tol.path {
        c.poses.push(sample.pose());
        if path_check(c, sampler, sample, (tol, at)) {
            let knot = plan.spline.interval(sample.s[0]);
            if c.bad_intervals.last() != Some(&knot) {
                c.bad_intervals.push(knot);
            }
        }
    }
    let law = law_interval(plan, sample.t);
    rate_ratios(c, &mut part.worst, (quantities, sample), at, law);
}

/// The path part of a sample's check (deviation, eq. 28, clearance) into
/// `c`: whether the sample is beyond a tolerance, a joint limit or the
/// clearance.
fn path_check(
    c: &mut PhaseCheck,
    sampler: &Sampler<'_>,
    sample: &MotionSample,
    (tol, at): (Tolerances, At),
) -> bool {
    let mut bad = false;
    if at.phase == Phase::Path {
        if sample.pos_deviation > c.pos.0 {
            c.pos = (sample.pos_deviation, at);
        }
        if sample.dir_deviation > c.dir.0 {
            c.dir = (sample.dir_deviation, at);
        }
        bad |= sample.pos_deviation > tol.pos || sample.dir_deviation > tol.dir;
    }
    if let Some((excess, j)) = limit_excess(sampler.cables.arm(), &sample.theta) {
        if excess > c.limit_excess.0 {
            c.limit_excess = (excess, Some((at, j)));
        }
        bad |= excess > tol.limit;
    }
    if let (Some(cl), Some(o)) = (sample.clearance, sampler.obstacles) {
        if c.clearance.is_none_or(|(b, _)| cl.distance < b.distance) {
            c.clearance = Some((cl, at));
        }
        if cl.distance < o.avoidance.clearance {
            c.clearance_violations += 1;
            bad = true;
        }
    }
    bad
}

/// The interval of the phase's time law holding `t` (the motion's time).
fn law_interval(plan: &PhasePlan, t: f64) -> usize {
    let k = plan.law.knot_times();
    let local = t - plan.start;
    k.partition_point(|&x| x <= local)
        .clamp(1, k.len().max(2) - 1)
        - 1
}

/// The largest excess of an active angle beyond eq. 28 and its flat index
/// (`None` when every angle is within).
pub(crate) fn limit_excess(arm: &Arm, theta: &[[f64; 2]]) -> Option<(f64, usize)> {
    let mut worst: Option<(f64, usize)> = None;
    for (i, (t, s)) in theta.iter().zip(arm.segments()).enumerate() {
        for (k, &v) in t.iter().enumerate() {
            let e = (s.limits.lower[k] - v).max(v - s.limits.upper[k]);
            if e > 0.0 && worst.is_none_or(|w| e > w.0) {
                worst = Some((e, 2 * i + k));
            }
        }
    }
    worst
}

/// The speed and acceleration ratios of one sample: the phase's largest,
/// its time-law interval's, and the worst sample of every quantity beyond
/// a limit (`worst`: speed then acceleration per quantity).
fn rate_ratios(
    c: &mut PhaseCheck,
    worst: &mut [Option<LimitExcess>],
    (quantities, x): (&[Quantity], &MotionSample),
    at: At,
    law: usize,
) {
    for (qi, q) in quantities.iter().enumerate() {
        let (v, a) = if q.cable {
            (x.cable_speeds[q.index], x.cable_accelerations[q.index])
        } else {
            let (i, k) = (q.index / 2, q.index % 2);
            (x.theta_dot[i][k], x.theta_ddot[i][k])
        };
        let rs = (v / q.speed).abs();
        let ra = (a / q.accel).abs();
        c.speed_ratio = c.speed_ratio.max(rs);
        c.accel_ratio = c.accel_ratio.max(ra);
        if let Some(r) = c.law_ratios.get_mut(law) {
            r[0] = r[0].max(rs);
            r[1] = r[1].max(ra);
        }
        let items = [
            (rs, v, q.speed, q.speed_kind, q.speed_scale),
            (ra, a, q.accel, q.accel_kind, q.accel_scale),
        ];
        for (j, (ratio, value, limit, kind, scale)) in items.into_iter().enumerate() {
            if ratio <= 1.0 {
                continue;
            }
            let slot = &mut worst[2 * qi + j];
            let count = slot.map_or(0, |w| w.samples) + 1;
            if slot.is_none_or(|w| ratio > w.ratio) {
                *slot = Some(LimitExcess {
                    kind,
                    index: q.index,
                    at,
                    value: value * scale,
                    limit: limit * scale,
                    ratio,
                    samples: count,
                });
            } else if let Some(w) = slot.as_mut() {
                w.samples = count;
            }
        }
    }
}
