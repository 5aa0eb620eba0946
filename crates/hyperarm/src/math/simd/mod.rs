//! Lane-generic arithmetic for the hot loops.
//!
//! The sin/cos kernel, the closed-form segment sums of eq. 5, the segment
//! product of eq. 6, the Jacobian columns of eqs. 7-12 and the segment step
//! of the joint walk (eqs. 22-23) are written once over [`Lanes`]: `f64` (one
//! value) or, on x86-64, `F64x4` (four values in an AVX2 register) and
//! `F64x8` (eight in an AVX-512 register). The lanes hold configurations of
//! a batch ([`Arm::fk_many`](crate::Arm::fk_many) and the batch Jacobians)
//! or segments of one arm (their sines, cosines and bend sums, or the
//! joint walk's segment terms, before the sequential frame products, whose
//! 3-vectors are [`Vec3`]s). A
//! lane does exactly the scalar operations in the same order (no
//! reassociation; a multiply-add is fused only where the kernel says so,
//! [`Lanes::mul_add`], and then on every width), so every width gives the
//! scalar numbers bit for bit. Branches of the scalar code become per-lane
//! selects; where they depend on the data, both sides run only when the
//! lanes disagree.
//!
//! The widest kernels the CPU has are chosen at run time (the crate-private
//! `simd_kernel!` and `fused_fn!` macros): AVX-512F, else AVX2 with FMA, else
//! scalar code, whose `f64::mul_add` is then the C library's (correctly
//! rounded, so the same numbers, only slower).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The most lanes of any [`Lanes`].
pub const MAX_LANES: usize = 8;

/// A number type the kinematic kernels are written over: `f64`, or four or
/// eight lanes (internal, x86-64).
pub trait Lanes:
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
    /// `(sin x, cos x)` per lane, to about 1 ulp ([`crate::math::trig::sin_cos`]):
    /// one shared reduction when every lane is within its fast range, else
    /// lane by lane.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let fast = self
            .abs()
            .lt(Self::splat(crate::math::trig::SINCOS_FAST_BELOW));
        if Self::all(fast) {
            return crate::math::trig::sin_cos_reduced(self);
        }
        // a huge or non-finite lane
        let mut a = [0.0; MAX_LANES];
        self.store(&mut a);
        let sc = a.map(crate::math::trig::sin_cos);
        (Self::from_fn(|j| sc[j].0), Self::from_fn(|j| sc[j].1))
    }
    /// `(sin, cos)` of `x = r + q pi/2` from `(s, c) = (sin r, cos r)` and
    /// `y = x 2/pi + 1.5 2^52` of a Cody-Waite reduction, whose low mantissa
    /// bits hold `q = round(x 2/pi)` (two's complement).
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self);
}

/// A 3-vector of a frame in the kernels: `[T; 3]`, one [`Lanes`] per
/// component (one frame, or one per lane of a batch), or, on x86-64, the
/// components x, y, z of one frame in the lanes of one AVX2 register (the
/// sequential frame products of one arm in fewer instructions).
/// Every operation is the same IEEE operation per component in both, so
/// both give the same numbers bit for bit.
pub trait Vec3: Copy {
    /// The components' type.
    type S: Lanes;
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
    /// `self k + o`, each component rounded once ([`Lanes::mul_add`]).
    fn mul_add(self, k: Self::S, o: Self) -> Self;
    /// `self x o`: `(a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0)`.
    fn cross(self, o: Self) -> Self;
}

impl<T: Lanes> Vec3 for [T; 3] {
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
    pub(crate) fn store<V: Lanes>(&mut self, v: [V; K]) {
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

/// [`Lanes::from_pairs`] one lane at a time.
#[inline(always)]
fn pairs_lane_by_lane<V: Lanes>(q: &[f64]) -> (V, V) {
    let m = q.len() / 2;
    let at = |j: usize, k: usize| q[2 * if j < m { j } else { 0 } + k];
    (V::from_fn(|j| at(j, 0)), V::from_fn(|j| at(j, 1)))
}

/// Lane j of the result is `q[j * stride + k]`: coordinate k of the j-th of
/// `V::LANES` configurations stored one after the other (a function, not a
/// closure, in the lane kernels: a closure does not get the SIMD target
/// features of the function it is used in).
#[inline(always)]
pub(crate) fn strided<V: Lanes>(q: &[f64], stride: usize, k: usize) -> V {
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

impl Lanes for f64 {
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
        crate::math::trig::sin_cos(self)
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
            $crate::math::simd::fused_fn! {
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
/// ([`Lanes::mul_add`]) are then one instruction each, not a call into the C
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
                    $(type $lanes = $crate::math::simd::F64x8;)?
                    $body
                }
                #[target_feature(enable = "avx2,fma")]
                fn avx2 $(<const $c: usize>)? ($($arg: $ty),*) $(-> $ret)? {
                    $(type $lanes = $crate::math::simd::F64x4;)?
                    $body
                }
                match $crate::math::simd::simd() {
                    // SAFETY: the CPU has AVX-512F (detected)
                    $crate::math::simd::Simd::Avx512 => {
                        return unsafe { avx512::<$($c)?>($($arg),*) };
                    }
                    // SAFETY: the CPU has AVX2 and FMA (detected)
                    $crate::math::simd::Simd::Avx2 => return unsafe { avx2::<$($c)?>($($arg),*) },
                    $crate::math::simd::Simd::None => {}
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

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx2;
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx512;

/// Runs the generic test function `$f::<V>()` for every lane type `V` this
/// CPU can run: `f64`, and `F64x4` / `F64x8` where it has AVX2 / AVX-512F.
#[cfg(test)]
macro_rules! for_each_width {
    ($f:ident) => {{
        #[cfg(target_arch = "x86_64")]
        {
            if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
                $f::<$crate::math::simd::F64x4>();
            }
            if is_x86_feature_detected!("avx512f") {
                $f::<$crate::math::simd::F64x8>();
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

    fn lanes_give_the_scalar_sin_cos<V: Lanes>() {
        for start in 0..XS.len() {
            let x = |j: usize| XS[(start + j) % XS.len()];
            let (s, c) = V::from_fn(x).sin_cos();
            let (mut sv, mut cv) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
            s.store(&mut sv);
            c.store(&mut cv);
            for j in 0..V::LANES {
                let (s1, c1) = crate::math::trig::sin_cos(x(j));
                assert_eq!(sv[j].to_bits(), s1.to_bits(), "sin {}", x(j));
                assert_eq!(cv[j].to_bits(), c1.to_bits(), "cos {}", x(j));
            }
        }
    }

    #[test]
    fn every_width_gives_the_scalar_sin_cos_bit_for_bit() {
        for_each_width!(lanes_give_the_scalar_sin_cos);
    }

    fn pairs_split_into_their_lanes<V: Lanes>() {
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
