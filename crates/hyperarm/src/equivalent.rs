//! The kinematic-equivalence arm (paper section III): each segment replaced by
//! a roll `beta_i` and n_i equal bends `alpha_i` (eq. 4), in closed form.

use crate::error::Result;
use crate::frame::{sin_cos, wrap_angle, Frame};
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
        // one division: D' = (n cos(nx) - D cos x) / sin x
        let inv = 1.0 / sx;
        let d = snx * inv;
        let dd = (n * cnx - d * cx) * inv;
        (d, dd)
    }
}

/// Up to this many bends per segment `sin, cos (n alpha / 2)` come from the
/// one sin/cos pair of `alpha / 2` by binary powering; beyond it from a
/// second sin/cos pair.
const POWER_UP_TO: usize = 32;

/// The sums of eq. 5 for a segment of `n` bends of `alpha` (closed form).
///
/// With `x = alpha / 2` and `D = sin(n x) / sin(x)`:
/// `sum sin(j alpha) = D sin((n+1) x)`, `sum cos(j alpha) = D cos((n+1) x)`, and
/// `sum j e^{i j alpha} = e^{i (n+1) x} ((n+1) D - i D') / 2`.
///
/// One sin/cos pair (of `x`) per call for n up to 32: `e^{i n x}` is its n-th
/// power (at most 2 log2(n) complex products); two pairs beyond.
pub fn bend_sums(n: usize, alpha: f64) -> BendSums {
    sums::<true>(n, alpha)
}

/// [`bend_sums`]; the `j`-weighted sums (Jacobian only) are left at 0 when
/// `DERIV` is false.
#[inline(always)]
fn sums<const DERIV: bool>(n: usize, alpha: f64) -> BendSums {
    let nf = n as f64;
    // every sum is 2 pi periodic in alpha: wrapping keeps n x finite (and
    // accurate) for huge alpha
    let x = 0.5 * wrap_angle(alpha);
    let (sx, cx) = sin_cos(x);
    let (snx, cnx) = if n <= POWER_UP_TO {
        // e^{i n x} by binary powering of e^{i x}: at most 2 log2(n) complex
        // products, error growing like n ulp (a three-term Chebyshev
        // recurrence would be cheaper but its error grows like n^2 ulp)
        let (mut rs, mut rc) = (0.0, 1.0);
        let (mut bs, mut bc) = (sx, cx);
        let mut k = n;
        loop {
            if k & 1 == 1 {
                let t = rc * bc - rs * bs;
                rs = rs * bc + rc * bs;
                rc = t;
            }
            k >>= 1;
            if k == 0 {
                break;
            }
            let t = (bc - bs) * (bc + bs);
            bs = 2.0 * bs * bc;
            bc = t;
        }
        (rs, rc)
    } else {
        sin_cos(nf * x)
    };
    let (d, dd) = dirichlet(nf, x, sx, cx, snx, cnx);
    // sin, cos of (n+1) x from the two pairs above
    let s1 = snx * cx + cnx * sx;
    let c1 = cnx * cx - snx * sx;
    let (j_cos_sum, j_sin_sum) = if DERIV {
        (
            0.5 * ((nf + 1.0) * d * c1 + dd * s1),
            0.5 * ((nf + 1.0) * d * s1 - dd * c1),
        )
    } else {
        (0.0, 0.0)
    };
    BendSums {
        sin_sum: d * s1,
        cos_sum: d * c1,
        j_cos_sum,
        j_sin_sum,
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
    let (sb, cb) = sin_cos(beta);
    segment_transform_sc(link_length, sb, cb, &sums::<false>(n, alpha))
}

#[inline]
fn segment_transform_sc(l: f64, sb: f64, cb: f64, s: &BendSums) -> Frame {
    let (sn, cn) = (s.sin_n, s.cos_n);
    Frame {
        rotation: Matrix3::new(cb, -sb * cn, sb * sn, sb, cb * cn, -cb * sn, 0.0, sn, cn),
        translation: Vector3::new(sb * s.sin_sum * l, -cb * s.sin_sum * l, s.cos_sum * l),
    }
}

/// `f <- f * T_i` for the segment of eq. 5 without forming `T_i`: the
/// rotation `Rot(z, beta) Rot(x, n alpha)` applied as two column rotations
/// (24 products instead of 27 for the matrix product and 9 for `T_i`), the
/// translation `L Rz(beta) (0, -sum sin, sum cos)` as 6 products.
///
/// Returns `f.rotation * Rot(z, beta)` (its columns 0 and 1; column 2 is the
/// one of `f` before the call), which the Jacobian needs.
#[inline(always)]
fn apply_segment(f: &mut Frame, l: f64, sb: f64, cb: f64, s: &BendSums) -> [Vector3<f64>; 2] {
    let r = &mut f.rotation;
    let (f0, f1, f2) = (
        r.column(0).into_owned(),
        r.column(1).into_owned(),
        r.column(2).into_owned(),
    );
    // G = R Rz(beta)
    let g0 = f0 * cb + f1 * sb;
    let g1 = f1 * cb - f0 * sb;
    f.translation += (f2 * s.cos_sum - g1 * s.sin_sum) * l;
    // R' = G Rx(n alpha)
    let (sn, cn) = (s.sin_n, s.cos_n);
    r.set_column(0, &g0);
    r.set_column(1, &(g1 * cn + f2 * sn));
    r.set_column(2, &(f2 * cn - g1 * sn));
    [g0, g1]
}

impl Arm {
    /// [`Arm::check_q`] without building its message unless `q` is bad (the
    /// message is formatted, so the check would allocate on every call).
    #[inline]
    pub(crate) fn check_q_fast(&self, q: &[f64]) -> Result<()> {
        if q.len() == self.dof() && q.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            self.check_q(q)
        }
    }

    /// Forward kinematics of the equivalent arm, eq. 6: `T_E = base T_1 ... T_N`
    /// from `q = [beta_1, alpha_1, ..., beta_N, alpha_N]` (rad). 2N products.
    pub fn fk(&self, q: &[f64]) -> Result<Frame> {
        self.check_q_fast(q)?;
        Ok(self.fk_unchecked(q))
    }

    /// [`Arm::fk`] without the input checks (`q.len() == 2N` is still required).
    #[inline]
    pub fn fk_unchecked(&self, q: &[f64]) -> Frame {
        let mut f = *self.base();
        for (seg, qi) in self.segments().iter().zip(q.chunks_exact(2)) {
            let (sb, cb) = sin_cos(qi[0]);
            let s = sums::<false>(seg.subsegments, qi[1]);
            apply_segment(&mut f, seg.link_length, sb, cb, &s);
        }
        f
    }

    /// The base and every segment-end frame of the equivalent arm (N + 1 frames).
    pub fn segment_frames(&self, q: &[f64]) -> Result<Vec<Frame>> {
        self.check_q_fast(q)?;
        let mut out = Vec::with_capacity(self.segment_count() + 1);
        let mut f = *self.base();
        out.push(f);
        for (seg, qi) in self.segments().iter().zip(q.chunks_exact(2)) {
            let (sb, cb) = sin_cos(qi[0]);
            let s = sums::<false>(seg.subsegments, qi[1]);
            apply_segment(&mut f, seg.link_length, sb, cb, &s);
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
        self.check_q_fast(q)?;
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
        self.fk_jacobian_into(q, cols);
    }

    /// [`Arm::fk_unchecked`] and [`Arm::jacobian_into`] in the one pass they
    /// share (eqs. 6-12): returns the end frame and writes the 2N columns.
    pub fn fk_jacobian_into(&self, q: &[f64], cols: &mut [[f64; 6]]) -> Frame {
        let mut f = *self.base();
        for (i, (seg, qi)) in self.segments().iter().zip(q.chunks_exact(2)).enumerate() {
            let (sb, cb) = sin_cos(qi[0]);
            let s = sums::<true>(seg.subsegments, qi[1]);
            // roll axis: z of frame i-1 through its origin
            let z = f.rotation.column(2).into_owned();
            let c_beta = -z.cross(&f.translation);
            let [u, v] = apply_segment(&mut f, seg.link_length, sb, cb, &s);
            // n parallel bend axes u (the x-axis of R_{i-1} Rz(beta)); their
            // moment about the segment end
            let un = u * seg.subsegments as f64;
            let c_alpha =
                (v * -s.j_cos_sum - z * s.j_sin_sum) * seg.link_length - un.cross(&f.translation);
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
        f
    }
}
