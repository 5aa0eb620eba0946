//! The kinematic-equivalence arm (paper section III): each segment replaced by
//! a roll `beta_i` and n_i equal bends `alpha_i` (eq. 4), in closed form.

use crate::error::Result;
use crate::frame::{rot_z_sc, wrap_angle, Frame};
use crate::model::Arm;
use nalgebra::{Matrix3, Vector3};

/// Below this value of `n * alpha / 2` the Dirichlet ratio and its derivative
/// are evaluated by their Taylor series instead of the quotient of sines.
const SERIES_BELOW: f64 = 0.05;

/// The trigonometric sums of one equivalent segment with n bends of `alpha`:
/// `sum_{j=1..n} sin(j alpha)`, `sum_{j=1..n} cos(j alpha)` (eq. 5) and, for the
/// Jacobian, `sum_j j cos(j alpha)` and `sum_j j sin(j alpha)`, all in closed
/// form (O(1) in n) and accurate as `alpha -> 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendSums {
    /// `sum_{j=1..n} sin(j alpha)`.
    pub sin_sum: f64,
    /// `sum_{j=1..n} cos(j alpha)`.
    pub cos_sum: f64,
    /// `sum_{j=1..n} j cos(j alpha)` (= d sin_sum / d alpha).
    pub j_cos_sum: f64,
    /// `sum_{j=1..n} j sin(j alpha)` (= -d cos_sum / d alpha).
    pub j_sin_sum: f64,
    /// `sin(n alpha)`.
    pub sin_n: f64,
    /// `cos(n alpha)`.
    pub cos_n: f64,
}

/// `D(x) = sin(n x) / sin(x)` and `D'(x)`, the Dirichlet ratio behind the
/// closed-form sums, with its removable singularity at `x = 0` handled by the
/// Taylor series `n - n(n^2-1)x^2/6 + n(n^2-1)(3n^2-7)x^4/360 - ...`.
#[inline]
fn dirichlet(n: f64, x: f64, sx: f64, cx: f64, snx: f64, cnx: f64) -> (f64, f64) {
    if (n * x).abs() < SERIES_BELOW {
        let n2 = n * n;
        let k = n * (n2 - 1.0);
        let c2 = -k / 6.0;
        let c4 = k * (3.0 * n2 - 7.0) / 360.0;
        let c6 = -k * ((3.0 * n2 - 18.0) * n2 + 31.0) / 15120.0;
        let c8 = k * (((5.0 * n2 - 55.0) * n2 + 239.0) * n2 - 381.0) / 1_814_400.0;
        let x2 = x * x;
        let d = n + x2 * (c2 + x2 * (c4 + x2 * (c6 + x2 * c8)));
        let dd = x * (2.0 * c2 + x2 * (4.0 * c4 + x2 * (6.0 * c6 + x2 * 8.0 * c8)));
        (d, dd)
    } else {
        let d = snx / sx;
        let dd = (n * cnx * sx - snx * cx) / (sx * sx);
        (d, dd)
    }
}

/// The sums of eq. 5 for a segment of `n` bends of `alpha` (closed form).
///
/// With `x = alpha / 2` and `D = sin(n x) / sin(x)`:
/// `sum sin(j alpha) = D sin((n+1) x)`, `sum cos(j alpha) = D cos((n+1) x)`, and
/// `sum j e^{i j alpha} = e^{i (n+1) x} ((n+1) D - i D') / 2`.
pub fn bend_sums(n: usize, alpha: f64) -> BendSums {
    let nf = n as f64;
    // every sum is 2 pi periodic in alpha: wrapping keeps n x finite (and
    // accurate) for huge alpha
    let x = 0.5 * wrap_angle(alpha);
    let (sx, cx) = x.sin_cos();
    let (snx, cnx) = (nf * x).sin_cos();
    // sin, cos of (n+1) x from the two pairs above
    let s1 = snx * cx + cnx * sx;
    let c1 = cnx * cx - snx * sx;
    let (d, dd) = dirichlet(nf, x, sx, cx, snx, cnx);
    BendSums {
        sin_sum: d * s1,
        cos_sum: d * c1,
        j_cos_sum: 0.5 * ((nf + 1.0) * d * c1 + dd * s1),
        j_sin_sum: 0.5 * ((nf + 1.0) * d * s1 - dd * c1),
        sin_n: 2.0 * snx * cnx,
        cos_n: (cnx - snx) * (cnx + snx),
    }
}

/// The transform of one equivalent segment, eq. 5:
/// `T_i = Rot(z, beta) prod_{j=1..n} (Rot(x, alpha) Trans(z, L))`.
///
/// Note: eq. 5 as printed has `+c(beta) s(n alpha)` in row 2, column 3; the
/// product it defines gives `-c(beta) s(n alpha)`, which is what is computed.
#[inline]
pub fn segment_transform(n: usize, link_length: f64, beta: f64, alpha: f64) -> Frame {
    let (sb, cb) = beta.sin_cos();
    segment_transform_sc(n, link_length, sb, cb, &bend_sums(n, alpha))
}

#[inline]
fn segment_transform_sc(_n: usize, l: f64, sb: f64, cb: f64, s: &BendSums) -> Frame {
    let (sn, cn) = (s.sin_n, s.cos_n);
    Frame {
        rotation: Matrix3::new(cb, -sb * cn, sb * sn, sb, cb * cn, -cb * sn, 0.0, sn, cn),
        translation: Vector3::new(sb * s.sin_sum * l, -cb * s.sin_sum * l, s.cos_sum * l),
    }
}

impl Arm {
    /// Forward kinematics of the equivalent arm, eq. 6: `T_E = base T_1 ... T_N`
    /// from `q = [beta_1, alpha_1, ..., beta_N, alpha_N]` (rad). 2N products.
    pub fn fk(&self, q: &[f64]) -> Result<Frame> {
        self.check_q(q)?;
        Ok(self.fk_unchecked(q))
    }

    /// [`Arm::fk`] without the input checks (`q.len() == 2N` is still required).
    #[inline]
    pub fn fk_unchecked(&self, q: &[f64]) -> Frame {
        let mut f = *self.base();
        for (seg, qi) in self.segments().iter().zip(q.chunks_exact(2)) {
            let t = segment_transform(seg.subsegments, seg.link_length, qi[0], qi[1]);
            f = f.compose(&t);
        }
        f
    }

    /// The base and every segment-end frame of the equivalent arm (N + 1 frames).
    pub fn segment_frames(&self, q: &[f64]) -> Result<Vec<Frame>> {
        self.check_q(q)?;
        let mut out = Vec::with_capacity(self.segment_count() + 1);
        let mut f = *self.base();
        out.push(f);
        for (seg, qi) in self.segments().iter().zip(q.chunks_exact(2)) {
            f = f.compose(&segment_transform(
                seg.subsegments,
                seg.link_length,
                qi[0],
                qi[1],
            ));
            out.push(f);
        }
        Ok(out)
    }

    /// The 6 x 2N Jacobian of the equivalent arm (eqs. 7-12): column `2i` is
    /// `d/d beta_i`, column `2i+1` is `d/d alpha_i`; rows 0-2 the linear velocity
    /// of the end point, rows 3-5 the angular velocity, both in the world frame.
    ///
    /// Analytic: the roll axis of segment i is the z-axis of frame i-1; its n
    /// bend axes are parallel (`u = R_{i-1} Rot(z, beta_i) x`), so the bend
    /// column is `[n u x (p_E - p_i) + L R' (0, -sum j cos, -sum j sin); n u]`.
    pub fn jacobian(&self, q: &[f64]) -> Result<Vec<[f64; 6]>> {
        self.check_q(q)?;
        let mut cols = vec![[0.0; 6]; self.dof()];
        self.jacobian_into(q, &mut cols);
        Ok(cols)
    }

    /// [`Arm::jacobian`] into a caller-provided buffer of 2N columns, no checks.
    ///
    /// One pass, no allocation: every column's linear part is `w x p_E + c`
    /// with `w` its angular part, so `c` is stored on the way out and `w x p_E`
    /// added once the end point is known.
    pub fn jacobian_into(&self, q: &[f64], cols: &mut [[f64; 6]]) {
        let mut f = *self.base();
        for (i, (seg, qi)) in self.segments().iter().zip(q.chunks_exact(2)).enumerate() {
            let (sb, cb) = qi[0].sin_cos();
            let s = bend_sums(seg.subsegments, qi[1]);
            // roll axis: z of frame i-1 through its origin
            let z = f.z_axis();
            let c_beta = -z.cross(&f.translation);
            let r_beta = f.rotation * rot_z_sc(sb, cb);
            f = f.compose(&segment_transform_sc(
                seg.subsegments,
                seg.link_length,
                sb,
                cb,
                &s,
            ));
            // n parallel bend axes u; their moment about the segment end
            let un = r_beta.column(0) * seg.subsegments as f64;
            let c_alpha = r_beta * Vector3::new(0.0, -s.j_cos_sum, -s.j_sin_sum) * seg.link_length
                - un.cross(&f.translation);
            cols[2 * i] = [c_beta[0], c_beta[1], c_beta[2], z[0], z[1], z[2]];
            cols[2 * i + 1] = [c_alpha[0], c_alpha[1], c_alpha[2], un[0], un[1], un[2]];
        }
        let pe = f.translation;
        for col in cols.iter_mut() {
            let w = Vector3::new(col[3], col[4], col[5]);
            let v = w.cross(&pe);
            col[0] += v[0];
            col[1] += v[1];
            col[2] += v[2];
        }
    }
}
