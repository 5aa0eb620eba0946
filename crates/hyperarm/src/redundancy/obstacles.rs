//! Obstacles (not in the paper): spheres, capsules and axis-aligned boxes;
//! the arm's links as capsules; signed distances between them and their
//! gradients with respect to the active angles.
//!
//! The links are the segments between consecutive joint centres of the full
//! chain ([`Arm::joint_frames`] origins: the base, then every link end), each
//! swollen by a `link_radius` into a capsule. The *clearance* of a link to an
//! obstacle is the signed distance between the two surfaces:
//! `min over points x of the link's axis of sdf(x) - link_radius`, with `sdf`
//! the exact signed distance function of the obstacle (negative inside).
//! Every obstacle's `sdf` is convex, so that minimum over the segment is
//! found exactly:
//! - sphere: the projection of the centre onto the segment;
//! - capsule: the closest points of two segments (Ericson, *Real-Time
//!   Collision Detection*, 5.1.9), parallel segments included;
//! - box: `sdf` along the segment is piecewise `sqrt(quadratic)` outside the
//!   box and piecewise linear inside, with pieces that change where the
//!   segment crosses a face plane; the minimum is at an end, at a crossing, at
//!   the minimiser of one of the quadratics, or where two of the six face
//!   distances are equal. Every such candidate (at most 30) is evaluated.
//!
//! The gradient follows from the envelope theorem: with `x` the closest point
//! of the link's axis and `n` the unit gradient of `sdf` there,
//! `d clearance / d theta_m = n . (d x / d theta_m)`, and the point `x` on link
//! k moves with every axis of joints 0..=k: by eq. 1,
//! `d x / d theta_m = sum over those axes j driven by theta_m of z_j x (x - c_j)`
//! (axis direction `z_j`, joint centre `c_j`), summed over the joints up to
//! link k from the axes and centres [`LinkGeometry`] keeps per joint.

use crate::arm::model::Arm;
use crate::error::{check_finite, Error, Result};
use crate::frame::Cols;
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

/// The closest approach of a segment to an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Signed distance from the segment to the obstacle's surface (m;
    /// negative: the segment enters the obstacle this deep).
    pub distance: f64,
    /// Parameter of the closest point on the segment, `x = p0 + t (p1 - p0)`.
    pub t: f64,
    /// The closest point on the segment (m).
    pub point: Vector3<f64>,
    /// The gradient of the distance with respect to the closest point: with
    /// `x = p0 + t (p1 - p0)`, `d distance / d p0 = (1 - t) normal` and
    /// `d distance / d p1 = t normal`. The unit gradient of the obstacle's
    /// signed distance at `point`, except for a segment inside a box whose
    /// deepest point lies where two face distances cross: there the
    /// combination of the two faces' normals (shorter than 1).
    pub normal: Vector3<f64>,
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
fn norm_dir(v: &Vector3<f64>, fallback: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let d = v.norm();
    if d > 0.0 {
        (d, v / d)
    } else {
        (0.0, *fallback)
    }
}

/// A unit vector perpendicular to `u` (the x axis for a zero `u`).
fn any_perpendicular(u: &Vector3<f64>) -> Vector3<f64> {
    if u.norm() == 0.0 {
        return Vector3::x();
    }
    crate::frame::perpendicular_axis(&u.normalize())
}

/// Parameter in [0, 1] of the point of segment `a`-`b` closest to `p`.
fn project(a: &Vector3<f64>, b: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    let u = b - a;
    let uu = u.dot(&u);
    if uu > 0.0 {
        ((p - a).dot(&u) / uu).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Parameters `(t, s)` of the closest points of the segments `p0`-`p1` and
/// `q0`-`q1` (Ericson 5.1.9; for parallel segments one of the closest pairs).
pub fn closest_segment_segment(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> (f64, f64) {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    if a == 0.0 && e == 0.0 {
        return (0.0, 0.0);
    }
    if a == 0.0 {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(&r);
    if e == 0.0 {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(&d2);
    let denom = a * e - b * b;
    let mut t = if denom > 1e-14 * a * e {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut s = (b * t + f) / e;
    if s < 0.0 {
        s = 0.0;
        t = (-c / a).clamp(0.0, 1.0);
    } else if s > 1.0 {
        s = 1.0;
        t = ((b - c) / a).clamp(0.0, 1.0);
    }
    (t, s)
}

/// Exact signed distance of an axis-aligned box and its unit gradient.
fn box_sdf(min: &Vector3<f64>, max: &Vector3<f64>, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let mut out = Vector3::zeros();
    let mut inside = true;
    for k in 0..3 {
        if p[k] < min[k] {
            out[k] = p[k] - min[k];
            inside = false;
        } else if p[k] > max[k] {
            out[k] = p[k] - max[k];
            inside = false;
        }
    }
    if !inside {
        let d = out.norm();
        return (d, out / d);
    }
    // inside (or on the surface): the nearest face
    let mut best = f64::NEG_INFINITY;
    let mut n = Vector3::x();
    for k in 0..3 {
        for (q, sign) in [(min[k] - p[k], -1.0), (p[k] - max[k], 1.0)] {
            if q > best {
                best = q;
                n = Vector3::zeros();
                n[k] = sign;
            }
        }
    }
    (best, n)
}

/// Exact closest approach of the segment `p0`-`p1` to a box (module docs).
fn segment_box(
    min: &Vector3<f64>,
    max: &Vector3<f64>,
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
) -> Contact {
    let u = p1 - p0;
    let mut cand = [0.0f64; 32];
    let mut nc = 0;
    let push = |t: f64, cand: &mut [f64; 32], nc: &mut usize| {
        if t.is_finite() && (0.0..=1.0).contains(&t) && *nc < cand.len() {
            cand[*nc] = t;
            *nc += 1;
        }
    };
    push(0.0, &mut cand, &mut nc);
    push(1.0, &mut cand, &mut nc);
    // face-plane crossings: where a piece of sdf changes
    let mut breaks = [0.0f64; 8];
    let mut nb = 0;
    breaks[nb] = 0.0;
    nb += 1;
    for k in 0..3 {
        if u[k] != 0.0 {
            for bound in [min[k], max[k]] {
                let t = (bound - p0[k]) / u[k];
                if t > 0.0 && t < 1.0 {
                    breaks[nb] = t;
                    nb += 1;
                    push(t, &mut cand, &mut nc);
                }
            }
        }
    }
    breaks[nb] = 1.0;
    nb += 1;
    breaks[..nb].sort_by(f64::total_cmp);
    // outside: per piece the squared distance is a quadratic in t
    for w in breaks[..nb].windows(2) {
        let (ta, tb) = (w[0], w[1]);
        let tm = 0.5 * (ta + tb);
        let pm = p0 + u * tm;
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..3 {
            let bound = if pm[k] < min[k] {
                min[k]
            } else if pm[k] > max[k] {
                max[k]
            } else {
                continue;
            };
            num -= u[k] * (p0[k] - bound);
            den += u[k] * u[k];
        }
        if den > 0.0 {
            push((num / den).clamp(ta, tb), &mut cand, &mut nc);
        }
    }
    // inside: sdf is the largest of six linear face distances
    // l(t) = sign (p0_k + t u_k) - sign bound_k; their pairwise crossings
    let mut lines = [(0.0f64, 0.0f64); 6]; // (value at 0, slope)
    for k in 0..3 {
        lines[2 * k] = (min[k] - p0[k], -u[k]);
        lines[2 * k + 1] = (p0[k] - max[k], u[k]);
    }
    for i in 0..6 {
        for j in i + 1..6 {
            let ds = lines[i].1 - lines[j].1;
            if ds != 0.0 {
                push((lines[j].0 - lines[i].0) / ds, &mut cand, &mut nc);
            }
        }
    }
    let mut best = Contact {
        distance: f64::INFINITY,
        t: 0.0,
        point: *p0,
        normal: Vector3::x(),
    };
    for &t in &cand[..nc] {
        let x = p0 + u * t;
        let (d, n) = box_sdf(min, max, &x);
        if d < best.distance {
            best = Contact {
                distance: d,
                t,
                point: x,
                normal: n,
            };
        }
    }
    if best.distance < 0.0 && best.t > 0.0 && best.t < 1.0 {
        // inside, at a crossing of two face distances (a kink in t): the
        // distance changes with the ends of the segment as the combination of
        // the two faces' normals whose slopes along the segment cancel
        let tie = 1e-12 * (1.0 + best.distance.abs());
        let (mut up, mut down) = (None::<(f64, usize)>, None::<(f64, usize)>);
        for (i, (v0, slope)) in lines.iter().enumerate() {
            if (v0 + slope * best.t - best.distance).abs() <= tie {
                if *slope > 0.0 && up.is_none_or(|(s, _)| *slope > s) {
                    up = Some((*slope, i));
                } else if *slope < 0.0 && down.is_none_or(|(s, _)| *slope < s) {
                    down = Some((*slope, i));
                }
            }
        }
        if let (Some((si, i)), Some((sj, j))) = (up, down) {
            let face = |i: usize| {
                let mut n = Vector3::zeros();
                n[i / 2] = if i.is_multiple_of(2) { -1.0 } else { 1.0 };
                n
            };
            let (wi, wj) = (-sj / (si - sj), si / (si - sj));
            best.normal = face(i) * wi + face(j) * wj;
        }
    }
    best
}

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

/// The links of the real arm for one configuration: the joint centres and
/// the two axes of every joint, from which the velocity of any point of a
/// link follows (the axes of joints 0..=k, through their centres, move link
/// k). Build once per arm ([`LinkGeometry::new`]); then
/// [`LinkGeometry::update`] does not allocate.
#[derive(Debug, Clone)]
pub struct LinkGeometry {
    dof: usize,
    /// Joint centres: the base, then every link end (1 + sum(n_i) points).
    points: Vec<Vector3<f64>>,
    /// Per joint k (at `points[k]`, the start of link k): the axes of its
    /// pitch and yaw, driven by the active angles `2 i` and `2 i + 1` of its
    /// segment i.
    axes: Vec<[Vector3<f64>; 2]>,
    /// Per joint: its segment.
    segment: Vec<usize>,
    /// The active angles' `[s1, c1, s2, c2]` per segment.
    sc: Vec<[f64; 4]>,
    /// Per active angle m: the sum over its joints of the chain's length
    /// from the joint to the end, the longest lever of each
    /// ([`LinkGeometry::point_speed_bound`]).
    lever: Vec<f64>,
}

impl LinkGeometry {
    /// Buffers for `arm`.
    pub fn new(arm: &Arm) -> Self {
        let links = arm.axis_count() / 2;
        let segment = (arm.segments().iter().enumerate())
            .flat_map(|(i, s)| std::iter::repeat_n(i, s.subsegments))
            .collect();
        let mut lever = vec![0.0; arm.dof()];
        let mut beyond = 0.0;
        for (i, s) in arm.segments().iter().enumerate().rev() {
            for _ in 0..s.subsegments {
                beyond += s.link_length;
                lever[2 * i] += beyond;
                lever[2 * i + 1] += beyond;
            }
        }
        LinkGeometry {
            dof: arm.dof(),
            points: vec![Vector3::zeros(); links + 1],
            axes: vec![[Vector3::zeros(); 2]; links],
            segment,
            sc: vec![[0.0; 4]; arm.segment_count()],
            lever,
        }
    }

    /// Number of links, sum(n_i).
    pub fn links(&self) -> usize {
        self.points.len() - 1
    }

    /// The joint centres (1 + sum(n_i) points, base first).
    pub fn points(&self) -> &[Vector3<f64>] {
        &self.points
    }

    /// The ends of link k.
    pub fn link(&self, k: usize) -> (&Vector3<f64>, &Vector3<f64>) {
        (&self.points[k], &self.points[k + 1])
    }

    /// Walks the full chain at the active angles `theta` (N pairs, not
    /// checked), with the axis convention of [`crate::arm::real`].
    pub fn update(&mut self, arm: &Arm, theta: &[[f64; 2]]) {
        // every axis turns two columns of the running rotation
        let mut r = Cols::of(&arm.base().rotation);
        let mut p = arm.base().translation;
        self.points[0] = p;
        let mut link = 0;
        arm.active_sin_cos_into(theta, &mut self.sc);
        for (seg, &[s1, c1, s2, c2]) in arm
            .segments()
            .iter()
            .zip(&self.sc[..theta.len().min(self.sc.len())])
        {
            for j in 0..seg.subsegments {
                let axes = &mut self.axes[link];
                if j % 2 == 0 {
                    axes[0] = r.col(1);
                    r.turn_y(s1, c1);
                    axes[1] = r.col(0);
                    r.turn_x(s2, c2);
                } else {
                    axes[1] = r.col(0);
                    r.turn_x(s2, c2);
                    axes[0] = r.col(1);
                    r.turn_y(s1, c1);
                }
                p += r.col(2) * seg.link_length;
                link += 1;
                self.points[link] = p;
            }
        }
    }

    /// The gradient of a distance whose closest point `x` lies on link `k`,
    /// with unit gradient `normal` at `x`: `out_m = normal . sum_j (z_j x (x
    /// - c_j))` over the axes j of angle m up to joint k (`z_j` through
    /// `c_j`).
    pub fn gradient(&self, k: usize, x: &Vector3<f64>, normal: &Vector3<f64>, out: &mut [f64]) {
        out[..self.dof].fill(0.0);
        for j in 0..=k {
            // normal . (z x d) = z . (d x normal)
            let c = (x - self.points[j]).cross(normal);
            let (m, [pitch, yaw]) = (2 * self.segment[j], &self.axes[j]);
            out[m] += pitch.dot(&c);
            out[m + 1] += yaw.dot(&c);
        }
    }

    /// The largest speed of a point of the arm (m/s) under the active-angle
    /// rates `rate` (2N): the speeds are affine along a link, so the largest
    /// is at a joint centre. A point `x` moved by joints 0..=k has the
    /// velocity `w_k x x - m_k` with the running sums `w_k = sum_j rate_j
    /// z_j` and `m_k = sum_j rate_j z_j x c_j` over their axes.
    pub fn max_point_speed(&self, rate: &[f64]) -> f64 {
        let mut top2 = 0.0f64;
        let (mut w, mut m) = (Vector3::zeros(), Vector3::zeros());
        for (k, ([pitch, yaw], &i)) in self.axes.iter().zip(&self.segment).enumerate() {
            let turn = pitch * rate[2 * i] + yaw * rate[2 * i + 1];
            w += turn;
            m += turn.cross(&self.points[k]);
            top2 = top2.max((w.cross(&self.points[k + 1]) - m).norm_squared());
        }
        top2.sqrt()
    }

    /// An upper bound of [`LinkGeometry::max_point_speed`] that needs no
    /// configuration: `sum_m |rate_m| lever_m`, since a unit axis moves a
    /// point at most as fast as the chain's length from the axis to it.
    pub fn point_speed_bound(&self, rate: &[f64]) -> f64 {
        rate.iter().zip(&self.lever).map(|(r, l)| r.abs() * l).sum()
    }

    /// The velocity Jacobian of a point `x` of link `k` (3 x 2N, one column
    /// per active angle).
    pub fn point_jacobian(&self, k: usize, x: &Vector3<f64>) -> Vec<Vector3<f64>> {
        let mut cols = vec![Vector3::zeros(); self.dof];
        for j in 0..=k {
            let d = x - self.points[j];
            let (m, [pitch, yaw]) = (2 * self.segment[j], &self.axes[j]);
            cols[m] += pitch.cross(&d);
            cols[m + 1] += yaw.cross(&d);
        }
        cols
    }

    /// The clearance of link `k` to `obstacle` with links of `link_radius`.
    pub fn contact(&self, k: usize, obstacle: &Obstacle, link_radius: f64) -> Contact {
        let (p0, p1) = self.link(k);
        let mut c = obstacle.segment_distance(p0, p1);
        c.distance -= link_radius;
        c
    }

    /// The closest link-obstacle pair (`None` without obstacles).
    pub fn closest(&self, obstacles: &[Obstacle], link_radius: f64) -> Option<Clearance> {
        let mut best: Option<Clearance> = None;
        for k in 0..self.links() {
            for (j, o) in obstacles.iter().enumerate() {
                let d = self.contact(k, o, link_radius).distance;
                if best.is_none_or(|b| d < b.distance) {
                    best = Some(Clearance {
                        distance: d,
                        link: k,
                        obstacle: j,
                    });
                }
            }
        }
        best
    }
}

/// The clearance of one link to one obstacle, with its gradient.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkClearance {
    /// Link index (0-based).
    pub link: usize,
    /// Obstacle index (0-based).
    pub obstacle: usize,
    /// Closest approach (the distance is between the surfaces: the link's
    /// radius is subtracted).
    pub contact: Contact,
    /// `d distance / d theta` (2N, flat `theta_1_1, theta_1_2, ...`; m/rad).
    pub gradient: Vec<f64>,
}

impl Arm {
    /// The clearance of every link (capsules of `link_radius`) to every
    /// obstacle at the active angles `theta`, with gradients; link-major
    /// order (`link * obstacles.len() + obstacle`).
    pub fn link_clearances(
        &self,
        theta: &[[f64; 2]],
        obstacles: &[Obstacle],
        link_radius: f64,
    ) -> Result<Vec<LinkClearance>> {
        self.check_theta(theta)?;
        validate_obstacles(obstacles)?;
        if !link_radius.is_finite() || link_radius < 0.0 {
            return Err(Error::invalid(
                "link_radius",
                link_radius,
                "finite and >= 0 m",
            ));
        }
        let mut g = LinkGeometry::new(self);
        g.update(self, theta);
        let mut out = Vec::with_capacity(g.links() * obstacles.len());
        for k in 0..g.links() {
            for (j, o) in obstacles.iter().enumerate() {
                let contact = g.contact(k, o, link_radius);
                let mut gradient = vec![0.0; self.dof()];
                g.gradient(k, &contact.point, &contact.normal, &mut gradient);
                out.push(LinkClearance {
                    link: k,
                    obstacle: j,
                    contact,
                    gradient,
                });
            }
        }
        Ok(out)
    }

    /// The closest link-obstacle pair at the active angles `theta` (`None`
    /// without obstacles).
    pub fn min_clearance(
        &self,
        theta: &[[f64; 2]],
        obstacles: &[Obstacle],
        link_radius: f64,
    ) -> Result<Option<Clearance>> {
        self.check_theta(theta)?;
        validate_obstacles(obstacles)?;
        let mut g = LinkGeometry::new(self);
        g.update(self, theta);
        Ok(g.closest(obstacles, link_radius))
    }
}
