//! Cable lengths, speeds and accelerations of a moving arm in one pass, to
//! second order and without allocating: what a motion needs at every
//! sample of a control loop.
//!
//! Across a joint with rotation `R(t)` a piece is `l = |R b - a|` (the
//! holes `a = (x, y, -h1)`, `b = (x, y, h2)` of [`super`]), so `l^2 = |a|^2
//! + |b|^2 - 2 a^T R b`, and for any matrix `M`
//!
//! `a^T M b = M00 x^2 + (M01 + M10) x y + M11 y^2 + (h2 M02 - h1 M20) x
//! + (h2 M12 - h1 M21) y - h1 h2 M22`:
//!
//! a quadratic polynomial in the hole position whose six coefficients
//! belong to the joint. Its time derivatives are the same forms of
//! `dR/dt` and `d2R/dt2`: with `g1 = d(l^2)/dt = -2 a^T (dR/dt) b` and
//! `g2 = -2 a^T (d2R/dt2) b`,
//!
//! `dl/dt = g1 / (2 l)`, `d2l/dt2 = (g2 / 2 - (dl/dt)^2) / l`.
//!
//! `dR/dt`, `d2R/dt2` follow from the two active angles of the joint's
//! segment and their first two time derivatives (eq. 1: every joint of the
//! segment turns by them). So each segment makes its three polynomials
//! once per joint kind, and every cable crossing it costs 18 products, a
//! square root and a division, with the cables in the SIMD lanes. A
//! cable's speed and acceleration are the sums over the joints it crosses,
//! as its length is.

use super::model::CableModel;
use crate::math::simd::{fused_fn, Lanes, MAX_LANES};

/// A 3x3 matrix, row by row.
type M3 = [[f64; 3]; 3];

/// The coefficients of a piece polynomial over the hole monomials `[x^2,
/// x y, y^2, x, y, 1]`.
type Poly = [f64; 6];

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

/// `-2 a^T M b` as a polynomial in the hole position, for disk offsets
/// `h1`, `h2` (m).
fn form(m: &M3, h1: f64, h2: f64) -> Poly {
    [
        -2.0 * m[0][0],
        -2.0 * (m[0][1] + m[1][0]),
        -2.0 * m[1][1],
        -2.0 * (h2 * m[0][2] - h1 * m[2][0]),
        -2.0 * (h2 * m[1][2] - h1 * m[2][1]),
        2.0 * h1 * h2 * m[2][2],
    ]
}

/// `sum_i c_i p_i`.
fn combine<const K: usize>(terms: [(f64, &Poly); K]) -> Poly {
    std::array::from_fn(|j| terms.iter().map(|(c, p)| c * p[j]).sum())
}

/// The polynomials of `l^2`, `d(l^2)/dt` and `d2(l^2)/dt2` of the two
/// joint kinds of a segment (`Ry Rx` odd, `Rx Ry` even, eq. 1) with disk
/// offsets `h1`, `h2` (m) at active angles `t` moving at `td` with `tdd`
/// (rad, rad/s, rad/s^2).
fn segment_polys(t: [f64; 2], td: [f64; 2], tdd: [f64; 2], h: [f64; 2]) -> [[Poly; 3]; 2] {
    let (s1, c1) = t[0].sin_cos();
    let (s2, c2) = t[1].sin_cos();
    let ry = [[c1, 0.0, s1], [0.0, 1.0, 0.0], [-s1, 0.0, c1]];
    let rx = [[1.0, 0.0, 0.0], [0.0, c2, -s2], [0.0, s2, c2]];
    let dy = [[-s1, 0.0, c1], [0.0, 0.0, 0.0], [-c1, 0.0, -s1]];
    let dx = [[0.0, 0.0, 0.0], [0.0, -s2, -c2], [0.0, c2, -s2]];
    let ddy = [[-c1, 0.0, -s1], [0.0, 0.0, 0.0], [s1, 0.0, -c1]];
    let ddx = [[0.0, 0.0, 0.0], [0.0, -c2, s2], [0.0, -s2, -c2]];
    // |a|^2 + |b|^2 = 2 x^2 + 2 y^2 + h1^2 + h2^2
    let norms: Poly = [2.0, 0.0, 2.0, 0.0, 0.0, h[0] * h[0] + h[1] * h[1]];
    let kind = |swap: bool| {
        let p = |a: &M3, b: &M3| form(&if swap { xy(b, a) } else { yx(a, b) }, h[0], h[1]);
        let (r, ay, ax) = (p(&ry, &rx), p(&dy, &rx), p(&ry, &dx));
        let (ayy, axy, axx) = (p(&ddy, &rx), p(&dy, &dx), p(&ry, &ddx));
        [
            combine([(1.0, &norms), (1.0, &r)]),
            combine([(td[0], &ay), (td[1], &ax)]),
            combine([
                (tdd[0], &ay),
                (tdd[1], &ax),
                (td[0] * td[0], &ayy),
                (2.0 * td[0] * td[1], &axy),
                (td[1] * td[1], &axx),
            ]),
        ]
    };
    [kind(false), kind(true)]
}

/// A piece polynomial at the hole monomials `m = [x^2, x y, y^2, x, y]`.
#[inline(always)]
fn at<V: Lanes>(p: &Poly, m: &[V; 5]) -> V {
    let c = |j: usize| V::splat(p[j]);
    c(0) * m[0] + c(1) * m[1] + c(2) * m[2] + c(3) * m[3] + c(4) * m[4] + c(5)
}

/// The length, speed and acceleration of one piece of polynomials `q` at
/// the hole monomials `m`; a piece of zero length (only possible for `h1 =
/// h2` and a large bend) moves at 0.
#[inline(always)]
fn piece<V: Lanes>(q: &[Poly; 3], m: &[V; 5]) -> [V; 3] {
    let zero = V::splat(0.0);
    let sq = at(&q[0], m);
    let len = V::select(V::lt(sq, zero), zero, sq).sqrt();
    let inv = V::select(V::lt(zero, len), V::splat(1.0) / len, zero);
    let half = V::splat(0.5);
    let d1 = half * at(&q[1], m) * inv;
    [len, d1, (half * at(&q[2], m) - d1 * d1) * inv]
}

/// The cables a segment's pieces are added to, and their monomials (the
/// same range of cables in each): lengths, speeds, accelerations, then
/// `x^2, x y, y^2, x, y`.
type Cables<'a> = ([&'a mut [f64]; 3], [&'a [f64]; 5]);

fused_fn! {
    /// Adds to every cable of `c` `w[0]` pieces of the polynomials `q[0]`
    /// and `w[1]` of `q[1]` (none when `w[1]` is 0), the cables in the
    /// widest SIMD lanes the CPU has (the same numbers on every width).
    #[inline(always)]
    fn add_pieces(q: [&[Poly; 3]; 2], w: [f64; 2], c: Cables<'_>) [V] {
        add_pieces_lanes::<V>(q, w, c)
    }
}

/// [`add_pieces`] with `V::LANES` cables at a time.
#[inline(always)]
fn add_pieces_lanes<V: Lanes>(q: [&[Poly; 3]; 2], w: [f64; 2], c: Cables<'_>) {
    let (mut out, holes) = c;
    let n = out[0].len();
    let mut buf = [0.0; MAX_LANES];
    for first in (0..n).step_by(V::LANES) {
        let lanes = V::LANES.min(n - first);
        let m = holes.map(|h| V::from_fn(|j| if j < lanes { h[first + j] } else { 0.0 }));
        let mut p = piece(q[0], &m).map(|v| V::splat(w[0]) * v);
        if w[1] != 0.0 {
            let e = piece(q[1], &m);
            p = std::array::from_fn(|i| p[i] + V::splat(w[1]) * e[i]);
        }
        for (col, v) in out.iter_mut().zip(p) {
            v.store(&mut buf);
            for (o, x) in col[first..first + lanes].iter_mut().zip(&buf) {
                *o += x;
            }
        }
    }
}

impl CableModel {
    /// Every cable's length (m), speed (m/s) and acceleration (m/s^2) at
    /// the active angles `theta` moving at `theta_dot` (rad/s) with
    /// `theta_ddot` (rad/s^2), into buffers of N k values each ((N, k)
    /// row-major, as [`CableModel::cable_lengths`]). The speed is
    /// [`CableModel::cable_velocities`]' `J theta_dot`; the acceleration
    /// `J theta_ddot + theta_dot^T H theta_dot`, `H` the Hessian of the
    /// length. No checks, no allocation: segment by segment, the piece
    /// polynomials of each joint kind once, then the pieces of every cable
    /// that crosses the segment.
    pub fn cable_motion_into(
        &self,
        (theta, theta_dot, theta_ddot): AngleMotion<'_>,
        lengths: &mut [f64],
        speeds: &mut [f64],
        accelerations: &mut [f64],
    ) {
        let (n, k) = (self.arm.segment_count(), self.routing.cables);
        let nc = (n * k)
            .min(self.holes.len())
            .min(lengths.len())
            .min(speeds.len())
            .min(accelerations.len());
        for c in 0..nc {
            lengths[c] = self.constant[c / k];
            speeds[c] = 0.0;
            accelerations[c] = 0.0;
        }
        let m = &self.monomials;
        let rows = theta.iter().zip(theta_dot).zip(theta_ddot);
        for (s, ((t, td), tdd)) in rows.enumerate().take(n) {
            let sr = &self.routing.segments[s];
            let [odd, even] = segment_polys(*t, *td, *tdd, [sr.h1, sr.h2]);
            let joints = self.arm.segments()[s].subsegments;
            // the cables of segment s cross its first joint only; those of
            // later segments cross all its joints
            let own = (s * k).min(nc)..((s + 1) * k).min(nc);
            let later = own.end..nc;
            let w = [joints.div_ceil(2) as f64, (joints / 2) as f64];
            for (r, q, w) in [(own, [&odd; 2], [1.0, 0.0]), (later, [&odd, &even], w)] {
                if r.is_empty() {
                    continue;
                }
                let holes = [&m.xx, &m.xy, &m.yy, &m.x, &m.y];
                let cables = (
                    [
                        &mut lengths[r.clone()],
                        &mut speeds[r.clone()],
                        &mut accelerations[r.clone()],
                    ],
                    [0, 1, 2, 3, 4].map(|j| &holes[j][r.clone()]),
                );
                add_pieces(q, w, cables);
            }
        }
    }
}
