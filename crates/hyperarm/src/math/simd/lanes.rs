//! The number type of the kernels ([`Lanes`]: one `f64`, or the lanes of a
//! SIMD register), the 3-vectors of their frames ([`Vec3`]) and the column
//! turns and lane shuffles every kernel uses; the sine and cosine kernel
//! written over them.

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
    /// `(sin x, cos x)` per lane, to about 1 ulp ([`sin_cos`]):
    /// one shared reduction when every lane is within its fast range, else
    /// lane by lane.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let fast = self.abs().lt(Self::splat(SINCOS_FAST_BELOW));
        if Self::all(fast) {
            return sin_cos_reduced(self);
        }
        // a huge or non-finite lane
        let mut a = [0.0; MAX_LANES];
        self.store(&mut a);
        let sc = a.map(sin_cos);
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
pub(crate) fn pairs_lane_by_lane<V: Lanes>(q: &[f64]) -> (V, V) {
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
        sin_cos(self)
    }
    #[inline(always)]
    fn quadrant(y: Self, s: Self, c: Self) -> (Self, Self) {
        quadrant_scalar(y, s, c)
    }
}

/// Beyond this magnitude [`sin_cos`] defers to the standard library (its
/// two-step Cody-Waite reduction stays exact while `n * PIO2_1` is).
pub(crate) const SINCOS_FAST_BELOW: f64 = 100000.0;

/// `(sin x, cos x)` in one call: one argument reduction modulo pi/2 (Cody-Waite,
/// 118 bits of pi/2) shared by the two fdlibm/musl kernel polynomials, instead
/// of two separate library calls each doing its own reduction. Accurate to
/// about 1 ulp like the C library; non-finite or huge arguments (|x| >= 1e5)
/// go to `f64::sin_cos`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // NaN fails the comparison too
    if x.abs().partial_cmp(&SINCOS_FAST_BELOW) != Some(std::cmp::Ordering::Less) {
        return x.sin_cos();
    }
    sin_cos_reduced(x)
}

/// [`sin_cos`] for `|x| < SINCOS_FAST_BELOW` in every lane, written once for
/// every lane width ([`Lanes`]).
#[inline(always)]
pub(crate) fn sin_cos_reduced<T: Lanes>(x: T) -> (T, T) {
    // pi/2 in three parts, the first two with trailing zero bits so that
    // their products with n (|n| < 2^20) are exact (musl __rem_pio2).
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.5707963267341256;
    const PIO2_2: f64 = 6.077100506303966e-11;
    const PIO2_2T: f64 = 2.0222662487959506e-21;
    const TOINT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    let c = T::splat;
    if T::all(x.abs().le(c(std::f64::consts::FRAC_PI_4))) {
        return kernel_sin_cos(x, c(0.0));
    }
    // f = round(x 2 / pi); the low bits of y hold it as an integer
    let y = x * c(INV_PIO2) + c(TOINT);
    let f = y - c(TOINT);
    // x - f pi/2 as a double-double (hi, lo); exactly (x, 0) where f = 0
    let r = x - f * c(PIO2_1);
    let w = f * c(PIO2_2);
    let t = r - w;
    let w = f * c(PIO2_2T) - ((r - t) - w);
    let hi = t - w;
    let lo = (t - hi) - w;
    let (s, co) = kernel_sin_cos(hi, lo);
    T::quadrant(y, s, co)
}

/// The musl kernels `__sin(x, y, 1)` and `__cos(x, y)` on `|x + y| <= pi/4`.
#[inline(always)]
fn kernel_sin_cos<T: Lanes>(x: T, y: T) -> (T, T) {
    const S1: f64 = -0.16666666666666632;
    const S2: f64 = 0.00833333333332249;
    const S3: f64 = -0.0001984126982985795;
    const S4: f64 = 2.7557313707070068e-06;
    const S5: f64 = -2.5050760253406863e-08;
    const S6: f64 = 1.58969099521155e-10;
    const C1: f64 = 0.0416666666666666;
    const C2: f64 = -0.001388888888887411;
    const C3: f64 = 2.480158728947673e-05;
    const C4: f64 = -2.7557314351390663e-07;
    const C5: f64 = 2.087572321298175e-09;
    const C6: f64 = -1.1359647557788195e-11;
    let k = T::splat;
    let z = x * x;
    let w = z * z;
    // sine
    let r = k(S2) + z * (k(S3) + z * k(S4)) + z * w * (k(S5) + z * k(S6));
    let v = z * x;
    let s = x - ((z * (k(0.5) * y - v * r) - y) - v * k(S1));
    // cosine
    let rc = z * (k(C1) + z * (k(C2) + z * k(C3))) + w * w * (k(C4) + z * (k(C5) + z * k(C6)));
    let hz = k(0.5) * z;
    let wc = k(1.0) - hz;
    let c = wc + (((k(1.0) - wc) - hz) + (z * rc - x * y));
    (s, c)
}
