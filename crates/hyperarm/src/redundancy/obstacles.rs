//! Obstacles (not in the paper): spheres, capsules and axis-aligned boxes;
//! the arm's links as capsules; signed distances between them and their
//! gradients with respect to the active angles.
//!
//! The links are the segments between consecutive joint centres of the full
//! chain ([`crate::Arm::joint_frames`] origins: the base, then every link end), each
//! swollen by a `link_radius` into a capsule. The *clearance* of a link to an
//! obstacle is the signed distance between the two surfaces:
//! `min over points x of the link's axis of sdf(x) - link_radius`, with `sdf`
//! the exact signed distance function of the obstacle (negative inside).
//!
//! The distance kernels are [`super::distance`]; the links, their
//! clearances and the gradients are [`super::links`].

use super::distance::{any_perpendicular, box_sdf, norm_dir, project, segment_box};
pub use super::distance::{closest_segment_segment, Contact};
use crate::error::{check_finite, Error, Result};
use nalgebra::Vector3;

/// Largest number of obstacles of a tracking run.
pub const MAX_OBSTACLES: usize = 1000;

/// An obstacle, in world coordinates (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstacle {
    /// A ball.
    Sphere {
        /// Centre (m).
        center: Vector3<f64>,
        /// Radius (m, > 0).
        radius: f64,
    },
    /// The points within `radius` of the segment `a`-`b` (`a == b` is a ball).
    Capsule {
        /// First end of the axis (m).
        a: Vector3<f64>,
        /// Second end of the axis (m).
        b: Vector3<f64>,
        /// Radius (m, > 0).
        radius: f64,
    },
    /// An axis-aligned box `min <= x <= max` (per coordinate).
    Box {
        /// Lower corner (m).
        min: Vector3<f64>,
        /// Upper corner (m), `> min` in every coordinate.
        max: Vector3<f64>,
    },
}

/// The closest link-obstacle pair of a configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Signed distance between the link's capsule and the obstacle (m).
    pub distance: f64,
    /// Link index (0-based, base to tip; link k joins joint centres k and k+1).
    pub link: usize,
    /// Obstacle index (0-based, in the order given).
    pub obstacle: usize,
}

fn finite3(field: &str, v: &Vector3<f64>) -> Result<()> {
    check_finite(field, v.as_slice())
}

fn positive_radius(field: &str, r: f64) -> Result<()> {
    if !r.is_finite() || r <= 0.0 {
        return Err(Error::invalid(field, r, "finite and > 0 m"));
    }
    Ok(())
}

impl Obstacle {
    /// A sphere.
    pub fn sphere(center: [f64; 3], radius: f64) -> Obstacle {
        Obstacle::Sphere {
            center: Vector3::from(center),
            radius,
        }
    }

    /// A capsule.
    pub fn capsule(a: [f64; 3], b: [f64; 3], radius: f64) -> Obstacle {
        Obstacle::Capsule {
            a: Vector3::from(a),
            b: Vector3::from(b),
            radius,
        }
    }

    /// An axis-aligned box.
    pub fn aabb(min: [f64; 3], max: [f64; 3]) -> Obstacle {
        Obstacle::Box {
            min: Vector3::from(min),
            max: Vector3::from(max),
        }
    }

    /// `"sphere"`, `"capsule"` or `"box"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Sphere { .. } => "sphere",
            Obstacle::Capsule { .. } => "capsule",
            Obstacle::Box { .. } => "box",
        }
    }

    /// A ball that contains the obstacle: `(centre, radius)`.
    pub fn bounding_sphere(&self) -> (Vector3<f64>, f64) {
        match self {
            Obstacle::Sphere { center, radius } => (*center, *radius),
            Obstacle::Capsule { a, b, radius } => ((a + b) * 0.5, 0.5 * (b - a).norm() + radius),
            Obstacle::Box { min, max } => ((min + max) * 0.5, 0.5 * (max - min).norm()),
        }
    }

    /// Checks the obstacle; `field` names it in errors
    /// (`"obstacles[2].radius must be finite and > 0 m, got -1"`).
    pub fn validate(&self, field: &str) -> Result<()> {
        match self {
            Obstacle::Sphere { center, radius } => {
                finite3(&format!("{field}.center"), center)?;
                positive_radius(&format!("{field}.radius"), *radius)
            }
            Obstacle::Capsule { a, b, radius } => {
                finite3(&format!("{field}.a"), a)?;
                finite3(&format!("{field}.b"), b)?;
                positive_radius(&format!("{field}.radius"), *radius)
            }
            Obstacle::Box { min, max } => {
                finite3(&format!("{field}.min"), min)?;
                finite3(&format!("{field}.max"), max)?;
                for k in 0..3 {
                    if min[k] >= max[k] {
                        return Err(Error::invalid(
                            format!("{field}.min[{k}]"),
                            min[k],
                            format!("< max[{k}] = {}", max[k]),
                        ));
                    }
                }
                Ok(())
            }
        }
    }

    /// The exact signed distance from a point to the obstacle's surface (m,
    /// negative inside) and its unit gradient.
    pub fn point_distance(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        match self {
            Obstacle::Sphere { center, radius } => {
                let (d, n) = norm_dir(&(p - center), &Vector3::x());
                (d - radius, n)
            }
            Obstacle::Capsule { a, b, radius } => {
                let t = project(a, b, p);
                let y = a + (b - a) * t;
                let (d, n) = norm_dir(&(p - y), &any_perpendicular(&(b - a)));
                (d - radius, n)
            }
            Obstacle::Box { min, max } => box_sdf(min, max, p),
        }
    }

    /// The closest approach of the segment `p0`-`p1` to the obstacle (exact;
    /// see the module documentation).
    pub fn segment_distance(&self, p0: &Vector3<f64>, p1: &Vector3<f64>) -> Contact {
        match self {
            Obstacle::Sphere { center, radius } => {
                let t = project(p0, p1, center);
                let x = p0 + (p1 - p0) * t;
                let (d, n) = norm_dir(&(x - center), &any_perpendicular(&(p1 - p0)));
                Contact {
                    distance: d - radius,
                    t,
                    point: x,
                    normal: n,
                }
            }
            Obstacle::Capsule { a, b, radius } => {
                let (t, s) = closest_segment_segment(p0, p1, a, b);
                let x = p0 + (p1 - p0) * t;
                let y = a + (b - a) * s;
                let u = p1 - p0;
                let v = b - a;
                let c = u.cross(&v);
                let fallback = if c.norm() > 0.0 {
                    c.normalize()
                } else {
                    any_perpendicular(&u)
                };
                let (d, n) = norm_dir(&(x - y), &fallback);
                Contact {
                    distance: d - radius,
                    t,
                    point: x,
                    normal: n,
                }
            }
            Obstacle::Box { min, max } => segment_box(min, max, p0, p1),
        }
    }
}

/// `|v|` and `v / |v|`, or `(0, fallback)` for a zero vector.
/// Settings of obstacle avoidance: the arm's links as capsules of
/// `link_radius`, kept at least `clearance` from every obstacle.
///
/// In the rate solve every link-obstacle pair whose clearance `d` is below
/// `clearance + margin + activation` adds the inequality (a velocity damper)
/// `grad(d) . theta_dot >= -gain (d - clearance - margin)`; see
/// [`crate::tracking`]. The nodes are checked against `clearance` alone: the
/// `margin` absorbs the second-order error of the Euler steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Avoidance {
    /// Radius of the links' capsules (m, >= 0; default 0: the links' axes).
    pub link_radius: f64,
    /// Smallest allowed distance between a link's capsule and an obstacle
    /// (m, >= 0, default 0: no contact).
    pub clearance: f64,
    /// What the constraints add to `clearance` (m, >= 0, default 0.001).
    pub margin: f64,
    /// Pairs closer than `clearance + margin + activation` are constrained
    /// (m, > 0, default 0.05).
    pub activation: f64,
    /// Gain of the velocity damper (1/s, > 0, default 20): the distance may
    /// fall towards `clearance + margin` at most at `gain (d - clearance - margin)` m/s.
    pub gain: f64,
}

impl Default for Avoidance {
    fn default() -> Self {
        Avoidance {
            link_radius: 0.0,
            clearance: 0.0,
            margin: 0.001,
            activation: 0.05,
            gain: 20.0,
        }
    }
}

impl Avoidance {
    /// Checks the settings; errors name the field
    /// (`"avoidance.link_radius must be finite and >= 0 m, got -1"`).
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("avoidance.link_radius", self.link_radius),
            ("avoidance.clearance", self.clearance),
            ("avoidance.margin", self.margin),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(Error::invalid(name, v, "finite and >= 0 m"));
            }
        }
        if !self.activation.is_finite() || self.activation <= 0.0 {
            return Err(Error::invalid(
                "avoidance.activation",
                self.activation,
                "finite and > 0 m",
            ));
        }
        if !self.gain.is_finite() || self.gain <= 0.0 {
            return Err(Error::invalid(
                "avoidance.gain",
                self.gain,
                "finite and > 0 1/s",
            ));
        }
        Ok(())
    }
}

/// Checks a list of obstacles (at most [`MAX_OBSTACLES`]); errors name the
/// obstacle by index (`obstacles[2].radius`).
pub fn validate_obstacles(obstacles: &[Obstacle]) -> Result<()> {
    if obstacles.len() > MAX_OBSTACLES {
        return Err(Error::invalid(
            "obstacles (count)",
            obstacles.len(),
            format!("<= {MAX_OBSTACLES}"),
        ));
    }
    for (i, o) in obstacles.iter().enumerate() {
        o.validate(&format!("obstacles[{i}]"))?;
    }
    Ok(())
}
