//! The full chain at one configuration, joint by joint, as the gravity and
//! Newton-Euler passes read it, and the workspace that holds it.

use crate::arm::model::Arm;
use crate::error::{check_finite, Error, Result};
use crate::frame::Cols;
use crate::math::trig::sin_cos;
use nalgebra::{Matrix3, Vector3};

/// One universal joint of the full chain at one configuration (world axes,
/// positions relative to the base origin so that a far base costs no
/// digits).
#[derive(Debug, Clone, Copy)]
pub(crate) struct JointRecord {
    /// The joint centre (m).
    pub(crate) o: Vector3<f64>,
    /// The unit directions of its two axes, in DH-table order.
    pub(crate) u: [Vector3<f64>; 2],
    /// The rotation of its link.
    pub(crate) r: Matrix3<f64>,
    /// The force the link takes (N), for the Newton-Euler pass.
    pub(crate) f: Vector3<f64>,
    /// The moment the link takes about the joint centre (N m), for the
    /// Newton-Euler pass.
    pub(crate) n: Vector3<f64>,
}

impl JointRecord {
    const ZERO: JointRecord = JointRecord {
        o: Vector3::new(0.0, 0.0, 0.0),
        u: [Vector3::new(0.0, 0.0, 0.0); 2],
        r: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        f: Vector3::new(0.0, 0.0, 0.0),
        n: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// The scratch memory of the gravity and inverse-dynamics passes of one arm
/// (the Model/Data split: the [`Arm`] never changes, the workspace is filled
/// by each call). Build one per arm (and per thread) and reuse it: the
/// `_into` calls then do not allocate.
#[derive(Debug, Clone)]
pub struct StaticsWorkspace {
    pub(crate) joints: Vec<JointRecord>,
    pub(crate) axes: Vec<f64>,
}

impl StaticsWorkspace {
    /// A workspace for `arm` (one record per universal joint, sum of n_i).
    pub fn new(arm: &Arm) -> Self {
        StaticsWorkspace {
            joints: vec![JointRecord::ZERO; arm.axis_count() / 2],
            axes: vec![0.0; arm.axis_count()],
        }
    }

    /// Checks that the workspace was built for an arm of `arm`'s size.
    pub(crate) fn check(&self, arm: &Arm) -> Result<()> {
        if self.joints.len() * 2 != arm.axis_count() {
            return Err(Error::shape(
                "workspace",
                format!(
                    "a workspace for {} universal joints (StaticsWorkspace::new(&arm))",
                    arm.axis_count() / 2
                ),
                format!("one for {}", self.joints.len()),
            ));
        }
        Ok(())
    }
}

/// Checks a set of N active pairs named `field` (`theta_dot`, ...): shape
/// `(N, 2)`, finite.
pub(crate) fn check_pairs(arm: &Arm, field: &str, v: &[[f64; 2]]) -> Result<()> {
    let n = arm.segment_count();
    if v.len() != n {
        return Err(Error::shape(
            field,
            format!("({n}, 2) values (N = {n})"),
            format!("({}, 2)", v.len()),
        ));
    }
    check_finite(field, v.as_flattened())
}

/// Checks an output buffer named `field` of `expected` entries.
pub(crate) fn check_out(field: &str, len: usize, expected: usize, what: &str) -> Result<()> {
    if len != expected {
        return Err(Error::shape(
            field,
            format!("{expected} entries ({what})"),
            format!("{len}"),
        ));
    }
    Ok(())
}

/// Walks the full chain at the active angles `theta` (eq. 1: every joint of
/// a segment turns by its segment's pair; odd joints `Ry(theta_1)
/// Rx(theta_2)`, even ones `Rx(theta_2) Ry(theta_1)`), filling one record
/// per joint; returns the end point (relative to the base origin) and the
/// end rotation. One sine and cosine per active angle.
pub(crate) fn walk(
    arm: &Arm,
    theta: &[[f64; 2]],
    joints: &mut [JointRecord],
) -> (Vector3<f64>, Matrix3<f64>) {
    let mut r = Cols::of(&arm.base().rotation);
    let mut p = Vector3::zeros();
    let mut k = 0;
    for (seg, t) in arm.segments().iter().zip(theta) {
        let (s1, c1) = sin_cos(t[0]);
        let (s2, c2) = sin_cos(t[1]);
        let l = seg.link_length;
        for j in 0..seg.subsegments {
            let rec = &mut joints[k];
            k += 1;
            rec.o = p;
            // the first axis is the frame's y (odd joint) or x (even joint)
            // before the turn; the second is x (odd) or y (even) after it
            let (first, second) = if j.is_multiple_of(2) { (1, 0) } else { (0, 1) };
            rec.u[0] = r.col(first);
            if j.is_multiple_of(2) {
                r.turn_joint(j, (s1, c1), (s2, c2));
            } else {
                r.turn_joint(j, (s2, c2), (s1, c1));
            }
            rec.u[1] = r.col(second);
            rec.r = r.matrix();
            p += r.col(2) * l;
        }
    }
    (p, r.matrix())
}

/// The pair of joint `j`'s two axes (DH-table order) from the active pair
/// `t` (eq. 1): odd joints (even 0-based `j`) `[t_1, t_2]`, even joints
/// `[t_2, t_1]`. The coupling is a swap, its own transpose: the same call
/// maps axis torques back onto the active angles.
#[inline(always)]
pub(crate) fn axis_pair(j: usize, t: [f64; 2]) -> [f64; 2] {
    if j.is_multiple_of(2) {
        t
    } else {
        [t[1], t[0]]
    }
}

/// Adds the torques `t` of joint `j`'s two axes to the active pair `a`
/// (`C^T`, eq. 1, virtual work).
#[inline(always)]
pub(crate) fn add_active(a: &mut [f64; 2], j: usize, t: [f64; 2]) {
    let p = axis_pair(j, t);
    a[0] += p[0];
    a[1] += p[1];
}

/// Adds axis torques in DH-table order to the active pairs through eq. 1
/// (virtual work, `tau_active = C^T tau_axes`): odd joints' axes are
/// `[theta_1, theta_2]`, even joints' `[theta_2, theta_1]`.
pub(crate) fn to_active(arm: &Arm, axes: &[f64], active: &mut [[f64; 2]]) {
    let mut k = 0;
    for (seg, a) in arm.segments().iter().zip(active.iter_mut()) {
        *a = [0.0; 2];
        for j in 0..seg.subsegments {
            add_active(a, j, [axes[k], axes[k + 1]]);
            k += 2;
        }
    }
}
