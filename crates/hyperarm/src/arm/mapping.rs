//! The mapping between the equivalent arm and the real arm (paper section IV.C,
//! eqs. 20-24), with the roll correction that makes it exact for a chain.
//!
//! Per segment, the real segment driven by the active angles `(theta_1,
//! theta_2)` has the same end position and end z-axis as the equivalent
//! segment `Rot(z, beta') S(alpha)` with (eqs. 22-23)
//! `cos(alpha) = c1 c2`, `sin(alpha) (cos beta', sin beta') = (s2, s1 c2)`.
//! Its end *frame*, however, is the equivalent one turned about the end
//! z-axis by a roll `tau`:
//! - n even: `tau = -beta'` (the real segment is `Rz(beta') S(alpha) Rz(-beta')`);
//! - n odd: `tau = atan2(-sin beta', cos alpha cos beta')`.
//!
//! In eq. 6, `beta_{i+1}` is measured in the equivalent frame of segment i,
//! but the real segment i+1 is mounted on the real frame, so the local roll
//! of segment i+1 is `beta'_{i+1} = beta_{i+1} - tau_i`. Applying eq. 24 to
//! the raw `beta_i` instead misses by metres from segment 2 on.

use crate::arm::model::Arm;
use crate::error::Result;
use crate::math::trig::{atan2, hypot1, sin_cos, wrap_angle};

/// Eq. 24: the active angles of one segment from its local equivalent
/// coordinates `(beta', alpha)`: `theta_1 = atan2(s(beta') s(alpha), c(alpha))`,
/// `theta_2 = asin(c(beta') s(alpha))` (evaluated by atan2 for full precision).
#[inline]
pub fn active_angles(beta: f64, alpha: f64) -> [f64; 2] {
    let (sb, cb) = sin_cos(beta);
    let (sa, ca) = sin_cos(alpha);
    active_angles_sc(sb, cb, sa, ca)
}

/// [`active_angles`] from the sines and cosines of `beta` and `alpha`.
#[inline(always)]
fn active_angles_sc(sb: f64, cb: f64, sa: f64, ca: f64) -> [f64; 2] {
    let t1 = atan2(sb * sa, ca);
    // cos(theta_2) = sqrt(1 - c(beta)^2 s(alpha)^2) = hypot(c(alpha), s(beta) s(alpha))
    let t2 = atan2(cb * sa, hypot1(ca, sb * sa));
    [t1, t2]
}

/// Eqs. 22-23 inverted: the local equivalent coordinates `(beta', alpha)` of a
/// segment from its active angles, `alpha in [0, pi)`, `beta' in (-pi, pi]`.
///
/// At `alpha = 0` (straight segment) `beta'` is undefined; `0` is returned.
#[inline]
pub fn local_equivalent(theta: [f64; 2]) -> (f64, f64) {
    let (beta, alpha, _) = local_equivalent_roll::<false>(1, theta);
    (beta, alpha)
}

/// [`local_equivalent`] and, when `ROLL`, the [`segment_roll`] of a segment
/// of `n` joints from the same sines and cosines (no further transcendental
/// call: for odd n, `tau = atan2(-sin beta', cos alpha cos beta')` is
/// `atan2(-wy, cos alpha wx)` with `(wx, wy) = sin alpha (cos beta', sin beta')`).
#[inline(always)]
fn local_equivalent_roll<const ROLL: bool>(n: usize, theta: [f64; 2]) -> (f64, f64, f64) {
    let (s1, c1) = sin_cos(theta[0]);
    let (s2, c2) = sin_cos(theta[1]);
    let (wx, wy) = (s2, s1 * c2);
    let sa = hypot1(wx, wy);
    let ca = c1 * c2;
    let alpha = atan2(sa, ca);
    let beta = if sa == 0.0 { 0.0 } else { atan2(wy, wx) };
    let tau = if !ROLL {
        0.0
    } else if n.is_multiple_of(2) {
        -beta
    } else if sa == 0.0 {
        // beta' = 0: atan2(-0, cos alpha)
        atan2(-0.0, ca)
    } else {
        // scaling both arguments by 1 / sin(alpha) > 0 keeps the angle
        atan2(-wy, ca * wx)
    };
    (beta, alpha, tau)
}

/// The roll `tau` of the real segment end frame relative to the equivalent one
/// (`F_real = F_eq Rot(z, tau)`), for a segment of `n` joints with local
/// coordinates `(beta', alpha)`.
#[inline]
pub fn segment_roll(n: usize, beta: f64, alpha: f64) -> f64 {
    if n.is_multiple_of(2) {
        -beta
    } else {
        let (sb, cb) = sin_cos(beta);
        let (_, ca) = sin_cos(alpha);
        atan2(-sb, ca * cb)
    }
}

impl Arm {
    /// The real arm's active angles `theta` (N pairs `[theta_i1, theta_i2]`)
    /// from the equivalent coordinates `q`: eq. 24 per segment with the local
    /// roll `beta'_i = beta_i - tau_{i-1}`.
    pub fn joint_angles(&self, q: &[f64]) -> Result<Vec<[f64; 2]>> {
        self.check_q(q)?;
        let mut out = vec![[0.0; 2]; self.segment_count()];
        self.joint_angles_into(q, &mut out);
        Ok(out)
    }

    /// [`Arm::joint_angles`] into a buffer, no checks.
    pub fn joint_angles_into(&self, q: &[f64], theta: &mut [[f64; 2]]) {
        let mut tau = 0.0;
        for ((seg, qi), t) in self
            .segments()
            .iter()
            .zip(q.chunks_exact(2))
            .zip(theta.iter_mut())
        {
            let beta = wrap_angle(qi[0] - tau);
            let (sb, cb) = sin_cos(beta);
            let (sa, ca) = sin_cos(qi[1]);
            *t = active_angles_sc(sb, cb, sa, ca);
            // segment_roll from the same sines and cosines
            tau = if seg.subsegments.is_multiple_of(2) {
                -beta
            } else {
                atan2(-sb, ca * cb)
            };
        }
    }

    /// The equivalent coordinates `q` of the real arm's active angles `theta`
    /// (inverse of [`Arm::joint_angles`]), `alpha_i in [0, pi)`,
    /// `beta_i in (-pi, pi]`. At a straight segment the local roll is taken as 0.
    pub fn equivalent(&self, theta: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.check_theta(theta)?;
        let mut q = vec![0.0; self.dof()];
        self.equivalent_into(theta, &mut q);
        Ok(q)
    }

    /// [`Arm::equivalent`] into a buffer, no checks.
    pub fn equivalent_into(&self, theta: &[[f64; 2]], q: &mut [f64]) {
        let mut tau = 0.0;
        for ((seg, t), qi) in self.segments().iter().zip(theta).zip(q.chunks_exact_mut(2)) {
            let (beta, alpha, roll) = local_equivalent_roll::<true>(seg.subsegments, *t);
            qi[0] = wrap_angle(beta + tau);
            qi[1] = alpha;
            tau = roll;
        }
    }
}
