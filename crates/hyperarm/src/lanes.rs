//! Lane-generic arithmetic for the hot loops.
//!
//! The sin/cos kernel, the closed-form segment sums of eq. 5, the segment
//! product of eq. 6, the Jacobian columns of eqs. 7-12 and the segment step
//! of the joint walk (eqs. 22-23) are written once over [`Real`]: `f64` (one
//! value) or, on x86-64, `F64x4` (four values in an AVX2 register) and
//! `F64x8` (eight in an AVX-512 register). The lanes hold configurations of
//! a batch ([`Arm::fk_many`](crate::Arm::fk_many) and the batch Jacobians)
//! or segments of one arm (their sines, cosines and bend sums, or the
//! joint walk's segment terms, before the sequential frame products, whose
//! 3-vectors are [`Vec3`]s). A
//! lane does exactly the scalar operations in the same order (no
//! reassociation; a multiply-add is fused only where the kernel says so,
//! [`Real::mul_add`], and then on every width), so every width gives the
//! scalar numbers bit for bit. Branches of the scalar code become per-lane
//! selects; where they depend on the data, both sides run only when the
//! lanes disagree.
//!
//! The widest kernels the CPU has are chosen at run time (the crate-private
//! `simd_kernel!` and `fused_fn!` macros): AVX-512F, else AVX2 with FMA, else
//! scalar code, whose `f64::mul_add` is then the C library's (correctly
//! rounded, so the same numbers, only slower).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The most lanes of any [`Real`].
pub const MAX_LANES: usize = 8;

/// A number type the kinematic kernels are written over: `f64`, or four or
/// eight lanes (internal, x86-64).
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
    /// The number of lanes.
    const LANES: usize;
    /// The 3-vectors of one frame in the kernels of this width: `[f64; 3]`,
    /// or x, y, z in one AVX2 register ([`Vec3`]).
    type Packed3: Vec3<S = f64>;
    /// The lanes `f(0), ..., f(LANES - 1)`.
    fn from_fn(f: impl Fn(usize) -> f64) -> Self;
    /// The lanes into `out[..LANES]`.
    fn store(self, out: &mut [f64; MAX_LANES]);
    /// The pairs `(x_j, y_j)` of `q` (`m` pairs, `1 <= m <= LANES`) as the
    /// lanes of x and of y; lanes `j >= m` repeat lane 0 (so they take the
    /// branches lane 0 takes).
    #[inline(always)]
    fn from_pairs(q: &[f64]) -> (Self, Self) {
        pairs_lane_by_lane(q)
    }
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// `|self|`, per lane.
    fn abs(self) -> Self;
    /// The square root, per lane (correctly rounded, as `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// `self a + b` rounded once (fused multiply-add, as `f64::mul_add`),
    /// per lane.
    fn mul_add(self, a: Self, b: Self) -> Self;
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
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut a = [0.0; MAX_LANES];
        self.store(&mut a);
        Self::from_fn(|j| f(a[j]))
    }
    /// `(sin x, cos x)` per lane, to about 1 ulp ([`crate::frame::sin_cos`]):
    /// one shared reduction when every lane is within its fast range, else
    /// lane by lane.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let fast = self.abs().lt(Self::splat(crate::frame::SINCOS_FAST_BELOW));
        if Self::all(fast) {
            return crate::frame::sin_cos_reduced(self);
        }
        // a huge or non-finite lane
        let mut a = [0.0; MAX_LANES];
        self.store(&mut a);
        let sc = a.map(crate::frame::sin_cos);
        (Self::from_fn(|j| sc[j].0), Self::from_fn(|j| sc[j].1))
    }
    /// `(sin, cos)` of `x = r + q pi/2` from `(s, c) = (sin r, cos r)` and
    /// `y = x 2/pi + 1.5 2^52` of a Cody-Waite reduction, whose low mantissa
    /// bits hold `q = round(x 2/pi)` (two's complement).
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self);
}

/// A 3-vector of a frame in the kernels: `[T; 3]`, one [`Real`] per
/// component (one frame, or one per lane of a batch), or, on x86-64, the
/// components x, y, z of one frame in the lanes of one AVX2 register (the
/// sequential frame products of one arm in fewer instructions).
/// Every operation is the same IEEE operation per component in both, so
/// both give the same numbers bit for bit.
pub trait Vec3: Copy {
    /// The components' type.
    type S: Real;
    /// The vector of the components `c`.
    fn new(c: [Self::S; 3]) -> Self;
    /// The components.
    fn get(self) -> [Self::S; 3];
    /// `self + o`.
    fn add(self, o: Self) -> Self;
    /// `self - o`.
    fn sub(self, o: Self) -> Self;
    /// `-self`.
    fn neg(self) -> Self;
    /// `self k`.
    fn scale(self, k: Self::S) -> Self;
    /// `self k + o`, each component rounded once ([`Real::mul_add`]).
    fn mul_add(self, k: Self::S, o: Self) -> Self;
    /// `self x o`: `(a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0)`.
    fn cross(self, o: Self) -> Self;
}

impl<T: Real> Vec3 for [T; 3] {
    type S = T;
    #[inline(always)]
    fn new(c: [T; 3]) -> Self {
        c
    }
    #[inline(always)]
    fn get(self) -> [T; 3] {
        self
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        [self[0] + o[0], self[1] + o[1], self[2] + o[2]]
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        [self[0] - o[0], self[1] - o[1], self[2] - o[2]]
    }
    #[inline(always)]
    fn neg(self) -> Self {
        [-self[0], -self[1], -self[2]]
    }
    #[inline(always)]
    fn scale(self, k: T) -> Self {
        [self[0] * k, self[1] * k, self[2] * k]
    }
    #[inline(always)]
    fn mul_add(self, k: T, o: Self) -> Self {
        [
            self[0].mul_add(k, o[0]),
            self[1].mul_add(k, o[1]),
            self[2].mul_add(k, o[2]),
        ]
    }
    #[inline(always)]
    fn cross(self, o: Self) -> Self {
        [
            self[1] * o[2] - self[2] * o[1],
            self[2] * o[0] - self[0] * o[2],
            self[0] * o[1] - self[1] * o[0],
        ]
    }
}

/// `a ka + b kb`, per component.
#[inline(always)]
pub(crate) fn lin<W: Vec3>(a: W, ka: W::S, b: W, kb: W::S) -> W {
    a.scale(ka).add(b.scale(kb))
}

/// `a ka - b kb`, per component.
#[inline(always)]
pub(crate) fn lin_sub<W: Vec3>(a: W, ka: W::S, b: W, kb: W::S) -> W {
    a.scale(ka).sub(b.scale(kb))
}

/// `R <- R Rot(y, angle)` for the columns `r` of `R`, from the angle's sine
/// and cosine (two columns turned, 4 products per component).
#[inline(always)]
pub(crate) fn turn_y<W: Vec3>(r: &mut [W; 3], s: W::S, c: W::S) {
    let [r0, _, r2] = *r;
    r[0] = lin_sub(r0, c, r2, s);
    r[2] = lin(r0, s, r2, c);
}

/// `R <- R Rot(x, angle)` for the columns `r` of `R`, from the angle's sine
/// and cosine.
#[inline(always)]
pub(crate) fn turn_x<W: Vec3>(r: &mut [W; 3], s: W::S, c: W::S) {
    let [_, r1, r2] = *r;
    r[1] = lin(r1, c, r2, s);
    r[2] = lin_sub(r2, c, r1, s);
}

/// The `K` values of a SIMD pass over the segments of one arm, stored value
/// by value as the lanes come, for the serial part that follows to read
/// segment (lane) by segment.
#[derive(Clone, Copy)]
pub(crate) struct PassLanes<const K: usize>([[f64; MAX_LANES]; K]);

impl<const K: usize> PassLanes<K> {
    pub(crate) const ZERO: Self = PassLanes([[0.0; MAX_LANES]; K]);

    /// Stores the lanes of the `K` values `v` (one segment for `f64`).
    #[inline(always)]
    pub(crate) fn store<V: Real>(&mut self, v: [V; K]) {
        for (o, x) in self.0.iter_mut().zip(v) {
            x.store(o);
        }
    }

    /// The `K` values of lane `j`.
    #[inline(always)]
    pub(crate) fn lane(&self, j: usize) -> [f64; K] {
        std::array::from_fn(|k| self.0[k][j])
    }
}

/// [`Real::from_pairs`] one lane at a time.
#[inline(always)]
fn pairs_lane_by_lane<V: Real>(q: &[f64]) -> (V, V) {
    let m = q.len() / 2;
    let at = |j: usize, k: usize| q[2 * if j < m { j } else { 0 } + k];
    (V::from_fn(|j| at(j, 0)), V::from_fn(|j| at(j, 1)))
}

/// Lane j of the result is `q[j * stride + k]`: coordinate k of the j-th of
/// `V::LANES` configurations stored one after the other (a function, not a
/// closure, in the lane kernels: a closure does not get the SIMD target
/// features of the function it is used in).
#[inline(always)]
pub(crate) fn strided<V: Real>(q: &[f64], stride: usize, k: usize) -> V {
    V::from_fn(|j| q[j * stride + k])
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
    const LANES: usize = 1;
    type Packed3 = [f64; 3];
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn store(self, out: &mut [f64; MAX_LANES]) {
        out[0] = self;
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        f64::mul_add(self, a, b)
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
    fn sin_cos(self) -> (Self, Self) {
        crate::frame::sin_cos(self)
    }
    #[inline(always)]
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self) {
        quadrant_scalar(y, s, c)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::{F64x4, P3};
#[cfg(target_arch = "x86_64")]
pub(crate) use avx512::F64x8;

/// The widest lanes this CPU runs the kernels in.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Simd {
    /// Eight lanes (AVX-512F).
    Avx512,
    /// Four lanes (AVX2 and FMA).
    Avx2,
    /// One (scalar).
    None,
}

/// What [`Simd`] this x86-64 CPU has (detected once by the standard
/// library, then atomic loads; no allocation).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn simd() -> Simd {
    if is_x86_feature_detected!("avx512f") {
        Simd::Avx512
    } else if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
        Simd::Avx2
    } else {
        Simd::None
    }
}

/// `fn name(&self, args) -> R` (`-> R` optional) on [`Arm`](crate::Arm)
/// running `self.generic::<V>(args)` with the widest lanes `V` this CPU
/// has: `F64x8` in a function compiled for AVX-512F, else `F64x4` in one
/// compiled for AVX2 and FMA, else `f64`. All give the same numbers.
///
/// Eight lanes measured faster here both for the batches and, since the
/// frame products of one arm run on packed 3-vectors, for the kernels of
/// one arm (the paper's 5 segments in one pass).
macro_rules! simd_kernel {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident(&self $(, $arg:ident: $ty:ty)* $(,)?) $(-> $ret:ty)? = $generic:ident;
    ) => {
        $(#[$meta])*
        $vis fn $name(&self $(, $arg: $ty)*) $(-> $ret)? {
            $crate::lanes::fused_fn! {
                #[inline(always)]
                fn widest(arm: &Arm $(, $arg: $ty)*) $(-> $ret)? [V] {
                    arm.$generic::<V>($($arg),*)
                }
            }
            widest(self $(, $arg)*)
        }
    };
}
pub(crate) use simd_kernel;

/// `fn name(args) -> R { body }` (`<const M: usize>` optional) with the
/// body compiled for AVX-512F, or for AVX2 + FMA, where the CPU has them
/// (else as it is): for scalar code whose fused multiply-adds
/// ([`Real::mul_add`]) are then one instruction each, not a call into the C
/// library. With `[V]` after the signature, `V` names the lanes of each
/// path in the body: `F64x8`, `F64x4`, `f64` ([`simd_kernel!`]). The same
/// numbers on every path.
macro_rules! fused_fn {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident $(<const $c:ident: usize>)? ($($arg:ident: $ty:ty),* $(,)?)
            $(-> $ret:ty)? $([$lanes:ident])? $body:block
    ) => {
        $(#[$meta])*
        #[allow(unsafe_code)]
        $vis fn $name $(<const $c: usize>)? ($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                fn avx512 $(<const $c: usize>)? ($($arg: $ty),*) $(-> $ret)? {
                    $(type $lanes = $crate::lanes::F64x8;)?
                    $body
                }
                #[target_feature(enable = "avx2,fma")]
                fn avx2 $(<const $c: usize>)? ($($arg: $ty),*) $(-> $ret)? {
                    $(type $lanes = $crate::lanes::F64x4;)?
                    $body
                }
                match $crate::lanes::simd() {
                    // SAFETY: the CPU has AVX-512F (detected)
                    $crate::lanes::Simd::Avx512 => {
                        return unsafe { avx512::<$($c)?>($($arg),*) };
                    }
                    // SAFETY: the CPU has AVX2 and FMA (detected)
                    $crate::lanes::Simd::Avx2 => return unsafe { avx2::<$($c)?>($($arg),*) },
                    $crate::lanes::Simd::None => {}
                }
            }
            $(type $lanes = f64;)?
            $body
        }
    };
}
pub(crate) use fused_fn;

/// `+ - * /` of a lane type `$t(register)` by its intrinsics.
#[cfg(target_arch = "x86_64")]
macro_rules! lane_ops {
    ($t:ident, $add:ident, $sub:ident, $mul:ident, $div:ident) => {
        lane_ops!(@ $t, Add, add, $add);
        lane_ops!(@ $t, Sub, sub, $sub);
        lane_ops!(@ $t, Mul, mul, $mul);
        lane_ops!(@ $t, Div, div, $div);
    };
    (@ $t:ident, $tr:ident, $f:ident, $intr:ident) => {
        impl $tr for $t {
            type Output = $t;
            #[inline(always)]
            fn $f(self, o: $t) -> $t {
                // SAFETY: the CPU has the lane type's features (its module
                // documentation)
                $t(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}

/// Four lanes in one AVX2 register.
///
/// Safety: every method runs AVX/AVX2 or FMA instructions, so an `F64x4`
/// may only exist on a CPU that has them. The type is crate-private and only
/// made in code reached after [`simd`] found AVX2 and FMA (the functions of
/// [`simd_kernel!`] and the tests, which check first).
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx2 {
    use super::{Real, Vec3, MAX_LANES};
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

    impl Real for F64x4 {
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
                return super::pairs_lane_by_lane(q);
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
}

/// Eight lanes in one AVX-512 register.
///
/// Safety: every method runs AVX-512F instructions, so an `F64x8` may only
/// exist on a CPU that has them. The type is crate-private and only made in
/// code reached after [`simd`] found AVX-512F (the functions of
/// [`simd_kernel!`] and the tests, which check first).
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx512 {
    use super::{Real, MAX_LANES};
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

    impl Real for F64x8 {
        /// One bit per lane.
        type Mask = __mmask8;
        const LANES: usize = 8;
        type Packed3 = super::P3;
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
}

/// Runs the generic test function `$f::<V>()` for every lane type `V` this
/// CPU can run: `f64`, and `F64x4` / `F64x8` where it has AVX2 / AVX-512F.
#[cfg(test)]
macro_rules! for_each_width {
    ($f:ident) => {{
        #[cfg(target_arch = "x86_64")]
        {
            if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
                $f::<$crate::lanes::F64x4>();
            }
            if is_x86_feature_detected!("avx512f") {
                $f::<$crate::lanes::F64x8>();
            }
        }
        $f::<f64>();
    }};
}
#[cfg(test)]
pub(crate) use for_each_width;

/// A xorshift generator of uniform numbers in [-0.5, 0.5), for the tests.
#[cfg(test)]
pub(crate) fn test_numbers(mut state: u64) -> impl FnMut() -> f64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Arguments of every kind: zeros, both sides of pi/4, every quadrant,
    /// the edge of the fast range, huge, non-finite, tiny.
    const XS: [f64; 20] = [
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

    fn lanes_give_the_scalar_sin_cos<V: Real>() {
        for start in 0..XS.len() {
            let x = |j: usize| XS[(start + j) % XS.len()];
            let (s, c) = V::from_fn(x).sin_cos();
            let (mut sv, mut cv) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
            s.store(&mut sv);
            c.store(&mut cv);
            for j in 0..V::LANES {
                let (s1, c1) = crate::frame::sin_cos(x(j));
                assert_eq!(sv[j].to_bits(), s1.to_bits(), "sin {}", x(j));
                assert_eq!(cv[j].to_bits(), c1.to_bits(), "cos {}", x(j));
            }
        }
    }

    #[test]
    fn every_width_gives_the_scalar_sin_cos_bit_for_bit() {
        for_each_width!(lanes_give_the_scalar_sin_cos);
    }

    fn pairs_split_into_their_lanes<V: Real>() {
        let q: Vec<f64> = (0..2 * MAX_LANES + 3).map(|k| XS[k % XS.len()]).collect();
        for start in 0..3 {
            for m in 1..=V::LANES {
                let (x, y) = V::from_pairs(&q[start..start + 2 * m]);
                let (mut xv, mut yv) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
                x.store(&mut xv);
                y.store(&mut yv);
                for j in 0..V::LANES {
                    let k = start + 2 * if j < m { j } else { 0 };
                    assert_eq!(xv[j].to_bits(), q[k].to_bits(), "x lane {j} of {m}");
                    assert_eq!(yv[j].to_bits(), q[k + 1].to_bits(), "y lane {j} of {m}");
                }
            }
        }
    }

    #[test]
    fn every_width_splits_pairs_into_lanes() {
        for_each_width!(pairs_split_into_their_lanes);
    }
}
