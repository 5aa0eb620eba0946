//! The report of a node: its active angles measured on the full chain
//! (eqs. 1-3), the joint limits of eq. 28, the objectives, the clearance,
//! and why it failed, if it did.

use super::options::{TrackOptions, LIMIT_TOLERANCE};
use super::prioritised::HoldBack;
use super::result::{Failure, NodeResult};
use crate::arm::Arm;
use crate::error::Result;
use crate::frame::angle_between;
use crate::paths::Node;
use crate::redundancy::links::LinkGeometry;
use crate::redundancy::objectives::{self, Manipulability, ObjectiveValues};
use crate::redundancy::obstacles::Clearance;
use crate::redundancy::Redundancy;

/// How a node's steps went, as the run loop saw them.
pub(crate) struct NodeRun<'a> {
    pub(crate) index: usize,
    pub(crate) target: &'a Node,
    /// The real active angles and the equivalent coordinates reached.
    pub(crate) theta: Vec<[f64; 2]>,
    pub(crate) q: Vec<f64>,
    pub(crate) iterations: usize,
    /// Why the approach failed, for node 0 after a failed approach.
    pub(crate) approach_failed: Option<String>,
    /// The state became non-finite and was reset to the previous node's.
    pub(crate) breakdown: bool,
    /// What the obstacle constraints did during the node's steps.
    pub(crate) hold: HoldBack,
}

/// The full-chain check of the nodes of one run, with the buffers it keeps.
pub(crate) struct Verifier<'a> {
    arm: &'a Arm,
    options: &'a TrackOptions,
    spec: Option<&'a Redundancy>,
    manip: Manipulability,
    geom: LinkGeometry,
    /// The active angles of the previous node (the start pose at first).
    previous: Vec<[f64; 2]>,
}

impl<'a> Verifier<'a> {
    /// A check of the nodes of a run from the start pose `start`.
    pub(crate) fn new(
        arm: &'a Arm,
        options: &'a TrackOptions,
        spec: Option<&'a Redundancy>,
        start: Vec<[f64; 2]>,
    ) -> Self {
        Verifier {
            arm,
            options,
            spec,
            manip: Manipulability::new(arm),
            geom: LinkGeometry::new(arm),
            previous: start,
        }
    }

    /// The node's result on the full chain and its failure, if any.
    ///
    /// # Errors
    /// The errors of [`Arm::fk_joints`] (none for angles of the arm's shape).
    pub(crate) fn check(&mut self, run: NodeRun<'_>) -> Result<(NodeResult, Option<Failure>)> {
        let (arm, opts) = (self.arm, self.options);
        let target = run.target;
        let mut reasons: Vec<String> = Vec::new();
        let dist = (target.position - arm.base().translation).norm();
        if run.breakdown {
            reasons.push(
                "numerical breakdown (non-finite joint values); state reset to the previous node"
                    .into(),
            );
        }
        let real = arm.fk_joints(&run.theta)?;
        let (position, direction) = (real.translation, real.z_axis());
        let pos_err = (position - target.position).norm();
        let dir_err = angle_between(&direction, &target.direction);
        let reached = pos_err <= opts.tol_pos && dir_err <= opts.tol_dir;
        let beyond = self.limit_report(&run.theta);
        let within_limits = beyond.is_none();
        reasons.extend(beyond);
        let objectives = self.objective_values(&run.theta);
        let clearance = match self.spec {
            Some(s) if !s.obstacles.is_empty() => {
                self.geom.update(arm, &run.theta);
                self.geom.closest(&s.obstacles, s.avoidance.link_radius)
            }
            _ => None,
        };
        let mut contact = None;
        if let (Some(c), Some(s)) = (clearance, self.spec) {
            if c.distance < s.avoidance.clearance {
                reasons.push(format!(
                    "contact: link {} is {:.4e} m from obstacle {} ({}), below the clearance {} m",
                    c.link,
                    c.distance,
                    c.obstacle,
                    s.obstacles[c.obstacle].kind(),
                    s.avoidance.clearance
                ));
                contact = Some(c);
            }
        }
        if !reached {
            // beyond the reach is why a node was missed, not a failure of a
            // node reached within the tolerance (the flags agree)
            if dist > arm.reach() {
                reasons.push(format!(
                    "out of reach: distance from the base {dist:.6} m > arm reach {:.6} m",
                    arm.reach()
                ));
            }
            let (why, held) = self.miss_reason(&run, (pos_err, dir_err), dist);
            reasons.extend(run.approach_failed.clone());
            reasons.push(why);
            contact = contact.or(held);
        }
        let failure = (!reasons.is_empty()).then(|| Failure {
            node: run.index,
            pos_err,
            dir_err,
            reason: reasons.join("; "),
            contact,
        });
        let result = NodeResult {
            target: *target,
            q: run.q,
            theta: run.theta,
            position,
            direction,
            pos_err,
            dir_err,
            iterations: run.iterations,
            reached,
            within_limits,
            objectives,
            clearance,
        };
        Ok((result, failure))
    }

    /// The worst real active angle beyond eq. 28 and how many are, as a
    /// reason (`None`: every one within its limits).
    fn limit_report(&self, theta: &[[f64; 2]]) -> Option<String> {
        let mut worst: Option<(f64, usize, usize, f64, f64, f64)> = None;
        let mut beyond = 0;
        for (si, (t, s)) in theta.iter().zip(self.arm.segments()).enumerate() {
            for (k, &v) in t.iter().enumerate() {
                let (lo, hi) = (s.limits.lower[k], s.limits.upper[k]);
                let excess = (lo - v).max(v - hi);
                if excess > LIMIT_TOLERANCE {
                    beyond += 1;
                    if worst.is_none_or(|w| excess > w.0) {
                        worst = Some((excess, si, k, v, lo, hi));
                    }
                }
            }
        }
        worst.map(|(_, si, k, v, lo, hi)| {
            format!(
                "real joint theta[{si}][{k}] = {:.4} deg outside its limit [{:.4}, {:.4}] deg of eq. 28 ({beyond} active angles beyond their limits)",
                v.to_degrees(),
                lo.to_degrees(),
                hi.to_degrees()
            )
        })
    }

    /// Every objective's value at `theta` (whether or not it is on); the
    /// motion is measured from the previous node.
    fn objective_values(&mut self, theta: &[[f64; 2]]) -> ObjectiveValues {
        let arm = self.arm;
        let flat = theta.as_flattened();
        let preferred = self
            .spec
            .and_then(|s| s.objectives.posture.as_ref())
            .map(|(_, p)| p.as_flattened());
        let values = ObjectiveValues {
            joint_limits: objectives::joint_limit_value(arm, flat),
            posture: match preferred {
                Some(p) => objectives::rms_difference(flat, p),
                None => objectives::rms_difference(flat, &vec![0.0; flat.len()]),
            },
            manipulability: self.manip.evaluate(arm, theta, None),
            motion: objectives::distance(flat, self.previous.as_flattened()),
        };
        self.previous.copy_from_slice(theta);
        values
    }

    /// Why a node was not reached, and the pair that held it back, if the
    /// obstacle constraints did.
    fn miss_reason(
        &self,
        run: &NodeRun<'_>,
        (pos_err, dir_err): (f64, f64),
        dist: f64,
    ) -> (String, Option<Clearance>) {
        let opts = self.options;
        let mut why = format!("not reached in {} steps:", run.iterations);
        if pos_err > opts.tol_pos {
            why += &format!(
                " position error {pos_err:.3e} m > tol_pos {:.3e} m",
                opts.tol_pos
            );
        }
        if dir_err > opts.tol_dir {
            why += &format!(
                " direction error {dir_err:.3e} rad > tol_dir {:.3e} rad",
                opts.tol_dir
            );
        }
        let at_limit = joints_at_limits(self.arm, &run.theta);
        if at_limit > 0 {
            why += &format!(" ({at_limit} active angles at their limits)");
        }
        let blocked = run.hold.steps > 0;
        if at_limit == 0 && !blocked && run.approach_failed.is_none() && dist <= self.arm.reach() {
            why += &format!(
                " (no limit or obstacle held it back: a node_time longer than {} s gives each node more steps)",
                opts.node_time
            );
        }
        let mut held = None;
        if let (Some(s), true, Some(c)) = (self.spec, blocked, run.hold.closest) {
            why += &format!(
                " (held back by obstacles: clearance constraints active in {} of {} steps, {} at the last; closest: link {} at {:.4e} m from obstacle {} ({}))",
                run.hold.steps,
                run.iterations,
                run.hold.last_active,
                c.link,
                c.distance,
                c.obstacle,
                s.obstacles[c.obstacle].kind()
            );
            held = Some(c);
        }
        (why, held)
    }
}

/// The number of real active angles at (within [`LIMIT_TOLERANCE`] of) a
/// limit.
fn joints_at_limits(arm: &Arm, theta: &[[f64; 2]]) -> usize {
    theta
        .iter()
        .zip(arm.segments())
        .map(|(t, s)| {
            (0..2)
                .filter(|&k| {
                    t[k] >= s.limits.upper[k] - LIMIT_TOLERANCE
                        || t[k] <= s.limits.lower[k] + LIMIT_TOLERANCE
                })
                .count()
        })
        .sum()
}
