//! Scalar trigonometry of the kernels: sine and cosine with one argument
//! reduction (written over the lanes in [`crate::math::simd`], whose
//! `Lanes::sin_cos` calls it), an arctangent, angle wrapping and a hypot for
//! unit-range arguments. Each is accurate to about 1 ulp, as the C library,
//! and faster here.

pub use crate::math::simd::sin_cos;

/// `angle` wrapped into (-pi, pi].
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if angle > -PI && angle <= PI {
        return angle;
    }
    // one turn off: angle -+ TAU is exact (Sterbenz: TAU / 2 <= |angle| <= 2 TAU)
    if angle > PI && angle <= 3.0 * PI {
        return angle - TAU;
    }
    if angle <= -PI && angle > -3.0 * PI {
        let w = angle + TAU;
        return if w <= -PI { w + TAU } else { w };
    }
    // rem_euclid is exact, so w lies in [-pi, pi] for every finite angle
    // (subtracting TAU * floor(...) misses by far more than 2 pi beyond ~1e17)
    let w = (angle + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// `atan2(y, x)` by the fdlibm/musl algorithm (argument reduction to
/// `|t| <= 7/16` around atan(1/2), atan(1), atan(3/2), atan(inf), then an
/// 11-term odd polynomial), about 1 ulp like the C library and about twice as
/// fast as `f64::atan2` here. Zeros, infinities, NaN and ratios beyond 2^60
/// or below 2^-60 go to `f64::atan2`.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    const PI_LO: f64 = 1.2246467991473532e-16;
    let (ax, ay) = (x.abs(), y.abs());
    const BIG: f64 = 1.152921504606847e+18; // 2^60
    if !(ax > 0.0 && ay > 0.0 && ax < f64::INFINITY && ay < f64::INFINITY)
        || ay > ax * BIG
        || ax > ay * BIG
    {
        return y.atan2(x);
    }
    let z = atan_positive(ay / ax);
    match (x < 0.0, y < 0.0) {
        (false, false) => z,
        (false, true) => -z,
        (true, false) => std::f64::consts::PI - (z - PI_LO),
        (true, true) => (z - PI_LO) - std::f64::consts::PI,
    }
}

/// musl's `atan` for a finite `t > 0`.
#[inline(always)]
fn atan_positive(t: f64) -> f64 {
    const ATANHI: [f64; 4] = [
        0.4636476090008061,
        std::f64::consts::FRAC_PI_4,
        0.982793723247329,
        std::f64::consts::FRAC_PI_2,
    ];
    const ATANLO: [f64; 4] = [
        2.2698777452961687e-17,
        3.061616997868383e-17,
        1.3903311031230998e-17,
        6.123233995736766e-17,
    ];
    const AT: [f64; 11] = [
        0.3333333333333293,
        -0.19999999999876483,
        0.14285714272503466,
        -0.11111110405462356,
        0.09090887133436507,
        -0.0769187620504483,
        0.06661073137387531,
        -0.058335701337905735,
        0.049768779946159324,
        -0.036531572744216916,
        0.016285820115365782,
    ];
    let (id, x) = if t < 0.4375 {
        if t < 7.450580596923828e-09 {
            // 2^-27
            return t;
        }
        (usize::MAX, t)
    } else if t < 0.6875 {
        (0, (2.0 * t - 1.0) / (2.0 + t))
    } else if t < 1.1875 {
        (1, (t - 1.0) / (t + 1.0))
    } else if t < 2.4375 {
        (2, (t - 1.5) / (1.0 + 1.5 * t))
    } else {
        (3, -1.0 / t)
    };
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    if id == usize::MAX {
        return x - x * (s1 + s2);
    }
    ATANHI[id] - ((x * (s1 + s2) - ATANLO[id]) - x)
}

/// `hypot(a, b)` for `|a|, |b| <= 1` (sines and cosines): the plain square
/// root of the sum of squares, which neither overflows nor loses accuracy
/// unless both are below 1e-150, where `f64::hypot` takes over.
#[inline(always)]
pub fn hypot1(a: f64, b: f64) -> f64 {
    let s = a * a + b * b;
    if s > 1e-300 {
        s.sqrt()
    } else {
        a.hypot(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let (ia, ib) = (a.to_bits() as i64, b.to_bits() as i64);
        let (ia, ib) = (
            if ia < 0 { i64::MIN - ia } else { ia },
            if ib < 0 { i64::MIN - ib } else { ib },
        );
        ia.abs_diff(ib)
    }

    #[test]
    fn wrap_angle_one_turn_off_is_exact() {
        use std::f64::consts::{PI, TAU};
        let mut x = -3.0 * PI - 0.5;
        while x < 3.0 * PI + 0.5 {
            let w = wrap_angle(x);
            assert!(w > -PI && w <= PI, "{x}");
            let r = (x + PI).rem_euclid(TAU) - PI;
            assert!(
                (w - r).abs() < 1e-15 || (w - r).abs() > TAU - 1e-12,
                "{x}: {w} vs {r}"
            );
            x += 0.000_913;
        }
        for x in [PI, -PI, 3.0 * PI, -3.0 * PI, PI + 1e-15, -PI - 1e-15] {
            let w = wrap_angle(x);
            assert!(w > -PI && w <= PI, "{x}: {w}");
        }
        assert_eq!(wrap_angle(-PI), PI);
    }

    #[test]
    fn atan2_matches_the_library() {
        let mut worst = 0u64;
        let mut rng = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..400_000 {
            // magnitudes over 2^-70 .. 2^70 and both signs
            let y = (next() - 0.5) * (2f64).powf(140.0 * next() - 70.0);
            let x = (next() - 0.5) * (2f64).powf(140.0 * next() - 70.0);
            let (a, e) = (atan2(y, x), y.atan2(x));
            worst = worst.max(ulps(a, e));
            assert!(ulps(a, e) <= 2, "atan2({y:e}, {x:e}) = {a:e} vs {e:e}");
        }
        for &(y, x) in &[
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (0.0, 0.0),
            (-0.0, -0.0),
            (1.0, 0.0),
            (-1.0, -0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (f64::INFINITY, 1.0),
            (1.0, f64::NEG_INFINITY),
            (f64::NAN, 1.0),
            (1e-300, 1.0),
            (1.0, 1e-300),
            (0.5, 1.0),
            (1.5, 1.0),
            (2.4375, 1.0),
            (0.4375, 1.0),
            (0.6875, 1.0),
            (1.1875, 1.0),
        ] {
            let (a, e) = (atan2(y, x), y.atan2(x));
            assert!(
                a.to_bits() == e.to_bits() || ulps(a, e) <= 1,
                "atan2({y}, {x})"
            );
        }
        assert!(worst <= 2);
    }

    #[test]
    fn sin_cos_matches_the_library() {
        let mut worst = (0u64, 0u64);
        let mut x = -2000.0;
        // a non-round step so that the points are not multiples of pi/2
        while x < 2000.0 {
            let (s, c) = sin_cos(x);
            let (se, ce) = x.sin_cos();
            assert!(
                (s - se).abs() <= 2.3e-16 && (c - ce).abs() <= 2.3e-16,
                "x = {x}"
            );
            worst = (worst.0.max(ulps(s, se)), worst.1.max(ulps(c, ce)));
            x += 0.000_731_3;
        }
        // within one ulp of the library away from the zeros (the absolute
        // bound above covers those)
        for &x in &[
            1e-300, 1e-9, 0.1, 0.785, 0.786, 1.0, 1.57, 3.0, 1e4, 99_999.0,
        ] {
            for x in [x, -x] {
                let (s, c) = sin_cos(x);
                assert!(ulps(s, x.sin()) <= 1 && ulps(c, x.cos()) <= 1, "x = {x}");
            }
        }
        // exact at the special points, defer beyond the fast range
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
        for x in [1e5, -3e7, 1e300] {
            assert_eq!(sin_cos(x), x.sin_cos());
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
        // the multiples of pi/2 where the reduction cancels most
        for k in -60_000i64..60_000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(x);
            let (se, ce) = x.sin_cos();
            assert!(
                (s - se).abs() <= 2.3e-16 && (c - ce).abs() <= 2.3e-16,
                "x = {x}"
            );
        }
        assert!(worst.0 <= 2 && worst.1 <= 2, "worst ulps {worst:?}");
    }
}
