//! The check of a planned phase at every sample of the control rate: the
//! deviation from the task path (full chain), the joint limits of eq. 28,
//! the clearance, and every speed and acceleration limit, with the worst
//! sample of each and, per interval of the time law and per knot interval,
//! what failed (for the repair of the timing and the refinement).

use super::limits::Quantity;
use super::report::{At, LimitExcess, Phase};
use super::sample::{MotionSample, Parts, Sampler};
use super::trajectory::PhasePlan;
use crate::arm::Arm;
use crate::redundancy::obstacles::Clearance;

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
}

/// Checks phase `phase` planned as `plan` at the motion's sample `times`
/// (s, within the phase), the limits of `quantities`, with `sample` as the
/// buffer; the path too (deviation, eq. 28, clearance) when `tol.path`.
pub(crate) fn check_phase(
    sampler: &Sampler<'_>,
    (phase, plan): (Phase, &PhasePlan),
    times: &[f64],
    quantities: &[Quantity],
    tol: Tolerances,
    sample: &mut MotionSample,
) -> PhaseCheck {
    let parts = Parts {
        pose: tol.path,
        cables: quantities.iter().any(|q| q.cable),
        clearance: tol.path && sampler.obstacles.is_some(),
    };
    let intervals = plan.law.knot_times().len().saturating_sub(1);
    let mut c = PhaseCheck {
        law_ratios: vec![[0.0; 2]; intervals],
        ..Default::default()
    };
    let mut worst: Vec<Option<LimitExcess>> = vec![None; 2 * quantities.len()];
    for &t in times {
        sampler.sample_phase(phase, plan, t, sample, parts);
        c.samples += 1;
        let at = At {
            t,
            phase,
            s: sample.s[0],
        };
        if tol.path && path_check(&mut c, sampler, sample, (tol, at)) {
            let knot = plan.spline.interval(sample.s[0]);
            if c.bad_intervals.last() != Some(&knot) {
                c.bad_intervals.push(knot);
            }
        }
        let law = law_interval(plan, t);
        rate_ratios(&mut c, &mut worst, (quantities, sample), at, law);
    }
    if c.limit_excess.0 <= tol.limit {
        c.limit_excess.1 = None;
    }
    c.bad_intervals.sort_unstable();
    c.bad_intervals.dedup();
    c.excesses = worst.into_iter().flatten().collect();
    c.excesses
        .sort_by(|a, b| b.ratio.total_cmp(&a.ratio).then(a.index.cmp(&b.index)));
    c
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
