//! The real arm as a full chain of 2 * sum(n_i) revolute axes (paper section
//! II.C, eqs. 1-3).
//!
//! Axis convention (pinned by eqs. 22-24): universal joint j (1-based) of
//! segment i turns `Rot(y, theta_i1) Rot(x, theta_i2)` for odd j and
//! `Rot(x, theta_i2) Rot(y, theta_i1)` for even j (the Pitch-Yaw-Yaw-Pitch
//! layout of Fig. 2), then the link `Trans(z, L_i)`. Eq. 1 gives every joint of
//! a segment the angles of its first, active joint.

use super::pose::{add_end_moments, Pose};
use crate::arm::model::{equal_run, Arm, Segment};
use crate::error::{check_vector, Result};
use crate::frame::{Cols, Frame};
use crate::math::simd::{simd_kernel, turn_x, turn_y, Lanes, PassLanes, Vec3, MAX_LANES};
use crate::math::trig::{hypot1, sin_cos};
use nalgebra::{Matrix3, Matrix4, Vector3};
use std::f64::consts::FRAC_PI_2;

/// The world direction a revolute axis turns about, in its joint's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisKind {
    /// About the joint's y-axis ("pitch"), driven by `theta_i1`.
    Pitch,
    /// About the joint's x-axis ("yaw"), driven by `theta_i2`.
    Yaw,
}

/// One row of the standard DH table (eq. 3):
/// `T = Rot(z, theta + theta_offset) Trans(z, d) Trans(x, a) Rot(x, alpha)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Segment index i (0-based).
    pub segment: usize,
    /// Universal joint index j in the segment (0-based).
    pub joint: usize,
    /// Axis index k in the joint (0 = first, 1 = second).
    pub axis: usize,
    /// Which way the axis turns.
    pub kind: AxisKind,
    /// Index into the segment's active angles (0: theta_i1, 1: theta_i2), eq. 1.
    pub active: usize,
    /// Link length a (m).
    pub a: f64,
    /// Link twist alpha (rad).
    pub alpha: f64,
    /// Link offset d (m).
    pub d: f64,
    /// Joint angle offset (rad).
    pub theta_offset: f64,
}

impl DhRow {
    /// The DH transform of eq. 3 for joint angle `theta`.
    pub fn transform(&self, theta: f64) -> Matrix4<f64> {
        let (st, ct) = sin_cos(theta + self.theta_offset);
        let (sa, ca) = sin_cos(self.alpha);
        dh_matrix(st, ct, sa, ca, self.a, self.d)
    }
}

/// The DH matrix of eq. 3 from the sines and cosines of the joint angle and
/// the twist.
#[inline(always)]
fn dh_matrix(st: f64, ct: f64, sa: f64, ca: f64, a: f64, d: f64) -> Matrix4<f64> {
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// The constant rotation from a joint's frame to the DH frame of its first
/// axis: columns `(z, x, y)`, i.e. DH z along the joint's y (first axis of an
/// odd joint) and DH x along the link.
fn dh_rotation() -> Matrix3<f64> {
    Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0)
}

/// Kind of the k-th axis of joint j (0-based j): odd joints (j even 0-based)
/// are pitch then yaw, even joints yaw then pitch.
#[inline]
fn axis_kind(joint: usize, axis: usize) -> AxisKind {
    if joint.is_multiple_of(2) == (axis == 0) {
        AxisKind::Pitch
    } else {
        AxisKind::Yaw
    }
}

impl Arm {
    /// The standard DH table of the real arm, one row per revolute axis in
    /// chain order (segment, joint, axis). With
    /// [`Arm::dh_base`] and [`Arm::dh_tool`]:
    /// `T_E = dh_base * prod_k T_k(angle_k) * dh_tool` (eq. 2).
    ///
    /// All offsets and d are 0; a is the link length when a link follows the
    /// axis, else 0; alpha is the turn from this axis to the next one about
    /// the link direction: pitch -> yaw -90 deg, yaw -> pitch +90 deg, same 0.
    pub fn dh_table(&self) -> Vec<DhRow> {
        let mut rows = Vec::with_capacity(self.axis_count());
        for (i, seg) in self.segments().iter().enumerate() {
            for j in 0..seg.subsegments {
                for k in 0..2 {
                    let kind = axis_kind(j, k);
                    rows.push(DhRow {
                        segment: i,
                        joint: j,
                        axis: k,
                        kind,
                        active: if kind == AxisKind::Pitch { 0 } else { 1 },
                        a: if k == 1 { seg.link_length } else { 0.0 },
                        alpha: 0.0,
                        d: 0.0,
                        theta_offset: 0.0,
                    });
                }
            }
        }
        // the twist of row k depends on the kind of axis k+1; after the last
        // axis a virtual pitch axis makes the tool transform a constant.
        for k in 0..rows.len() {
            let next = rows.get(k + 1).map_or(AxisKind::Pitch, |r| r.kind);
            rows[k].alpha = match (rows[k].kind, next) {
                (AxisKind::Pitch, AxisKind::Yaw) => -FRAC_PI_2,
                (AxisKind::Yaw, AxisKind::Pitch) => FRAC_PI_2,
                _ => 0.0,
            };
        }
        rows
    }

    /// The fixed transform from the world to DH frame 0 (base pose times the
    /// axis-relabelling rotation with columns (z, x, y)).
    pub fn dh_base(&self) -> Frame {
        self.base()
            .compose(&Frame::new(dh_rotation(), Vector3::zeros()))
    }

    /// The fixed transform from the last DH frame to the end frame.
    pub fn dh_tool(&self) -> Frame {
        Frame::new(dh_rotation().transpose(), Vector3::zeros())
    }

    /// Eq. 1: all 2 * sum(n_i) axis angles, in DH-table order, from the N
    /// active pairs: odd joints `[theta_i1, theta_i2]`, even joints
    /// `[theta_i2, theta_i1]`.
    pub fn expand(&self, theta: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.check_theta(theta)?;
        let mut out = Vec::with_capacity(self.axis_count());
        for (seg, t) in self.segments().iter().zip(theta) {
            for j in 0..seg.subsegments {
                if j % 2 == 0 {
                    out.extend_from_slice(&[t[0], t[1]]);
                } else {
                    out.extend_from_slice(&[t[1], t[0]]);
                }
            }
        }
        Ok(out)
    }

    fn check_angles(&self, angles: &[f64]) -> Result<()> {
        check_vector(
            "angles",
            angles,
            self.axis_count(),
            "one per axis, 2 * sum of subsegments",
        )
    }

    /// Forward kinematics of the full chain the traditional way (eqs. 2-3):
    /// one 4x4 DH product per axis, 2 * sum(n_i) of them. A reference; see
    /// [`Arm::fk_chain`] for the fast path.
    pub fn fk_chain_dh(&self, angles: &[f64]) -> Result<Frame> {
        self.check_angles(angles)?;
        // the rows of dh_table() without building it: a is the link length
        // after the second axis of a joint, the twist depends on the kinds of
        // this axis and the next (sines and cosines of the three twists
        // computed once)
        let twist = |kind: AxisKind, next: AxisKind| match (kind, next) {
            (AxisKind::Pitch, AxisKind::Yaw) => -FRAC_PI_2,
            (AxisKind::Yaw, AxisKind::Pitch) => FRAC_PI_2,
            _ => 0.0,
        };
        let sc = [sin_cos(-FRAC_PI_2), sin_cos(0.0), sin_cos(FRAC_PI_2)];
        let twist_sc = |t: f64| sc[(t / FRAC_PI_2 + 1.0) as usize];
        let mut t = self.dh_base().to_matrix();
        let mut k = 0;
        let segments = self.segments();
        for (i, seg) in segments.iter().enumerate() {
            for j in 0..seg.subsegments {
                for axis in 0..2 {
                    let kind = axis_kind(j, axis);
                    let next = if axis == 0 {
                        axis_kind(j, 1)
                    } else if j + 1 < seg.subsegments {
                        axis_kind(j + 1, 0)
                    } else if i + 1 < segments.len() {
                        axis_kind(0, 0)
                    } else {
                        AxisKind::Pitch
                    };
                    let a = if axis == 1 { seg.link_length } else { 0.0 };
                    let (sa, ca) = twist_sc(twist(kind, next));
                    let (st, ct) = sin_cos(angles[k]);
                    k += 1;
                    t *= dh_matrix(st, ct, sa, ca, a, 0.0);
                }
            }
        }
        t *= self.dh_tool().to_matrix();
        let m = t;
        Ok(Frame::new(
            m.fixed_view::<3, 3>(0, 0).into_owned(),
            m.fixed_view::<3, 1>(0, 3).into_owned(),
        ))
    }

    /// Forward kinematics of the full chain from all axis angles (DH-table
    /// order), by elementary rotations: the end frame.
    pub fn fk_chain(&self, angles: &[f64]) -> Result<Frame> {
        self.check_angles(angles)?;
        let mut f = *self.base();
        self.walk_chain(angles, |_, _, fr| f = *fr);
        Ok(f)
    }

    /// Every subsegment frame of the full chain from all axis angles: the base,
    /// then the frame at the end of each link (1 + sum(n_i) frames).
    pub fn chain_frames(&self, angles: &[f64]) -> Result<Vec<Frame>> {
        self.check_angles(angles)?;
        let mut out = Vec::with_capacity(self.axis_count() / 2 + 1);
        out.push(*self.base());
        self.walk_chain(angles, |_, _, fr| out.push(*fr));
        Ok(out)
    }

    /// Walks the chain; calls `visit(segment, joint, frame)` at every link end.
    ///
    /// One sin/cos pair per axis; every axis turns two columns of the running
    /// rotation (12 products, no 3x3 matrix product), every link adds its
    /// z column.
    fn walk_chain(&self, angles: &[f64], mut visit: impl FnMut(usize, usize, &Frame)) {
        let mut r = Cols::of(&self.base().rotation);
        let mut f = *self.base();
        let mut k = 0;
        for (i, seg) in self.segments().iter().enumerate() {
            for j in 0..seg.subsegments {
                r.turn_joint(j, sin_cos(angles[k]), sin_cos(angles[k + 1]));
                k += 2;
                f.translation += r.col(2) * seg.link_length;
                f.rotation = r.matrix();
                visit(i, j, &f);
            }
        }
    }

    /// The end frame of the full chain from the N active pairs without
    /// expanding them: eq. 1 shares the two angles of a segment among its n
    /// joints, so one sin/cos pair per angle and per segment, then 2n
    /// elementary column turns (12 products each) and n link steps, in chain
    /// order (2 * sum(n_i) axes, no 3x3 matrix product). The fastest full-chain
    /// forward kinematics short of the equivalence itself.
    pub fn fk_joints_unchecked(&self, theta: &[[f64; 2]]) -> Frame {
        let mut r = Cols::of(&self.base().rotation);
        let mut p = self.base().translation;
        for (seg, t) in self.segments().iter().zip(theta) {
            let (s1, c1) = sin_cos(t[0]);
            let (s2, c2) = sin_cos(t[1]);
            let l = seg.link_length;
            for j in 0..seg.subsegments {
                // eq. 1: the axes of odd joints come in the other order
                if j % 2 == 0 {
                    r.turn_joint(j, (s1, c1), (s2, c2));
                } else {
                    r.turn_joint(j, (s2, c2), (s1, c1));
                }
                p += r.col(2) * l;
            }
        }
        Frame::new(r.matrix(), p)
    }

    /// Forward kinematics of the real arm from its N active pairs (eq. 1 then
    /// the full chain): the end frame.
    pub fn fk_joints(&self, theta: &[[f64; 2]]) -> Result<Frame> {
        self.check_theta(theta)?;
        Ok(self.fk_joints_unchecked(theta))
    }

    /// Every subsegment frame of the real arm from its N active pairs
    /// (1 + sum(n_i) frames: the base, then each link end).
    pub fn joint_frames(&self, theta: &[[f64; 2]]) -> Result<Vec<Frame>> {
        self.chain_frames(&self.expand(theta)?)
    }

    /// The base and every segment-end frame of the real arm (N + 1 frames).
    pub fn real_segment_frames(&self, theta: &[[f64; 2]]) -> Result<Vec<Frame>> {
        let angles = self.expand(theta)?;
        let mut out = Vec::with_capacity(self.segment_count() + 1);
        out.push(*self.base());
        let last: Vec<usize> = self.segments().iter().map(|s| s.subsegments - 1).collect();
        self.walk_chain(&angles, |i, j, fr| {
            if j == last[i] {
                out.push(*fr)
            }
        });
        Ok(out)
    }

    /// The 6 x 2N Jacobian of the real arm's end frame with respect to the
    /// active angles (columns `d/d theta_i1`, `d/d theta_i2` per segment; rows
    /// linear then angular velocity, world frame).
    ///
    /// By the chain rule through eq. 1: an active angle drives one axis of every
    /// joint of its segment, so its column is the sum of those axes' columns
    /// `[a x (p_E - c); a]`. Regular everywhere, the straight pose included,
    /// and equal, in the position and end-direction it moves, to the
    /// equivalent Jacobian times `d q / d theta`.
    pub fn joint_jacobian(&self, theta: &[[f64; 2]]) -> Result<Vec<[f64; 6]>> {
        self.check_theta(theta)?;
        let mut cols = vec![[0.0; 6]; self.dof()];
        self.joint_jacobian_into(theta, &mut cols);
        Ok(cols)
    }

    /// [`Arm::joint_jacobian`] into a buffer of 2N columns, no checks.
    ///
    /// O(N) transcendental calls and O(sum n_i) cheap steps: with
    /// `sin(alpha) (cos beta', sin beta') = (s2, s1 c2)`, `cos(alpha) = c1 c2`
    /// (eqs. 22-23, no inverse trigonometric call needed), every pair of
    /// joints turns `Rz(beta') Rx(2 alpha) Rz(-beta')`, so in the frame
    /// `G = R_{i-1} Rz(beta')` the frame before joint 2m is `Rx(2m alpha)
    /// Rz(-beta')` and every link end is the equivalent one,
    /// `L sum_k Rx(k alpha) e_z`. The 2n axes of a segment are then two fixed
    /// vectors turned about x by multiples of alpha (one complex product per
    /// joint) and their moments 2-D cross products; the sums go to the world
    /// once per segment.
    pub fn joint_jacobian_into(&self, theta: &[[f64; 2]], cols: &mut [[f64; 6]]) {
        self.fk_joint_jacobian_into(theta, cols);
    }

    simd_kernel! {
        /// [`Arm::fk_joints_unchecked`] and [`Arm::joint_jacobian_into`] in the
        /// one walk they share: returns the real arm's end frame and writes the
        /// 2N columns.
        pub fn fk_joint_jacobian_into(
            &self,
            theta: &[[f64; 2]],
            cols: &mut [[f64; 6]],
        ) -> Frame = fk_joint_jacobian_walk;
    }

    /// The walk of [`Arm::fk_joint_jacobian_into`]: the [`LocalSegment`]s of
    /// up to `V::LANES` segments with as many joints in one pass, then each
    /// placed on the frame before it.
    #[inline(always)]
    fn fk_joint_jacobian_walk<V: Lanes>(&self, theta: &[[f64; 2]], cols: &mut [[f64; 6]]) -> Frame {
        let mut f = Pose::<V::Packed3>::splat(self.base());
        let segments = &self.segments()[..self.segment_count().min(theta.len())];
        let mut lanes = PassLanes::<LOCAL_VALUES>::ZERO;
        let mut i = 0;
        while i < segments.len() {
            let m = local_segments::<V>(segments, theta, i, &mut lanes);
            let odd = segments[i].subsegments % 2 == 1;
            for (j, pair) in cols[2 * i..2 * (i + m)].chunks_exact_mut(2).enumerate() {
                let s = LocalSegment::of_values(lanes.lane(j));
                [pair[0], pair[1]] = place_segment(&mut f, &s, odd);
            }
            i += m;
        }
        add_end_moments(cols, f.p.get());
        f.frame()
    }

    simd_kernel! {
        /// `[sin theta_i1, cos theta_i1, sin theta_i2, cos theta_i2]` of the
        /// active pairs `theta` into `out` (as many as both hold), the
        /// segments `V::LANES` at a time: the sines and cosines of the full
        /// chain's walks (every joint of a segment turns by its two angles).
        pub(crate) fn active_sin_cos_into(&self, theta: &[[f64; 2]], out: &mut [[f64; 4]]) = active_sin_cos_lanes;
    }

    #[inline(always)]
    fn active_sin_cos_lanes<V: Lanes>(&self, theta: &[[f64; 2]], out: &mut [[f64; 4]]) {
        let n = theta.len().min(out.len());
        for (t, o) in theta[..n].chunks(V::LANES).zip(out.chunks_mut(V::LANES)) {
            let (t1, t2) = V::from_pairs(t.as_flattened());
            let (s1, c1) = t1.sin_cos();
            let (s2, c2) = t2.sin_cos();
            let mut v = [[0.0; MAX_LANES]; 4];
            for (x, l) in [s1, c1, s2, c2].into_iter().zip(&mut v) {
                x.store(l);
            }
            for (j, o) in o.iter_mut().enumerate() {
                *o = [v[0][j], v[1][j], v[2][j], v[3][j]];
            }
        }
    }
}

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
fn local_segments<V: Lanes>(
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
struct LocalSegment<T> {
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
const LOCAL_VALUES: usize = 22;

impl<T: Copy> LocalSegment<T> {
    #[inline(always)]
    fn values(&self) -> [T; LOCAL_VALUES] {
        let ([w0, w1], [m0, m1]) = (self.w, self.mo);
        let ([cy, cz], [ec, es], [s1, c1, s2, c2]) = (self.c, self.e, self.sc);
        [
            self.cb, self.sb, w0[0], w0[1], w0[2], w1[0], w1[1], w1[2], m0[0], m0[1], m0[2], m1[0],
            m1[1], m1[2], cy, cz, ec, es, s1, c1, s2, c2,
        ]
    }

    #[inline(always)]
    fn of_values(v: [T; LOCAL_VALUES]) -> Self {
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
fn local_segment<T: Lanes>(l: T, n: usize, [s1, c1, s2, c2]: [T; 4]) -> LocalSegment<T> {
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
fn place_segment<W: Vec3>(f: &mut Pose<W>, s: &LocalSegment<W::S>, odd: bool) -> [[W::S; 6]; 2] {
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

mod many;
pub(crate) use many::ChainEnd;

#[cfg(test)]
mod tests;
