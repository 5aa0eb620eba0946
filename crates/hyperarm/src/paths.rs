//! Paths for the end effector to track (paper section V.A, eqs. 25-27): the
//! spatial arc, a straight line and a list of waypoints, each a list of
//! [`Node`]s (a target position `p_t` and a target end direction `a_t`).
//!
//! The paper tracks the z-axis of the end frame only (section IV.A), so a node
//! has a position and a unit direction, no roll. How `a_t` is chosen along a
//! path is a [`DirectionRule`].
//!
//! Every constructor validates its input and names the field, the value and
//! the rule it breaks. Direction vectors (the rule's fixed vector, the arc's
//! normal, per-node directions) are normalised; zero or non-finite vectors are
//! rejected.

use crate::error::{check_finite, short, Error, Result};
use nalgebra::{Matrix3, Vector3};

/// Largest number of nodes a path may have.
pub const MAX_NODES: usize = 1_000_000;

/// How far from perpendicular the arc's normal `n_c` and radius vector `R_0`
/// may be: `|n_c . R_0| / (|n_c| |R_0|) <= PERPENDICULAR_TOLERANCE`.
pub const PERPENDICULAR_TOLERANCE: f64 = 1e-9;

/// One target of the path: the position `p_t` (m) and the unit direction `a_t`
/// the end z-axis must point along (eqs. 14-16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Target position `p_t` of the end point (m, world frame).
    pub position: Vector3<f64>,
    /// Target direction `a_t` of the end z-axis (unit, world frame).
    pub direction: Vector3<f64>,
}

impl Node {
    /// A node from a position and a direction; the direction is normalised.
    ///
    /// Errors: a non-finite position, a zero or non-finite direction.
    pub fn new(position: Vector3<f64>, direction: Vector3<f64>) -> Result<Node> {
        check_point("node.position", &position)?;
        Ok(Node {
            position,
            direction: unit("node.direction", &direction)?,
        })
    }
}

/// How the target direction `a_t` of every node is chosen. The paper does not
/// say which `a_t` it tracked along its arc.
#[derive(Debug, Clone, PartialEq)]
pub enum DirectionRule {
    /// The same direction at every node (normalised; must be finite, non-zero).
    Fixed(Vector3<f64>),
    /// The unit tangent of the path in the direction of travel: analytic for
    /// the arc and the line, the normalised difference of the neighbours
    /// (one-sided at the two ends) for waypoints.
    Tangent,
    /// One direction per node, given (each normalised; must be finite,
    /// non-zero; as many as there are nodes).
    PerNode(Vec<Vector3<f64>>),
}

/// The direction rule of the paper scenario: [`DirectionRule::Fixed`] along
/// world +x.
///
/// The paper leaves `a_t` open. +x is chosen because:
/// - it is the direction of the only measurement of the paper's own loop
///   (docs/tracking.md, "The paper scenario: figures": the paper's
///   (beta, alpha) loop with eq. 29 reproduces the paper's error figures
///   with `a_t = +x`), so the project's result and
///   the eq. 29 report can be compared with it;
/// - every node of the arc is reachable with it within the exact limits of
///   eq. 28 (the paper-claim test of this crate checks all 101);
/// - a fixed direction is the plainest reading of "the Z-axis direction
///   deviation ... and the desired point" (section IV.A): the tool keeps its
///   heading while its tip follows the arc, as for an inspection or a
///   spraying task, and it is an option ([`DirectionRule`]) anyway.
pub fn paper_direction_rule() -> DirectionRule {
    DirectionRule::Fixed(Vector3::x())
}

/// `[x, y, z]` with full precision, for messages.
fn fmt_vec(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", short(v[0]), short(v[1]), short(v[2]))
}

fn check_point(field: &str, p: &Vector3<f64>) -> Result<()> {
    match p.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            field: field.to_string(),
            index,
            value: p[index],
        }),
    }
}

/// `|v|` for a finite `v`, without the underflow or overflow of the squares:
/// the plain norm where it is exact, else scaled by the largest component
/// (`[0, 0, 1e-300]` has length 1e-300, not 0).
fn length(v: &Vector3<f64>) -> f64 {
    let n = v.norm();
    if n.is_finite() && n > 1e-150 {
        return n;
    }
    let m = v.amax();
    if m == 0.0 {
        0.0
    } else {
        m * (v / m).norm()
    }
}

/// `v / |v|`, or an error naming `field` if `v` is zero or not finite; any
/// non-zero finite vector has a direction, however short or long.
///
/// # Errors
/// [`Error::NonFinite`] for a NaN or an infinity, [`Error::InvalidParameter`]
/// for the zero vector.
pub(crate) fn unit(field: &str, v: &Vector3<f64>) -> Result<Vector3<f64>> {
    check_point(field, v)?;
    let n = v.norm();
    if n.is_finite() && n > 1e-150 {
        return Ok(v / n);
    }
    if v.amax() == 0.0 {
        return Err(Error::invalid(field, fmt_vec(v), "a non-zero vector"));
    }
    let w = v / v.amax();
    Ok(w / w.norm())
}

/// Nodes given from outside (a path a caller built): 1..=[`MAX_NODES`] of
/// them, finite positions, finite non-zero directions, returned with unit
/// directions.
///
/// # Errors
/// [`Error::InvalidParameter`] for the count or a direction (naming
/// `nodes[i].direction`), [`Error::NonFinite`] for a position (naming
/// `nodes[i].position`).
pub fn checked_nodes(nodes: &[Node]) -> Result<Vec<Node>> {
    if nodes.is_empty() {
        return Err(Error::invalid("nodes (count)", 0, ">= 1"));
    }
    if nodes.len() > MAX_NODES {
        return Err(Error::invalid(
            "nodes (count)",
            nodes.len(),
            format!("<= {MAX_NODES}"),
        ));
    }
    nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            check_finite(&format!("nodes[{i}].position"), n.position.as_slice())?;
            Ok(Node {
                position: n.position,
                direction: unit(&format!("nodes[{i}].direction"), &n.direction)?,
            })
        })
        .collect()
}

fn check_count(field: &str, nodes: usize) -> Result<()> {
    if nodes < 2 {
        return Err(Error::invalid(field, nodes, ">= 2"));
    }
    if nodes > MAX_NODES {
        return Err(Error::invalid(field, nodes, format!("<= {MAX_NODES}")));
    }
    Ok(())
}

/// The cross-product matrix `n^x` (`n^x v = n x v`).
pub fn skew(n: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -n[2], n[1], n[2], 0.0, -n[0], -n[1], n[0], 0.0)
}

/// Eq. 26, Rodrigues' formula: `e^{eta n^x} = I + sin(eta) n^x + (1 - cos(eta))
/// n^x n^x`, the rotation by `eta` (rad) about the unit axis `n`.
pub fn rodrigues(n: &Vector3<f64>, eta: f64) -> Matrix3<f64> {
    let k = skew(n);
    let (s, c) = eta.sin_cos();
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// The spatial arc of eqs. 25-26: `P_c(eta) = O_c + e^{eta n_c^x} R_0` for
/// `eta` from `eta_start` to `eta_end`, sampled at `nodes` equally spaced
/// central angles (both ends included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Centre `O_c` (m).
    pub centre: Vector3<f64>,
    /// Normal `n_c` of the arc's plane (normalised when used; must be finite,
    /// non-zero and perpendicular to `radius`).
    pub normal: Vector3<f64>,
    /// Radius vector `R_0` from the centre to the point at `eta = 0` (m).
    pub radius: Vector3<f64>,
    /// First central angle (rad).
    pub eta_start: f64,
    /// Last central angle (rad), different from `eta_start`.
    pub eta_end: f64,
    /// Number of nodes, 2..=[`MAX_NODES`].
    pub nodes: usize,
}

impl Arc {
    /// The arc of eq. 27: `O_c = [0.35, -0.05, 1.45]` m, `n_c = [0, 0, 1]`,
    /// `R_0 = [0, 0.3, 0]` m, `eta` from 0 to 100 deg, 101 nodes (section V.B:
    /// "divided equally into 100 segments with 101 nodes").
    pub fn paper() -> Arc {
        Arc {
            centre: Vector3::new(0.35, -0.05, 1.45),
            normal: Vector3::z(),
            radius: Vector3::new(0.0, 0.3, 0.0),
            eta_start: 0.0,
            eta_end: 100f64.to_radians(),
            nodes: 101,
        }
    }

    /// Checks the arc; returns the unit normal.
    pub fn validate(&self) -> Result<Vector3<f64>> {
        check_point("arc.centre", &self.centre)?;
        let n = unit("arc.normal", &self.normal)?;
        check_point("arc.radius", &self.radius)?;
        let r = length(&self.radius);
        if r == 0.0 {
            return Err(Error::invalid(
                "arc.radius",
                fmt_vec(&self.radius),
                "a non-zero vector (m)",
            ));
        }
        let off = n.dot(&self.radius).abs() / r;
        if off > PERPENDICULAR_TOLERANCE {
            return Err(Error::invalid(
                "arc.normal",
                fmt_vec(&self.normal),
                format!(
                    "perpendicular to arc.radius {} (|n.R_0| / (|n| |R_0|) = {off:.3e} > {PERPENDICULAR_TOLERANCE:e})",
                    fmt_vec(&self.radius)
                ),
            ));
        }
        for (field, v) in [
            ("arc.eta_start", self.eta_start),
            ("arc.eta_end", self.eta_end),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(field, v, "finite (rad)"));
            }
        }
        if self.eta_end == self.eta_start {
            return Err(Error::invalid(
                "arc.eta_end",
                self.eta_end,
                format!("different from arc.eta_start = {} rad", self.eta_start),
            ));
        }
        check_count("arc.nodes", self.nodes)?;
        Ok(n)
    }

    /// The central angle of node `i` (rad).
    pub fn eta(&self, i: usize) -> f64 {
        let den = (self.nodes.max(2) - 1) as f64;
        self.eta_start + (self.eta_end - self.eta_start) * (i as f64 / den)
    }

    /// Eq. 25: the point at central angle `eta` (m). The normal is normalised;
    /// no other checks.
    pub fn point(&self, eta: f64) -> Vector3<f64> {
        let n = self.normal.normalize();
        self.centre + rodrigues(&n, eta) * self.radius
    }

    /// The unit tangent at central angle `eta`, in the direction of travel
    /// (from `eta_start` to `eta_end`): `+-n_c x (e^{eta n_c^x} R_0) / |R_0|`.
    pub fn tangent(&self, eta: f64) -> Vector3<f64> {
        let n = self.normal.normalize();
        let sign = if self.eta_end >= self.eta_start {
            1.0
        } else {
            -1.0
        };
        n.cross(&(rodrigues(&n, eta) * self.radius)) * (sign / self.radius.norm())
    }

    /// The nodes of the arc with target directions by `rule`.
    pub fn nodes(&self, rule: &DirectionRule) -> Result<Vec<Node>> {
        let n = self.validate()?;
        let fixed = check_rule(rule, self.nodes)?;
        Ok(self.build(&n, rule, fixed))
    }

    /// The nodes of an arc known to be valid, with a checked rule.
    fn build(
        &self,
        n: &Vector3<f64>,
        rule: &DirectionRule,
        fixed: Option<Vector3<f64>>,
    ) -> Vec<Node> {
        let sign = if self.eta_end >= self.eta_start {
            1.0
        } else {
            -1.0
        };
        let inv_r = sign / self.radius.norm();
        (0..self.nodes)
            .map(|i| {
                let r = rodrigues(n, self.eta(i)) * self.radius;
                let direction = match (rule, fixed) {
                    (_, Some(d)) => d,
                    (DirectionRule::PerNode(d), None) => d[i].normalize(),
                    _ => n.cross(&r) * inv_r,
                };
                Node {
                    position: self.centre + r,
                    direction,
                }
            })
            .collect()
    }
}

/// Checks a rule for a path of `nodes` nodes; returns the unit vector of a
/// fixed rule.
fn check_rule(rule: &DirectionRule, nodes: usize) -> Result<Option<Vector3<f64>>> {
    match rule {
        DirectionRule::Fixed(d) => Ok(Some(unit("direction", d)?)),
        DirectionRule::Tangent => Ok(None),
        DirectionRule::PerNode(ds) => {
            if ds.len() != nodes {
                return Err(Error::shape(
                    "directions",
                    format!("{nodes} directions (one per node)"),
                    format!("{}", ds.len()),
                ));
            }
            for (i, d) in ds.iter().enumerate() {
                unit(&format!("directions[{i}]"), d)?;
            }
            Ok(None)
        }
    }
}

/// The spatial arc of eqs. 25-26 as nodes; see [`Arc`].
pub fn arc(
    centre: Vector3<f64>,
    normal: Vector3<f64>,
    radius: Vector3<f64>,
    eta_start: f64,
    eta_end: f64,
    nodes: usize,
    rule: &DirectionRule,
) -> Result<Vec<Node>> {
    Arc {
        centre,
        normal,
        radius,
        eta_start,
        eta_end,
        nodes,
    }
    .nodes(rule)
}

/// The paper's path: the arc of eq. 27 ([`Arc::paper`], 101 nodes) with the
/// direction rule of [`paper_direction_rule`] (`a_t = +x`).
pub fn paper_arc() -> Vec<Node> {
    let a = Arc::paper();
    a.build(&Vector3::z(), &paper_direction_rule(), Some(Vector3::x()))
}

/// A straight line from `start` to `end` (m, different points) with `nodes`
/// equally spaced nodes, both ends included. The tangent is `(end - start) /
/// |end - start|`.
pub fn line(
    start: Vector3<f64>,
    end: Vector3<f64>,
    nodes: usize,
    rule: &DirectionRule,
) -> Result<Vec<Node>> {
    check_point("line.start", &start)?;
    check_point("line.end", &end)?;
    let d = end - start;
    let len = d.norm();
    if len.is_nan() || len <= 0.0 || !len.is_finite() {
        return Err(Error::invalid(
            "line.end",
            fmt_vec(&end),
            format!(
                "a finite point different from line.start = {}",
                fmt_vec(&start)
            ),
        ));
    }
    check_count("line.nodes", nodes)?;
    let fixed = check_rule(rule, nodes)?;
    let tangent = d / len;
    let den = (nodes - 1) as f64;
    Ok((0..nodes)
        .map(|i| {
            let s = i as f64 / den;
            // exact end points: no rounding of start + 1.0 * d
            let position = if i + 1 == nodes { end } else { start + d * s };
            let direction = match (rule, fixed) {
                (_, Some(f)) => f,
                (DirectionRule::PerNode(ds), None) => ds[i].normalize(),
                _ => tangent,
            };
            Node {
                position,
                direction,
            }
        })
        .collect())
}

/// Nodes at the given positions (m), 2..=[`MAX_NODES`] of them, with target
/// directions by `rule`. For [`DirectionRule::Tangent`] the direction at node
/// i is the normalised `p[i+1] - p[i-1]` (`p[1] - p[0]` and `p[n-1] - p[n-2]`
/// at the ends); a zero difference is an error naming the node.
pub fn waypoints(positions: &[Vector3<f64>], rule: &DirectionRule) -> Result<Vec<Node>> {
    check_count("waypoints.positions (count)", positions.len())?;
    for (i, p) in positions.iter().enumerate() {
        check_point(&format!("waypoints.positions[{i}]"), p)?;
    }
    let fixed = check_rule(rule, positions.len())?;
    let last = positions.len() - 1;
    let mut out = Vec::with_capacity(positions.len());
    for (i, p) in positions.iter().enumerate() {
        let direction = match (rule, fixed) {
            (_, Some(f)) => f,
            (DirectionRule::PerNode(ds), None) => ds[i].normalize(),
            _ => {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(last));
                let d = positions[b] - positions[a];
                let n = d.norm();
                if n.is_nan() || n <= 0.0 || !n.is_finite() {
                    return Err(Error::invalid(
                        format!("waypoints.positions[{b}]"),
                        fmt_vec(&positions[b]),
                        format!(
                            "different from waypoints.positions[{a}] (the tangent at node {i} is their normalised difference)"
                        ),
                    ));
                }
                d / n
            }
        };
        out.push(Node {
            position: *p,
            direction,
        });
    }
    Ok(out)
}
