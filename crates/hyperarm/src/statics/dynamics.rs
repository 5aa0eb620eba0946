//! Inverse dynamics of a motion of the active angles: recursive Newton-Euler
//! over the full chain with the coupling of eq. 1.
//!
//! Convention (Pinocchio's `rnea`): the torques returned are those the drive
//! must apply, `tau = M(q) q_ddot + C(q, q_dot) q_dot + g(q)`; at rest they
//! are the holding torques of [`Arm::gravity_torques`].

use super::chain::{
    axis_pair, check_out, check_pairs, to_active, walk, JointRecord, StaticsWorkspace,
};
use super::mass::Payload;
use crate::arm::model::Arm;
use crate::error::{check_finite, Error, Result};
use nalgebra::Vector3;
use rayon::prelude::*;

impl Arm {
    /// The torques on the active angles that move the arm and `payload` with
    /// `theta_dot` (rad/s) and `theta_ddot` (rad/s^2) at `theta` under
    /// gravity: `(N, 2)`, N m, `tau_active = C^T tau_axes` (eq. 1, virtual
    /// work) with the axis torques of [`Arm::axis_inverse_dynamics`].
    ///
    /// # Errors
    /// `theta`, `theta_dot` or `theta_ddot` of the wrong shape or not finite;
    /// an invalid payload.
    pub fn inverse_dynamics(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
    ) -> Result<Vec<[f64; 2]>> {
        let mut ws = StaticsWorkspace::new(self);
        let mut out = vec![[0.0; 2]; self.segment_count()];
        self.inverse_dynamics_into(theta, theta_dot, theta_ddot, payload, &mut ws, &mut out)?;
        Ok(out)
    }

    /// The torques on every axis of the full chain (DH-table order, `2
    /// sum(n_i)` values, N m) that move it with the axis rates `C theta_dot`
    /// and accelerations `C theta_ddot` of eq. 1: recursive Newton-Euler,
    /// gravity as an upward acceleration of the base.
    ///
    /// # Errors
    /// As [`Arm::inverse_dynamics`].
    pub fn axis_inverse_dynamics(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
    ) -> Result<Vec<f64>> {
        let mut ws = StaticsWorkspace::new(self);
        let mut out = vec![0.0; self.axis_count()];
        self.axis_inverse_dynamics_into(theta, theta_dot, theta_ddot, payload, &mut ws, &mut out)?;
        Ok(out)
    }

    /// [`Arm::inverse_dynamics`] into `out` (N pairs) with a workspace: no
    /// allocation unless it fails.
    ///
    /// # Errors
    /// As [`Arm::inverse_dynamics`]; `out` or `ws` of another arm's size.
    pub fn inverse_dynamics_into(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
        ws: &mut StaticsWorkspace,
        out: &mut [[f64; 2]],
    ) -> Result<()> {
        self.check_motion(theta, theta_dot, theta_ddot, payload, ws)?;
        check_out("out", out.len(), self.segment_count(), "N active pairs")?;
        self.inverse_dynamics_unchecked(theta, theta_dot, theta_ddot, payload, ws, out);
        Ok(())
    }

    /// [`Arm::inverse_dynamics_into`] without the checks: `theta`,
    /// `theta_dot`, `theta_ddot` N finite pairs, a valid payload, `ws` built
    /// for this arm, `out` N pairs.
    pub fn inverse_dynamics_unchecked(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
        ws: &mut StaticsWorkspace,
        out: &mut [[f64; 2]],
    ) {
        let StaticsWorkspace { joints, axes } = ws;
        rnea(self, theta, theta_dot, theta_ddot, payload, joints, axes);
        to_active(self, axes, out);
    }

    /// [`Arm::axis_inverse_dynamics`] into `out` (2 sum(n_i) values) with a
    /// workspace: no allocation unless it fails.
    ///
    /// # Errors
    /// As [`Arm::inverse_dynamics_into`].
    pub fn axis_inverse_dynamics_into(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
        ws: &mut StaticsWorkspace,
        out: &mut [f64],
    ) -> Result<()> {
        self.check_motion(theta, theta_dot, theta_ddot, payload, ws)?;
        check_out("out", out.len(), self.axis_count(), "one per axis")?;
        rnea(
            self,
            theta,
            theta_dot,
            theta_ddot,
            payload,
            &mut ws.joints,
            out,
        );
        Ok(())
    }

    /// [`Arm::inverse_dynamics`] of `k` configurations at once, on all
    /// cores: `theta`, `theta_dot` and `theta_ddot` hold k sets of N active
    /// pairs each (rad, rad/s, rad/s^2), one after the other; `out` gets k
    /// sets of N pairs (N m). Each configuration gives the single call's
    /// numbers bit for bit.
    ///
    /// # Errors
    /// `theta` not a whole number of finite configurations, `theta_dot` or
    /// `theta_ddot` of another length or not finite, `out` of another
    /// length, an invalid payload.
    pub fn inverse_dynamics_many(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
        out: &mut [[f64; 2]],
    ) -> Result<()> {
        let n = self.segment_count();
        self.check_motion_batch([theta, theta_dot, theta_ddot], payload, out.len(), n)?;
        theta
            .par_chunks_exact(n)
            .zip(theta_dot.par_chunks_exact(n))
            .zip(theta_ddot.par_chunks_exact(n))
            .zip(out.par_chunks_exact_mut(n))
            .for_each_init(
                || StaticsWorkspace::new(self),
                |ws, (((t, td), tdd), o)| {
                    self.inverse_dynamics_unchecked(t, td, tdd, payload, ws, o)
                },
            );
        Ok(())
    }

    /// [`Arm::axis_inverse_dynamics`] of `k` configurations at once, on all
    /// cores: `out` gets k sets of `2 sum(n_i)` values (N m).
    ///
    /// # Errors
    /// As [`Arm::inverse_dynamics_many`].
    pub fn axis_inverse_dynamics_many(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
        out: &mut [f64],
    ) -> Result<()> {
        let (n, axes) = (self.segment_count(), self.axis_count());
        self.check_motion_batch([theta, theta_dot, theta_ddot], payload, out.len(), axes)?;
        theta
            .par_chunks_exact(n)
            .zip(theta_dot.par_chunks_exact(n))
            .zip(theta_ddot.par_chunks_exact(n))
            .zip(out.par_chunks_exact_mut(axes))
            .for_each_init(
                || StaticsWorkspace::new(self),
                |ws, (((t, td), tdd), o)| rnea(self, t, td, tdd, payload, &mut ws.joints, o),
            );
        Ok(())
    }

    /// The checks of the batch entry points: `theta` a whole number of
    /// finite configurations, its rates and accelerations as many and
    /// finite, `out` of `per` values per configuration, a valid payload.
    fn check_motion_batch(
        &self,
        [theta, theta_dot, theta_ddot]: [&[[f64; 2]]; 3],
        payload: &Payload,
        out: usize,
        per: usize,
    ) -> Result<()> {
        self.check_statics_batch(theta, payload, out, per)?;
        for (field, v) in [("theta_dot", theta_dot), ("theta_ddot", theta_ddot)] {
            if v.len() != theta.len() {
                return Err(Error::shape(
                    field,
                    format!("({}, 2) values, as many as theta", theta.len()),
                    format!("({}, 2)", v.len()),
                ));
            }
            check_finite(field, v.as_flattened())?;
        }
        Ok(())
    }

    fn check_motion(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
        ws: &StaticsWorkspace,
    ) -> Result<()> {
        self.check_statics(theta, payload, ws)?;
        check_pairs(self, "theta_dot", theta_dot)?;
        check_pairs(self, "theta_ddot", theta_ddot)
    }
}

/// Recursive Newton-Euler in world axes (positions from the base origin).
///
/// Out: each axis adds `u q_dot` to the angular velocity `w` and `u q_ddot +
/// w x u q_dot` to the angular acceleration `a`; the joint centre keeps its
/// linear acceleration (both axes pass through it), which starts at `-g`
/// (gravity as a base acceleration); a point `r` from the centre on the link
/// accelerates by `acc + a x r + w x (w x r)`. Each link takes the force
/// `f = m a_c` and the moment about its joint centre `I a + w x I w + r_c x
/// f` (`I` turned to the world); the payload adds its own to the last link.
/// Back: the moment about each joint centre is its link's plus the next
/// joint's, moved by `r_L x F`; both axes of the joint take its projection.
fn rnea(
    arm: &Arm,
    theta: &[[f64; 2]],
    theta_dot: &[[f64; 2]],
    theta_ddot: &[[f64; 2]],
    payload: &Payload,
    joints: &mut [JointRecord],
    out: &mut [f64],
) {
    walk(arm, theta, joints);
    let mass = arm.mass_model();
    let (mut w, mut a) = (Vector3::zeros(), Vector3::zeros());
    let mut acc = -mass.gravity;
    let mut k = 0;
    // the last link's end and its joint centre's acceleration
    let (mut last, mut last_acc) = (Vector3::zeros(), acc);
    for ((seg, link), (td, tdd)) in arm
        .segments()
        .iter()
        .zip(&mass.segments)
        .zip(theta_dot.iter().zip(theta_ddot))
    {
        let l = seg.link_length;
        for j in 0..seg.subsegments {
            let rec = &mut joints[k];
            k += 1;
            let (qd, qdd) = (axis_pair(j, *td), axis_pair(j, *tdd));
            for (u, (v, dv)) in rec.u.iter().zip(qd.into_iter().zip(qdd)) {
                let turn = u * v;
                a += u * dv + w.cross(&turn);
                w += turn;
            }
            let rl = rec.r.column(2) * l;
            let (f, n) = body(rec.r, w, a, acc, link.mass, link.com, &link.inertia);
            rec.f = f;
            rec.n = n;
            (last, last_acc) = (rl, acc);
            acc += a.cross(&rl) + w.cross(&w.cross(&rl));
        }
    }
    if payload.mass > 0.0 && k > 0 {
        // the payload is rigid with the last link: its terms about the last
        // joint centre, from the end point `last`
        let rec = &mut joints[k - 1];
        let com = last + rec.r * payload.com;
        let (f, n) = body_at(rec.r, w, a, last_acc, payload.mass, com, &payload.inertia);
        rec.f += f;
        rec.n += n;
    }
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    let mut next_o = Vector3::zeros();
    for (k, rec) in joints.iter().enumerate().rev() {
        // moment about this joint's centre: its link's, and the next joint's
        // moved from that joint's centre
        moment = rec.n + moment + (next_o - rec.o).cross(&force);
        force += rec.f;
        next_o = rec.o;
        out[2 * k] = rec.u[0].dot(&moment);
        out[2 * k + 1] = rec.u[1].dot(&moment);
    }
}

/// Force and moment about the joint centre of a link with rotation `r`,
/// angular velocity `w` and acceleration `a`, its joint centre accelerating
/// by `acc`, of mass `m`, centre `com` and inertia `inertia` in the link
/// frame.
#[inline(always)]
fn body(
    r: nalgebra::Matrix3<f64>,
    w: Vector3<f64>,
    a: Vector3<f64>,
    acc: Vector3<f64>,
    m: f64,
    com: Vector3<f64>,
    inertia: &nalgebra::Matrix3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    if m == 0.0 {
        return (Vector3::zeros(), Vector3::zeros());
    }
    body_at(r, w, a, acc, m, r * com, inertia)
}

/// [`body`] with the centre `rc` already in world axes, from the centre.
#[inline(always)]
fn body_at(
    r: nalgebra::Matrix3<f64>,
    w: Vector3<f64>,
    a: Vector3<f64>,
    acc: Vector3<f64>,
    m: f64,
    rc: Vector3<f64>,
    inertia: &nalgebra::Matrix3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let ac = acc + a.cross(&rc) + w.cross(&w.cross(&rc));
    let f = ac * m;
    // I_world x = R I R^T x
    let iw = |x: &Vector3<f64>| r * (inertia * (r.transpose() * x));
    let n = iw(&a) + w.cross(&iw(&w)) + rc.cross(&f);
    (f, n)
}
