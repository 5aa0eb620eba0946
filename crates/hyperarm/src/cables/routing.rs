//! The cable routing: how many cables drive each segment, where their holes
//! are, and the disks they pass; plain data checked against an arm.

use crate::arm::Arm;
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::f64::consts::TAU;

/// Largest number of cables per segment a routing may have.
pub const MAX_CABLES: usize = 256;
/// Default number of cables per segment.
pub const DEFAULT_CABLES: usize = 3;
/// Default drum radius of the cable motors (m): 10 mm.
pub const DEFAULT_DRUM_RADIUS: f64 = 0.01;
/// Default hole radius as a fraction of the arm's shortest link: 0.2, i.e.
/// 20 mm for the paper's 0.1 m links.
pub const DEFAULT_HOLE_RADIUS_PER_LINK: f64 = 0.2;
/// Default disk offsets `h1 = h2` as a fraction of the arm's shortest link:
/// 0.1, i.e. 10 mm either side of the joint centre for 0.1 m links.
pub const DEFAULT_DISK_OFFSET_PER_LINK: f64 = 0.1;
/// Largest hole radius and drum radius a routing may have (m). Larger values
/// are surely a unit mistake, and far larger ones overflow the lengths.
pub const MAX_RADIUS: f64 = 1e3;
/// Smallest drum radius a routing may have (m): motor angles are
/// displacements divided by it.
pub const MIN_DRUM_RADIUS: f64 = 1e-6;

/// Smallest hole radius, as a share of the link length: below it a cable's
/// length changes by less than a thousandth of the link length over a
/// radian of bend, and the inverse of [`crate::cables::CableModel`] loses
/// the angles in round-off.
pub const MIN_HOLE_RADIUS_PER_LINK: f64 = 1e-3;

/// The cable routing of one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentRouting {
    /// Radius `r` of the segment's cable holes (m), the same in every disk
    /// its cables pass. Finite, > 0.
    pub hole_radius: f64,
    /// Angle of the segment's cable 0 about the arm axis (rad), from the local
    /// x-axis towards the y-axis; cable m is at `offset + 2 pi m / k`. Finite.
    pub offset: f64,
    /// Distance from each joint centre of this segment back to its lower disk
    /// on the proximal link (m). Finite, >= 0.
    pub h1: f64,
    /// Distance from each joint centre of this segment to its upper disk on
    /// the distal link (m). Finite, >= 0, `h1 + h2 > 0`.
    pub h2: f64,
    /// Radius of the drums that wind this segment's cables (m), for motor
    /// commands. Finite, > 0.
    pub drum_radius: f64,
}

/// The cable routing of the whole arm: `k` cables per segment and one
/// [`SegmentRouting`] per segment. Plain data; checked against an arm by
/// [`CableRouting::validate`] (done by [`super::CableModel::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CableRouting {
    /// k, the number of cables of every segment (>= 3).
    pub cables: usize,
    /// One entry per segment, base to tip.
    pub segments: Vec<SegmentRouting>,
}

impl CableRouting {
    /// The default routing of an arm with [`DEFAULT_CABLES`] cables per segment.
    /// See [`CableRouting::with_cables`].
    pub fn default_for(arm: &Arm) -> Self {
        Self::with_cables(arm, DEFAULT_CABLES)
    }

    /// The default routing of an arm with `k` cables per segment (a documented
    /// choice for a plausible prototype, not a measurement):
    /// - hole radius `0.2 L_min` for every segment (20 mm for 0.1 m links),
    ///   `L_min` the shortest link of the arm;
    /// - disk offsets `h1 = h2 = 0.1 L_min` (10 mm);
    /// - drum radius [`DEFAULT_DRUM_RADIUS`] (10 mm);
    /// - offsets `offset_i = i * 2 pi / (k N)`: the `k N` cables of the arm are
    ///   spread evenly around the circle, so no two segments share a hole.
    ///
    /// Valid for every valid arm when `3 <= k <= MAX_CABLES`.
    pub fn with_cables(arm: &Arm, k: usize) -> Self {
        let n = arm.segment_count();
        let lmin = arm
            .segments()
            .iter()
            .map(|s| s.link_length)
            .fold(f64::INFINITY, f64::min);
        let segments = (0..n)
            .map(|i| SegmentRouting {
                hole_radius: DEFAULT_HOLE_RADIUS_PER_LINK * lmin,
                offset: i as f64 * TAU / (k * n) as f64,
                h1: DEFAULT_DISK_OFFSET_PER_LINK * lmin,
                h2: DEFAULT_DISK_OFFSET_PER_LINK * lmin,
                drum_radius: DEFAULT_DRUM_RADIUS,
            })
            .collect();
        CableRouting {
            cables: k,
            segments,
        }
    }

    /// The angle of cable `m` of segment `i` (rad): `offset_i + 2 pi m / k`.
    /// Panics if `i >= segments.len()`.
    pub fn hole_angle(&self, i: usize, m: usize) -> f64 {
        self.segments[i].offset + TAU * m as f64 / self.cables as f64
    }

    /// Checks the routing against an arm. Errors ([`Error::InvalidParameter`])
    /// name the field, the value and the rule:
    /// - `routing.cables`: `3 <= k <= MAX_CABLES`;
    /// - `routing.segments`: one entry per arm segment;
    /// - `routing.segments[i].hole_radius`: finite, >= [`MIN_HOLE_RADIUS_PER_LINK`]
    ///   times the link length and <= [`MAX_RADIUS`];
    ///   `.drum_radius`: in [`MIN_DRUM_RADIUS`]..=[`MAX_RADIUS`];
    ///   `.offset`: finite; `.h1`, `.h2`: finite and >= 0, `h1 + h2 > 0` (a
    ///   piece of zero length at the straight pose has no derivative);
    /// - `h1_i + h2_i < L_i` (the two disks on a link of segment i would
    ///   overlap), and across a segment boundary `h2_i + h1_{i+1} < L_i`;
    /// - no two cables of different segments in the same hole (same radius
    ///   and angle, to about 1e-9).
    pub fn validate(&self, arm: &Arm) -> Result<()> {
        let k = self.cables;
        if k < 3 {
            return Err(Error::invalid(
                "routing.cables",
                k,
                ">= 3 (two angles per segment need at least three cables)",
            ));
        }
        if k > MAX_CABLES {
            return Err(Error::invalid(
                "routing.cables",
                k,
                format!("<= {MAX_CABLES}"),
            ));
        }
        let n = arm.segment_count();
        if self.segments.len() != n {
            return Err(Error::invalid(
                "routing.segments",
                format!("{} entries", self.segments.len()),
                format!("one entry per arm segment ({n})"),
            ));
        }
        for (i, (s, seg)) in self.segments.iter().zip(arm.segments()).enumerate() {
            s.validate(i, seg.link_length, self.segments.get(i + 1))?;
        }
        self.check_shared_holes()
    }

    /// No two cables of different segments in the same hole: (radius,
    /// angle) quantised to 1e-9 m / rad.
    fn check_shared_holes(&self) -> Result<()> {
        let k = self.cables;
        let full = (TAU * 1e9).round() as i64;
        let mut seen: HashMap<(i64, i64), (usize, usize)> = HashMap::new();
        for (i, s) in self.segments.iter().enumerate() {
            for m in 0..k {
                let phi = self.hole_angle(i, m).rem_euclid(TAU);
                let key = (
                    (s.hole_radius * 1e9).round() as i64,
                    ((phi * 1e9).round() as i64).rem_euclid(full),
                );
                if let Some(&(j, mj)) = seen.get(&key) {
                    if j != i {
                        return Err(Error::invalid(
                            format!("routing.segments[{i}].offset"),
                            s.offset,
                            format!(
                                "such that no two segments share a hole, but cable {m} of segment {i} and cable {mj} of segment {j} are both at {phi:.9} rad, radius {} m",
                                s.hole_radius
                            ),
                        ));
                    }
                } else {
                    seen.insert(key, (i, m));
                }
            }
        }
        Ok(())
    }
}

impl SegmentRouting {
    /// Checks the routing of segment `i`, whose links are `l` m long,
    /// followed by `next` (the next segment's routing, if any).
    fn validate(&self, i: usize, l: f64, next: Option<&SegmentRouting>) -> Result<()> {
        let s = self;
        let name = |f: &str| format!("routing.segments[{i}].{f}");
        if !s.hole_radius.is_finite() || s.hole_radius <= 0.0 {
            return Err(Error::invalid(
                name("hole_radius"),
                s.hole_radius,
                "finite and > 0 m",
            ));
        }
        if s.hole_radius < MIN_HOLE_RADIUS_PER_LINK * l {
            return Err(Error::invalid(
                name("hole_radius"),
                s.hole_radius,
                format!(
                    ">= {:e} m ({MIN_HOLE_RADIUS_PER_LINK:e} of the link length {l} m: a cable closer to the axis barely changes length)",
                    MIN_HOLE_RADIUS_PER_LINK * l
                ),
            ));
        }
        if s.hole_radius > MAX_RADIUS {
            return Err(Error::invalid(
                name("hole_radius"),
                s.hole_radius,
                format!("<= {MAX_RADIUS} m"),
            ));
        }
        if !s.offset.is_finite() {
            return Err(Error::invalid(name("offset"), s.offset, "finite (rad)"));
        }
        for (f, v) in [("h1", s.h1), ("h2", s.h2)] {
            if !v.is_finite() || v < 0.0 {
                return Err(Error::invalid(name(f), v, "finite and >= 0 m"));
            }
        }
        if s.h1 + s.h2 <= 0.0 {
            return Err(Error::invalid(
                name("h1 + h2"),
                s.h1 + s.h2,
                "> 0 m (a cable piece of zero length at the straight pose has no derivative)",
            ));
        }
        if s.h1 + s.h2 >= l {
            return Err(Error::invalid(
                name("h1 + h2"),
                s.h1 + s.h2,
                format!("< the link length {l} m (the disks on a link would overlap)"),
            ));
        }
        if let Some(next) = next {
            if s.h2 + next.h1 >= l {
                return Err(Error::invalid(
                    format!("routing.segments[{i}].h2 + routing.segments[{}].h1", i + 1),
                    s.h2 + next.h1,
                    format!(
                        "< the link length {l} m of segment {i} (the disks on its last link would overlap)"
                    ),
                ));
            }
        }
        if !s.drum_radius.is_finite() || s.drum_radius <= 0.0 {
            return Err(Error::invalid(
                name("drum_radius"),
                s.drum_radius,
                "finite and > 0 m",
            ));
        }
        if !(MIN_DRUM_RADIUS..=MAX_RADIUS).contains(&s.drum_radius) {
            return Err(Error::invalid(
                name("drum_radius"),
                s.drum_radius,
                format!("in [{MIN_DRUM_RADIUS:e}, {MAX_RADIUS}] m"),
            ));
        }
        Ok(())
    }
}
