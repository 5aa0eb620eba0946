//! Rigid frames (rotation + translation), the elementary rotations of the
//! paper, and the deviation between two directions (eqs. 15-16).

use crate::math::simd::{turn_x, turn_y};
use crate::math::trig::atan2;
use nalgebra::{Matrix3, Matrix4, Vector3};
use std::f64::consts::PI;

/// A rigid transform: `x_parent = rotation * x_child + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Orientation of the child frame in the parent frame.
    pub rotation: Matrix3<f64>,
    /// Origin of the child frame in the parent frame (m).
    pub translation: Vector3<f64>,
}

impl Default for Frame {
    fn default() -> Self {
        Self::identity()
    }
}

impl Frame {
    /// The identity transform.
    pub fn identity() -> Self {
        Frame {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A frame from a rotation and a translation.
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Frame {
            rotation,
            translation,
        }
    }

    /// `self * other`.
    #[inline]
    pub fn compose(&self, other: &Frame) -> Frame {
        Frame {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Frame {
        let rt = self.rotation.transpose();
        Frame {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// The z-axis of the frame (the direction vector `a` of the paper).
    #[inline]
    pub fn z_axis(&self) -> Vector3<f64> {
        self.rotation.column(2).into_owned()
    }

    /// The 4x4 homogeneous matrix.
    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// A frame from a 4x4 homogeneous matrix given row by row (no checks).
    pub fn from_rows(m: &[[f64; 4]; 4]) -> Frame {
        Frame {
            rotation: Matrix3::new(
                m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
            ),
            translation: Vector3::new(m[0][3], m[1][3], m[2][3]),
        }
    }

    /// The 4x4 homogeneous matrix, row by row.
    pub fn to_rows(&self) -> [[f64; 4]; 4] {
        let r = &self.rotation;
        let p = &self.translation;
        [
            [r[(0, 0)], r[(0, 1)], r[(0, 2)], p[0]],
            [r[(1, 0)], r[(1, 1)], r[(1, 2)], p[1]],
            [r[(2, 0)], r[(2, 1)], r[(2, 2)], p[2]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }
}

/// `Rot(x, angle)` from its sine and cosine.
#[inline]
pub fn rot_x_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// `Rot(y, angle)` from its sine and cosine.
#[inline]
pub fn rot_y_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// `Rot(z, angle)` from its sine and cosine.
#[inline]
pub fn rot_z_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `Rot(x, angle)`.
pub fn rot_x(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    rot_x_sc(s, c)
}

/// `Rot(y, angle)`.
pub fn rot_y(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    rot_y_sc(s, c)
}

/// `Rot(z, angle)`.
pub fn rot_z(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    rot_z_sc(s, c)
}

/// A unit vector perpendicular to the unit vector `a`, chosen
/// deterministically: `a x e_k / |a x e_k|` with `e_k` the world axis least
/// aligned with `a` (the first one on ties). For `a = +z` it is `+y`.
pub fn perpendicular_axis(a: &Vector3<f64>) -> Vector3<f64> {
    let m = a.map(f64::abs);
    let k = if m[0] <= m[1] && m[0] <= m[2] {
        0
    } else if m[1] <= m[2] {
        1
    } else {
        2
    };
    let mut e = Vector3::zeros();
    e[k] = 1.0;
    let c = a.cross(&e);
    let n = c.norm();
    if n > 0.0 {
        c / n
    } else {
        Vector3::y()
    }
}

/// Eqs. 15-16: the direction deviation `dO = (a_e x a_t) / |a_e x a_t| phi`
/// and the angle `phi` between the unit vectors `a_e` and `a_t`.
///
/// `phi = atan2(|a_e x a_t|, a_e . a_t)`, which is accurate near 0 and pi
/// (eq. 16's `acos` is not). At `phi = 0` the deviation is zero. When the cross
/// product vanishes with `a_e . a_t < 0` (`phi = pi`, opposite directions),
/// every axis perpendicular to `a_e` turns `a_e` onto `a_t`:
/// [`perpendicular_axis`]`(a_e)` is used. Never NaN for finite input; `phi`
/// is [`angle_between`]`(a_e, a_t)` in every case.
pub fn orientation_deviation(a_e: &Vector3<f64>, a_t: &Vector3<f64>) -> (Vector3<f64>, f64) {
    (direction_deviation(a_e, a_t), angle_between(a_e, a_t))
}

/// The vector `dO` of [`orientation_deviation`] alone (what the tracking
/// step needs; its angle is the step's error, computed only when asked for).
///
/// Below 2^-9 rad (`tan^2 phi < 2^-18`, `a_e . a_t > 0`), `phi / |a_e x
/// a_t|` is `atan(t) / (t d)` with `t = tan phi = s / d`: the odd series of
/// atan to `t^5` over `t d`, whose first term left out (`t^6 / 7`, relative)
/// is below 2^-56, so neither the square root nor atan2 is needed.
pub fn direction_deviation(a_e: &Vector3<f64>, a_t: &Vector3<f64>) -> Vector3<f64> {
    const SMALL_TAN2: f64 = 1.0 / 262_144.0; // 2^-18
    let c = a_e.cross(a_t);
    let n2 = c.norm_squared();
    let d = a_e.dot(a_t);
    if d > 0.0 && n2 < SMALL_TAN2 * (d * d) {
        let r = 1.0 / d;
        let z = n2 * (r * r);
        return c * (r * (1.0 + z * (z * 0.2 - 1.0 / 3.0)));
    }
    let s = n2.sqrt();
    if s > 1e-300 && s.is_finite() {
        c * (atan2(s, d) / s)
    } else if d < 0.0 {
        perpendicular_axis(a_e) * PI
    } else {
        Vector3::zeros()
    }
}

/// The angle between two unit vectors (rad), `atan2(|a x b|, a . b)`.
pub fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    atan2(a.cross(b).norm(), a.dot(b))
}

/// A rotation as its three columns, for turning columns in place (the
/// column turns of the kernels, [`crate::math::simd::turn_x`] and
/// [`crate::math::simd::turn_y`]).
#[derive(Clone, Copy)]
pub(crate) struct Cols([[f64; 3]; 3]);

impl Cols {
    #[inline(always)]
    pub(crate) fn of(m: &Matrix3<f64>) -> Self {
        Cols(std::array::from_fn(|k| m.column(k).into_owned().into()))
    }

    #[inline(always)]
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        let [a, b, c] = self.0;
        Matrix3::new(a[0], b[0], c[0], a[1], b[1], c[1], a[2], b[2], c[2])
    }

    /// Column `k`.
    #[inline(always)]
    pub(crate) fn col(&self, k: usize) -> Vector3<f64> {
        self.0[k].into()
    }

    /// `R <- R R_j(a) R_j(b)` for joint `j` of a segment, its two axes' sines
    /// and cosines in chain order: y then x for even `j`, x then y for odd.
    #[inline(always)]
    pub(crate) fn turn_joint(&mut self, j: usize, a: (f64, f64), b: (f64, f64)) {
        if j.is_multiple_of(2) {
            self.turn_y(a.0, a.1);
            self.turn_x(b.0, b.1);
        } else {
            self.turn_x(a.0, a.1);
            self.turn_y(b.0, b.1);
        }
    }

    /// `R <- R Rot(y, angle)` from its sine and cosine.
    #[inline(always)]
    pub(crate) fn turn_y(&mut self, s: f64, c: f64) {
        turn_y(&mut self.0, s, c);
    }

    /// `R <- R Rot(x, angle)` from its sine and cosine.
    #[inline(always)]
    pub(crate) fn turn_x(&mut self, s: f64, c: f64) {
        turn_x(&mut self.0, s, c);
    }
}
