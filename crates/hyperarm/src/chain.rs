//! The real arm as a full chain of 2 * sum(n_i) revolute axes (paper section
//! II.C, eqs. 1-3).
//!
//! Axis convention (pinned by eqs. 22-24): universal joint j (1-based) of
//! segment i turns `Rot(y, theta_i1) Rot(x, theta_i2)` for odd j and
//! `Rot(x, theta_i2) Rot(y, theta_i1)` for even j (the Pitch-Yaw-Yaw-Pitch
//! layout of Fig. 2), then the link `Trans(z, L_i)`. Eq. 1 gives every joint of
//! a segment the angles of its first, active joint.

use crate::error::{check_vector, Result};
use crate::frame::{rot_x_sc, rot_y_sc, Frame};
use crate::model::Arm;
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
        let (st, ct) = (theta + self.theta_offset).sin_cos();
        let (sa, ca) = self.alpha.sin_cos();
        Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            self.a * ct,
            st,
            ct * ca,
            -ct * sa,
            self.a * st,
            0.0,
            sa,
            ca,
            self.d,
            0.0,
            0.0,
            0.0,
            1.0,
        )
    }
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
        let mut t = self.dh_base().to_matrix();
        for (row, &a) in self.dh_table().iter().zip(angles) {
            t *= row.transform(a);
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
    fn walk_chain(&self, angles: &[f64], mut visit: impl FnMut(usize, usize, &Frame)) {
        let mut f = *self.base();
        let mut k = 0;
        for (i, seg) in self.segments().iter().enumerate() {
            for j in 0..seg.subsegments {
                let (s0, c0) = angles[k].sin_cos();
                let (s1, c1) = angles[k + 1].sin_cos();
                k += 2;
                let r = if j % 2 == 0 {
                    rot_y_sc(s0, c0) * rot_x_sc(s1, c1)
                } else {
                    rot_x_sc(s0, c0) * rot_y_sc(s1, c1)
                };
                f.rotation *= r;
                f.translation += f.rotation.column(2) * seg.link_length;
                visit(i, j, &f);
            }
        }
    }

    /// Forward kinematics of the real arm from its N active pairs (eq. 1 then
    /// the full chain): the end frame.
    pub fn fk_joints(&self, theta: &[[f64; 2]]) -> Result<Frame> {
        self.fk_chain(&self.expand(theta)?)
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
    pub fn joint_jacobian_into(&self, theta: &[[f64; 2]], cols: &mut [[f64; 6]]) {
        let mut f = *self.base();
        for (i, (seg, t)) in self.segments().iter().zip(theta).enumerate() {
            let (s1, c1) = t[0].sin_cos();
            let (s2, c2) = t[1].sin_cos();
            let ry = rot_y_sc(s1, c1);
            let rx = rot_x_sc(s2, c2);
            // per active angle: sum of axis directions w and of -w x c
            let mut w = [Vector3::zeros(); 2];
            let mut m = [Vector3::zeros(); 2];
            for j in 0..seg.subsegments {
                let c = f.translation;
                if j % 2 == 0 {
                    let a = f.rotation.column(1).into_owned();
                    w[0] += a;
                    m[0] -= a.cross(&c);
                    f.rotation *= ry;
                    let a = f.rotation.column(0).into_owned();
                    w[1] += a;
                    m[1] -= a.cross(&c);
                    f.rotation *= rx;
                } else {
                    let a = f.rotation.column(0).into_owned();
                    w[1] += a;
                    m[1] -= a.cross(&c);
                    f.rotation *= rx;
                    let a = f.rotation.column(1).into_owned();
                    w[0] += a;
                    m[0] -= a.cross(&c);
                    f.rotation *= ry;
                }
                f.translation += f.rotation.column(2) * seg.link_length;
            }
            for k in 0..2 {
                cols[2 * i + k] = [m[k][0], m[k][1], m[k][2], w[k][0], w[k][1], w[k][2]];
            }
        }
        let pe = f.translation;
        for col in cols.iter_mut() {
            let v = Vector3::new(col[3], col[4], col[5]).cross(&pe);
            col[0] += v[0];
            col[1] += v[1];
            col[2] += v[2];
        }
    }
}
