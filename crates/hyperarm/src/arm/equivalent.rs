//! The kinematic-equivalence arm (paper section III): each segment replaced by
//! a roll `beta_i` and n_i equal bends `alpha_i` (eq. 4), in closed form.

use super::pose::{add_end_moments, add_lane_end_moments, store_lane_columns, Pose};
use crate::arm::model::{equal_run, Arm};
use crate::error::{check_finite, Error, Result};
use crate::frame::Frame;
use crate::math::simd::{lin, lin_sub, simd_kernel, strided, Lanes, PassLanes, Vec3};
use crate::math::trig::{sin_cos, wrap_angle};
use nalgebra::{Matrix3, Vector3};

/// Below this value of `n * alpha / 2` the Dirichlet ratio and its derivative
/// are evaluated by their Taylor series instead of the quotient of sines.
const SERIES_BELOW: f64 = 0.05;

/// The trigonometric sums of one equivalent segment with n bends of `alpha`:
/// `sum_{j=1..n} sin(j alpha)`, `sum_{j=1..n} cos(j alpha)` (eq. 5) and, for the
/// Jacobian, `sum_j j cos(j alpha)` and `sum_j j sin(j alpha)`, all in closed
/// form (O(1) in n) and accurate as `alpha -> 0`; one segment (`f64`) or
/// several in SIMD lanes (internal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendSums<T = f64> {
    /// `sum_{j=1..n} sin(j alpha)`.
    pub sin_sum: T,
    /// `sum_{j=1..n} cos(j alpha)`.
    pub cos_sum: T,
    /// `sum_{j=1..n} j cos(j alpha)` (= d sin_sum / d alpha).
    pub j_cos_sum: T,
    /// `sum_{j=1..n} j sin(j alpha)` (= -d cos_sum / d alpha).
    pub j_sin_sum: T,
    /// `sin(n alpha)`.
    pub sin_n: T,
    /// `cos(n alpha)`.
    pub cos_n: T,
}

/// `D(x) = sin(n x) / sin(x)` and `D'(x)`, the Dirichlet ratio behind the
/// closed-form sums, with its removable singularity at `x = 0` handled by the
/// Taylor series `n - n(n^2-1)x^2/6 + n(n^2-1)(3n^2-7)x^4/360 - ...`.
#[inline(always)]
fn dirichlet<T: Lanes>(n: f64, x: T, sx: T, cx: T, snx: T, cnx: T) -> (T, T) {
    let small = (T::splat(n) * x).abs().lt(T::splat(SERIES_BELOW));
    if T::all(small) {
        dirichlet_series(n, x)
    } else if !T::any(small) {
        dirichlet_quotient(n, sx, cx, snx, cnx)
    } else {
        let (d1, dd1) = dirichlet_series(n, x);
        let (d2, dd2) = dirichlet_quotient(n, sx, cx, snx, cnx);
        (T::select(small, d1, d2), T::select(small, dd1, dd2))
    }
}

/// [`dirichlet`] near `x = 0`: the series to `x^8`.
#[inline(always)]
fn dirichlet_series<T: Lanes>(n: f64, x: T) -> (T, T) {
    let k = T::splat;
    let n2 = n * n;
    let k1 = n * (n2 - 1.0);
    let c2 = -k1 / 6.0;
    let c4 = k1 * (3.0 * n2 - 7.0) / 360.0;
    let c6 = -k1 * ((3.0 * n2 - 18.0) * n2 + 31.0) / 15120.0;
    let c8 = k1 * (((5.0 * n2 - 55.0) * n2 + 239.0) * n2 - 381.0) / 1_814_400.0;
    let x2 = x * x;
    let d = k(n) + x2 * (k(c2) + x2 * (k(c4) + x2 * (k(c6) + x2 * k(c8))));
    let dd = x * (k(2.0 * c2) + x2 * (k(4.0 * c4) + x2 * (k(6.0 * c6) + x2 * k(8.0) * k(c8))));
    (d, dd)
}

/// [`dirichlet`] away from `x = 0`, with one division:
/// `D' = (n cos(nx) - D cos x) / sin x`.
#[inline(always)]
fn dirichlet_quotient<T: Lanes>(n: f64, sx: T, cx: T, snx: T, cnx: T) -> (T, T) {
    let inv = T::splat(1.0) / sx;
    let d = snx * inv;
    let dd = (T::splat(n) * cnx - d * cx) * inv;
    (d, dd)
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
    sums::<f64, true>(n, alpha)
}

/// [`bend_sums`]; the `j`-weighted sums (Jacobian only) are left at 0 when
/// `DERIV` is false.
#[inline(always)]
fn sums<T: Lanes, const DERIV: bool>(n: usize, alpha: T) -> BendSums<T> {
    use std::f64::consts::PI;
    let k = T::splat;
    let nf = n as f64;
    // every sum is 2 pi periodic in alpha: wrapping keeps n x finite (and
    // accurate) for huge alpha
    let in_range = T::and(k(-PI).lt(alpha), alpha.le(k(PI)));
    let alpha = if T::all(in_range) {
        alpha
    } else {
        alpha.map(wrap_angle)
    };
    let x = k(0.5) * alpha;
    let (sx, cx) = x.sin_cos();
    let (snx, cnx) = if n <= POWER_UP_TO {
        // e^{i n x} by binary powering of e^{i x}: at most 2 log2(n) complex
        // products, error growing like n ulp (a three-term Chebyshev
        // recurrence would be cheaper but its error grows like n^2 ulp)
        let (mut rs, mut rc) = (k(0.0), k(1.0));
        let (mut bs, mut bc) = (sx, cx);
        let mut m = n;
        loop {
            if m & 1 == 1 {
                let t = rc * bc - rs * bs;
                rs = rs * bc + rc * bs;
                rc = t;
            }
            m >>= 1;
            if m == 0 {
                break;
            }
            let t = (bc - bs) * (bc + bs);
            bs = k(2.0) * bs * bc;
            bc = t;
        }
        (rs, rc)
    } else {
        (k(nf) * x).sin_cos()
    };
    let (d, dd) = dirichlet(nf, x, sx, cx, snx, cnx);
    // sin, cos of (n+1) x from the two pairs above
    let s1 = snx * cx + cnx * sx;
    let c1 = cnx * cx - snx * sx;
    let (j_cos_sum, j_sin_sum) = if DERIV {
        (
            k(0.5) * (k(nf + 1.0) * d * c1 + dd * s1),
            k(0.5) * (k(nf + 1.0) * d * s1 - dd * c1),
        )
    } else {
        (k(0.0), k(0.0))
    };
    BendSums {
        sin_sum: d * s1,
        cos_sum: d * c1,
        j_cos_sum,
        j_sin_sum,
        sin_n: k(2.0) * snx * cnx,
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
    segment_transform_sc(link_length, sb, cb, &sums::<f64, false>(n, alpha))
}

#[inline]
fn segment_transform_sc(l: f64, sb: f64, cb: f64, s: &BendSums) -> Frame {
    let (sn, cn) = (s.sin_n, s.cos_n);
    Frame {
        rotation: Matrix3::new(cb, -sb * cn, sb * sn, sb, cb * cn, -cb * sn, 0.0, sn, cn),
        translation: Vector3::new(sb * s.sin_sum * l, -cb * s.sin_sum * l, s.cos_sum * l),
    }
}

/// The number of terms a segment contributes to eqs. 6-12 ([`terms`]).
const TERMS: usize = 8;

/// What a segment contributes to eqs. 6-12: `sin beta`, `cos beta` and the
/// sums of its bends, as the values of a [`PassLanes`].
#[inline(always)]
fn terms<T: Copy>(sb: T, cb: T, s: &BendSums<T>) -> [T; TERMS] {
    [
        sb,
        cb,
        s.sin_sum,
        s.cos_sum,
        s.j_cos_sum,
        s.j_sin_sum,
        s.sin_n,
        s.cos_n,
    ]
}

/// [`terms`] back to `(sin beta, cos beta, sums)`.
#[inline(always)]
fn of_terms(
    [sb, cb, sin_sum, cos_sum, j_cos_sum, j_sin_sum, sin_n, cos_n]: [f64; TERMS],
) -> (f64, f64, BendSums) {
    let sums = BendSums {
        sin_sum,
        cos_sum,
        j_cos_sum,
        j_sin_sum,
        sin_n,
        cos_n,
    };
    (sb, cb, sums)
}

/// `f <- f * T_i` for the segment of eq. 5 without forming `T_i`: the
/// rotation `Rot(z, beta) Rot(x, n alpha)` applied as two column rotations
/// (24 products instead of 27 for the matrix product and 9 for `T_i`), the
/// translation `L Rz(beta) (0, -sum sin, sum cos)` as 6 products.
///
/// Returns `f.rotation * Rot(z, beta)` (its columns 0 and 1; column 2 is the
/// one of `f` before the call), which the Jacobian needs.
#[inline(always)]
fn apply_segment<W: Vec3>(
    f: &mut Pose<W>,
    l: W::S,
    sb: W::S,
    cb: W::S,
    s: &BendSums<W::S>,
) -> [W; 2] {
    let [f0, f1, f2] = f.r;
    // G = R Rz(beta)
    let g0 = lin(f0, cb, f1, sb);
    let g1 = lin_sub(f1, cb, f0, sb);
    let dp = lin_sub(f2, s.cos_sum, g1, s.sin_sum);
    f.p = f.p.add(dp.scale(l));
    // R' = G Rx(n alpha)
    let (sn, cn) = (s.sin_n, s.cos_n);
    f.r = [g0, lin(g1, cn, f2, sn), lin_sub(f2, cn, g1, sn)];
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

    simd_kernel! {
        /// [`Arm::fk`] without the input checks (`q.len() == 2N` is still required).
        #[inline]
        pub fn fk_unchecked(&self, q: &[f64]) -> Frame = fk_terms;
    }

    /// Eq. 6 from the terms of [`Arm::segment_terms`].
    #[inline(always)]
    fn fk_terms<V: Lanes>(&self, q: &[f64]) -> Frame {
        let mut f = Pose::<V::Packed3>::splat(self.base());
        let segs = self.segments();
        let mut t = PassLanes::<TERMS>::ZERO;
        let mut i = 0;
        while i < segs.len() {
            let m = self.segment_terms::<false, V>(q, i, &mut t);
            for (j, seg) in segs[i..i + m].iter().enumerate() {
                let (sb, cb, s) = of_terms(t.lane(j));
                apply_segment(&mut f, seg.link_length, sb, cb, &s);
            }
            i += m;
        }
        f.frame()
    }

    /// The terms of segment `i` and of up to `V::LANES - 1` more after it
    /// that have as many bends, from one pass in `V` lanes, into `out`;
    /// returns how many (`q.len() >= 2N`). Bit for bit the scalar terms.
    #[inline(always)]
    fn segment_terms<const DERIV: bool, V: Lanes>(
        &self,
        q: &[f64],
        i: usize,
        out: &mut PassLanes<TERMS>,
    ) -> usize {
        let segs = self.segments();
        let (n, m) = (segs[i].subsegments, equal_run(segs, i, V::LANES));
        if m == 1 {
            // one segment: the scalar kernels (which skip the reduction of
            // small angles)
            let (sb, cb) = sin_cos(q[2 * i]);
            out.store(terms(sb, cb, &sums::<f64, DERIV>(n, q[2 * i + 1])));
            return 1;
        }
        // lanes j < m hold segments i + j, the others repeat segment i
        let (beta, alpha) = V::from_pairs(&q[2 * i..2 * (i + m)]);
        let (sb, cb) = beta.sin_cos();
        out.store(terms(sb, cb, &sums::<V, DERIV>(n, alpha)));
        m
    }

    /// Eq. 6 over [`Lanes`] lanes, lane j the configuration at `q[j * dof..]`.
    #[inline(always)]
    fn fk_pose<T: Lanes>(&self, q: &[f64], dof: usize) -> Pose<[T; 3]> {
        let mut f = Pose::splat(self.base());
        for (i, seg) in self.segments().iter().enumerate() {
            let (sb, cb) = strided::<T>(q, dof, 2 * i).sin_cos();
            let s = sums::<T, false>(seg.subsegments, strided(q, dof, 2 * i + 1));
            apply_segment(&mut f, T::splat(seg.link_length), sb, cb, &s);
        }
        f
    }

    /// [`Arm::fk`] of many configurations: `q` holds `out.len()`
    /// configurations of 2N values one after the other, `out` gets their end
    /// frames. Eight configurations at a time in AVX-512 lanes, or four in
    /// AVX2 lanes, where the CPU has them; each lane gives the single call's
    /// numbers bit for bit.
    pub fn fk_many(&self, q: &[f64], out: &mut [Frame]) -> Result<()> {
        self.check_batch("q", q, out.len())?;
        self.fk_many_unchecked(q, out);
        Ok(())
    }

    /// How many configurations `columns` batch Jacobian columns hold (2N
    /// each), or the error of a batch entry point.
    pub(crate) fn batch_columns(&self, columns: usize) -> Result<usize> {
        let dof = self.dof();
        if !columns.is_multiple_of(dof) {
            return Err(Error::shape(
                "cols",
                format!("a multiple of 2N = {dof} columns"),
                format!("{columns}"),
            ));
        }
        Ok(columns / dof)
    }

    /// The checks of the batch entry points: `values` (the argument `name`,
    /// `q` or the active pairs `theta` flattened) holds `k` configurations
    /// of 2N finite values.
    pub(crate) fn check_batch(&self, name: &str, values: &[f64], k: usize) -> Result<()> {
        let dof = self.dof();
        if values.len() != k * dof {
            return Err(Error::shape(
                name,
                format!("{} values ({k} configurations of 2N = {dof})", k * dof),
                format!("{}", values.len()),
            ));
        }
        check_finite(name, values)
    }

    simd_kernel! {
        /// [`Arm::fk_many`] without the checks (`q.len() == out.len() * 2N` is
        /// still required: configurations beyond it are left out).
        pub fn fk_many_unchecked(&self, q: &[f64], out: &mut [Frame]) = fk_many_lanes;
    }

    /// [`Arm::fk_many_unchecked`] `V::LANES` configurations at a time, the
    /// last `k mod V::LANES` by the single call.
    #[inline(always)]
    fn fk_many_lanes<V: Lanes>(&self, q: &[f64], out: &mut [Frame]) {
        let dof = self.dof();
        let mut blocks = out.chunks_exact_mut(V::LANES);
        let mut qs = q.chunks_exact(dof * V::LANES);
        for (o, qb) in (&mut blocks).zip(&mut qs) {
            self.fk_pose::<V>(qb, dof).frames_into(o);
        }
        let rest = qs.remainder().chunks_exact(dof);
        for (o, qi) in blocks.into_remainder().iter_mut().zip(rest) {
            *o = self.fk_unchecked(qi);
        }
    }

    /// The base and every segment-end frame of the equivalent arm (N + 1 frames).
    pub fn segment_frames(&self, q: &[f64]) -> Result<Vec<Frame>> {
        self.check_q_fast(q)?;
        let mut out = Vec::with_capacity(self.segment_count() + 1);
        let mut f = Pose::<[f64; 3]>::splat(self.base());
        out.push(f.frame());
        for (seg, qi) in self.segments().iter().zip(q.chunks_exact(2)) {
            let (sb, cb) = sin_cos(qi[0]);
            let s = sums::<f64, false>(seg.subsegments, qi[1]);
            apply_segment(&mut f, seg.link_length, sb, cb, &s);
            out.push(f.frame());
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

    simd_kernel! {
        /// [`Arm::fk_unchecked`] and [`Arm::jacobian_into`] in the one pass they
        /// share (eqs. 6-12): returns the end frame and writes the 2N columns.
        pub fn fk_jacobian_into(&self, q: &[f64], cols: &mut [[f64; 6]]) -> Frame = fk_jacobian_terms;
    }

    /// Eqs. 6-12 from the terms of [`Arm::segment_terms`].
    #[inline(always)]
    fn fk_jacobian_terms<V: Lanes>(&self, q: &[f64], cols: &mut [[f64; 6]]) -> Frame {
        let mut f = Pose::<V::Packed3>::splat(self.base());
        let segs = self.segments();
        let mut t = PassLanes::<TERMS>::ZERO;
        let mut i0 = 0;
        while i0 < segs.len() {
            let m = self.segment_terms::<true, V>(q, i0, &mut t);
            for j in 0..m {
                let (l, n) = (segs[i0 + j].link_length, segs[i0 + j].subsegments as f64);
                let (sb, cb, s) = of_terms(t.lane(j));
                let i = i0 + j;
                [cols[2 * i], cols[2 * i + 1]] = jacobian_segment(&mut f, l, n, sb, cb, &s);
            }
            i0 += m;
        }
        add_end_moments(cols, f.p.get());
        f.frame()
    }

    /// [`Arm::jacobian_into`] of many configurations: `q` holds `k`
    /// configurations of 2N values one after the other, `cols` gets their
    /// 2N columns each (`k * 2N` columns). Eight configurations at a time in
    /// AVX-512 lanes, or four in AVX2 lanes, where the CPU has them; each
    /// lane gives the single call's numbers bit for bit.
    pub fn jacobian_many(&self, q: &[f64], cols: &mut [[f64; 6]]) -> Result<()> {
        self.check_batch("q", q, self.batch_columns(cols.len())?)?;
        self.jacobian_many_unchecked(q, cols);
        Ok(())
    }

    simd_kernel! {
        /// [`Arm::jacobian_many`] without the checks (`q.len() == cols.len()`
        /// is still required: configurations beyond it are left out).
        pub fn jacobian_many_unchecked(&self, q: &[f64], cols: &mut [[f64; 6]]) = jacobian_many_lanes;
    }

    /// [`Arm::jacobian_many_unchecked`] `V::LANES` configurations at a time,
    /// the last `k mod V::LANES` by the single call.
    #[inline(always)]
    fn jacobian_many_lanes<V: Lanes>(&self, q: &[f64], cols: &mut [[f64; 6]]) {
        let dof = self.dof();
        let mut blocks = cols.chunks_exact_mut(dof * V::LANES);
        let mut qs = q.chunks_exact(dof * V::LANES);
        for (c, qb) in (&mut blocks).zip(&mut qs) {
            let mut f = Pose::splat(self.base());
            for (i, seg) in self.segments().iter().enumerate() {
                let (sb, cb) = strided::<V>(qb, dof, 2 * i).sin_cos();
                let s = sums::<V, true>(seg.subsegments, strided(qb, dof, 2 * i + 1));
                let (l, n) = (V::splat(seg.link_length), V::splat(seg.subsegments as f64));
                let pair = jacobian_segment(&mut f, l, n, sb, cb, &s);
                store_lane_columns(c, dof, i, &pair);
            }
            add_lane_end_moments(c, dof, f.p);
        }
        let rest = qs.remainder().chunks_exact(dof);
        for (c, qi) in blocks.into_remainder().chunks_exact_mut(dof).zip(rest) {
            self.fk_jacobian_into(qi, c);
        }
    }
}

/// The two columns of segment i (eqs. 7-12) without their `w x p_E` term,
/// and `f <- f T_i` ([`apply_segment`]; `l`, `n` the link length and the
/// number of bends). The roll axis is the z-axis of frame i-1 through its
/// origin; the n bend axes are parallel (`u = R_{i-1} Rot(z, beta_i) x`), so
/// the bend column is `[n u x (p_E - p_i) + L R' (0, -sum j cos, -sum j
/// sin); n u]`.
#[inline(always)]
fn jacobian_segment<W: Vec3>(
    f: &mut Pose<W>,
    l: W::S,
    n: W::S,
    sb: W::S,
    cb: W::S,
    s: &BendSums<W::S>,
) -> [[W::S; 6]; 2] {
    let z = f.r[2];
    let m = z.cross(f.p).neg();
    let [u, v] = apply_segment(f, l, sb, cb, s);
    let un = u.scale(n);
    let mu = un.cross(f.p);
    let (jc, js) = (-s.j_cos_sum, s.j_sin_sum);
    let c = lin_sub(v, jc, z, js).scale(l).sub(mu);
    let ([m0, m1, m2], [z0, z1, z2]) = (m.get(), z.get());
    let ([c0, c1, c2], [u0, u1, u2]) = (c.get(), un.get());
    [[m0, m1, m2, z0, z1, z2], [c0, c1, c2, u0, u1, u2]]
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use crate::arm::model::{Arm, JointLimits, Segment};
    use crate::math::simd::Lanes;
    use crate::Frame;

    fn bits(f: &Frame) -> Vec<u64> {
        f.rotation
            .iter()
            .chain(f.translation.iter())
            .map(|v| v.to_bits())
            .collect()
    }

    /// Arms of 1 to 9 segments, all with 6 bends or with mixed numbers of
    /// bends (which the 4-lane pass must leave to the scalar one).
    fn arms() -> Vec<Arm> {
        let mut arms = vec![Arm::paper()];
        for n_seg in 1..=9 {
            for mixed in [false, true] {
                let segs = (0..n_seg)
                    .map(|i| Segment {
                        subsegments: if mixed {
                            [6, 6, 3, 6, 40, 1, 6][i % 7]
                        } else {
                            6
                        },
                        link_length: 0.1 + 0.01 * i as f64,
                        limits: JointLimits::symmetric(0.26),
                    })
                    .collect();
                arms.push(Arm::new(segs, Frame::identity()).unwrap());
            }
        }
        arms
    }

    /// Angles of every size: tiny (the series branch of the Dirichlet ratio),
    /// ordinary, beyond pi (wrapped) and huge (the library sin/cos).
    fn configurations(dof: usize) -> Vec<Vec<f64>> {
        let mut next = crate::math::simd::test_numbers(0x2545_f491_4f6c_dd1d);
        let scales = [1e-3, 0.02, 0.5, 3.0, 20.0, 1e6];
        (0..243)
            .map(|c| {
                (0..dof)
                    .map(|k| next() * scales[(c + k / 3) % scales.len()])
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_simd_paths_give_the_scalar_numbers_bit_for_bit() {
        crate::math::simd::for_each_width!(lanes_give_the_scalar_numbers);
    }

    /// `V` lanes over configurations (batch FK) and over segments (FK,
    /// Jacobian), against the scalar kernels, and the public entry points.
    fn lanes_give_the_scalar_numbers<V: Lanes>() {
        let cb = |c: &[[f64; 6]]| {
            c.as_flattened()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        for arm in arms() {
            let dof = arm.dof();
            let qs = configurations(dof);
            let flat: Vec<f64> = qs.concat();
            let (mut many, mut many_v) = (
                vec![Frame::identity(); qs.len()],
                vec![Frame::identity(); qs.len()],
            );
            arm.fk_many(&flat, &mut many).unwrap();
            arm.fk_many_lanes::<V>(&flat, &mut many_v);
            let (mut jmany, mut jmany_v) = (vec![[0.0; 6]; flat.len()], vec![[0.0; 6]; flat.len()]);
            arm.jacobian_many(&flat, &mut jmany).unwrap();
            arm.jacobian_many_lanes::<V>(&flat, &mut jmany_v);
            let (mut c1, mut c2, mut c3) = (
                vec![[0.0; 6]; dof],
                vec![[0.0; 6]; dof],
                vec![[0.0; 6]; dof],
            );
            let jm = jmany.chunks_exact(dof).zip(jmany_v.chunks_exact(dof));
            for (((q, m), mv), (jm, jmv)) in qs.iter().zip(&many).zip(&many_v).zip(jm) {
                let scalar = arm.fk_terms::<f64>(q);
                assert_eq!(
                    bits(&arm.fk_terms::<V>(q)),
                    bits(&scalar),
                    "fk lanes, q = {q:?}"
                );
                assert_eq!(bits(&arm.fk_unchecked(q)), bits(&scalar), "fk, q = {q:?}");
                assert_eq!(bits(mv), bits(&scalar), "fk_many lanes, q = {q:?}");
                assert_eq!(bits(m), bits(&scalar), "fk_many, q = {q:?}");
                let f1 = arm.fk_jacobian_terms::<V>(q, &mut c1);
                let f2 = arm.fk_jacobian_terms::<f64>(q, &mut c2);
                let f3 = arm.fk_jacobian_into(q, &mut c3);
                for f in [f1, f2, f3] {
                    assert_eq!(bits(&f), bits(&scalar), "jacobian pass frame, q = {q:?}");
                }
                assert_eq!(cb(&c1), cb(&c2), "jacobian lanes, q = {q:?}");
                assert_eq!(cb(&c3), cb(&c2), "jacobian, q = {q:?}");
                assert_eq!(cb(jmv), cb(&c2), "jacobian_many lanes, q = {q:?}");
                assert_eq!(cb(jm), cb(&c2), "jacobian_many, q = {q:?}");
            }
        }
    }

    #[test]
    fn fk_many_checks_its_input() {
        let arm = Arm::paper();
        let mut out = vec![Frame::identity(); 3];
        let err = arm.fk_many(&[0.0; 29], &mut out).unwrap_err().to_string();
        assert!(
            err.contains("q") && err.contains("30") && err.contains("29"),
            "{err}"
        );
        let mut q = vec![0.1; 30];
        q[17] = f64::NAN;
        let err = arm.fk_many(&q, &mut out).unwrap_err().to_string();
        assert!(
            err.contains("q") && err.contains("17") && err.contains("NaN"),
            "{err}"
        );
        // nothing to do is not an error
        arm.fk_many(&[], &mut []).unwrap();
    }

    #[test]
    fn jacobian_many_checks_its_input() {
        let arm = Arm::paper();
        let mut cols = vec![[0.0; 6]; 30];
        let err = arm
            .jacobian_many(&[0.0; 29], &mut cols)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("q") && err.contains("30") && err.contains("29"),
            "{err}"
        );
        // columns that are not whole configurations
        let mut cols15 = vec![[0.0; 6]; 15];
        let err = arm
            .jacobian_many(&[0.0; 15], &mut cols15)
            .unwrap_err()
            .to_string();
        assert!(err.contains("cols") && err.contains("15"), "{err}");
        let mut q = vec![0.1; 30];
        q[17] = f64::INFINITY;
        let err = arm.jacobian_many(&q, &mut cols).unwrap_err().to_string();
        assert!(
            err.contains("q") && err.contains("17") && err.contains("inf"),
            "{err}"
        );
        arm.jacobian_many(&[], &mut []).unwrap();
    }
}
