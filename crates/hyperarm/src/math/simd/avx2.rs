//! Four lanes in one AVX2 register.
//!
//! Safety: every method runs AVX/AVX2 or FMA instructions, so an `F64x4`
//! may only exist on a CPU that has them. The type is crate-private and only
//! made in code reached after [`simd`](super::simd) found AVX2 and FMA (the functions of
//! [`simd_kernel!`](super::simd_kernel) and the tests, which check first).

use super::lanes::{pairs_lane_by_lane, Lanes, Vec3, MAX_LANES};
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

const LANES: usize = 4;

/// Four `f64` lanes (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub(crate) struct F64x4(__m256d);

lane_ops!(
    F64x4,
    _mm256_add_pd,
    _mm256_sub_pd,
    _mm256_mul_pd,
    _mm256_div_pd
);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        // SAFETY: AVX (module documentation); flips the sign bits
        F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

/// A 3-vector in the lanes 0-2 of an AVX2 register ([`Vec3`]); lane 3
/// starts at zero, holds whatever the operations make of it, and never
/// moves into lanes 0-2.
#[derive(Debug, Clone, Copy)]
pub(crate) struct P3(__m256d);

impl Vec3 for P3 {
    type S = f64;
    #[inline(always)]
    fn new([x, y, z]: [f64; 3]) -> Self {
        // SAFETY: AVX (module documentation)
        P3(unsafe { _mm256_set_pd(0.0, z, y, x) })
    }
    #[inline(always)]
    fn get(self) -> [f64; 3] {
        let mut a = [0.0; 4];
        // SAFETY: AVX (module documentation); a holds 4 values
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        [a[0], a[1], a[2]]
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        P3((F64x4(self.0) + F64x4(o.0)).0)
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        P3((F64x4(self.0) - F64x4(o.0)).0)
    }
    #[inline(always)]
    fn neg(self) -> Self {
        P3((-F64x4(self.0)).0)
    }
    #[inline(always)]
    fn scale(self, k: f64) -> Self {
        P3((F64x4(self.0) * F64x4::splat(k)).0)
    }
    #[inline(always)]
    fn mul_add(self, k: f64, o: Self) -> Self {
        P3(F64x4(self.0).mul_add(F64x4::splat(k), F64x4(o.0)).0)
    }
    #[inline(always)]
    fn cross(self, o: Self) -> Self {
        // SAFETY: AVX2 (module documentation). Lanes (1, 2, 0, 3) and
        // (2, 0, 1, 3): a.yzx b.zxy - a.zxy b.yzx
        unsafe {
            let a_yzx = F64x4(_mm256_permute4x64_pd::<0b11_00_10_01>(self.0));
            let a_zxy = F64x4(_mm256_permute4x64_pd::<0b11_01_00_10>(self.0));
            let b_yzx = F64x4(_mm256_permute4x64_pd::<0b11_00_10_01>(o.0));
            let b_zxy = F64x4(_mm256_permute4x64_pd::<0b11_01_00_10>(o.0));
            P3((a_yzx * b_zxy - a_zxy * b_yzx).0)
        }
    }
}

impl Lanes for F64x4 {
    /// All ones in a true lane, zeros in a false one.
    type Mask = __m256d;
    const LANES: usize = LANES;
    type Packed3 = P3;
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        // SAFETY: AVX (module documentation)
        F64x4(unsafe { _mm256_set_pd(f(3), f(2), f(1), f(0)) })
    }
    #[inline(always)]
    fn store(self, out: &mut [f64; MAX_LANES]) {
        // SAFETY: AVX (module documentation); out holds 8 >= 4 values
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
    }
    #[inline(always)]
    fn from_pairs(q: &[f64]) -> (Self, Self) {
        let Ok(q) = <&[f64; 8]>::try_from(q) else {
            // fewer than four pairs
            return pairs_lane_by_lane(q);
        };
        // SAFETY: AVX2 (module documentation); q holds 8 values
        unsafe {
            let a = _mm256_loadu_pd(q.as_ptr());
            let b = _mm256_loadu_pd(q.as_ptr().add(4));
            // (q0, q4, q2, q6) and (q1, q5, q3, q7), then lanes 1 and 2 swapped
            let x = _mm256_unpacklo_pd(a, b);
            let y = _mm256_unpackhi_pd(a, b);
            (
                F64x4(_mm256_permute4x64_pd(x, 0b11_01_10_00)),
                F64x4(_mm256_permute4x64_pd(y, 0b11_01_10_00)),
            )
        }
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: AVX (module documentation)
        F64x4(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: AVX (module documentation); clears the sign bits
        F64x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX (module documentation)
        F64x4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        // SAFETY: FMA (module documentation)
        F64x4(unsafe { _mm256_fmadd_pd(self.0, a.0, b.0) })
    }
    #[inline(always)]
    fn lt(self, other: Self) -> __m256d {
        // SAFETY: AVX (module documentation); false for NaN, like `<`
        unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, other.0) }
    }
    #[inline(always)]
    fn le(self, other: Self) -> __m256d {
        // SAFETY: AVX (module documentation); false for NaN, like `<=`
        unsafe { _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, other.0) }
    }
    #[inline(always)]
    fn and(a: __m256d, b: __m256d) -> __m256d {
        // SAFETY: AVX (module documentation)
        unsafe { _mm256_and_pd(a, b) }
    }
    #[inline(always)]
    fn select(m: __m256d, a: Self, b: Self) -> Self {
        // SAFETY: AVX (module documentation)
        F64x4(unsafe { _mm256_blendv_pd(b.0, a.0, m) })
    }
    #[inline(always)]
    fn all(m: __m256d) -> bool {
        // SAFETY: AVX (module documentation)
        unsafe { _mm256_movemask_pd(m) == 0b1111 }
    }
    #[inline(always)]
    fn any(m: __m256d) -> bool {
        // SAFETY: AVX (module documentation)
        unsafe { _mm256_movemask_pd(m) != 0 }
    }
    #[inline(always)]
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self) {
        // SAFETY: AVX and AVX2 (module documentation). Branch-free: swap
        // where q is odd, then flip the sign bits of the sine where q & 2
        // and of the cosine where (q + 1) & 2.
        unsafe {
            let q = _mm256_castpd_si256(y.0);
            let one = _mm256_set1_epi64x(1);
            let two = _mm256_set1_epi64x(2);
            let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(q, one), one));
            let a = _mm256_blendv_pd(s.0, c.0, odd);
            let b = _mm256_blendv_pd(c.0, s.0, odd);
            let ns = _mm256_slli_epi64::<62>(_mm256_and_si256(q, two));
            let nc = _mm256_slli_epi64::<62>(_mm256_and_si256(_mm256_add_epi64(q, one), two));
            (
                F64x4(_mm256_xor_pd(a, _mm256_castsi256_pd(ns))),
                F64x4(_mm256_xor_pd(b, _mm256_castsi256_pd(nc))),
            )
        }
    }
}
