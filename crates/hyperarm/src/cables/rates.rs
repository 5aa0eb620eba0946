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
use crate::math::simd::{fused_fn, strided, Lanes, MAX_LANES};

/// The coefficients of a piece polynomial over the hole monomials `[x^2,
/// x y, y^2, x, y, 1]`.
type Poly = [f64; 6];

/// Active angles, their speeds and their accelerations (N pairs each).
pub type AngleMotion<'a> = (&'a [[f64; 2]], &'a [[f64; 2]], &'a [[f64; 2]]);

/// A 3x3 matrix over lanes, row by row.
type M3<V> = [[V; 3]; 3];

/// `Y X` for `Y` of the pattern of `Ry` and its derivatives (`[[p, 0, q],
/// [0, e, 0], [r, 0, t]]`) and `X` of that of `Rx` (`[[f, 0, 0], [0, g,
/// h], [0, k, m]]`): every entry one product, 7 in all, the zeros left out
/// (the same values as the full product).
#[inline(always)]
fn yx<V: Lanes>(y: &M3<V>, x: &M3<V>) -> M3<V> {
    let z = V::splat(0.0);
    [
        [y[0][0] * x[0][0], y[0][2] * x[2][1], y[0][2] * x[2][2]],
        [z, y[1][1] * x[1][1], y[1][1] * x[1][2]],
        [y[2][0] * x[0][0], y[2][2] * x[2][1], y[2][2] * x[2][2]],
    ]
}

/// `X Y` for the patterns of [`yx`].
#[inline(always)]
fn xy<V: Lanes>(x: &M3<V>, y: &M3<V>) -> M3<V> {
    let z = V::splat(0.0);
    [
        [x[0][0] * y[0][0], z, x[0][0] * y[0][2]],
        [x[1][2] * y[2][0], x[1][1] * y[1][1], x[1][2] * y[2][2]],
        [x[2][2] * y[2][0], x[2][1] * y[1][1], x[2][2] * y[2][2]],
    ]
}

/// `-2 a^T M b` as a polynomial in the hole position, for disk offsets
/// `h1`, `h2` (m).
#[inline(always)]
fn form<V: Lanes>(m: &M3<V>, h1: V, h2: V) -> [V; 6] {
    let two = V::splat(2.0);
    [
        -(two * m[0][0]),
        -(two * (m[0][1] + m[1][0])),
        -(two * m[1][1]),
        -(two * (h2 * m[0][2] - h1 * m[2][0])),
        -(two * (h2 * m[1][2] - h1 * m[2][1])),
        two * h1 * h2 * m[2][2],
    ]
}

/// `sum_i c_i p_i`.
#[inline(always)]
fn combine<V: Lanes, const K: usize>(terms: [(V, &[V; 6]); K]) -> [V; 6] {
    let mut out = [V::splat(0.0); 6];
    for (j, o) in out.iter_mut().enumerate() {
        let mut acc = terms[0].0 * terms[0].1[j];
        for (c, p) in &terms[1..] {
            acc = acc + *c * p[j];
        }
        *o = acc;
    }
    out
}

/// The polynomials of `l^2`, `d(l^2)/dt` and `d2(l^2)/dt2` of the two
/// joint kinds of a segment (`Ry Rx` odd, `Rx Ry` even, eq. 1) with disk
/// offsets `h = [h1, h2]` (m) at active angles `t` moving at `td` with
/// `tdd` (rad, rad/s, rad/s^2), one segment per lane.
#[inline(always)]
fn segment_polys<V: Lanes>(t: [V; 2], td: [V; 2], tdd: [V; 2], h: [V; 2]) -> [[[V; 6]; 3]; 2] {
    let (s1, c1) = t[0].sin_cos();
    let (s2, c2) = t[1].sin_cos();
    let (z, one) = (V::splat(0.0), V::splat(1.0));
    let ry = [[c1, z, s1], [z, one, z], [-s1, z, c1]];
    let rx = [[one, z, z], [z, c2, -s2], [z, s2, c2]];
    let dy = [[-s1, z, c1], [z, z, z], [-c1, z, -s1]];
    let dx = [[z, z, z], [z, -s2, -c2], [z, c2, -s2]];
    let ddy = [[-c1, z, -s1], [z, z, z], [s1, z, -c1]];
    let ddx = [[z, z, z], [z, -c2, s2], [z, -s2, -c2]];
    // |a|^2 + |b|^2 = 2 x^2 + 2 y^2 + h1^2 + h2^2
    let two = V::splat(2.0);
    let norms = [two, z, two, z, z, h[0] * h[0] + h[1] * h[1]];
    let rot = [[ry, dy, ddy], [rx, dx, ddx]];
    let rates = [td, tdd];
    [
        kind_polys(&rot, rates, h, &norms, false),
        kind_polys(&rot, rates, h, &norms, true),
    ]
}

/// The three polynomials of one joint kind (`swap`: `Rx Ry`, else `Ry
/// Rx`) from the elementary rotations `rot` (`[Ry, Ry', Ry'']`, `[Rx, Rx',
/// Rx'']`) and the rates `[td, tdd]` (a function, not a closure: a closure
/// does not get the SIMD target features of the kernel).
#[inline(always)]
fn kind_polys<V: Lanes>(
    rot: &[[M3<V>; 3]; 2],
    [td, tdd]: [[V; 2]; 2],
    h: [V; 2],
    norms: &[V; 6],
    swap: bool,
) -> [[V; 6]; 3] {
    let [y, x] = rot;
    let r = product_form(&y[0], &x[0], h, swap);
    let ay = product_form(&y[1], &x[0], h, swap);
    let ax = product_form(&y[0], &x[1], h, swap);
    let ayy = product_form(&y[2], &x[0], h, swap);
    let axy = product_form(&y[1], &x[1], h, swap);
    let axx = product_form(&y[0], &x[2], h, swap);
    let (one, two) = (V::splat(1.0), V::splat(2.0));
    [
        combine([(one, norms), (one, &r)]),
        combine([(td[0], &ay), (td[1], &ax)]),
        combine([
            (tdd[0], &ay),
            (tdd[1], &ax),
            (td[0] * td[0], &ayy),
            (two * td[0] * td[1], &axy),
            (td[1] * td[1], &axx),
        ]),
    ]
}

/// [`form`] of `Y X` (or `X Y` with `swap`).
#[inline(always)]
fn product_form<V: Lanes>(y: &M3<V>, x: &M3<V>, h: [V; 2], swap: bool) -> [V; 6] {
    let m = if swap { xy(x, y) } else { yx(y, x) };
    form(&m, h[0], h[1])
}

/// A piece polynomial at the hole monomials `m = [x^2, x y, y^2, x, y]`.
#[inline(always)]
fn at<V: Lanes>(p: &Poly, m: &[V; 5]) -> V {
    V::splat(p[0]) * m[0]
        + V::splat(p[1]) * m[1]
        + V::splat(p[2]) * m[2]
        + V::splat(p[3]) * m[3]
        + V::splat(p[4]) * m[4]
        + V::splat(p[5])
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

/// The cables a segment's pieces are added to: their lengths, speeds and
/// accelerations, then their monomials `x^2, x y, y^2, x, y` from the same
/// first cable on (with at least [`MAX_LANES`] more after the last).
type Cables<'a> = ([&'a mut [f64]; 3], [&'a [f64]; 5]);

/// Adds to every cable of `c` `w[0]` pieces of the polynomials `q[0]`
/// and `w[1]` of `q[1]` (none when `w[1]` is 0), `V::LANES` cables at a
/// time.
#[inline(always)]
fn add_pieces<V: Lanes>(q: [&[Poly; 3]; 2], w: [f64; 2], c: Cables<'_>) {
    let ([l, ld, ldd], [xx, xy, yy, x, y]) = c;
    let n = l.len();
    let (ld, ldd) = (&mut ld[..n], &mut ldd[..n]);
    let (w0, w1) = (V::splat(w[0]), V::splat(w[1]));
    let mut buf = [[0.0; MAX_LANES]; 3];
    let mut first = 0;
    while first < n {
        let lanes = V::LANES.min(n - first);
        // a last, partial group reads the next cables' monomials (or the
        // padding) in its spare lanes, whose results are not used
        let m = [
            strided::<V>(&xx[first..], 1, 0),
            strided::<V>(&xy[first..], 1, 0),
            strided::<V>(&yy[first..], 1, 0),
            strided::<V>(&x[first..], 1, 0),
            strided::<V>(&y[first..], 1, 0),
        ];
        let [a, b, c] = piece(q[0], &m);
        let mut p = [w0 * a, w0 * b, w0 * c];
        if w[1] != 0.0 {
            let [a, b, c] = piece(q[1], &m);
            p = [p[0] + w1 * a, p[1] + w1 * b, p[2] + w1 * c];
        }
        p[0].store(&mut buf[0]);
        p[1].store(&mut buf[1]);
        p[2].store(&mut buf[2]);
        for i in 0..lanes {
            l[first + i] += buf[0][i];
            ld[first + i] += buf[1][i];
            ldd[first + i] += buf[2][i];
        }
        first += V::LANES;
    }
}

fused_fn! {
    /// [`CableModel::cable_motion_into`] in the widest SIMD lanes the CPU
    /// has (the same numbers on every width).
    #[inline(always)]
    fn motion_lanes(model: &CableModel, angles: AngleMotion<'_>, out: [&mut [f64]; 3]) [V] {
        model.motion_in_lanes::<V>(angles, out)
    }
}

impl CableModel {
    /// Every cable's length (m), speed (m/s) and acceleration (m/s^2) at
    /// the active angles `theta` moving at `theta_dot` (rad/s) with
    /// `theta_ddot` (rad/s^2), into buffers of N k values each ((N, k)
    /// row-major, as [`CableModel::cable_lengths`]). The speed is
    /// [`CableModel::cable_velocities`]' `J theta_dot`; the acceleration
    /// `J theta_ddot + theta_dot^T H theta_dot`, `H` the Hessian of the
    /// length. No checks, no allocation: the piece polynomials of the
    /// segments, several segments at a time, then the pieces of every
    /// cable that crosses each segment, several cables at a time.
    pub fn cable_motion_into(
        &self,
        angles: AngleMotion<'_>,
        lengths: &mut [f64],
        speeds: &mut [f64],
        accelerations: &mut [f64],
    ) {
        motion_lanes(self, angles, [lengths, speeds, accelerations]);
    }

    /// [`CableModel::cable_motion_into`] in lanes of `V`.
    #[inline(always)]
    fn motion_in_lanes<V: Lanes>(
        &self,
        (theta, theta_dot, theta_ddot): AngleMotion<'_>,
        [lengths, speeds, accelerations]: [&mut [f64]; 3],
    ) {
        let (k, rows) = (self.routing.cables, theta.len().min(theta_dot.len()));
        let n = self.arm.segment_count().min(rows).min(theta_ddot.len());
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
        let holes = [&m.xx, &m.xy, &m.yy, &m.x, &m.y];
        let mut stored = [[[[0.0; MAX_LANES]; 6]; 3]; 2];
        for first in (0..n).step_by(V::LANES) {
            // the angles, rates and disk offsets of the segments of the
            // lanes; lanes past the last segment repeat it
            let mut input = [[0.0; MAX_LANES]; 8];
            for (j, col) in (0..V::LANES)
                .map(|j| first + j.min(n - 1 - first))
                .enumerate()
            {
                let sr = &self.routing.segments[col];
                let row = [theta[col], theta_dot[col], theta_ddot[col], [sr.h1, sr.h2]];
                for (q, v) in row.as_flattened().iter().enumerate() {
                    input[q][j] = *v;
                }
            }
            let mut v = [V::splat(0.0); 8];
            for (v, x) in v.iter_mut().zip(&input) {
                *v = strided::<V>(x, 1, 0);
            }
            let polys = segment_polys::<V>([v[0], v[1]], [v[2], v[3]], [v[4], v[5]], [v[6], v[7]]);
            for (kind, st) in polys.iter().zip(&mut stored) {
                for (poly, st) in kind.iter().zip(st.iter_mut()) {
                    for (v, st) in poly.iter().zip(st.iter_mut()) {
                        v.store(st);
                    }
                }
            }
            let group = &self.arm.segments()[first..first + V::LANES.min(n - first)];
            for (j, segment) in group.iter().enumerate() {
                let s = first + j;
                let polys: [[Poly; 3]; 2] = std::array::from_fn(|kd| {
                    std::array::from_fn(|q| std::array::from_fn(|c| stored[kd][q][c][j]))
                });
                let joints = segment.subsegments;
                // the cables of segment s cross its first joint only; those
                // of later segments cross all its joints
                let own = (s * k).min(nc)..((s + 1) * k).min(nc);
                let later = own.end..nc;
                let w = [joints.div_ceil(2) as f64, (joints / 2) as f64];
                let [odd, even] = &polys;
                for (r, q, w) in [(own, [odd; 2], [1.0, 0.0]), (later, [odd, even], w)] {
                    if r.is_empty() {
                        continue;
                    }
                    let cables = (
                        [
                            &mut lengths[r.clone()],
                            &mut speeds[r.clone()],
                            &mut accelerations[r.clone()],
                        ],
                        holes.map(|h| &h[r.start..]),
                    );
                    add_pieces::<V>(q, w, cables);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::{Arm, Segment};
    use crate::cables::CableRouting;

    #[test]
    fn every_lane_width_gives_the_scalar_numbers_bit_for_bit() {
        crate::math::simd::for_each_width!(lanes_match);
    }

    /// [`CableModel::motion_in_lanes`] in `V` lanes against one lane, for
    /// arms of 1 to 11 segments (partial lane groups), odd and even
    /// subsegment counts and 3 to 7 cables per segment (partial cable
    /// groups).
    fn lanes_match<V: Lanes>() {
        let mut next = crate::math::simd::test_numbers(0x6a09_e667_f3bc_c908);
        for (segments, subsegments, k) in [(1, 1, 3), (3, 5, 4), (5, 6, 7), (11, 3, 3)] {
            let segment = Segment {
                subsegments,
                ..Segment::paper()
            };
            let arm = Arm::uniform(segments, segment).expect("a valid arm");
            let model =
                CableModel::new(&arm, CableRouting::with_cables(&arm, k)).expect("a valid routing");
            let nc = model.cable_count();
            for _ in 0..10 {
                let mut pairs = |scale: f64| -> Vec<[f64; 2]> {
                    (0..segments)
                        .map(|_| [next() * scale, next() * scale])
                        .collect()
                };
                let (t, td, tdd) = (pairs(0.5), pairs(2.0), pairs(8.0));
                let mut one = [vec![0.0; nc], vec![0.0; nc], vec![0.0; nc]];
                let mut wide = one.clone();
                let [a, b, c] = &mut one;
                model.motion_in_lanes::<f64>((&t, &td, &tdd), [a, b, c]);
                let [a, b, c] = &mut wide;
                model.motion_in_lanes::<V>((&t, &td, &tdd), [a, b, c]);
                for (x, y) in one.iter().flatten().zip(wide.iter().flatten()) {
                    assert_eq!(x.to_bits(), y.to_bits(), "{} lanes", V::LANES);
                }
            }
        }
    }
}
