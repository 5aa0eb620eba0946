//! The path phase's geometry: the cubic spline through the node angles in
//! `s`, checked against the task path between the knots, with knots
//! inserted where it strays.
//!
//! A knot interval fails when a check point (`checks_per_interval` of them,
//! equally spaced) is farther from the task path than half the tolerance,
//! has an active angle beyond eq. 28 by more than `limit_tolerance`, or a
//! link nearer an obstacle than the clearance. Its midpoint `s_m` becomes
//! a knot: the spline's angles there, corrected onto the task path by a few
//! resolved-rate steps (the tracker with `K dt = 1`, i.e. Gauss-Newton steps
//! of damped least squares with the joint limits and the obstacle
//! constraints), the smallest change of the angles that puts the end on the
//! path, so the new knot lies between its neighbours on the same branch.
//! Halving the interval divides the interpolation error by about 16; an
//! interval next to a node that itself misses the tolerance is not split
//! (no knot can mend the node).

use super::path::TaskPath;
use super::spline::CubicSpline;
use super::trajectory::ObstacleCheck;
use super::verify::limit_excess;
use crate::arm::Arm;
use crate::error::Result;
use crate::frame::angle_between;
use crate::paths::Node;
use crate::redundancy::links::LinkGeometry;
use crate::tracking::Tracker;

/// Most resolved-rate steps that correct an inserted knot onto the path.
pub const MAX_CORRECTION_STEPS: usize = 30;
/// Smallest knot interval refinement makes (in node intervals).
pub const MIN_KNOT_INTERVAL: f64 = 1.0 / 65_536.0;

/// The knots of the path phase.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Knots {
    pub(crate) s: Vec<f64>,
    /// 2N active angles per knot.
    pub(crate) theta: Vec<f64>,
    pub(crate) is_node: Vec<bool>,
}

impl Knots {
    pub(crate) fn spline(&self, dof: usize) -> Result<CubicSpline> {
        CubicSpline::new(self.s.clone(), self.theta.clone(), dof)
    }
}

/// What refines: the arm, the path, the corrector and the tolerances.
pub(crate) struct Refiner<'a> {
    pub(crate) arm: &'a Arm,
    pub(crate) path: &'a TaskPath,
    pub(crate) corrector: &'a mut Tracker,
    pub(crate) obstacles: Option<&'a ObstacleCheck>,
    pub(crate) geometry: LinkGeometry,
    /// Position (m), direction (rad) and joint-limit (rad) tolerances.
    pub(crate) tol: [f64; 3],
    pub(crate) checks: usize,
}

impl Refiner<'_> {
    /// Whether the angles at `s` stray: beyond half the tolerances, the
    /// joint-limit tolerance or the clearance.
    fn strays(&mut self, s: f64, theta: &[[f64; 2]]) -> bool {
        let f = self.arm.fk_joints_unchecked(theta);
        let (p, a) = self.path.pose(s);
        let [tp, td, tl] = self.tol;
        if (f.translation - p).norm() > 0.5 * tp || angle_between(&f.z_axis(), &a) > 0.5 * td {
            return true;
        }
        if limit_excess(self.arm, theta).is_some_and(|(e, _)| e > tl) {
            return true;
        }
        if let Some(o) = self.obstacles {
            self.geometry.update(self.arm, theta);
            let c = self.geometry.closest(&o.obstacles, o.avoidance.link_radius);
            if c.is_some_and(|c| c.distance < o.avoidance.clearance) {
                return true;
            }
        }
        false
    }

    /// Whether knot `i` itself is off the path by more than half the
    /// tolerances.
    fn knot_misses(&self, knots: &Knots, i: usize) -> bool {
        let dof = self.arm.dof();
        let theta = as_pairs(&knots.theta[i * dof..(i + 1) * dof]);
        let f = self.arm.fk_joints_unchecked(&theta);
        let (p, a) = self.path.pose(knots.s[i]);
        (f.translation - p).norm() > 0.5 * self.tol[0]
            || angle_between(&f.z_axis(), &a) > 0.5 * self.tol[1]
    }

    /// The knot intervals of `spline` that fail their checks.
    pub(crate) fn failing(&mut self, spline: &CubicSpline) -> Vec<usize> {
        let n = self.arm.segment_count();
        let mut theta = vec![[0.0; 2]; n];
        let (mut d1, mut d2) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        let knots = spline.knots();
        let mut out = Vec::new();
        for i in 0..knots.len() - 1 {
            let (s0, s1) = (knots[i], knots[i + 1]);
            for j in 1..=self.checks {
                let s = s0 + (s1 - s0) * (j as f64 / (self.checks + 1) as f64);
                spline.eval_into(s, theta.as_flattened_mut(), &mut d1, &mut d2);
                if self.strays(s, &theta) {
                    out.push(i);
                    break;
                }
            }
        }
        out
    }

    /// Inserts the midpoint of every interval of `intervals` (indices into
    /// `knots`, sorted) that may be split; returns how many were inserted.
    ///
    /// # Errors
    /// The errors of the corrector's steps (none for finite angles).
    pub(crate) fn split(&mut self, knots: &mut Knots, intervals: &[usize]) -> Result<usize> {
        let dof = self.arm.dof();
        let spline = knots.spline(dof)?;
        let mut inserts: Vec<(usize, f64, Vec<f64>)> = Vec::new();
        for &i in intervals {
            let (s0, s1) = (knots.s[i], knots.s[i + 1]);
            if s1 - s0 < 2.0 * MIN_KNOT_INTERVAL
                || self.knot_misses(knots, i)
                || self.knot_misses(knots, i + 1)
            {
                continue;
            }
            let s = 0.5 * (s0 + s1);
            let mut x = vec![0.0; dof];
            let (mut d1, mut d2) = (vec![0.0; dof], vec![0.0; dof]);
            spline.eval_into(s, &mut x, &mut d1, &mut d2);
            self.correct(s, &mut x)?;
            inserts.push((i + 1, s, x));
        }
        for (at, s, x) in inserts.iter().rev() {
            knots.s.insert(*at, *s);
            knots.is_node.insert(*at, false);
            let k = at * dof;
            knots.theta.splice(k..k, x.iter().copied());
        }
        Ok(inserts.len())
    }

    /// Corrects the angles `x` (flat) onto the task path at `s`.
    fn correct(&mut self, s: f64, x: &mut [f64]) -> Result<()> {
        let (position, direction) = self.path.pose(s);
        let target = Node {
            position,
            direction,
        };
        let (tp, td) = (0.01 * self.tol[0], 0.01 * self.tol[1]);
        for _ in 0..MAX_CORRECTION_STEPS {
            let e = self.corrector.measure(x, &target)?;
            if e.pos_err <= tp && e.dir_err <= td {
                break;
            }
            self.corrector.step(x, &target)?;
        }
        Ok(())
    }
}

/// Flat angles as N pairs.
pub(crate) fn as_pairs(x: &[f64]) -> Vec<[f64; 2]> {
    x.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
}
