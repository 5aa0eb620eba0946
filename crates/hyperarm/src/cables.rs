//! Cable space: drive-cable lengths, their Jacobian, motor commands and the
//! inverse (active joint angles from measured cable lengths).
//!
//! The paper stops at joint angles (eq. 24); a cable-driven arm is commanded
//! in cable displacements. This module is the model of that last step. It is
//! **not** from the paper: the routing below is a documented default of this
//! library, every part of it configurable through [`CableRouting`]. See
//! `docs/cables.md` for a drawing.
//!
//! # Routing
//!
//! - Segment i (0-based) is driven by `k` cables ([`CableRouting::cables`],
//!   default 3, any `k >= 3`), cable m in a hole at angle
//!   `phi_im = offset_i + 2 pi m / k` about the arm axis (from the x-axis of
//!   the local frame towards its y-axis) and radius `r_i`.
//! - Every cable runs from the base, straight along the arm, through the
//!   holes of every universal joint of segments `0..i` (all their joints,
//!   active and passive), and ends on the distal disk of the **first**
//!   (active) joint of segment i. Its hole has the same angle and radius in
//!   every disk it passes (the proximal disks carry holes for the cables of
//!   all distal segments).
//! - Every universal joint has two disks: one on the proximal link at `h1`
//!   before the joint centre and one on the distal link at `h2` after it
//!   (`h1`, `h2` of the joint's segment). The joint centre is the origin of
//!   the frame before the joint's rotation (the end of the previous link).
//!
//! # Lengths
//!
//! Across a joint with rotation `R` (`Ry(theta_1) Rx(theta_2)` for odd joints,
//! `Rx(theta_2) Ry(theta_1)` for even ones, eq. 1) the cable is straight from
//! the lower-disk hole `a = [r cos phi, r sin phi, -h1]` to the upper-disk hole
//! `b = [r cos phi, r sin phi, h2]`, both in the joint's local frame, so the
//! piece is `|R b - a|` (NOTES section 10); between two joints it runs
//! parallel to the rigid link, a constant `L - h2 - h1'`. A cable's length is
//! the sum, measured from the lower disk of the arm's first joint (`h1` of
//! segment 0 below the base frame) to its termination. At the straight pose
//! the cable of segment i is `h1_0 + sum_{s < i} n_s L_s + h2_i` long (its rest
//! length). A piece depends only on its own joint's rotation, so a cable of
//! segment i depends on the angles of segments `0..=i` only.
//!
//! # Shapes
//!
//! Cable quantities are flat, row-major `(N, k)`: entry `i * k + m` is cable m
//! of segment i. The cable Jacobian is flat, row-major `(N k, 2N)`, columns
//! `d/d theta_i1, d/d theta_i2` per segment as in [`Arm::joint_jacobian`].
//!
//! ```
//! use hyperarm::{Arm, CableModel};
//! let arm = Arm::paper();
//! let cables = CableModel::default_for(&arm).unwrap(); // 3 cables per segment
//! let theta = vec![[0.1, -0.05]; 5];
//! let lengths = cables.cable_lengths(&theta).unwrap(); // 15 lengths (m)
//! let fit = cables.joint_angles_from_cables(&lengths).unwrap();
//! assert!((fit.theta[3][1] - theta[3][1]).abs() < 1e-10);
//! ```

use crate::arm::model::Arm;
use crate::error::{check_finite, Error, Result};
use crate::math::lstsq::levenberg_marquardt;
use crate::math::trig::wrap_angle;
use std::collections::HashMap;
use std::f64::consts::TAU;

/// Largest number of cables per segment a routing may have.
pub const MAX_CABLES: usize = 256;
/// Default number of cables per segment.
pub const DEFAULT_CABLES: usize = 3;
/// Default drum radius of the cable motors (m): 10 mm.
pub const DEFAULT_DRUM_RADIUS: f64 = 0.01;
/// Default hole radius as a fraction of the arm's shortest link: 0.2, i.e.
/// 20 mm for the paper's 0.1 m links.
pub const DEFAULT_HOLE_RADIUS_PER_LINK: f64 = 0.2;
/// Default disk offsets `h1 = h2` as a fraction of the arm's shortest link:
/// 0.1, i.e. 10 mm either side of the joint centre for 0.1 m links.
pub const DEFAULT_DISK_OFFSET_PER_LINK: f64 = 0.1;
/// Largest hole radius and drum radius a routing may have (m). Larger values
/// are surely a unit mistake, and far larger ones overflow the lengths.
pub const MAX_RADIUS: f64 = 1e3;
/// Smallest drum radius a routing may have (m): motor angles are
/// displacements divided by it.
pub const MIN_DRUM_RADIUS: f64 = 1e-6;
/// Default largest cable-length residual (m) [`CableModel::joint_angles_from_cables`]
/// accepts: 1 nm.
pub const DEFAULT_CABLE_TOLERANCE: f64 = 1e-9;

/// The cable routing of one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentRouting {
    /// Radius `r` of the segment's cable holes (m), the same in every disk
    /// its cables pass. Finite, > 0.
    pub hole_radius: f64,
    /// Angle of the segment's cable 0 about the arm axis (rad), from the local
    /// x-axis towards the y-axis; cable m is at `offset + 2 pi m / k`. Finite.
    pub offset: f64,
    /// Distance from each joint centre of this segment back to its lower disk
    /// on the proximal link (m). Finite, >= 0.
    pub h1: f64,
    /// Distance from each joint centre of this segment to its upper disk on
    /// the distal link (m). Finite, >= 0, `h1 + h2 > 0`.
    pub h2: f64,
    /// Radius of the drums that wind this segment's cables (m), for motor
    /// commands. Finite, > 0.
    pub drum_radius: f64,
}

/// The cable routing of the whole arm: `k` cables per segment and one
/// [`SegmentRouting`] per segment. Plain data; checked against an arm by
/// [`CableRouting::validate`] (done by [`CableModel::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CableRouting {
    /// k, the number of cables of every segment (>= 3).
    pub cables: usize,
    /// One entry per segment, base to tip.
    pub segments: Vec<SegmentRouting>,
}

impl CableRouting {
    /// The default routing of an arm with [`DEFAULT_CABLES`] cables per segment.
    /// See [`CableRouting::with_cables`].
    pub fn default_for(arm: &Arm) -> Self {
        Self::with_cables(arm, DEFAULT_CABLES)
    }

    /// The default routing of an arm with `k` cables per segment (a documented
    /// choice for a plausible prototype, not a measurement):
    /// - hole radius `0.2 L_min` for every segment (20 mm for 0.1 m links),
    ///   `L_min` the shortest link of the arm;
    /// - disk offsets `h1 = h2 = 0.1 L_min` (10 mm);
    /// - drum radius [`DEFAULT_DRUM_RADIUS`] (10 mm);
    /// - offsets `offset_i = i * 2 pi / (k N)`: the `k N` cables of the arm are
    ///   spread evenly around the circle, so no two segments share a hole.
    ///
    /// Valid for every valid arm when `3 <= k <= MAX_CABLES`.
    pub fn with_cables(arm: &Arm, k: usize) -> Self {
        let n = arm.segment_count();
        let lmin = arm
            .segments()
            .iter()
            .map(|s| s.link_length)
            .fold(f64::INFINITY, f64::min);
        let segments = (0..n)
            .map(|i| SegmentRouting {
                hole_radius: DEFAULT_HOLE_RADIUS_PER_LINK * lmin,
                offset: i as f64 * TAU / (k * n) as f64,
                h1: DEFAULT_DISK_OFFSET_PER_LINK * lmin,
                h2: DEFAULT_DISK_OFFSET_PER_LINK * lmin,
                drum_radius: DEFAULT_DRUM_RADIUS,
            })
            .collect();
        CableRouting {
            cables: k,
            segments,
        }
    }

    /// The angle of cable `m` of segment `i` (rad): `offset_i + 2 pi m / k`.
    /// Panics if `i >= segments.len()`.
    pub fn hole_angle(&self, i: usize, m: usize) -> f64 {
        self.segments[i].offset + TAU * m as f64 / self.cables as f64
    }

    /// Checks the routing against an arm. Errors ([`Error::InvalidParameter`])
    /// name the field, the value and the rule:
    /// - `routing.cables`: `3 <= k <= MAX_CABLES`;
    /// - `routing.segments`: one entry per arm segment;
    /// - `routing.segments[i].hole_radius`: finite, > 0 and <= [`MAX_RADIUS`];
    ///   `.drum_radius`: in [`MIN_DRUM_RADIUS`]..=[`MAX_RADIUS`];
    ///   `.offset`: finite; `.h1`, `.h2`: finite and >= 0, `h1 + h2 > 0` (a
    ///   piece of zero length at the straight pose has no derivative);
    /// - `h1_i + h2_i < L_i` (the two disks on a link of segment i would
    ///   overlap), and across a segment boundary `h2_i + h1_{i+1} < L_i`;
    /// - no two cables of different segments in the same hole (same radius
    ///   and angle, to about 1e-9).
    pub fn validate(&self, arm: &Arm) -> Result<()> {
        let k = self.cables;
        if k < 3 {
            return Err(Error::invalid(
                "routing.cables",
                k,
                ">= 3 (two angles per segment need at least three cables)",
            ));
        }
        if k > MAX_CABLES {
            return Err(Error::invalid(
                "routing.cables",
                k,
                format!("<= {MAX_CABLES}"),
            ));
        }
        let n = arm.segment_count();
        if self.segments.len() != n {
            return Err(Error::invalid(
                "routing.segments",
                format!("{} entries", self.segments.len()),
                format!("one entry per arm segment ({n})"),
            ));
        }
        for (i, (s, seg)) in self.segments.iter().zip(arm.segments()).enumerate() {
            let name = |f: &str| format!("routing.segments[{i}].{f}");
            if !s.hole_radius.is_finite() || s.hole_radius <= 0.0 {
                return Err(Error::invalid(
                    name("hole_radius"),
                    s.hole_radius,
                    "finite and > 0 m",
                ));
            }
            if s.hole_radius > MAX_RADIUS {
                return Err(Error::invalid(
                    name("hole_radius"),
                    s.hole_radius,
                    format!("<= {MAX_RADIUS} m"),
                ));
            }
            if !s.offset.is_finite() {
                return Err(Error::invalid(name("offset"), s.offset, "finite (rad)"));
            }
            for (f, v) in [("h1", s.h1), ("h2", s.h2)] {
                if !v.is_finite() || v < 0.0 {
                    return Err(Error::invalid(name(f), v, "finite and >= 0 m"));
                }
            }
            if s.h1 + s.h2 <= 0.0 {
                return Err(Error::invalid(
                    name("h1 + h2"),
                    s.h1 + s.h2,
                    "> 0 m (a cable piece of zero length at the straight pose has no derivative)",
                ));
            }
            let l = seg.link_length;
            if s.h1 + s.h2 >= l {
                return Err(Error::invalid(
                    name("h1 + h2"),
                    s.h1 + s.h2,
                    format!("< the link length {l} m (the disks on a link would overlap)"),
                ));
            }
            if let Some(next) = self.segments.get(i + 1) {
                if s.h2 + next.h1 >= l {
                    return Err(Error::invalid(
                        format!("routing.segments[{i}].h2 + routing.segments[{}].h1", i + 1),
                        s.h2 + next.h1,
                        format!(
                            "< the link length {l} m of segment {i} (the disks on its last link would overlap)"
                        ),
                    ));
                }
            }
            if !s.drum_radius.is_finite() || s.drum_radius <= 0.0 {
                return Err(Error::invalid(
                    name("drum_radius"),
                    s.drum_radius,
                    "finite and > 0 m",
                ));
            }
            if !(MIN_DRUM_RADIUS..=MAX_RADIUS).contains(&s.drum_radius) {
                return Err(Error::invalid(
                    name("drum_radius"),
                    s.drum_radius,
                    format!("in [{MIN_DRUM_RADIUS:e}, {MAX_RADIUS}] m"),
                ));
            }
        }
        // shared holes: quantise (radius, angle) to 1e-9 m / rad.
        let full = (TAU * 1e9).round() as i64;
        let mut seen: HashMap<(i64, i64), (usize, usize)> = HashMap::new();
        for (i, s) in self.segments.iter().enumerate() {
            for m in 0..k {
                let phi = self.hole_angle(i, m).rem_euclid(TAU);
                let key = (
                    (s.hole_radius * 1e9).round() as i64,
                    ((phi * 1e9).round() as i64).rem_euclid(full),
                );
                if let Some(&(j, mj)) = seen.get(&key) {
                    if j != i {
                        return Err(Error::invalid(
                            format!("routing.segments[{i}].offset"),
                            s.offset,
                            format!(
                                "such that no two segments share a hole, but cable {m} of segment {i} and cable {mj} of segment {j} are both at {phi:.9} rad, radius {} m",
                                s.hole_radius
                            ),
                        ));
                    }
                } else {
                    seen.insert(key, (i, m));
                }
            }
        }
        Ok(())
    }
}

/// Options of [`CableModel::joint_angles_from_cables_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableSolveOptions {
    /// Largest accepted cable-length residual, `max |l(theta) - l_measured|`
    /// over all cables (m). Default [`DEFAULT_CABLE_TOLERANCE`] (1 nm): exact
    /// lengths only; raise it for measured, noisy lengths.
    pub tolerance: f64,
    /// Iteration bound of each Levenberg-Marquardt stage (per segment, then
    /// all segments together). Default 100.
    pub max_iterations: usize,
}

impl Default for CableSolveOptions {
    fn default() -> Self {
        CableSolveOptions {
            tolerance: DEFAULT_CABLE_TOLERANCE,
            max_iterations: 100,
        }
    }
}

/// Active joint angles fitted to cable lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct CableFit {
    /// The N active pairs `[theta_i1, theta_i2]` (rad), wrapped into (-pi, pi].
    /// Not checked against the joint limits (see [`Arm::check_limits`]).
    pub theta: Vec<[f64; 2]>,
    /// `max |l(theta) - l_measured|` over all cables (m).
    pub residual: f64,
    /// The same, per segment over its k cables (m).
    pub segment_residuals: Vec<f64>,
    /// Levenberg-Marquardt iterations spent, all stages.
    pub iterations: usize,
}

/// Everything a cable drive needs at one configuration; every vector is flat,
/// row-major `(N, k)`.
#[derive(Debug, Clone, PartialEq)]
pub struct CableState {
    /// Cable lengths (m).
    pub lengths: Vec<f64>,
    /// Length minus rest length (m); positive when the cable is paid out.
    pub displacements: Vec<f64>,
    /// Cable velocities `J theta_dot` (m/s).
    pub velocities: Vec<f64>,
    /// Motor angles, displacement / drum radius (rad).
    pub motor_angles: Vec<f64>,
    /// Motor speeds, velocity / drum radius (rad/s).
    pub motor_speeds: Vec<f64>,
}

/// A 3x3 matrix, row by row (plain arrays keep the hot loops cheap).
type M3 = [[f64; 3]; 3];

#[inline]
fn mul3(a: &M3, b: &M3) -> M3 {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

#[inline]
fn mv3(a: &M3, v: &[f64; 3]) -> [f64; 3] {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

/// The rotations of the two joint kinds of a segment at its active angles
/// (`Ry(theta_1) Rx(theta_2)` for odd joints, `Rx(theta_2) Ry(theta_1)` for
/// even ones, as in [`crate::arm::real`]), and their derivatives with respect to
/// `theta_1`, `theta_2`.
struct JointRotations {
    odd: M3,
    even: M3,
    d_odd: [M3; 2],
    d_even: [M3; 2],
}

impl JointRotations {
    fn new(t: [f64; 2]) -> Self {
        let (s1, c1) = t[0].sin_cos();
        let (s2, c2) = t[1].sin_cos();
        let ry = [[c1, 0.0, s1], [0.0, 1.0, 0.0], [-s1, 0.0, c1]];
        let rx = [[1.0, 0.0, 0.0], [0.0, c2, -s2], [0.0, s2, c2]];
        let dry = [[-s1, 0.0, c1], [0.0, 0.0, 0.0], [-c1, 0.0, -s1]];
        let drx = [[0.0, 0.0, 0.0], [0.0, -s2, -c2], [0.0, c2, -s2]];
        JointRotations {
            odd: mul3(&ry, &rx),
            even: mul3(&rx, &ry),
            d_odd: [mul3(&dry, &rx), mul3(&ry, &drx)],
            d_even: [mul3(&rx, &dry), mul3(&drx, &ry)],
        }
    }
}

/// The cable piece `|R b - a|` across one joint and its gradient with respect
/// to the joint's two active angles, `((R b - a) / |R b - a|) . (dR/dtheta b)`.
/// At a zero-length piece (only possible for `h1 = h2` and a large bend) the
/// gradient is taken as 0.
#[inline]
fn piece(r: &M3, dr: &[M3; 2], hole: [f64; 2], h1: f64, h2: f64) -> (f64, [f64; 2]) {
    let b = [hole[0], hole[1], h2];
    let rb = mv3(r, &b);
    let v = [rb[0] - hole[0], rb[1] - hole[1], rb[2] + h1];
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l == 0.0 {
        return (0.0, [0.0; 2]);
    }
    let dot = |w: [f64; 3]| (v[0] * w[0] + v[1] * w[1] + v[2] * w[2]) / l;
    (l, [dot(mv3(&dr[0], &b)), dot(mv3(&dr[1], &b))])
}

/// An arm with a validated cable routing: the cable model. Immutable.
#[derive(Debug, Clone, PartialEq)]
pub struct CableModel {
    arm: Arm,
    routing: CableRouting,
    /// Hole position `[x, y]` of every cable, (N, k) row-major.
    holes: Vec<[f64; 2]>,
    /// Per segment i, the constant straight part of its cables: the runs
    /// along the links of segments `0..i`.
    constant: Vec<f64>,
    /// Rest lengths, (N, k) row-major.
    rest: Vec<f64>,
}

impl CableModel {
    /// Validates `routing` against `arm` ([`CableRouting::validate`]) and
    /// builds the model (a copy of the arm is kept).
    pub fn new(arm: &Arm, routing: CableRouting) -> Result<Self> {
        routing.validate(arm)?;
        let n = arm.segment_count();
        let k = routing.cables;
        let mut holes = Vec::with_capacity(n * k);
        for (i, s) in routing.segments.iter().enumerate() {
            for m in 0..k {
                let (sp, cp) = routing.hole_angle(i, m).sin_cos();
                holes.push([s.hole_radius * cp, s.hole_radius * sp]);
            }
        }
        let mut constant = vec![0.0; n];
        let mut run = 0.0;
        for (i, ((c, seg), s)) in constant
            .iter_mut()
            .zip(arm.segments())
            .zip(&routing.segments)
            .enumerate()
        {
            *c = run;
            let next_h1 = routing.segments.get(i + 1).map_or(s.h1, |x| x.h1);
            let ns = seg.subsegments as f64;
            // n links, each from an upper disk (h2) to the next lower disk
            run += ns * (seg.link_length - s.h2) - (ns - 1.0) * s.h1 - next_h1;
        }
        let mut model = CableModel {
            arm: arm.clone(),
            routing,
            holes,
            constant,
            rest: Vec::new(),
        };
        let mut rest = vec![0.0; n * k];
        model.cable_lengths_into(&vec![[0.0; 2]; n], &mut rest);
        model.rest = rest;
        Ok(model)
    }

    /// The arm with the default routing ([`CableRouting::default_for`]).
    pub fn default_for(arm: &Arm) -> Result<Self> {
        Self::new(arm, CableRouting::default_for(arm))
    }

    /// The arm.
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// The routing.
    pub fn routing(&self) -> &CableRouting {
        &self.routing
    }

    /// k, the number of cables per segment.
    pub fn cables_per_segment(&self) -> usize {
        self.routing.cables
    }

    /// N k, the number of cables.
    pub fn cable_count(&self) -> usize {
        self.holes.len()
    }

    /// Hole positions `[x, y]` (m) of every cable in the local frame of every
    /// disk it passes, (N, k) row-major.
    pub fn holes(&self) -> &[[f64; 2]] {
        &self.holes
    }

    /// Rest lengths (m), the lengths at the straight pose, (N, k) row-major:
    /// `h1_0 + sum_{s < i} n_s L_s + h2_i` for every cable of segment i.
    pub fn rest_lengths(&self) -> &[f64] {
        &self.rest
    }

    fn check_rates(&self, field: &str, v: &[[f64; 2]]) -> Result<()> {
        let n = self.arm.segment_count();
        if v.len() != n {
            return Err(Error::shape(
                field,
                format!("({n}, 2) values (N = {n})"),
                format!("({}, 2)", v.len()),
            ));
        }
        check_finite(field, v.as_flattened())
    }

    /// Cable lengths (m) at the active angles `theta`, (N, k) row-major.
    pub fn cable_lengths(&self, theta: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.arm.check_theta(theta)?;
        let mut out = vec![0.0; self.cable_count()];
        self.cable_lengths_into(theta, &mut out);
        Ok(out)
    }

    /// [`CableModel::cable_lengths`] into a buffer of N k values, no checks.
    pub fn cable_lengths_into(&self, theta: &[[f64; 2]], lengths: &mut [f64]) {
        self.evaluate(theta, lengths, None);
    }

    /// Cable length changes from rest (m), (N, k) row-major; positive when a
    /// cable is paid out.
    pub fn cable_displacements(&self, theta: &[[f64; 2]]) -> Result<Vec<f64>> {
        let mut l = self.cable_lengths(theta)?;
        for (x, r) in l.iter_mut().zip(&self.rest) {
            *x -= r;
        }
        Ok(l)
    }

    /// The cable Jacobian `d l / d theta` (m/rad), flat row-major `(N k, 2N)`:
    /// entry `(i k + m) * 2N + 2 s + q` is the derivative of cable m of
    /// segment i with respect to `theta_{s,q+1}`. Analytic: each piece
    /// `|R b - a|` has the gradient `u . (dR/dtheta b)` with `u` its unit
    /// direction, summed over every joint the cable crosses (eq. 1 gives all
    /// joints of a segment the same two angles). Lower block triangular:
    /// zero for `s > i`.
    pub fn cable_jacobian(&self, theta: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.arm.check_theta(theta)?;
        let mut l = vec![0.0; self.cable_count()];
        let mut j = vec![0.0; self.cable_count() * self.arm.dof()];
        self.cable_lengths_and_jacobian_into(theta, &mut l, &mut j);
        Ok(j)
    }

    /// Lengths and Jacobian into buffers of N k and N k * 2N values, no checks.
    pub fn cable_lengths_and_jacobian_into(
        &self,
        theta: &[[f64; 2]],
        lengths: &mut [f64],
        jacobian: &mut [f64],
    ) {
        self.evaluate(theta, lengths, Some(jacobian));
    }

    /// Cable velocities `J(theta) theta_dot` (m/s), (N, k) row-major.
    pub fn cable_velocities(&self, theta: &[[f64; 2]], theta_dot: &[[f64; 2]]) -> Result<Vec<f64>> {
        Ok(self.cable_state(theta, theta_dot)?.velocities)
    }

    /// Motor angles (rad), cable displacement / drum radius, (N, k) row-major.
    /// Positive when the cable is paid out; the sign of a real drive depends on
    /// its winding.
    pub fn motor_angles(&self, theta: &[[f64; 2]]) -> Result<Vec<f64>> {
        let mut d = self.cable_displacements(theta)?;
        let k = self.routing.cables;
        for (c, x) in d.iter_mut().enumerate() {
            *x /= self.routing.segments[c / k].drum_radius;
        }
        Ok(d)
    }

    /// Motor speeds (rad/s), cable velocity / drum radius, (N, k) row-major.
    pub fn motor_speeds(&self, theta: &[[f64; 2]], theta_dot: &[[f64; 2]]) -> Result<Vec<f64>> {
        Ok(self.cable_state(theta, theta_dot)?.motor_speeds)
    }

    /// Lengths, displacements, velocities, motor angles and speeds at `theta`
    /// moving at `theta_dot` (rad/s), in one pass.
    pub fn cable_state(&self, theta: &[[f64; 2]], theta_dot: &[[f64; 2]]) -> Result<CableState> {
        self.arm.check_theta(theta)?;
        self.check_rates("theta_dot", theta_dot)?;
        let (nc, dof, k) = (self.cable_count(), self.arm.dof(), self.routing.cables);
        let mut lengths = vec![0.0; nc];
        let mut jac = vec![0.0; nc * dof];
        self.cable_lengths_and_jacobian_into(theta, &mut lengths, &mut jac);
        let td = theta_dot.as_flattened();
        let velocities: Vec<f64> = jac
            .chunks_exact(dof)
            .map(|row| row.iter().zip(td).map(|(a, b)| a * b).sum())
            .collect();
        let displacements: Vec<f64> = lengths.iter().zip(&self.rest).map(|(l, r)| l - r).collect();
        let drum = |c: usize| self.routing.segments[c / k].drum_radius;
        let motor_angles = displacements
            .iter()
            .enumerate()
            .map(|(c, d)| d / drum(c))
            .collect();
        let motor_speeds = velocities
            .iter()
            .enumerate()
            .map(|(c, v)| v / drum(c))
            .collect();
        Ok(CableState {
            lengths,
            displacements,
            velocities,
            motor_angles,
            motor_speeds,
        })
    }

    /// The number of odd and even joints of segment `s`.
    #[inline]
    fn parity_counts(&self, s: usize) -> (f64, f64) {
        let n = self.arm.segments()[s].subsegments;
        (n.div_ceil(2) as f64, (n / 2) as f64)
    }

    /// The pieces of cable `c` across all joints of segment `s` (a proximal
    /// segment of the cable's own), with their gradient.
    #[inline]
    fn segment_pieces(&self, s: usize, rot: &JointRotations, c: usize) -> (f64, [f64; 2]) {
        let sr = &self.routing.segments[s];
        let (no, ne) = self.parity_counts(s);
        let (po, go) = piece(&rot.odd, &rot.d_odd, self.holes[c], sr.h1, sr.h2);
        let (pe, ge) = if ne > 0.0 {
            piece(&rot.even, &rot.d_even, self.holes[c], sr.h1, sr.h2)
        } else {
            (0.0, [0.0; 2])
        };
        (
            no * po + ne * pe,
            [no * go[0] + ne * ge[0], no * go[1] + ne * ge[1]],
        )
    }

    /// The piece of cable `c` across the first joint of its own segment `i`.
    #[inline]
    fn own_piece(&self, i: usize, rot: &JointRotations, c: usize) -> (f64, [f64; 2]) {
        let sr = &self.routing.segments[i];
        piece(&rot.odd, &rot.d_odd, self.holes[c], sr.h1, sr.h2)
    }

    fn evaluate(&self, theta: &[[f64; 2]], lengths: &mut [f64], mut jac: Option<&mut [f64]>) {
        let (n, k, dof) = (
            self.arm.segment_count(),
            self.routing.cables,
            self.arm.dof(),
        );
        let rots: Vec<JointRotations> = theta.iter().map(|t| JointRotations::new(*t)).collect();
        if let Some(j) = jac.as_deref_mut() {
            j.fill(0.0);
        }
        for i in 0..n {
            for m in 0..k {
                let c = i * k + m;
                let mut l = self.constant[i];
                for (s, rot) in rots.iter().enumerate().take(i) {
                    let (p, g) = self.segment_pieces(s, rot, c);
                    l += p;
                    if let Some(j) = jac.as_deref_mut() {
                        j[c * dof + 2 * s] = g[0];
                        j[c * dof + 2 * s + 1] = g[1];
                    }
                }
                let (p, g) = self.own_piece(i, &rots[i], c);
                lengths[c] = l + p;
                if let Some(j) = jac.as_deref_mut() {
                    j[c * dof + 2 * i] = g[0];
                    j[c * dof + 2 * i + 1] = g[1];
                }
            }
        }
    }

    /// The active joint angles from cable lengths (m, (N, k) row-major) with
    /// the default options: see [`CableModel::joint_angles_from_cables_with`].
    pub fn joint_angles_from_cables(&self, lengths: &[f64]) -> Result<CableFit> {
        self.joint_angles_from_cables_with(lengths, &CableSolveOptions::default())
    }

    /// The active joint angles whose cable lengths best fit `lengths` (m,
    /// (N, k) row-major, referenced like [`CableModel::cable_lengths`]) in the
    /// least-squares sense, for state estimation.
    ///
    /// Cables of segment i depend on segments `0..=i` only, so the angles are
    /// first solved segment by segment from the base outwards (2 unknowns from
    /// k >= 3 lengths, Levenberg-Marquardt with the analytic Jacobian, started
    /// at the straight pose), then polished by Levenberg-Marquardt on all 2N
    /// angles and all N k lengths together (the least-squares fit when the
    /// lengths are noisy). The straight-pose start finds the solution near
    /// the straight pose; the result is not checked against the joint limits.
    ///
    /// Errors: a wrong number of lengths ([`Error::ShapeMismatch`]), a
    /// non-finite one ([`Error::NonFinite`]), bad options, and lengths no
    /// configuration fits within `options.tolerance`
    /// ([`Error::InvalidParameter`] on `lengths[i]`, i the segment with the
    /// largest residual, with the residual).
    pub fn joint_angles_from_cables_with(
        &self,
        lengths: &[f64],
        options: &CableSolveOptions,
    ) -> Result<CableFit> {
        let (n, k, dof, nc) = (
            self.arm.segment_count(),
            self.routing.cables,
            self.arm.dof(),
            self.cable_count(),
        );
        if lengths.len() != nc {
            return Err(Error::shape(
                "lengths",
                format!("({n}, {k}) = {nc} cable lengths, row-major (N = {n}, k = {k})"),
                format!("{} values", lengths.len()),
            ));
        }
        check_finite("lengths", lengths)?;
        if !options.tolerance.is_finite() || options.tolerance <= 0.0 {
            return Err(Error::invalid(
                "options.tolerance",
                options.tolerance,
                "finite and > 0 m",
            ));
        }
        if options.max_iterations == 0 {
            return Err(Error::invalid("options.max_iterations", 0, ">= 1"));
        }
        let mut theta = vec![[0.0; 2]; n];
        let mut iterations = 0;
        // stage 1: segment by segment, base outwards.
        let mut known = vec![0.0; k];
        let mut solved: Vec<JointRotations> = Vec::with_capacity(n);
        for (i, ti) in theta.iter_mut().enumerate() {
            for (m, kn) in known.iter_mut().enumerate() {
                let c = i * k + m;
                *kn = self.constant[i];
                for (s, rot) in solved.iter().enumerate() {
                    *kn += self.segment_pieces(s, rot, c).0;
                }
            }
            let mut x = [0.0; 2];
            let (it, _) = levenberg_marquardt(&mut x, k, options.max_iterations, |x, r, j| {
                let rot = JointRotations::new([x[0], x[1]]);
                for m in 0..k {
                    let c = i * k + m;
                    let (p, g) = self.own_piece(i, &rot, c);
                    r[m] = known[m] + p - lengths[c];
                    j[2 * m] = g[0];
                    j[2 * m + 1] = g[1];
                }
            });
            iterations += it;
            *ti = x;
            solved.push(JointRotations::new(x));
        }
        // stage 2: all segments together, from the stage-1 result; if that
        // leaves more than the tolerance, also from the straight pose (stage 1
        // amplifies a proximal length error into the distal segments), and
        // keep the better fit.
        let (mut x, cost, it) = self.fit_all(theta.as_flattened(), lengths, options.max_iterations);
        iterations += it;
        if cost.sqrt() > options.tolerance {
            let (x0, cost0, it) = self.fit_all(&vec![0.0; dof], lengths, options.max_iterations);
            iterations += it;
            if cost0 < cost {
                x = x0;
            }
        }
        for (t, xs) in theta.iter_mut().zip(x.chunks_exact(2)) {
            *t = [wrap_angle(xs[0]), wrap_angle(xs[1])];
        }
        let mut fitted = vec![0.0; nc];
        self.cable_lengths_into(&theta, &mut fitted);
        let segment_residuals: Vec<f64> = fitted
            .chunks_exact(k)
            .zip(lengths.chunks_exact(k))
            .map(|(f, m)| {
                f.iter()
                    .zip(m)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let (worst, residual) = segment_residuals
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0), |acc, (i, r)| if r > acc.1 { (i, r) } else { acc });
        if residual.is_nan() || residual > options.tolerance {
            return Err(Error::invalid(
                format!("lengths[{worst}]"),
                format!(
                    "{:?} m",
                    &lengths[worst * k..(worst + 1) * k]
                ),
                format!(
                    "consistent with the cable routing: the least-squares fit leaves a residual of {residual:.3e} m on the cables of segment {worst} (0-based), above the tolerance {:e} m",
                    options.tolerance
                ),
            ));
        }
        Ok(CableFit {
            theta,
            residual,
            segment_residuals,
            iterations,
        })
    }

    /// Levenberg-Marquardt on all 2N angles and all N k lengths from `x0`:
    /// the angles, the final sum of squared residuals and the iterations.
    fn fit_all(
        &self,
        x0: &[f64],
        lengths: &[f64],
        max_iterations: usize,
    ) -> (Vec<f64>, f64, usize) {
        let nc = self.cable_count();
        let mut x = x0.to_vec();
        let mut th = vec![[0.0; 2]; self.arm.segment_count()];
        let (it, cost) = levenberg_marquardt(&mut x, nc, max_iterations, |x, r, j| {
            for (t, xs) in th.iter_mut().zip(x.chunks_exact(2)) {
                *t = [xs[0], xs[1]];
            }
            self.cable_lengths_and_jacobian_into(&th, r, j);
            for (rc, lc) in r.iter_mut().zip(lengths) {
                *rc -= lc;
            }
        });
        (x, cost, it)
    }
}
