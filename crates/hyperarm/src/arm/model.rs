//! The arm model (paper section II.A-B): N segments of n_i subsegments, each a
//! universal joint followed by a rigid link, the first joint of every segment
//! active and the others coupled to it by eq. 1.
//!
//! The model is immutable once built and validated; algorithms read it and
//! never change it.

use crate::error::{short, Error, Result};
use crate::frame::Frame;
use std::f64::consts::FRAC_PI_2;

/// Largest number of segments a model may have.
pub const MAX_SEGMENTS: usize = 256;
/// Largest number of subsegments (universal joints) a segment may have.
pub const MAX_SUBSEGMENTS: usize = 256;
/// Largest number of revolute axes (2 * sum of n_i) a model may have.
pub const MAX_AXES: usize = 65_536;
/// Longest link (m). Far beyond any real arm; it keeps every position of the
/// kinematics, and the squares the error norms take of them, finite.
pub const MAX_LINK_LENGTH: f64 = 1e3;
/// Largest distance (m) of the base from the world origin along each axis.
pub const MAX_BASE_OFFSET: f64 = 1e6;

/// Limits of the two active angles of a segment (rad), applied to every
/// universal joint of the segment since eq. 1 copies the angles (eq. 28).
///
/// Index 0 is `theta_i1` (first axis of odd joints, about y: "pitch"),
/// index 1 is `theta_i2` (second axis of odd joints, about x: "yaw").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower bounds of `[theta_i1, theta_i2]` (rad).
    pub lower: [f64; 2],
    /// Upper bounds of `[theta_i1, theta_i2]` (rad).
    pub upper: [f64; 2],
}

impl JointLimits {
    /// `-limit <= theta <= limit` on both axes.
    pub fn symmetric(limit: f64) -> Self {
        JointLimits {
            lower: [-limit, -limit],
            upper: [limit, limit],
        }
    }

    /// Whether `theta` lies within the limits (inclusive).
    #[inline]
    pub fn contains(&self, theta: [f64; 2]) -> bool {
        (0..2).all(|k| theta[k] >= self.lower[k] && theta[k] <= self.upper[k])
    }

    /// `theta` clamped into the box.
    #[inline]
    pub fn clamp(&self, theta: [f64; 2]) -> [f64; 2] {
        [
            theta[0].clamp(self.lower[0], self.upper[0]),
            theta[1].clamp(self.lower[1], self.upper[1]),
        ]
    }

    /// The paper's bound on the equivalent bend (eq. 29), the largest
    /// `alpha` of its box: `acos(cos(l1) cos(l2))` (rad) with `l_k` the
    /// larger magnitude of the two bounds of axis k.
    pub fn paper_alpha_max(&self) -> f64 {
        let l1 = self.lower[0].abs().max(self.upper[0].abs());
        let l2 = self.lower[1].abs().max(self.upper[1].abs());
        (l1.cos() * l2.cos()).acos()
    }

    /// The former name of [`JointLimits::paper_alpha_max`].
    #[deprecated(note = "renamed paper_alpha_max")]
    pub fn alpha_max_eq29(&self) -> f64 {
        self.paper_alpha_max()
    }
}

/// One segment: `subsegments` universal joints, each followed by a link of
/// `link_length` metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// n_i >= 1.
    pub subsegments: usize,
    /// L_i > 0 (m).
    pub link_length: f64,
    /// Limits of the segment's active angles (rad).
    pub limits: JointLimits,
}

/// How many segments of `segments[i..]`, at most `max`, have as many
/// subsegments as segment `i`: the segments one SIMD pass of the kernels
/// can share.
pub(crate) fn equal_run(segments: &[Segment], i: usize, max: usize) -> usize {
    let n = segments[i].subsegments;
    segments[i..]
        .iter()
        .take(max)
        .take_while(|s| s.subsegments == n)
        .count()
}

impl Segment {
    /// The segment of the paper's prototype: 6 subsegments, 0.1 m, +-15 deg.
    pub fn paper() -> Self {
        Segment {
            subsegments: 6,
            link_length: 0.1,
            limits: JointLimits::symmetric(15f64.to_radians()),
        }
    }
}

/// The arm: its segments and the pose of its base in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    segments: Vec<Segment>,
    base: Frame,
    axes: usize,
}

impl Arm {
    /// Builds and validates an arm.
    ///
    /// Errors name the field, the value and the rule: `segments` in
    /// 1..=[`MAX_SEGMENTS`], `subsegments` in 1..=[`MAX_SUBSEGMENTS`],
    /// `link_length` finite, > 0 and <= [`MAX_LINK_LENGTH`], limits finite, `lower <= upper`, inside
    /// (-pi/2, pi/2) (a universal joint cannot fold back), and a base made of a
    /// finite proper rotation and a translation within [`MAX_BASE_OFFSET`].
    pub fn new(segments: Vec<Segment>, base: Frame) -> Result<Self> {
        if segments.is_empty() {
            return Err(Error::invalid("segments", 0, ">= 1"));
        }
        if segments.len() > MAX_SEGMENTS {
            return Err(Error::invalid(
                "segments",
                segments.len(),
                format!("<= {MAX_SEGMENTS}"),
            ));
        }
        let mut axes = 0usize;
        for (i, s) in segments.iter().enumerate() {
            let name = |f: &str| format!("segments[{i}].{f}");
            if s.subsegments == 0 {
                return Err(Error::invalid(name("subsegments"), 0, ">= 1"));
            }
            if s.subsegments > MAX_SUBSEGMENTS {
                return Err(Error::invalid(
                    name("subsegments"),
                    s.subsegments,
                    format!("<= {MAX_SUBSEGMENTS}"),
                ));
            }
            if !(s.link_length > 0.0 && s.link_length <= MAX_LINK_LENGTH) {
                return Err(Error::invalid(
                    name("link_length"),
                    short(s.link_length),
                    format!("finite, > 0 and <= {MAX_LINK_LENGTH} m"),
                ));
            }
            for k in 0..2 {
                let (lo, hi) = (s.limits.lower[k], s.limits.upper[k]);
                let lname = |which: &str| name(&format!("limits.{which}[{k}]"));
                for (which, v) in [("lower", lo), ("upper", hi)] {
                    if !v.is_finite() {
                        return Err(Error::invalid(lname(which), v, "finite"));
                    }
                    if v.abs() >= FRAC_PI_2 {
                        return Err(Error::invalid(lname(which), v, "inside (-pi/2, pi/2) rad"));
                    }
                }
                if lo > hi {
                    return Err(Error::invalid(
                        lname("lower"),
                        lo,
                        format!("<= the upper limit {hi}"),
                    ));
                }
            }
            axes += 2 * s.subsegments;
        }
        if axes > MAX_AXES {
            return Err(Error::invalid(
                "axes (2 * sum of subsegments)",
                axes,
                format!("<= {MAX_AXES}"),
            ));
        }
        validate_base(&base)?;
        Ok(Arm {
            segments,
            base,
            axes,
        })
    }

    /// `segments` equal segments, base at the world origin.
    pub fn uniform(segments: usize, segment: Segment) -> Result<Self> {
        if segments > MAX_SEGMENTS {
            return Err(Error::invalid(
                "segments",
                segments,
                format!("<= {MAX_SEGMENTS}"),
            ));
        }
        Arm::new(vec![segment; segments], Frame::identity())
    }

    /// The paper's prototype (section V): 5 segments x 6 subsegments,
    /// L = 0.1 m, +-15 deg on every axis (eq. 28).
    pub fn paper() -> Self {
        Arm {
            segments: vec![Segment::paper(); 5],
            base: Frame::identity(),
            axes: 60,
        }
    }

    /// The same arm with another base pose.
    pub fn with_base(&self, base: Frame) -> Result<Self> {
        Arm::new(self.segments.clone(), base)
    }

    /// The segments, base to tip.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// N, the number of segments.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// 2N, the number of equivalent coordinates (and of active angles).
    pub fn dof(&self) -> usize {
        2 * self.segments.len()
    }

    /// 2 * sum of n_i, the number of revolute axes of the real arm.
    pub fn axis_count(&self) -> usize {
        self.axes
    }

    /// The pose of the base in the world.
    pub fn base(&self) -> &Frame {
        &self.base
    }

    /// Total length of the straight arm (m).
    pub fn reach(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| s.subsegments as f64 * s.link_length)
            .sum()
    }

    /// Checks a vector of equivalent coordinates `q = [beta_1, alpha_1, ...]`.
    pub fn check_q(&self, q: &[f64]) -> Result<()> {
        crate::error::check_vector(
            "q",
            q,
            self.dof(),
            &format!("2N, N = {}", self.segment_count()),
        )
    }

    /// Checks a set of active angles `theta` (N pairs).
    pub fn check_theta(&self, theta: &[[f64; 2]]) -> Result<()> {
        let n = self.segment_count();
        if theta.len() != n {
            return Err(Error::shape(
                "theta",
                format!("({n}, 2) active angles (N = {n})"),
                format!("({}, 2)", theta.len()),
            ));
        }
        crate::error::check_finite("theta", theta.as_flattened())
    }

    /// Checks that `theta` lies within the joint limits of eq. 28.
    pub fn check_limits(&self, theta: &[[f64; 2]]) -> Result<()> {
        for (i, (t, s)) in theta.iter().zip(&self.segments).enumerate() {
            for (k, &v) in t.iter().enumerate() {
                let (lo, hi) = (s.limits.lower[k], s.limits.upper[k]);
                if !(lo..=hi).contains(&v) {
                    return Err(Error::JointLimit {
                        field: format!("theta[{i}][{k}]"),
                        value: v,
                        lower: lo,
                        upper: hi,
                    });
                }
            }
        }
        Ok(())
    }
}

fn validate_base(base: &Frame) -> Result<()> {
    let r = &base.rotation;
    if let Some(v) = r
        .iter()
        .chain(base.translation.iter())
        .find(|v| !v.is_finite())
    {
        return Err(Error::invalid("base", v, "finite"));
    }
    if let Some(v) = base.translation.iter().find(|v| v.abs() > MAX_BASE_OFFSET) {
        return Err(Error::invalid(
            "base translation",
            short(*v),
            format!("within +-{MAX_BASE_OFFSET} m per axis"),
        ));
    }
    check_rotation("base rotation", r)
}

/// Checks that `r` (finite) is a proper rotation: `|R^T R - I| <= 1e-9`
/// entry by entry and `det R > 0`.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `field`, with both figures.
pub(crate) fn check_rotation(field: &str, r: &nalgebra::Matrix3<f64>) -> Result<()> {
    let err = (r.transpose() * r - nalgebra::Matrix3::identity())
        .abs()
        .max();
    if err.is_nan() || err > 1e-9 || r.determinant() <= 0.0 {
        return Err(Error::invalid(
            field,
            format!(
                "a matrix with |R^T R - I| = {err:.1e}, det = {:.6}",
                r.determinant()
            ),
            "a proper rotation (|R^T R - I| <= 1e-9, det = +1)",
        ));
    }
    Ok(())
}
