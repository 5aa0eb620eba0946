//! The cable model: every drive cable's length, its change from rest, its
//! Jacobian with respect to the active angles, and the motor commands.

use super::routing::CableRouting;
use crate::arm::Arm;
use crate::error::{check_finite, Error, Result};
use crate::math::simd::MAX_LANES;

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
/// even ones, as in [`crate::arm::real`]).
pub(crate) struct JointRotations {
    odd: M3,
    even: M3,
}

impl JointRotations {
    pub(crate) fn new(t: [f64; 2]) -> Self {
        let (s1, c1) = t[0].sin_cos();
        let (s2, c2) = t[1].sin_cos();
        let ry = [[c1, 0.0, s1], [0.0, 1.0, 0.0], [-s1, 0.0, c1]];
        let rx = [[1.0, 0.0, 0.0], [0.0, c2, -s2], [0.0, s2, c2]];
        JointRotations {
            odd: mul3(&ry, &rx),
            even: mul3(&rx, &ry),
        }
    }
}

/// Which of the two joint kinds a piece crosses.
#[derive(Clone, Copy)]
enum Kind {
    /// `R = Ry(theta_1) Rx(theta_2)`.
    Odd,
    /// `R = Rx(theta_2) Ry(theta_1)`.
    Even,
}

/// The cable piece `|v|`, `v = R b - a`, across one joint and its gradient
/// with respect to the joint's two active angles, `(v / |v|) . (dR/dtheta
/// b)`. The derivative of an elementary rotation is a cross product
/// (`Ry' = [e_y]x Ry = Ry [e_y]x`), so for an odd joint `dR/dtheta_1 b =
/// e_y x R b`, whose product with `v = R b - a` is `v . (e_y x a)`, and
/// `dR/dtheta_2 b = R (e_x x b)`; for an even joint `v . (e_x x a)` and `R
/// (e_y x b)`. At a zero-length piece (only possible for `h1 = h2` and a
/// large bend) the gradient is taken as 0.
#[inline]
fn piece(r: &M3, kind: Kind, hole: [f64; 2], h1: f64, h2: f64) -> (f64, [f64; 2]) {
    let [x, y] = hole;
    let rb = mv3(r, &[x, y, h2]);
    let v = [rb[0] - x, rb[1] - y, rb[2] + h1];
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l == 0.0 {
        return (0.0, [0.0; 2]);
    }
    // v . R w for the column combination R w
    let along = |w: [f64; 3]| v[0] * w[0] + v[1] * w[1] + v[2] * w[2];
    let col = |j: usize| [r[0][j], r[1][j], r[2][j]];
    let (g1, g2) = match kind {
        Kind::Odd => {
            // e_y x a = (-h1, 0, -x); e_x x b = (0, -h2, y)
            let (c1, c2) = (col(1), col(2));
            let w = [
                y * c2[0] - h2 * c1[0],
                y * c2[1] - h2 * c1[1],
                y * c2[2] - h2 * c1[2],
            ];
            (-h1 * v[0] - x * v[2], along(w))
        }
        Kind::Even => {
            // e_y x b = (h2, 0, -x); e_x x a = (0, h1, y)
            let (c0, c2) = (col(0), col(2));
            let w = [
                h2 * c0[0] - x * c2[0],
                h2 * c0[1] - x * c2[1],
                h2 * c0[2] - x * c2[2],
            ];
            (along(w), h1 * v[1] + y * v[2])
        }
    };
    (l, [g1 / l, g2 / l])
}

/// The hole monomials `x^2, x y, y^2, x, y` of every cable, (N, k)
/// row-major, one column each (so a loop over the cables runs in SIMD
/// lanes), each followed by [`MAX_LANES`] zeros (so a last, partial group
/// of lanes is read whole).
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct HoleMonomials {
    pub(crate) xx: Vec<f64>,
    pub(crate) xy: Vec<f64>,
    pub(crate) yy: Vec<f64>,
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
}

impl HoleMonomials {
    pub(crate) fn new(holes: &[[f64; 2]]) -> Self {
        let col = |f: fn(&[f64; 2]) -> f64| {
            let pad = std::iter::repeat_n(0.0, MAX_LANES);
            holes.iter().map(f).chain(pad).collect()
        };
        HoleMonomials {
            xx: col(|h| h[0] * h[0]),
            xy: col(|h| h[0] * h[1]),
            yy: col(|h| h[1] * h[1]),
            x: col(|h| h[0]),
            y: col(|h| h[1]),
        }
    }
}

/// An arm with a validated cable routing: the cable model. Immutable.
#[derive(Debug, Clone, PartialEq)]
pub struct CableModel {
    pub(crate) arm: Arm,
    pub(crate) routing: CableRouting,
    /// Hole position `[x, y]` of every cable, (N, k) row-major.
    pub(crate) holes: Vec<[f64; 2]>,
    /// Per segment i, the constant straight part of its cables: the runs
    /// along the links of segments `0..i`.
    pub(crate) constant: Vec<f64>,
    /// Rest lengths, (N, k) row-major.
    pub(crate) rest: Vec<f64>,
    /// The hole monomials of the piece polynomials of [`super::rates`]
    /// (the length, speed and acceleration of a moving arm).
    pub(crate) monomials: HoleMonomials,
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
            monomials: HoleMonomials::new(&holes),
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
    pub(crate) fn segment_pieces(
        &self,
        s: usize,
        rot: &JointRotations,
        c: usize,
    ) -> (f64, [f64; 2]) {
        let sr = &self.routing.segments[s];
        let (no, ne) = self.parity_counts(s);
        let (po, go) = piece(&rot.odd, Kind::Odd, self.holes[c], sr.h1, sr.h2);
        let (pe, ge) = if ne > 0.0 {
            piece(&rot.even, Kind::Even, self.holes[c], sr.h1, sr.h2)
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
    pub(crate) fn own_piece(&self, i: usize, rot: &JointRotations, c: usize) -> (f64, [f64; 2]) {
        let sr = &self.routing.segments[i];
        piece(&rot.odd, Kind::Odd, self.holes[c], sr.h1, sr.h2)
    }

    /// Lengths (and the Jacobian) segment by segment: the rotations of
    /// segment s are made once, then every cable that crosses it (those of
    /// segments >= s) adds its pieces there. Each length is summed in the
    /// order of its joints, base to tip; nothing is allocated.
    fn evaluate(&self, theta: &[[f64; 2]], lengths: &mut [f64], mut jac: Option<&mut [f64]>) {
        let (k, dof) = (self.routing.cables, self.arm.dof());
        let nc = self.cable_count();
        if let Some(j) = jac.as_deref_mut() {
            j.fill(0.0);
        }
        for (c, l) in lengths[..nc].iter_mut().enumerate() {
            *l = self.constant[c / k];
        }
        for (s, t) in theta.iter().enumerate().take(self.arm.segment_count()) {
            let rot = JointRotations::new(*t);
            for c in s * k..nc {
                let (p, g) = if c < (s + 1) * k {
                    self.own_piece(s, &rot, c)
                } else {
                    self.segment_pieces(s, &rot, c)
                };
                lengths[c] += p;
                if let Some(j) = jac.as_deref_mut() {
                    j[c * dof + 2 * s] = g[0];
                    j[c * dof + 2 * s + 1] = g[1];
                }
            }
        }
    }
}
