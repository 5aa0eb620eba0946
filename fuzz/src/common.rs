//! Shared input decoding of the fuzz targets: sizes and floats from the raw
//! bytes, with the interesting floats (NaN, infinities, zero, subnormals,
//! huge values, multiples of pi) over-represented.

use arbitrary::Unstructured;
use hyperarm::{Arm, Frame, JointLimits, Segment};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const SPECIAL: [f64; 20] = [
    0.0,
    -0.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    f64::EPSILON,
    1.0,
    -1.0,
    PI,
    -PI,
    TAU,
    FRAC_PI_2,
    -FRAC_PI_2,
    1e300,
    1e17,
    0.2617993877991494, // 15 deg
];

/// A float: any bit pattern, a moderate value or a special one.
pub fn float(u: &mut Unstructured) -> f64 {
    match u.int_in_range(0u8..=9).unwrap_or(0) {
        0 | 1 => f64::from_bits(u.arbitrary::<u64>().unwrap_or(0)),
        2 => SPECIAL[u.choose_index(SPECIAL.len()).unwrap_or(0)],
        _ => moderate(u, 4.0),
    }
}

/// A finite float in [-scale, scale].
pub fn moderate(u: &mut Unstructured, scale: f64) -> f64 {
    let x = u.arbitrary::<u32>().unwrap_or(0) as f64 / u32::MAX as f64;
    (2.0 * x - 1.0) * scale
}

/// `n` floats.
pub fn floats(u: &mut Unstructured, n: usize) -> Vec<f64> {
    (0..n).map(|_| float(u)).collect()
}

/// A size, mostly small, sometimes 0 or huge.
pub fn size(u: &mut Unstructured, small: usize) -> usize {
    match u.int_in_range(0u8..=15).unwrap_or(0) {
        0 => 0,
        1 => u.arbitrary::<u16>().unwrap_or(0) as usize,
        2 => usize::MAX,
        _ => u.int_in_range(1..=small).unwrap_or(1),
    }
}

/// A pose: identity, a random proper rotation, or arbitrary floats.
pub fn base(u: &mut Unstructured) -> Frame {
    match u.int_in_range(0u8..=3).unwrap_or(0) {
        0 => Frame::identity(),
        1 | 2 => {
            let axis = Vector3::new(moderate(u, 1.0), moderate(u, 1.0), moderate(u, 1.0));
            let axis = if axis.norm() < 1e-6 {
                Vector3::z_axis()
            } else {
                Unit::new_normalize(axis)
            };
            let rot = Rotation3::from_axis_angle(&axis, moderate(u, PI)).into_inner();
            Frame::new(
                rot,
                Vector3::new(moderate(u, 5.0), moderate(u, 5.0), moderate(u, 5.0)),
            )
        }
        _ => {
            let v = floats(u, 12);
            Frame::new(
                Matrix3::from_row_slice(&v[..9]),
                Vector3::new(v[9], v[10], v[11]),
            )
        }
    }
}

/// Segments from sizes and floats (some invalid on purpose).
pub fn segments(u: &mut Unstructured, max_segments: usize, max_sub: usize) -> Vec<Segment> {
    let count = if u.int_in_range(0u8..=31).unwrap_or(0) == 0 {
        size(u, 300).min(300)
    } else {
        u.int_in_range(1..=max_segments).unwrap_or(1)
    };
    (0..count)
        .map(|_| {
            let sane = u.int_in_range(0u8..=7).unwrap_or(0) != 0;
            if sane {
                let a = moderate(u, 1.5);
                let b = moderate(u, 1.5);
                let c = moderate(u, 1.5);
                let d = moderate(u, 1.5);
                Segment {
                    subsegments: u.int_in_range(1..=max_sub).unwrap_or(1),
                    link_length: 0.01 + moderate(u, 1.0).abs(),
                    limits: JointLimits {
                        lower: [a.min(b), c.min(d)],
                        upper: [a.max(b), c.max(d)],
                    },
                }
            } else {
                let v = floats(u, 5);
                Segment {
                    subsegments: size(u, max_sub),
                    link_length: v[0],
                    limits: JointLimits {
                        lower: [v[1], v[2]],
                        upper: [v[3], v[4]],
                    },
                }
            }
        })
        .collect()
}

/// An arm (or the error its construction gave, checked to be typed).
pub fn arm(u: &mut Unstructured, max_segments: usize, max_sub: usize) -> Option<Arm> {
    let segs = segments(u, max_segments, max_sub);
    let base = base(u);
    match Arm::new(segs, base) {
        Ok(arm) => Some(arm),
        Err(e) => {
            assert!(
                matches!(e, hyperarm::Error::InvalidParameter { .. }),
                "Arm::new: unexpected error {e:?}"
            );
            assert!(!e.to_string().is_empty());
            None
        }
    }
}

/// Whether the arm's sizes are moderate (no overflow possible in its
/// kinematics): links and base translation within 1e6 m.
pub fn moderate_arm(arm: &Arm) -> bool {
    arm.segments().iter().all(|s| s.link_length <= 1e6)
        && arm.base().translation.iter().all(|v| v.abs() <= 1e6)
}

pub fn pairs(x: &[f64]) -> Vec<[f64; 2]> {
    x.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
}

pub fn frame_finite(f: &Frame) -> bool {
    f.rotation
        .iter()
        .chain(f.translation.iter())
        .all(|v| v.is_finite())
}
