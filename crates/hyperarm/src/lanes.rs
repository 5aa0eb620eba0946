//! Lane-generic arithmetic for the hot loops.
//!
//! The sin/cos kernel, the closed-form segment sums of eq. 5 and the segment
//! product of eq. 6 are written once over [`Real`], which is `f64` (one value)
//! or, on x86-64 CPUs with AVX2, `F64x4` (four values in one vector register:
//! four configurations of a batch, see [`Arm::fk_many`](crate::Arm::fk_many)).
//! A lane does exactly the scalar operations in the same order (no fused
//! multiply-add, no reassociation), so four lanes give the four single calls'
//! numbers bit for bit. Branches of the scalar code become per-lane selects;
//! where they depend on the data, both sides run only when the lanes disagree.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number type the kinematic kernels are written over: `f64` or `F64x4` (four lanes, internal).
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// One boolean per lane.
    type Mask: Copy;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// `|self|`, per lane.
    fn abs(self) -> Self;
    /// `self < other`, per lane.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self <= other`, per lane.
    fn le(self, other: Self) -> Self::Mask;
    /// `a && b`, per lane.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `if m { a } else { b }`, per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// True when every lane of `m` is.
    fn all(m: Self::Mask) -> bool;
    /// True when some lane of `m` is.
    fn any(m: Self::Mask) -> bool;
    /// `f` applied to each lane.
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
    /// `(sin x, cos x)` per lane, to about 1 ulp ([`crate::frame::sin_cos`]).
    fn sin_cos(self) -> (Self, Self);
    /// `(sin, cos)` of `x = r + q pi/2` from `(s, c) = (sin r, cos r)` and
    /// `y = x 2/pi + 1.5 2^52` of a Cody-Waite reduction, whose low mantissa
    /// bits hold `q = round(x 2/pi)` (two's complement).
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self);
}

#[inline(always)]
fn quadrant_scalar(y: f64, s: f64, c: f64) -> (f64, f64) {
    match y.to_bits() & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a && b
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        crate::frame::sin_cos(self)
    }
    #[inline(always)]
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self) {
        quadrant_scalar(y, s, c)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::{F64x4, LANES};

/// How many values the kernels take at once where they can ([`LANES`] on
/// x86-64, 1 elsewhere).
#[cfg(target_arch = "x86_64")]
pub(crate) const LANES_OR_1: usize = LANES;
/// How many values the kernels take at once where they can (1 off x86-64).
#[cfg(not(target_arch = "x86_64"))]
pub(crate) const LANES_OR_1: usize = 1;

/// `[sin a, cos a, sin b, cos b]` of each pair `(a, b)` of `pairs[i..]`, up
/// to [`LANES_OR_1`] of them, into `out`; returns how many. With `SIMD`,
/// which only the `*_avx2` functions set, two 4-lane passes for up to four
/// pairs, bit for bit the scalar [`crate::frame::sin_cos`].
#[inline(always)]
pub(crate) fn sin_cos_pairs<const SIMD: bool>(
    pairs: &[[f64; 2]],
    i: usize,
    out: &mut [[f64; 4]; LANES_OR_1],
) -> usize {
    let m = (pairs.len() - i).min(LANES_OR_1);
    #[cfg(target_arch = "x86_64")]
    if SIMD && m > 1 {
        // lanes j < m hold pairs i + j, the others repeat pair i
        let k = [0, 1, 2, 3].map(|j| i + if j < m { j } else { 0 });
        let a = F64x4::new([
            pairs[k[0]][0],
            pairs[k[1]][0],
            pairs[k[2]][0],
            pairs[k[3]][0],
        ]);
        let b = F64x4::new([
            pairs[k[0]][1],
            pairs[k[1]][1],
            pairs[k[2]][1],
            pairs[k[3]][1],
        ]);
        let ((sa, ca), (sb, cb)) = (a.sin_cos(), b.sin_cos());
        let (sa, ca, sb, cb) = (sa.to_array(), ca.to_array(), sb.to_array(), cb.to_array());
        for j in 0..LANES {
            out[j] = [sa[j], ca[j], sb[j], cb[j]];
        }
        return m;
    }
    let (sa, ca) = crate::frame::sin_cos(pairs[i][0]);
    let (sb, cb) = crate::frame::sin_cos(pairs[i][1]);
    out[0] = [sa, ca, sb, cb];
    1
}

/// True when this x86-64 CPU has AVX2, so the `*_avx2` kernels may run
/// (detected once by the standard library, then an atomic load; no
/// allocation).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx2() -> bool {
    is_x86_feature_detected!("avx2")
}

/// Four lanes in one AVX2 register.
///
/// Safety: every method runs AVX/AVX2 instructions, so an `F64x4` may only
/// exist on a CPU that has them. The type is crate-private and only made in
/// code reached after `is_x86_feature_detected!("avx2")` (the `*_avx2`
/// functions and the tests, which check first).
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx2 {
    use super::Real;
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// The number of lanes of [`F64x4`].
    pub(crate) const LANES: usize = 4;

    /// Four `f64` lanes (see the module documentation).
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct F64x4(__m256d);

    impl F64x4 {
        /// The lanes `v[0], ..., v[3]`.
        #[inline(always)]
        pub(crate) fn new(v: [f64; LANES]) -> Self {
            // SAFETY: AVX (module documentation); v holds 4 values
            F64x4(unsafe { _mm256_loadu_pd(v.as_ptr()) })
        }

        /// The four lanes.
        #[inline(always)]
        pub(crate) fn to_array(self) -> [f64; LANES] {
            let mut a = [0.0; LANES];
            // SAFETY: AVX (module documentation); a holds 4 values
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
            a
        }
    }

    macro_rules! lane_op {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $f(self, o: F64x4) -> F64x4 {
                    // SAFETY: AVX (module documentation)
                    F64x4(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    lane_op!(Add, add, _mm256_add_pd);
    lane_op!(Sub, sub, _mm256_sub_pd);
    lane_op!(Mul, mul, _mm256_mul_pd);
    lane_op!(Div, div, _mm256_div_pd);

    impl Neg for F64x4 {
        type Output = F64x4;
        #[inline(always)]
        fn neg(self) -> F64x4 {
            // SAFETY: AVX (module documentation); flips the sign bits
            F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl Real for F64x4 {
        /// All ones in a true lane, zeros in a false one.
        type Mask = __m256d;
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
        fn map(self, f: impl Fn(f64) -> f64) -> Self {
            F64x4::new(self.to_array().map(f))
        }
        #[inline(always)]
        fn sin_cos(self) -> (Self, Self) {
            let fast = self.abs().lt(Self::splat(crate::frame::SINCOS_FAST_BELOW));
            if Self::all(fast) {
                return crate::frame::sin_cos_reduced(self);
            }
            // a huge or non-finite lane: every lane by the scalar function
            let (mut s, mut c) = ([0.0; LANES], [0.0; LANES]);
            for (i, x) in self.to_array().into_iter().enumerate() {
                (s[i], c[i]) = crate::frame::sin_cos(x);
            }
            (F64x4::new(s), F64x4::new(c))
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

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn four_lanes_give_the_scalar_sin_cos_bit_for_bit() {
            if !crate::lanes::has_avx2() {
                eprintln!("no AVX2 on this CPU: the 4-lane kernels are not used, nothing to test");
                return;
            }
            let xs = [
                0.0,
                -0.0,
                0.3,
                -0.78,
                0.79,
                1.0,
                -2.5,
                3.2,
                7.0,
                -12.0,
                99_999.0,
                1e5,
                -1e7,
                f64::NAN,
                f64::INFINITY,
                1e-300,
                std::f64::consts::FRAC_PI_4,
                -3.0,
                2.0,
                1.5,
            ];
            for w in xs.windows(LANES) {
                let (s, c) = Real::sin_cos(F64x4::new([w[0], w[1], w[2], w[3]]));
                for (i, (s, c)) in s.to_array().into_iter().zip(c.to_array()).enumerate() {
                    let (s1, c1) = crate::frame::sin_cos(w[i]);
                    assert_eq!(s.to_bits(), s1.to_bits(), "sin {}", w[i]);
                    assert_eq!(c.to_bits(), c1.to_bits(), "cos {}", w[i]);
                }
            }
        }
    }
}
