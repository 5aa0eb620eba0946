//! The real arm as a full chain of 2 * sum(n_i) revolute axes (paper section
//! II.C, eqs. 1-3).
//!
//! Axis convention (pinned by eqs. 22-24): universal joint j (1-based) of
//! segment i turns `Rot(y, theta_i1) Rot(x, theta_i2)` for odd j and
//! `Rot(x, theta_i2) Rot(y, theta_i1)` for even j (the Pitch-Yaw-Yaw-Pitch
//! layout of Fig. 2), then the link `Trans(z, L_i)`. Eq. 1 gives every joint of
//! a segment the angles of its first, active joint.

use super::pose::{add_end_moments, Pose};
use crate::arm::model::Arm;
use crate::error::{check_vector, Result};
use crate::frame::{Cols, Frame};
use crate::math::simd::{simd_kernel, Lanes, PassLanes, Vec3, MAX_LANES};
use crate::math::trig::sin_cos;
use nalgebra::{Matrix3, Matrix4, Vector3};
use segment::{local_segments, place_segment, LocalSegment, LOCAL_VALUES};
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
        self.expand_onto(theta.as_flattened(), &mut out);
        Ok(out)
    }

    /// [`Arm::expand`] of the 2N active angles `theta` (flat), appended to
    /// `out`; no checks.
    pub(crate) fn expand_onto(&self, theta: &[f64], out: &mut Vec<f64>) {
        for (seg, t) in self.segments().iter().zip(theta.chunks_exact(2)) {
            for j in 0..seg.subsegments {
                if j % 2 == 0 {
                    out.extend_from_slice(&[t[0], t[1]]);
                } else {
                    out.extend_from_slice(&[t[1], t[0]]);
                }
            }
        }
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

mod many;
mod segment;
pub(crate) use many::{ChainEnd, LaneColumn};

#[cfg(test)]
mod tests;
