//! One segment of the real arm's joint walk (eqs. 22-23, the method at
//! [`Arm::joint_jacobian_into`](crate::Arm::joint_jacobian_into)): the part
//! that does not depend on the frame before the segment, one segment or one
//! per SIMD lane, and its placing on that frame.

use crate::arm::model::{equal_run, Segment};
use crate::arm::pose::Pose;
use crate::math::simd::{turn_x, turn_y, Lanes, PassLanes, Vec3, MAX_LANES};
use crate::math::trig::{hypot1, sin_cos};

/// `(sin alpha, cos beta', sin beta')` of a segment from `(wx, wy) =
/// sin(alpha) (cos beta', sin beta') = (s2, s1 c2)` (eqs. 22-23), with no
/// inverse trigonometric call; straight (`alpha = 0`): `beta' = 0`.
#[inline(always)]
fn bend_axis(wx: f64, wy: f64) -> (f64, f64, f64) {
    let sa = hypot1(wx, wy);
    let (cb, sb) = if sa > 1e-300 {
        let inv = 1.0 / sa;
        (wx * inv, wy * inv)
    } else if sa > 0.0 {
        // 1 / sa would overflow
        (wx / sa, wy / sa)
    } else {
        (1.0, 0.0)
    };
    (sa, cb, sb)
}

/// [`bend_axis`] per lane: one square root and one division for all lanes
/// when none is (nearly) straight, else lane by lane.
#[inline(always)]
fn bend_axis_lanes<T: Lanes>(wx: T, wy: T) -> (T, T, T) {
    let sa2 = wx * wx + wy * wy;
    if T::all(T::splat(1e-300).lt(sa2)) {
        let sa = sa2.sqrt();
        let inv = T::splat(1.0) / sa;
        return (sa, wx * inv, wy * inv);
    }
    let (mut x, mut y) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
    wx.store(&mut x);
    wy.store(&mut y);
    let b: [(f64, f64, f64); MAX_LANES] = std::array::from_fn(|j| bend_axis(x[j], y[j]));
    (
        T::from_fn(|j| b[j].0),
        T::from_fn(|j| b[j].1),
        T::from_fn(|j| b[j].2),
    )
}

/// The [`LocalSegment`]s of segment `i` of `theta` and of up to
/// `V::LANES - 1` more after it that have as many joints, from one pass in
/// `V` lanes, into `out`; returns how many. Bit for bit the scalar ones.
#[inline(always)]
pub(super) fn local_segments<V: Lanes>(
    segments: &[Segment],
    theta: &[[f64; 2]],
    i: usize,
    out: &mut PassLanes<LOCAL_VALUES>,
) -> usize {
    let (n, m) = (segments[i].subsegments, equal_run(segments, i, V::LANES));
    if m == 1 {
        // one segment: the scalar kernels (sin_cos skips the reduction of
        // small angles)
        let (s1, c1) = sin_cos(theta[i][0]);
        let (s2, c2) = sin_cos(theta[i][1]);
        out.store(local_segment(segments[i].link_length, n, [s1, c1, s2, c2]).values());
        return 1;
    }
    // lanes j < m hold segments i + j, the others repeat segment i
    let (t1, t2) = V::from_pairs(theta[i..i + m].as_flattened());
    let (s1, c1) = t1.sin_cos();
    let (s2, c2) = t2.sin_cos();
    let l = V::from_fn(|j| segments[i + if j < m { j } else { 0 }].link_length);
    out.store(local_segment(l, n, [s1, c1, s2, c2]).values());
    m
}

/// `G v` for the rotation columns `g`.
#[inline(always)]
fn turned<W: Vec3>(g: &[W; 3], v: [W::S; 3]) -> W {
    let [g0, g1, g2] = g;
    g2.mul_add(v[2], g1.mul_add(v[1], g0.scale(v[0])))
}

/// The column `[-(G w) x p - G mo; G w]` of an active angle whose axes sum to
/// `w` with moments `mo` in the frame `G` at `p`.
#[inline(always)]
fn joint_column<W: Vec3>(g: &[W; 3], w: [W::S; 3], mo: [W::S; 3], p: W) -> [W::S; 6] {
    let wk = turned(g, w);
    let [l0, l1, l2] = wk.cross(p).neg().sub(turned(g, mo)).get();
    let [a0, a1, a2] = wk.get();
    [l0, l1, l2, a0, a1, a2]
}

/// The part of one segment of the joint walk (eqs. 22-23, the method at
/// [`Arm::joint_jacobian_into`]) that does not depend on the frame before
/// it: the roll `(cos beta', sin beta')`, the axis sums `w` and moments `mo`
/// of its two active angles and its end point `(cy, cz)` and turn `e =
/// e^{i m alpha}` in the frame `G = R Rz(beta')`; one segment (`f64`) or one
/// per SIMD lane, so that the segments of one arm can share a pass.
#[derive(Clone, Copy)]
pub(super) struct LocalSegment<T> {
    cb: T,
    sb: T,
    w: [[T; 3]; 2],
    mo: [[T; 3]; 2],
    c: [T; 2],
    e: [T; 2],
    /// The active `[s1, c1, s2, c2]` (an odd segment ends with one more joint).
    sc: [T; 4],
}

/// The number of values in a [`LocalSegment`].
pub(super) const LOCAL_VALUES: usize = 22;

impl<T: Copy> LocalSegment<T> {
    #[inline(always)]
    pub(super) fn values(&self) -> [T; LOCAL_VALUES] {
        let ([w0, w1], [m0, m1]) = (self.w, self.mo);
        let ([cy, cz], [ec, es], [s1, c1, s2, c2]) = (self.c, self.e, self.sc);
        [
            self.cb, self.sb, w0[0], w0[1], w0[2], w1[0], w1[1], w1[2], m0[0], m0[1], m0[2], m1[0],
            m1[1], m1[2], cy, cz, ec, es, s1, c1, s2, c2,
        ]
    }

    #[inline(always)]
    pub(super) fn of_values(v: [T; LOCAL_VALUES]) -> Self {
        LocalSegment {
            cb: v[0],
            sb: v[1],
            w: [[v[2], v[3], v[4]], [v[5], v[6], v[7]]],
            mo: [[v[8], v[9], v[10]], [v[11], v[12], v[13]]],
            c: [v[14], v[15]],
            e: [v[16], v[17]],
            sc: [v[18], v[19], v[20], v[21]],
        }
    }
}

/// [`LocalSegment`] of a segment of `n` joints of link length `l` from its
/// active sines and cosines `[s1, c1, s2, c2]`.
#[inline(always)]
pub(super) fn local_segment<T: Lanes>(l: T, n: usize, [s1, c1, s2, c2]: [T; 4]) -> LocalSegment<T> {
    let k = T::splat;
    let (sa, cb, sb) = bend_axis_lanes(s2, s1 * c2);
    let ca = c1 * c2;
    // the two axis directions in Rz(-beta') coordinates: pitch Rz(-b) e_y =
    // (sb, cb, 0), yaw Rz(-b) Ry(t1) e_x = (cb c1, -sb c1, -s1). Rx(k alpha)
    // keeps their x components and turns their (y, z) parts, taken as
    // complex numbers y + i z, by e^{i k alpha}; a link end moves by
    // L Rx(k alpha) e_z = L i e^{i k alpha}.
    let yaw_x = cb * c1;
    let (yaw_y, yaw_z) = (-sb * c1, -s1);
    // by pairs of joints 2m, 2m+1: e = e^{i 2m alpha} turns the yaw axis of
    // both and the pitch axis of joint 2m (that of 2m + 1 is turned by
    // e^{i (2m+2) alpha}); c = (cy, cz) is the point of joint 2m. Sums over
    // the joints j of the segment (points c_j, pitch turns p_j, yaw turns
    // y_j): sum_c = sum c_j, sum_p = sum p_j, sum_y = sum y_j,
    // x_p = sum Im(conj(p_j) c_j), q_y = sum conj(y_j) c_j.
    let zero = k(0.0);
    let (mut ec, mut es) = (k(1.0), zero);
    let (mut cy, mut cz) = (zero, zero);
    let (mut sum_cy, mut sum_cz) = (zero, zero);
    let (mut sum_pc, mut sum_ps) = (zero, zero);
    let (mut sum_yc, mut sum_ys) = (zero, zero);
    let mut x_p = zero;
    let (mut q_re, mut q_im) = (zero, zero);
    let (nsa, nl, two) = (-sa, -l, k(2.0));
    for _ in 0..n / 2 {
        let (e1c, e1s) = (es.mul_add(nsa, ec * ca), ec.mul_add(sa, es * ca));
        let (cy1, cz1) = (e1s.mul_add(nl, cy), e1c.mul_add(l, cz));
        let (e2c, e2s) = (e1s.mul_add(nsa, e1c * ca), e1c.mul_add(sa, e1s * ca));
        let (dy, dz) = (cy + cy1, cz + cz1);
        sum_cy = sum_cy + dy;
        sum_cz = sum_cz + dz;
        sum_pc = sum_pc + (ec + e2c);
        sum_ps = sum_ps + (es + e2s);
        sum_yc = ec.mul_add(two, sum_yc);
        sum_ys = es.mul_add(two, sum_ys);
        x_p = x_p + ((ec * cz - es * cy) + (e2c * cz1 - e2s * cy1));
        q_re = q_re + es.mul_add(dz, ec * dy);
        q_im = q_im + (ec * dz - es * dy);
        (cy, cz) = (e2s.mul_add(nl, cy1), e2c.mul_add(l, cz1));
        (ec, es) = (e2c, e2s);
    }
    if n % 2 == 1 {
        // the last joint 2m = n - 1 (e stays e^{i (n-1) alpha})
        sum_cy = sum_cy + cy;
        sum_cz = sum_cz + cz;
        sum_pc = sum_pc + ec;
        sum_ps = sum_ps + es;
        sum_yc = sum_yc + ec;
        sum_ys = sum_ys + es;
        x_p = x_p + (ec * cz - es * cy);
        q_re = q_re + (ec * cy + es * cz);
        q_im = q_im + (ec * cz - es * cy);
        cy = cy - l * (es * ca + ec * sa);
        cz = cz + l * (ec * ca - es * sa);
    }
    // the axis sums w and the moments sum_j u_j x c_j, with
    // u x (0, cy, cz) = (u_y cz - u_z cy, -u_x cz, u_x cy)
    let nf = k(n as f64);
    LocalSegment {
        cb,
        sb,
        w: [
            [nf * sb, cb * sum_pc, cb * sum_ps],
            [
                nf * yaw_x,
                yaw_y * sum_yc - yaw_z * sum_ys,
                yaw_y * sum_ys + yaw_z * sum_yc,
            ],
        ],
        mo: [
            [cb * x_p, -sb * sum_cz, sb * sum_cy],
            [yaw_y * q_im - yaw_z * q_re, -yaw_x * sum_cz, yaw_x * sum_cy],
        ],
        c: [cy, cz],
        e: [ec, es],
        sc: [s1, c1, s2, c2],
    }
}

/// The rest of one segment of the joint walk: from the frame `f` before
/// it and its [`LocalSegment`], the two columns of its active angles
/// without their `w x p_E` term ([`add_end_moments`]), and `f` moved to its
/// end (`odd`: the segment has an odd number of joints).
#[inline(always)]
pub(super) fn place_segment<W: Vec3>(
    f: &mut Pose<W>,
    s: &LocalSegment<W::S>,
    odd: bool,
) -> [[W::S; 6]; 2] {
    let (cb, sb) = (s.cb, s.sb);
    let ([cy, cz], [ec, es]) = (s.c, s.e);
    // G = R Rz(beta'); the columns [-(G w) x p - G mo; G w]
    let [r0, r1, r2] = f.r;
    let g = [
        r1.mul_add(sb, r0.scale(cb)),
        r0.mul_add(-sb, r1.scale(cb)),
        r2,
    ];
    let cols = [
        joint_column(&g, s.w[0], s.mo[0], f.p),
        joint_column(&g, s.w[1], s.mo[1], f.p),
    ];
    let [g0, g1, _] = g;
    // the segment end: p + G c_n, R = G Rx(m alpha) Rz(-beta') with m = n
    // (n even), or that with m = n - 1 times Ry(t1) Rx(t2) (n odd)
    f.p = g1.mul_add(cy, r2.mul_add(cz, f.p));
    let h1 = r2.mul_add(es, g1.scale(ec));
    let h2 = g1.mul_add(-es, r2.scale(ec));
    f.r = [
        h1.mul_add(-sb, g0.scale(cb)),
        h1.mul_add(cb, g0.scale(sb)),
        h2,
    ];
    if odd {
        // R Ry(t1), then R Rx(t2)
        let [s1, c1, s2, c2] = s.sc;
        turn_y(&mut f.r, s1, c1);
        turn_x(&mut f.r, s2, c2);
    }
    cols
}
