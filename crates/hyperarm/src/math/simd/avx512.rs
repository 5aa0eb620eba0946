//! Eight lanes in one AVX-512 register.
//!
//! Safety: every method runs AVX-512F instructions, so an `F64x8` may only
//! exist on a CPU that has them. The type is crate-private and only made in
//! code reached after [`simd`](super::simd) found AVX-512F (the functions of
//! [`simd_kernel!`](super::simd_kernel) and the tests, which check first).

use super::avx2::P3;
use super::lanes::{Lanes, MAX_LANES};
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Eight `f64` lanes (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub(crate) struct F64x8(__m512d);

lane_ops!(
    F64x8,
    _mm512_add_pd,
    _mm512_sub_pd,
    _mm512_mul_pd,
    _mm512_div_pd
);

/// The sign bit of every lane.
#[inline(always)]
fn sign_bits() -> __m512i {
    // SAFETY: AVX-512F (module documentation)
    unsafe { _mm512_set1_epi64(i64::MIN) }
}

impl Neg for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn neg(self) -> F64x8 {
        // SAFETY: AVX-512F (module documentation); flips the sign bits
        F64x8(unsafe {
            _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(self.0), sign_bits()))
        })
    }
}

impl Lanes for F64x8 {
    /// One bit per lane.
    type Mask = __mmask8;
    const LANES: usize = 8;
    type Packed3 = P3;
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        // SAFETY: AVX-512F (module documentation)
        F64x8(unsafe { _mm512_set_pd(f(7), f(6), f(5), f(4), f(3), f(2), f(1), f(0)) })
    }
    #[inline(always)]
    fn store(self, out: &mut [f64; MAX_LANES]) {
        // SAFETY: AVX-512F (module documentation); out holds 8 values
        unsafe { _mm512_storeu_pd(out.as_mut_ptr(), self.0) };
    }
    #[inline(always)]
    fn from_pairs(q: &[f64]) -> (Self, Self) {
        let m = (q.len() / 2).clamp(1, 8);
        assert!(q.len() >= 2 * m, "from_pairs: at least one pair");
        // masked loads of the 2m values (masked-off lanes are not read)
        let (na, nb) = ((2 * m).min(8), (2 * m).saturating_sub(8));
        let mask = |n: usize| ((1u16 << n) - 1) as __mmask8;
        // SAFETY: AVX-512F (module documentation); the masks cover
        // q[..2m] only, and q.as_ptr().add(8) is formed only when q
        // holds more than 8 values
        unsafe {
            let a = _mm512_maskz_loadu_pd(mask(na), q.as_ptr());
            let b = if nb > 0 {
                _mm512_maskz_loadu_pd(mask(nb), q.as_ptr().add(8))
            } else {
                _mm512_setzero_pd()
            };
            // entries 0-7 from a, 8-15 from b
            let even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
            let odd = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
            let (x, y) = (
                _mm512_permutex2var_pd(a, even, b),
                _mm512_permutex2var_pd(a, odd, b),
            );
            // lanes m.. take lane 0
            let pad = !mask(m);
            let first = _mm512_setzero_si512();
            (
                F64x8(_mm512_mask_blend_pd(
                    pad,
                    x,
                    _mm512_permutexvar_pd(first, x),
                )),
                F64x8(_mm512_mask_blend_pd(
                    pad,
                    y,
                    _mm512_permutexvar_pd(first, y),
                )),
            )
        }
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: AVX-512F (module documentation)
        F64x8(unsafe { _mm512_set1_pd(x) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: AVX-512F (module documentation); clears the sign bits
        F64x8(unsafe { _mm512_abs_pd(self.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX-512F (module documentation)
        F64x8(unsafe { _mm512_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        // SAFETY: AVX-512F (module documentation)
        F64x8(unsafe { _mm512_fmadd_pd(self.0, a.0, b.0) })
    }
    #[inline(always)]
    fn lt(self, other: Self) -> __mmask8 {
        // SAFETY: AVX-512F (module documentation); false for NaN, like `<`
        unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, other.0) }
    }
    #[inline(always)]
    fn le(self, other: Self) -> __mmask8 {
        // SAFETY: AVX-512F (module documentation); false for NaN, like `<=`
        unsafe { _mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.0, other.0) }
    }
    #[inline(always)]
    fn and(a: __mmask8, b: __mmask8) -> __mmask8 {
        a & b
    }
    #[inline(always)]
    fn select(m: __mmask8, a: Self, b: Self) -> Self {
        // SAFETY: AVX-512F (module documentation); a where m is set
        F64x8(unsafe { _mm512_mask_blend_pd(m, b.0, a.0) })
    }
    #[inline(always)]
    fn all(m: __mmask8) -> bool {
        m == 0xff
    }
    #[inline(always)]
    fn any(m: __mmask8) -> bool {
        m != 0
    }
    #[inline(always)]
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self) {
        // SAFETY: AVX-512F (module documentation). Branch-free: swap
        // where q is odd, then flip the sign bits of the sine where q & 2
        // and of the cosine where (q + 1) & 2.
        unsafe {
            let q = _mm512_castpd_si512(y.0);
            let one = _mm512_set1_epi64(1);
            let two = _mm512_set1_epi64(2);
            let odd = _mm512_test_epi64_mask(q, one);
            let a = _mm512_castpd_si512(_mm512_mask_blend_pd(odd, s.0, c.0));
            let b = _mm512_castpd_si512(_mm512_mask_blend_pd(odd, c.0, s.0));
            let ns = _mm512_slli_epi64::<62>(_mm512_and_si512(q, two));
            let nc = _mm512_slli_epi64::<62>(_mm512_and_si512(_mm512_add_epi64(q, one), two));
            (
                F64x8(_mm512_castsi512_pd(_mm512_xor_si512(a, ns))),
                F64x8(_mm512_castsi512_pd(_mm512_xor_si512(b, nc))),
            )
        }
    }
}
