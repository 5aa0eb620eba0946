//! Gravity and payload on the full chain: the torques that hold the arm at
//! rest, on every axis and on the active angles (eq. 1), the potential energy
//! and the centre of mass.
//!
//! Sign convention (Pinocchio's generalized gravity `g(q)`): the torques
//! returned are those the drive must apply to **hold** the arm,
//! `tau = dV/dq` with `V = -sum_b m_b g . c_b`, so `tau = g(q)` at rest; the
//! torque gravity itself exerts is `-tau`.

use super::chain::{add_active, check_out, walk, JointRecord, StaticsWorkspace};
use super::mass::Payload;
use crate::arm::model::Arm;
use crate::error::{check_finite, Error, Result};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

impl Arm {
    /// The torques that hold the arm at rest against gravity and `payload`,
    /// on the active angles: `(N, 2)`, N m, `[d V / d theta_i1, d V / d
    /// theta_i2]` per segment. By virtual work through eq. 1 each is the sum
    /// of the axis torques of [`Arm::axis_gravity_torques`] its angle drives:
    /// `tau_active = C^T tau_axes`.
    ///
    /// # Errors
    /// `theta` of the wrong shape or not finite; an invalid payload
    /// ([`Payload::validate`]).
    pub fn gravity_torques(&self, theta: &[[f64; 2]], payload: &Payload) -> Result<Vec<[f64; 2]>> {
        let mut ws = StaticsWorkspace::new(self);
        let mut out = vec![[0.0; 2]; self.segment_count()];
        self.gravity_torques_into(theta, payload, &mut ws, &mut out)?;
        Ok(out)
    }

    /// The torques that hold the arm at rest against gravity and `payload`,
    /// on every revolute axis of the full chain in DH-table order
    /// ([`Arm::dh_table`]): `2 sum(n_i)` values, N m. Axis `k` at the joint
    /// centre `o` with unit direction `z_k` holds
    /// `tau_k = -z_k . sum_b (c_b - o) x m_b g`, the bodies `b` beyond it.
    ///
    /// # Errors
    /// As [`Arm::gravity_torques`].
    pub fn axis_gravity_torques(&self, theta: &[[f64; 2]], payload: &Payload) -> Result<Vec<f64>> {
        let mut ws = StaticsWorkspace::new(self);
        let mut out = vec![0.0; self.axis_count()];
        self.axis_gravity_torques_into(theta, payload, &mut ws, &mut out)?;
        Ok(out)
    }

    /// [`Arm::gravity_torques`] into `out` (N pairs) with a workspace: no
    /// allocation unless it fails.
    ///
    /// # Errors
    /// As [`Arm::gravity_torques`]; `out` or `ws` of another arm's size.
    pub fn gravity_torques_into(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        ws: &mut StaticsWorkspace,
        out: &mut [[f64; 2]],
    ) -> Result<()> {
        self.check_statics(theta, payload, ws)?;
        check_out("out", out.len(), self.segment_count(), "N active pairs")?;
        self.gravity_torques_unchecked(theta, payload, ws, out);
        Ok(())
    }

    /// [`Arm::axis_gravity_torques`] into `out` (2 sum(n_i) values) with a
    /// workspace: no allocation unless it fails.
    ///
    /// # Errors
    /// As [`Arm::gravity_torques_into`].
    pub fn axis_gravity_torques_into(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        ws: &mut StaticsWorkspace,
        out: &mut [f64],
    ) -> Result<()> {
        self.check_statics(theta, payload, ws)?;
        check_out("out", out.len(), self.axis_count(), "one per axis")?;
        axis_gravity(self, theta, payload, &mut ws.joints, out);
        Ok(())
    }

    /// [`Arm::gravity_torques_into`] without the checks: `theta` N finite
    /// pairs, a valid payload, `ws` built for this arm, `out` N pairs.
    pub fn gravity_torques_unchecked(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        ws: &mut StaticsWorkspace,
        out: &mut [[f64; 2]],
    ) {
        active_gravity(self, theta, payload, &mut ws.joints, out);
    }

    /// [`Arm::gravity_torques`] of `k` configurations at once, on all cores:
    /// `theta` holds k sets of N active pairs one after the other, `out` gets
    /// k sets of N pairs. Each configuration gives the single call's numbers
    /// bit for bit.
    ///
    /// # Errors
    /// `theta` not a whole number of finite configurations, `out` of another
    /// length, an invalid payload.
    pub fn gravity_torques_many(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        out: &mut [[f64; 2]],
    ) -> Result<()> {
        let n = self.segment_count();
        self.check_statics_batch(theta, payload, out.len(), n)?;
        theta
            .par_chunks_exact(n)
            .zip(out.par_chunks_exact_mut(n))
            .for_each_init(
                || StaticsWorkspace::new(self),
                |ws, (t, o)| self.gravity_torques_unchecked(t, payload, ws, o),
            );
        Ok(())
    }

    /// [`Arm::axis_gravity_torques`] of `k` configurations at once, on all
    /// cores: `out` gets k sets of `2 sum(n_i)` values.
    ///
    /// # Errors
    /// As [`Arm::gravity_torques_many`].
    pub fn axis_gravity_torques_many(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        out: &mut [f64],
    ) -> Result<()> {
        let (n, axes) = (self.segment_count(), self.axis_count());
        self.check_statics_batch(theta, payload, out.len(), axes)?;
        theta
            .par_chunks_exact(n)
            .zip(out.par_chunks_exact_mut(axes))
            .for_each_init(
                || StaticsWorkspace::new(self),
                |ws, (t, o)| axis_gravity(self, t, payload, &mut ws.joints, o),
            );
        Ok(())
    }

    /// The potential energy of the arm and `payload` in gravity (J),
    /// `V = -sum_b m_b g . c_b` with the centres `c_b` in the world frame
    /// (zero at the world origin). Its gradient is [`Arm::gravity_torques`].
    ///
    /// # Errors
    /// As [`Arm::gravity_torques`].
    pub fn potential_energy(&self, theta: &[[f64; 2]], payload: &Payload) -> Result<f64> {
        let (m, c) = self.mass_and_centre(theta, payload)?;
        Ok(-m * self.mass_model().gravity.dot(&c))
    }

    /// The centre of mass of the arm and `payload` in the world frame (m).
    /// At zero total mass, the base origin.
    ///
    /// # Errors
    /// As [`Arm::gravity_torques`].
    pub fn centre_of_mass(&self, theta: &[[f64; 2]], payload: &Payload) -> Result<Vector3<f64>> {
        Ok(self.mass_and_centre(theta, payload)?.1)
    }

    /// The total mass of the arm's links and `payload` (kg).
    pub fn total_mass(&self, payload: &Payload) -> f64 {
        let links: f64 = self
            .segments()
            .iter()
            .zip(&self.mass_model().segments)
            .map(|(s, l)| s.subsegments as f64 * l.mass)
            .sum();
        links + payload.mass
    }

    fn mass_and_centre(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
    ) -> Result<(f64, Vector3<f64>)> {
        let mut ws = StaticsWorkspace::new(self);
        self.check_statics(theta, payload, &ws)?;
        let (p, r) = walk(self, theta, &mut ws.joints);
        let (m, s) = first_moment(self, &ws.joints, payload, p, r, |_, _, _, _, _| ());
        let c = if m > 0.0 { s / m } else { Vector3::zeros() };
        Ok((m, c + self.base().translation))
    }

    /// The checks of the single-configuration entry points.
    pub(crate) fn check_statics(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        ws: &StaticsWorkspace,
    ) -> Result<()> {
        self.check_theta(theta)?;
        payload.validate()?;
        ws.check(self)
    }

    pub(crate) fn check_statics_batch(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        out: usize,
        per: usize,
    ) -> Result<()> {
        let n = self.segment_count();
        if !theta.len().is_multiple_of(n) {
            return Err(Error::shape(
                "theta",
                format!("k configurations of N = {n} active pairs"),
                format!("({}, 2)", theta.len()),
            ));
        }
        check_finite("theta", theta.as_flattened())?;
        check_out("out", out, theta.len() / n * per, "per configuration")?;
        payload.validate()
    }
}

/// The total mass and first moment `sum m_b c_b` (relative to the base
/// origin) of the bodies beyond each joint, from the tip inwards; calls
/// `visit(joint, segment, j, mass, moment)` with the sums of the bodies
/// beyond joint `joint` (the `j`-th of its segment, its link included) and
/// returns the sums of the whole arm.
#[inline(always)]
fn first_moment(
    arm: &Arm,
    joints: &[JointRecord],
    payload: &Payload,
    end: Vector3<f64>,
    end_rotation: Matrix3<f64>,
    mut visit: impl FnMut(usize, usize, usize, f64, &Vector3<f64>),
) -> (f64, Vector3<f64>) {
    let mut m = payload.mass;
    let mut s = if m > 0.0 {
        (end + end_rotation * payload.com) * m
    } else {
        Vector3::zeros()
    };
    let mut k = joints.len();
    let links = &arm.mass_model().segments;
    for (i, (seg, link)) in arm.segments().iter().zip(links).enumerate().rev() {
        for j in (0..seg.subsegments).rev() {
            k -= 1;
            let rec = &joints[k];
            if link.mass > 0.0 {
                m += link.mass;
                s += (rec.o + rec.r * link.com) * link.mass;
            }
            visit(k, i, j, m, &s);
        }
    }
    (m, s)
}

/// The holding torques of every axis (DH-table order) into `out`: one walk
/// out, one pass back accumulating the mass and first moment beyond each
/// joint; both axes of a joint pass through its centre `o`, so they take the
/// one moment `(S - M o) x g`.
fn axis_gravity(
    arm: &Arm,
    theta: &[[f64; 2]],
    payload: &Payload,
    joints: &mut [JointRecord],
    out: &mut [f64],
) {
    let g = arm.mass_model().gravity;
    let (p, r) = walk(arm, theta, joints);
    let joints = &*joints;
    first_moment(arm, joints, payload, p, r, |k, _, _, m, s| {
        let rec = &joints[k];
        let w = (s - rec.o * m).cross(&g);
        out[2 * k] = -rec.u[0].dot(&w);
        out[2 * k + 1] = -rec.u[1].dot(&w);
    });
}

/// The holding torques on the active angles into `out` (N pairs): the pass
/// of [`axis_gravity`] with each axis torque added straight to the angle it
/// belongs to (eq. 1, `tau_active = C^T tau_axes`: the first axis of joint
/// `j` is `theta_1` for even `j` (0-based), `theta_2` for odd), from the tip
/// inwards.
fn active_gravity(
    arm: &Arm,
    theta: &[[f64; 2]],
    payload: &Payload,
    joints: &mut [JointRecord],
    out: &mut [[f64; 2]],
) {
    let g = arm.mass_model().gravity;
    let (p, r) = walk(arm, theta, joints);
    let joints = &*joints;
    out.fill([0.0; 2]);
    first_moment(arm, joints, payload, p, r, |k, i, j, m, s| {
        let rec = &joints[k];
        let w = (s - rec.o * m).cross(&g);
        add_active(&mut out[i], j, [-rec.u[0].dot(&w), -rec.u[1].dot(&w)]);
    });
}
