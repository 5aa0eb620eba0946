//! Cable lengths, speeds and accelerations of a moving arm in one pass, to
//! second order and without allocating: what a motion needs at every
//! sample of a control loop.
//!
//! Across a joint with rotation `R(t)` a piece is `l = |v|`, `v = R b - a`
//! (the holes `a`, `b` of [`super`]), so with `w1 = dR/dt b` and
//! `w2 = d2R/dt2 b`:
//!
//! `dl/dt = v . w1 / l`, `d2l/dt2 = (w1 . w1 + v . w2 - (dl/dt)^2) / l`,
//!
//! and `dR/dt`, `d2R/dt2` follow from the two active angles of the joint's
//! segment and their first two time derivatives (eq. 1: every joint of the
//! segment turns by them). A cable's speed and acceleration are the sums
//! over the joints it crosses, as its length is.

use super::model::CableModel;

/// A 3x3 matrix, row by row.
type M3 = [[f64; 3]; 3];

/// Active angles, their speeds and their accelerations (N pairs each).
pub type AngleMotion<'a> = (&'a [[f64; 2]], &'a [[f64; 2]], &'a [[f64; 2]]);

/// `Y X` for `Y` of the pattern of `Ry` and its derivatives (`[[p, 0, q],
/// [0, e, 0], [r, 0, t]]`) and `X` of that of `Rx` (`[[f, 0, 0], [0, g,
/// h], [0, k, m]]`): every entry one product, 7 in all, the zeros left out
/// (the same values as the full product).
fn yx(y: &M3, x: &M3) -> M3 {
    [
        [y[0][0] * x[0][0], y[0][2] * x[2][1], y[0][2] * x[2][2]],
        [0.0, y[1][1] * x[1][1], y[1][1] * x[1][2]],
        [y[2][0] * x[0][0], y[2][2] * x[2][1], y[2][2] * x[2][2]],
    ]
}

/// `X Y` for the patterns of [`yx`].
fn xy(x: &M3, y: &M3) -> M3 {
    [
        [x[0][0] * y[0][0], 0.0, x[0][0] * y[0][2]],
        [x[1][2] * y[2][0], x[1][1] * y[1][1], x[1][2] * y[2][2]],
        [x[2][2] * y[2][0], x[2][1] * y[1][1], x[2][2] * y[2][2]],
    ]
}

fn lin(terms: &[(f64, &M3)]) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| terms.iter().map(|(c, m)| c * m[i][j]).sum()))
}

fn mv(a: &M3, v: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A joint's rotation and its first two time derivatives.
struct Moving {
    r: M3,
    d1: M3,
    d2: M3,
}

/// The two joint kinds of a segment (`Ry Rx` odd, `Rx Ry` even, eq. 1) at
/// active angles `t` moving at `td` with `tdd` (rad, rad/s, rad/s^2).
fn joint_motion(t: [f64; 2], td: [f64; 2], tdd: [f64; 2]) -> (Moving, Moving) {
    let (s1, c1) = t[0].sin_cos();
    let (s2, c2) = t[1].sin_cos();
    let ry = [[c1, 0.0, s1], [0.0, 1.0, 0.0], [-s1, 0.0, c1]];
    let rx = [[1.0, 0.0, 0.0], [0.0, c2, -s2], [0.0, s2, c2]];
    let dy = [[-s1, 0.0, c1], [0.0, 0.0, 0.0], [-c1, 0.0, -s1]];
    let dx = [[0.0, 0.0, 0.0], [0.0, -s2, -c2], [0.0, c2, -s2]];
    let ddy = [[-c1, 0.0, -s1], [0.0, 0.0, 0.0], [s1, 0.0, -c1]];
    let ddx = [[0.0, 0.0, 0.0], [0.0, -c2, s2], [0.0, -s2, -c2]];
    let kind = |first: [&M3; 3], second: [&M3; 3], swap: bool| {
        let p = |a: &M3, b: &M3| if swap { xy(b, a) } else { yx(a, b) };
        let (r, ay, ax) = (
            p(first[0], second[0]),
            p(first[1], second[0]),
            p(first[0], second[1]),
        );
        let (ayy, axy, axx) = (
            p(first[2], second[0]),
            p(first[1], second[1]),
            p(first[0], second[2]),
        );
        let d1 = lin(&[(td[0], &ay), (td[1], &ax)]);
        let d2 = lin(&[
            (tdd[0], &ay),
            (tdd[1], &ax),
            (td[0] * td[0], &ayy),
            (2.0 * td[0] * td[1], &axy),
            (td[1] * td[1], &axx),
        ]);
        Moving { r, d1, d2 }
    };
    let (y, x) = ([&ry, &dy, &ddy], [&rx, &dx, &ddx]);
    (kind(y, x, false), kind(y, x, true))
}

/// A piece's length, speed and acceleration across a moving joint.
#[inline]
fn piece(m: &Moving, hole: [f64; 2], h1: f64, h2: f64) -> [f64; 3] {
    let b = [hole[0], hole[1], h2];
    let rb = mv(&m.r, &b);
    let v = [rb[0] - hole[0], rb[1] - hole[1], rb[2] + h1];
    let l = dot(&v, &v).sqrt();
    if l == 0.0 {
        return [0.0; 3];
    }
    let (w1, w2) = (mv(&m.d1, &b), mv(&m.d2, &b));
    let ld = dot(&v, &w1) / l;
    [l, ld, (dot(&w1, &w1) + dot(&v, &w2) - ld * ld) / l]
}

impl CableModel {
    /// Every cable's length (m), speed (m/s) and acceleration (m/s^2) at
    /// the active angles `theta` moving at `theta_dot` (rad/s) with
    /// `theta_ddot` (rad/s^2), into buffers of N k values each ((N, k)
    /// row-major, as [`CableModel::cable_lengths`]). The speed is
    /// [`CableModel::cable_velocities`]' `J theta_dot`; the acceleration
    /// `J theta_ddot + theta_dot^T H theta_dot`, `H` the Hessian of the
    /// length. No checks, no allocation: segment by segment, the rotation of
    /// each joint kind and its two derivatives once, then the pieces of every
    /// cable that crosses the segment.
    pub fn cable_motion_into(
        &self,
        (theta, theta_dot, theta_ddot): AngleMotion<'_>,
        lengths: &mut [f64],
        speeds: &mut [f64],
        accelerations: &mut [f64],
    ) {
        let (n, k) = (self.arm.segment_count(), self.routing.cables);
        let nc = (n * k)
            .min(lengths.len())
            .min(speeds.len())
            .min(accelerations.len());
        for c in 0..nc {
            lengths[c] = self.constant[c / k];
            speeds[c] = 0.0;
            accelerations[c] = 0.0;
        }
        let rows = theta.iter().zip(theta_dot).zip(theta_ddot);
        for (s, ((t, td), tdd)) in rows.enumerate().take(n) {
            let (odd, even) = joint_motion(*t, *td, *tdd);
            let sr = &self.routing.segments[s];
            let seg = &self.arm.segments()[s];
            let (no, ne) = (
                seg.subsegments.div_ceil(2) as f64,
                (seg.subsegments / 2) as f64,
            );
            for c in s * k..nc {
                let hole = self.holes[c];
                let p = if c / k == s {
                    // the cable's own segment: its first joint only
                    piece(&odd, hole, sr.h1, sr.h2)
                } else {
                    let po = piece(&odd, hole, sr.h1, sr.h2);
                    let pe = if ne > 0.0 {
                        piece(&even, hole, sr.h1, sr.h2)
                    } else {
                        [0.0; 3]
                    };
                    std::array::from_fn(|q| no * po[q] + ne * pe[q])
                };
                lengths[c] += p[0];
                speeds[c] += p[1];
                accelerations[c] += p[2];
            }
        }
    }
}
