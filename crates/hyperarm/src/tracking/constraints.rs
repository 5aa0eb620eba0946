//! The obstacle constraints of a step: the link-obstacle pairs close enough
//! to act become velocity dampers on their distances,
//! `grad(d) . theta_dot >= -gain (d - clearance - margin)`; a trial step is
//! measured against the clearance and corrected for the curvature the
//! linear constraints miss (`docs/redundancy.md`).

use crate::arm::Arm;
use crate::redundancy::links::LinkGeometry;
use crate::redundancy::obstacles::{Avoidance, Clearance, Obstacle};
use crate::redundancy::Redundancy;
use nalgebra::Vector3;

/// With obstacles, the largest change (rad) of any active angle in one Euler
/// step: larger rates are scaled down (all together, so their direction is
/// kept). The paper's loop has no such cap.
pub const MAX_JOINT_STEP: f64 = 0.05;

/// The candidate constraints of a step and the links they come from.
#[derive(Debug, Clone)]
pub(crate) struct Constraints {
    dof: usize,
    obstacles: Vec<Obstacle>,
    avoidance: Avoidance,
    /// The links at the state (at `geom_at`, if `geom_valid`) and at the
    /// trial step; an accepted trial's become the state's.
    geom: LinkGeometry,
    geom_at: Vec<[f64; 2]>,
    geom_valid: bool,
    trial_geom: LinkGeometry,
    /// The configuration a trial step would reach.
    pub(crate) trial: Vec<[f64; 2]>,
    /// Per candidate: its gradient row (dof values), its bound `b` of
    /// `g . rate >= b`, its pair; `count` of them in use.
    grad: Vec<f64>,
    bound: Vec<f64>,
    pair: Vec<Clearance>,
    pub(crate) count: usize,
    /// The distance each candidate would reach in the trial step.
    reached: Vec<f64>,
    /// A ball around each obstacle, to skip the pairs that are far apart.
    balls: Vec<(Vector3<f64>, f64)>,
    /// The closest pair at the state of the last step.
    pub(crate) closest: Option<Clearance>,
}

impl Constraints {
    /// Buffers for `arm` and the obstacles of `spec`.
    pub(crate) fn new(arm: &Arm, spec: &Redundancy) -> Self {
        let dof = arm.dof();
        let pairs = (arm.axis_count() / 2) * spec.obstacles.len();
        let none = Clearance {
            distance: 0.0,
            link: 0,
            obstacle: 0,
        };
        Constraints {
            dof,
            obstacles: spec.obstacles.clone(),
            avoidance: spec.avoidance,
            geom: LinkGeometry::new(arm),
            geom_at: vec![[0.0; 2]; arm.segment_count()],
            geom_valid: false,
            trial_geom: LinkGeometry::new(arm),
            trial: vec![[0.0; 2]; arm.segment_count()],
            grad: vec![0.0; pairs * dof],
            bound: vec![0.0; pairs],
            pair: vec![none; pairs],
            count: 0,
            reached: vec![0.0; pairs],
            balls: spec.obstacles.iter().map(|o| o.bounding_sphere()).collect(),
            closest: None,
        }
    }

    /// Whether there are obstacles at all.
    pub(crate) fn any(&self) -> bool {
        !self.obstacles.is_empty()
    }

    /// The gradient row and the bound of candidate `c`.
    pub(crate) fn row(&self, c: usize) -> (&[f64], f64) {
        (&self.grad[c * self.dof..(c + 1) * self.dof], self.bound[c])
    }

    /// The clearances at `theta`; the pairs closer than `clearance + margin
    /// + activation` become the candidates.
    pub(crate) fn collect(&mut self, arm: &Arm, theta: &[[f64; 2]]) {
        self.count = 0;
        self.closest = None;
        if self.obstacles.is_empty() {
            return;
        }
        let dof = self.dof;
        let av = self.avoidance;
        let hold = av.clearance + av.margin;
        // the links of an accepted trial step are those of the state
        let (at, now) = (self.geom_at.as_flattened(), theta.as_flattened());
        let same = at.iter().zip(now).all(|(a, b)| a.to_bits() == b.to_bits());
        if !(self.geom_valid && same) {
            self.geom.update(arm, theta);
            self.geom_at.copy_from_slice(theta);
            self.geom_valid = true;
        }
        for k in 0..self.geom.links() {
            let (p0, p1) = self.geom.link(k);
            let (mid, half) = ((p0 + p1) * 0.5, 0.5 * (p1 - p0).norm());
            for (j, o) in self.obstacles.iter().enumerate() {
                // a lower bound of the clearance from the bounding balls
                let (bc, br) = self.balls[j];
                let low = (mid - bc).norm() - half - br - av.link_radius;
                if low >= hold + av.activation && self.closest.is_some_and(|b| low >= b.distance) {
                    continue;
                }
                let c = self.geom.contact(k, o, av.link_radius);
                let pair = Clearance {
                    distance: c.distance,
                    link: k,
                    obstacle: j,
                };
                if self.closest.is_none_or(|b| c.distance < b.distance) {
                    self.closest = Some(pair);
                }
                if c.distance < hold + av.activation {
                    let n = self.count;
                    self.geom.gradient(
                        k,
                        &c.point,
                        &c.normal,
                        &mut self.grad[n * dof..(n + 1) * dof],
                    );
                    self.bound[n] = -av.gain * (c.distance - hold);
                    self.pair[n] = pair;
                    self.count += 1;
                }
            }
        }
    }

    /// By how much `rate` falls short of candidate `c`: `b_c - g_c . rate`
    /// (> 0: violated), and what is let pass: round-off, and as much as
    /// would move the damper's target by a thousandth of the margin.
    fn shortfall_tol(&self, c: usize, rate: &[f64]) -> (f64, f64) {
        let (g, b) = self.row(c);
        let (mut gd, mut size) = (0.0, 0.0);
        for (a, r) in g.iter().zip(rate) {
            gd += a * r;
            size += (a * r).abs();
        }
        let av = &self.avoidance;
        (b - gd, 1e-9 * (b.abs() + size) + 1e-3 * av.gain * av.margin)
    }

    /// `b_c - g_c . rate` of candidate `c` (> 0: violated).
    pub(crate) fn shortfall(&self, c: usize, rate: &[f64]) -> f64 {
        self.shortfall_tol(c, rate).0
    }

    /// The factor (<= 1) that scales `rate` so that no joint moves more than
    /// [`MAX_JOINT_STEP`] in a step of `dt`, and no point of the arm more
    /// than half the activation distance; 1 without obstacles.
    pub(crate) fn step_scale(&self, rate: &[f64], dt: f64) -> f64 {
        let mut k = 1.0;
        if !self.obstacles.is_empty() {
            let top = rate.iter().fold(0.0f64, |m, r| m.max(r.abs())) * dt;
            if top > MAX_JOINT_STEP {
                k = MAX_JOINT_STEP / top;
            }
            let band = 0.5 * self.avoidance.activation;
            // the walk's speeds only where the bound does not settle it
            if self.geom.point_speed_bound(rate) * dt * k > band {
                let reach = self.geom.max_point_speed(rate) * dt * k;
                if reach > band {
                    k *= band / reach;
                }
            }
        }
        k
    }

    /// Whether `rate` violates a candidate constraint beyond round-off.
    pub(crate) fn violates(&self, rate: &[f64]) -> bool {
        (0..self.count).any(|c| {
            let (v, tol) = self.shortfall_tol(c, rate);
            v > tol
        })
    }

    /// The largest `s` in [0, 1] for which `rate + s (full - rate)` meets
    /// every candidate constraint that `rate` meets, and falls short of the
    /// others by no more than `rate` does.
    pub(crate) fn blend_factor(&self, rate: &[f64], full: &[f64]) -> f64 {
        let mut s = 1.0f64;
        for c in 0..self.count {
            let (a, tol) = self.shortfall_tol(c, rate);
            let (f, _) = self.shortfall_tol(c, full);
            // shortfalls: -a at s = 0, -f at s = 1 (as excesses a, f below)
            let (a, f) = (-a, -f);
            let lo = a.min(0.0) - tol;
            if f < lo {
                s = s.min((a - lo) / (a - f));
            }
        }
        s.clamp(0.0, 1.0)
    }

    /// Whether the configuration in `trial` keeps every link-obstacle pair
    /// at least `clearance` apart, or, for a candidate (closer at the start
    /// of the step), no closer than then. The new distances of the
    /// candidates that fail are kept for [`Constraints::correct`].
    pub(crate) fn keeps_clearance(&mut self, arm: &Arm) -> bool {
        let av = self.avoidance;
        self.trial_geom.update(arm, &self.trial);
        let mut ok = true;
        // the candidates are in link-major order, as the pairs below
        let mut next = 0;
        for k in 0..self.trial_geom.links() {
            let (p0, p1) = self.trial_geom.link(k);
            let (mid, half) = ((p0 + p1) * 0.5, 0.5 * (p1 - p0).norm());
            for (j, o) in self.obstacles.iter().enumerate() {
                let mut need = av.clearance;
                let mut slot = None;
                if next < self.count && self.pair[next].link == k && self.pair[next].obstacle == j {
                    need = need.min(self.pair[next].distance);
                    self.reached[next] = f64::INFINITY;
                    slot = Some(next);
                    next += 1;
                }
                let need = need - 1e-12;
                let (bc, br) = self.balls[j];
                if (mid - bc).norm() - half - br - av.link_radius >= need {
                    continue;
                }
                let d = self.trial_geom.contact(k, o, av.link_radius).distance;
                if d < need {
                    ok = false;
                    if let Some(c) = slot {
                        self.reached[c] = d;
                    }
                }
            }
        }
        ok
    }

    /// The trial step was taken: its links are the state's.
    pub(crate) fn accept_trial(&mut self) {
        std::mem::swap(&mut self.geom, &mut self.trial_geom);
        self.geom_at.copy_from_slice(&self.trial);
        self.geom_valid = true;
    }

    /// After a step of `h * rate` that failed [`Constraints::keeps_clearance`]:
    /// every failing candidate asks in addition for what the curvature of
    /// the distance lost over the step (its linear prediction minus the
    /// distance reached, per second). Whether any did.
    pub(crate) fn correct(&mut self, rate: &[f64], h: f64) -> bool {
        let dof = rate.len();
        let mut any = false;
        for c in 0..self.count {
            let d_new = self.reached[c];
            if !d_new.is_finite() {
                continue;
            }
            let g = &self.grad[c * dof..(c + 1) * dof];
            let gd: f64 = g.iter().zip(rate).map(|(a, r)| a * r).sum();
            let lost = self.pair[c].distance + h * gd - d_new;
            if lost > 0.0 {
                self.bound[c] += lost / h;
                any = true;
            }
        }
        any
    }
}
