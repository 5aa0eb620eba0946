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

mod lanes;

pub(crate) use lanes::{lin, lin_sub, strided, turn_x, turn_y, PassLanes};
pub use lanes::{sin_cos, Lanes, Vec3, MAX_LANES};

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::F64x4;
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

/// The lanes of the widest kernels this CPU runs ([`simd_kernel!`]): 8,
/// 4 or 1. A batch of a multiple of it runs in whole passes.
pub(crate) fn widest_lanes() -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        match simd() {
            Simd::Avx512 => 8,
            Simd::Avx2 => 4,
            Simd::None => 1,
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        1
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
                let (s1, c1) = sin_cos(x(j));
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
