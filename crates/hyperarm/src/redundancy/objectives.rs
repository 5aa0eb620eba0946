//! Secondary objectives (not in the paper): what the redundancy of the arm
//! (2N active angles for a 5-row task) can optimise while the task is
//! tracked, and their gradients with respect to the active angles `theta`.
//!
//! Each objective is a cost `h(theta)`; the tracker descends it in the null
//! space of the task ([`crate::tracking`]) with `theta_dot_0 = -weight grad h`:
//!
//! | objective | cost `h` | `grad h` | reported value |
//! |---|---|---|---|
//! | `joint_limits` | `1/2 sum ((theta_k - m_k) / r_k)^2` | `(theta_k - m_k) / r_k^2` | `mean ((theta_k - m_k) / r_k)^2`, 0 (all centred) .. 1 (all at a limit) |
//! | `posture` | `1/2 sum (theta_k - theta*_k)^2` | `theta - theta*` | rms of `theta - theta*` (rad) |
//! | `manipulability` | `-ln w` | `-grad ln w`, analytic | `w` |
//! | `motion` | `1/2 sum (theta_k - theta_ref_k)^2` | `theta - theta_ref` | `|theta_i - theta_{i-1}|` (rad) |
//!
//! with `m_k`, `r_k` the middle and half-width of the joint box of eq. 28,
//! `theta*` the preferred posture and `theta_ref` the configuration at the
//! start of the node (the previous node's result).
//!
//! # Manipulability
//! `w = sqrt(det(A A^T + u u^T))` with `A = [J_v; P J_w]` the position rows
//! and the angular rows projected across the end axis `a`
//! (`P = I - a a^T`, the rows of the 5-row pointing task in any basis) of the
//! real arm's Jacobian with respect to `theta`, and `u = [0; a]`, which fills
//! the one direction `A` cannot reach, so that `w` is the product of the 5
//! singular values of the pointing Jacobian (Yoshikawa's measure of the task).
//!
//! Its gradient is analytic: `d ln w / d theta_m = sum_k y_k . dA_k/dtheta_m`
//! with `y_k = G^-1 A_k` and `G = A A^T + u u^T` (the `u` term drops out since
//! `G^-1 u = u` and `u . du = 0`). The derivatives of the Jacobian columns
//! follow from the axes of the full chain (axis i: direction `z_i`, centre
//! `c_i`, `r_i = p_e - c_i`, driven by `theta_{s(i)}`, eq. 1):
//! - `d z_i / d q_j = z_j x z_i` for axes j before i, else 0;
//! - `d (z_i x r_i) / d q_j = (z_j x z_i) x r_i + z_i x (z_j x r_i)` for j
//!   before i, and `z_i x (z_j x r_j)` for j = i and after;
//! - `d a / d theta_m = w_m x a` with `w_m` the angular column m.
//!
//! Each term of `sum_k y_k . dA_k/dtheta_m` is linear in one `z_j` or one
//! `z_j x r_j` of an axis j of angle m, so the sums swap: with, per axis i
//! (`y = y_{s(i)}`, `y_v`, `y_w` its linear and angular parts,
//! `Q_i = y_v x z_i`),
//! `P_i = z_i x (r_i x y_v) + r_i x Q_i + z_i x P y_w
//! = r_i (z_i . y_v) - z_i (r_i . y_v) + z_i x P y_w`,
//! `d ln w / d theta_m = sum_{j: s(j) = m} (z_j . sum_{i > j} P_i +
//! (z_j x r_j) . sum_{i <= j} Q_i) - (w_m x a) . V`,
//! `V = sum_k (y_wk (a . w_k) + w_k (a . y_wk))`: one suffix and one prefix
//! sum over the axes, so one gradient costs O(axes + 2N).

use crate::arm::model::Arm;
use crate::error::{Error, Result};
use crate::frame::Cols;
use crate::math::linalg::ldl_factor;
use crate::math::simd::fused_fn;
use crate::redundancy::tensions::TensionObjective;
use nalgebra::{Matrix6, Vector3, Vector6};

/// Weights of the secondary objectives (each >= 0, finite; 0 is off).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Objectives {
    /// Keep the joints away from their limits (rad^2/s: the null-space rate is
    /// `-weight (theta - m) / r^2`).
    pub joint_limits: f64,
    /// Stay close to a preferred posture: `(weight (1/s), theta*)` with
    /// `theta*` N pairs of active angles (rad).
    pub posture: Option<(f64, Vec<[f64; 2]>)>,
    /// Maximise the manipulability `w` of the pointing task (rad^2/s: the
    /// null-space rate is `weight grad ln w`).
    pub manipulability: f64,
    /// Minimise the joint motion between nodes (1/s: the null-space rate is
    /// `-weight (theta - theta_ref)`).
    pub motion: f64,
    /// Keep the cable tensions below a maximum ([`TensionObjective`];
    /// `None`: off).
    pub tensions: Option<Box<TensionObjective>>,
}

impl Objectives {
    /// Whether any weight is > 0.
    pub fn is_active(&self) -> bool {
        self.joint_limits > 0.0
            || self.manipulability > 0.0
            || self.motion > 0.0
            || self.posture.as_ref().is_some_and(|(w, _)| *w > 0.0)
            || self.tensions.as_ref().is_some_and(|t| t.weight > 0.0)
    }

    /// Checks the weights and the preferred posture against `arm`; errors
    /// name the field (`"objectives.motion must be finite and >= 0, got -1"`).
    pub fn validate(&self, arm: &Arm) -> Result<()> {
        let mut weights = vec![
            ("objectives.joint_limits", self.joint_limits),
            ("objectives.manipulability", self.manipulability),
            ("objectives.motion", self.motion),
        ];
        if let Some((w, theta)) = &self.posture {
            weights.push(("objectives.posture", *w));
            arm.check_theta(theta).map_err(|e| match e {
                Error::ShapeMismatch {
                    expected, actual, ..
                } => Error::ShapeMismatch {
                    field: "objectives.posture_theta".into(),
                    expected,
                    actual,
                },
                Error::NonFinite { index, value, .. } => Error::NonFinite {
                    field: "objectives.posture_theta".into(),
                    index,
                    value,
                },
                other => other,
            })?;
        }
        for (name, w) in weights {
            if !w.is_finite() || w < 0.0 {
                return Err(Error::invalid(name, w, "finite and >= 0"));
            }
        }
        if let Some(t) = &self.tensions {
            t.validate()?;
            if t.model.arm().segments() != arm.segments() {
                return Err(Error::invalid(
                    "objectives.tensions",
                    "a cable model of another arm",
                    "the cable model of the tracked arm",
                ));
            }
        }
        Ok(())
    }
}

/// The value of every objective at one configuration (see the module table).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObjectiveValues {
    /// Mean squared normalised offset from the middle of the joint box
    /// (0: every joint centred, 1: every joint at a limit).
    pub joint_limits: f64,
    /// Rms deviation from the preferred posture (rad; from the straight arm
    /// when no posture is given).
    pub posture: f64,
    /// Manipulability `w` of the pointing task.
    pub manipulability: f64,
    /// Joint motion from the previous node `|theta_i - theta_{i-1}|` (rad;
    /// node 0: from the start pose).
    pub motion: f64,
}

/// Middle and half-width of the joint box of axis k.
#[inline]
fn mid_half(arm: &Arm, k: usize) -> (f64, f64) {
    let l = &arm.segments()[k / 2].limits;
    let (lo, hi) = (l.lower[k % 2], l.upper[k % 2]);
    (0.5 * (lo + hi), 0.5 * (hi - lo))
}

/// The reported joint-limit value: `mean ((theta_k - m_k) / r_k)^2` over the
/// axes with a box of non-zero width.
pub fn joint_limit_value(arm: &Arm, theta: &[f64]) -> f64 {
    let (mut s, mut n) = (0.0, 0);
    for (k, &t) in theta.iter().enumerate() {
        let (m, r) = mid_half(arm, k);
        if r > 0.0 {
            s += ((t - m) / r).powi(2);
            n += 1;
        }
    }
    if n > 0 {
        s / n as f64
    } else {
        0.0
    }
}

/// `grad h` of the joint-limit cost `1/2 sum ((theta_k - m_k) / r_k)^2`
/// (0 for axes with a box of zero width), into `out`.
pub fn joint_limit_gradient(arm: &Arm, theta: &[f64], out: &mut [f64]) {
    for (k, (o, &t)) in out.iter_mut().zip(theta).enumerate() {
        let (m, r) = mid_half(arm, k);
        *o = if r > 0.0 { (t - m) / (r * r) } else { 0.0 };
    }
}

/// Rms of `a - b`.
pub fn rms_difference(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().max(1) as f64;
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n).sqrt()
}

/// Euclidean norm of `a - b`.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Buffers of the manipulability and its gradient for one arm; after
/// [`Manipulability::new`], [`Manipulability::evaluate`] does not allocate.
#[derive(Debug, Clone)]
pub struct Manipulability {
    dof: usize,
    /// Per axis: direction, centre, active index.
    z: Vec<Vector3<f64>>,
    c: Vec<Vector3<f64>>,
    s: Vec<usize>,
    /// Per axis: `z_i x r_i`.
    zr: Vec<Vector3<f64>>,
    /// Columns of A (6 rows) and `y = G^-1 A`.
    a: Vec<Vector6<f64>>,
    y: Vec<Vector6<f64>>,
    /// Angular columns `w_m` (unprojected).
    w: Vec<Vector3<f64>>,
    /// The joint walk's columns, for the value alone.
    cols: Vec<[f64; 6]>,
    /// The active angles' `[s1, c1, s2, c2]` per segment.
    sc: Vec<[f64; 4]>,
}

impl Manipulability {
    /// Buffers for `arm`.
    pub fn new(arm: &Arm) -> Self {
        let axes = arm.axis_count();
        let dof = arm.dof();
        Manipulability {
            dof,
            z: vec![Vector3::zeros(); axes],
            c: vec![Vector3::zeros(); axes],
            s: vec![0; axes],
            zr: vec![Vector3::zeros(); axes],
            a: vec![Vector6::zeros(); dof],
            y: vec![Vector6::zeros(); dof],
            w: vec![Vector3::zeros(); dof],
            cols: vec![[0.0; 6]; dof],
            sc: vec![[0.0; 4]; arm.segment_count()],
        }
    }

    /// The axes of the full chain at `theta` (not checked); returns the end
    /// position and end axis.
    fn walk(&mut self, arm: &Arm, theta: &[[f64; 2]]) -> (Vector3<f64>, Vector3<f64>) {
        // every axis turns two columns of the running rotation
        let mut r = Cols::of(&arm.base().rotation);
        let mut p = arm.base().translation;
        let mut n = 0;
        arm.active_sin_cos_into(theta, &mut self.sc);
        for (i, (seg, &[s1, c1, s2, c2])) in arm
            .segments()
            .iter()
            .zip(&self.sc[..theta.len().min(self.sc.len())])
            .enumerate()
        {
            for j in 0..seg.subsegments {
                // (column, active angle, pitch) of the joint's two axes
                let (first, second) = if j % 2 == 0 {
                    ((1, 2 * i, true), (0, 2 * i + 1, false))
                } else {
                    ((0, 2 * i + 1, false), (1, 2 * i, true))
                };
                for (col, m, pitch) in [first, second] {
                    self.z[n] = r.col(col);
                    self.c[n] = p;
                    self.s[n] = m;
                    n += 1;
                    if pitch {
                        r.turn_y(s1, c1);
                    } else {
                        r.turn_x(s2, c2);
                    }
                }
                p += r.col(2) * seg.link_length;
            }
        }
        (p, r.col(2))
    }

    /// `A`'s angular rows projected across the end axis `a` (the columns
    /// `self.a` hold `[J_v; J_w]` on entry), then `G = A A^T + u u^T` and
    /// `w = sqrt(det G)`.
    fn pointing_gram(&mut self, a: &Vector3<f64>) -> (Matrix6<f64>, f64) {
        let mut g = Matrix6::zeros();
        for col in &mut self.a {
            let w = Vector3::new(col[3], col[4], col[5]);
            let wp = w - a * a.dot(&w);
            for r in 0..3 {
                col[3 + r] = wp[r];
            }
            g += *col * col.transpose();
        }
        let u = Vector6::new(0.0, 0.0, 0.0, a[0], a[1], a[2]);
        g += u * u.transpose();
        (g, g.determinant().max(0.0).sqrt())
    }

    /// The manipulability `w` at `theta` (N pairs, not checked), and, with
    /// `grad`, the gradient of `ln w` (2N values) computed with `G`
    /// regularised by `1e-12 trace(G)` so that it stays finite at a
    /// singularity (`w = 0`, e.g. the straight arm).
    ///
    /// The value alone comes from the real arm's joint Jacobian of
    /// [`Arm::fk_joint_jacobian_into`] (one pass, about a third of the
    /// instructions); with
    /// the gradient, from the axes of the full chain the gradient needs. The
    /// two agree to rounding.
    pub fn evaluate(&mut self, arm: &Arm, theta: &[[f64; 2]], grad: Option<&mut [f64]>) -> f64 {
        let Some(grad) = grad else {
            let f = arm.fk_joint_jacobian_into(theta, &mut self.cols);
            let a = f.z_axis();
            for (am, c) in self.a.iter_mut().zip(&self.cols) {
                *am = Vector6::from_column_slice(c);
            }
            return self.pointing_gram(&a).1;
        };
        let dof = self.dof;
        let (pe, a) = self.walk(arm, theta);
        let axes = self.z.len();
        // columns of the Jacobian
        for m in 0..dof {
            self.a[m] = Vector6::zeros();
            self.w[m] = Vector3::zeros();
        }
        for i in 0..axes {
            let m = self.s[i];
            let v = self.z[i].cross(&(pe - self.c[i]));
            self.zr[i] = v;
            self.w[m] += self.z[i];
            for r in 0..3 {
                self.a[m][r] += v[r];
            }
        }
        for (am, w) in self.a.iter_mut().zip(&self.w) {
            for r in 0..3 {
                am[3 + r] = w[r];
            }
        }
        let (g, value) = self.pointing_gram(&a);
        if !solve_columns(&g, 1e-12 * g.trace(), &self.a, &mut self.y) {
            grad.fill(0.0);
            return value;
        }
        // the linear and angular parts of y_m
        let parts = |y: &Vector6<f64>| {
            (
                Vector3::new(y[0], y[1], y[2]),
                Vector3::new(y[3], y[4], y[5]),
            )
        };
        grad.fill(0.0);
        // (z_j x r_j) . sum_{i <= j} Q_i
        let mut q_sum = Vector3::zeros();
        for j in 0..axes {
            let (yv, _) = parts(&self.y[self.s[j]]);
            q_sum += yv.cross(&self.z[j]);
            grad[self.s[j]] += self.zr[j].dot(&q_sum);
        }
        // z_j . sum_{i > j} P_i
        let mut p_sum = Vector3::zeros();
        for j in (0..axes).rev() {
            let (zj, rj) = (self.z[j], pe - self.c[j]);
            grad[self.s[j]] += zj.dot(&p_sum);
            let (yv, yw) = parts(&self.y[self.s[j]]);
            let pyw = yw - a * a.dot(&yw);
            // z x (r x y_v) + r x (y_v x z) = r (z . y_v) - z (r . y_v)
            p_sum += rj * zj.dot(&yv) - zj * rj.dot(&yv) + zj.cross(&pyw);
        }
        // the change of the projector: dP = -(da a^T + a da^T), da = w_m x a
        let mut v = Vector3::zeros();
        for (y, wk) in self.y.iter().zip(&self.w) {
            let (_, yw) = parts(y);
            v += yw * a.dot(wk) + wk * a.dot(&yw);
        }
        for (gm, wm) in grad.iter_mut().zip(&self.w) {
            *gm -= wm.cross(&a).dot(&v);
        }
        value
    }
}

fused_fn! {
    /// `y_m = (G + eps I)^-1 A_m` for the columns `a` into `y`, by
    /// [`ldl_factor`] compiled for the widest instructions the CPU has;
    /// false if `G + eps I` is not numerically positive definite.
    fn solve_columns(g: &Matrix6<f64>, eps: f64, a: &[Vector6<f64>], y: &mut [Vector6<f64>]) -> bool {
        let lower: [[f64; 6]; 6] = std::array::from_fn(|r| std::array::from_fn(|c| g[(r, c)]));
        let Some(f) = ldl_factor(&lower, eps) else {
            return false;
        };
        for (ym, am) in y.iter_mut().zip(a) {
            let e: [f64; 6] = std::array::from_fn(|r| am[r]);
            *ym = Vector6::from(f.solve(&e));
        }
        true
    }
}

impl Arm {
    /// The manipulability `w` of the pointing task at the active angles
    /// `theta` and its gradient `d w / d theta` (2N values, analytic; see
    /// [`crate::redundancy::objectives`]).
    pub fn manipulability(&self, theta: &[[f64; 2]]) -> Result<(f64, Vec<f64>)> {
        self.check_theta(theta)?;
        let mut m = Manipulability::new(self);
        let mut g = vec![0.0; self.dof()];
        let w = m.evaluate(self, theta, Some(&mut g));
        for v in &mut g {
            *v *= w;
        }
        Ok((w, g))
    }

    /// Every objective's value at `theta` (see [`ObjectiveValues`]), with
    /// `posture` the preferred posture (`None`: the straight arm) and
    /// `previous` the configuration the motion is measured from (`None`: 0).
    pub fn objective_values(
        &self,
        theta: &[[f64; 2]],
        posture: Option<&[[f64; 2]]>,
        previous: Option<&[[f64; 2]]>,
    ) -> Result<ObjectiveValues> {
        self.check_theta(theta)?;
        let flat = theta.as_flattened();
        let zeros = vec![0.0; flat.len()];
        let post = posture.map_or(&zeros[..], |p| p.as_flattened());
        let prev = previous.map_or(&zeros[..], |p| p.as_flattened());
        if post.len() != flat.len() || prev.len() != flat.len() {
            return Err(Error::shape(
                "posture/previous",
                format!("({}, 2)", theta.len()),
                format!("{} / {} values", post.len(), prev.len()),
            ));
        }
        let mut m = Manipulability::new(self);
        Ok(ObjectiveValues {
            joint_limits: joint_limit_value(self, flat),
            posture: rms_difference(flat, post),
            manipulability: m.evaluate(self, theta, None),
            motion: if previous.is_some() {
                distance(flat, prev)
            } else {
                0.0
            },
        })
    }
}
