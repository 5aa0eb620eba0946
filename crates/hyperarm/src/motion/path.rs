//! The continuous task path: the end position and direction the arm must
//! follow between the nodes as well as at them.
//!
//! A path of `M` nodes has the path parameter `s` in `[0, M - 1]`, node i at
//! `s = i`. Between the nodes the position is the path itself: the arc of
//! eqs. 25-26 at the central angle `eta(s)` (linear in `s`), the straight
//! line, the polyline through the waypoints, or the cubic spline through
//! them (not-a-knot, in `s`), whichever the user picked. The direction
//! follows the [`DirectionRule`]: fixed, the analytic tangent (arc, line,
//! spline), or, for directions given per node and for the tangents of a
//! polyline (the normalised differences of the neighbours at the nodes),
//! the great-circle interpolation between the directions of the two nodes.

use super::spline::CubicSpline;
use crate::error::{Error, Result};
use crate::paths::{self, Arc, DirectionRule, Node};
use nalgebra::Vector3;

/// Largest angle between the directions of two neighbouring nodes that the
/// great-circle interpolation accepts (rad): opposite directions have no
/// one great circle through them.
pub const MAX_NODE_TURN: f64 = std::f64::consts::PI - 1e-6;

/// How the position runs between waypoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Straight from waypoint to waypoint (corners at the waypoints).
    #[default]
    Polyline,
    /// The cubic spline through the waypoints in `s` (C2, not-a-knot ends).
    Spline,
}

impl crate::tracking::Choice for Interpolation {
    const OPTION: &'static str = "interpolation";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("polyline", Interpolation::Polyline),
        ("spline", Interpolation::Spline),
    ];
}

/// The geometry of a path between its nodes.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Arc {
        arc: Arc,
        normal: Vector3<f64>,
    },
    Line {
        start: Vector3<f64>,
        end: Vector3<f64>,
    },
    Polyline,
    Spline(CubicSpline),
}

/// How the direction runs between the nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Heading {
    Fixed(Vector3<f64>),
    /// The analytic tangent of the shape.
    Tangent,
    /// Great-circle interpolation between the node directions.
    BetweenNodes,
}

/// A task path: its nodes (what the tracker tracks) and the position and
/// direction at every `s` in `[0, M - 1]` between them ([`TaskPath::pose`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskPath {
    shape: Shape,
    heading: Heading,
    nodes: Vec<Node>,
}

impl TaskPath {
    /// The spatial arc of eqs. 25-26 with target directions by `rule`; the
    /// nodes are [`Arc::nodes`].
    ///
    /// # Errors
    /// The errors of [`Arc::nodes`]; opposite directions at neighbouring
    /// nodes for [`DirectionRule::PerNode`].
    pub fn arc(arc: Arc, rule: &DirectionRule) -> Result<Self> {
        let normal = arc.validate()?;
        let nodes = arc.nodes(rule)?;
        Self::build(Shape::Arc { arc, normal }, rule, nodes)
    }

    /// The paper's path: the arc of eq. 27 with `a_t = +x`; its nodes are
    /// [`paths::paper_arc`].
    pub fn paper() -> Self {
        TaskPath {
            shape: Shape::Arc {
                arc: Arc::paper(),
                normal: Vector3::z(),
            },
            heading: Heading::Fixed(Vector3::x()),
            nodes: paths::paper_arc(),
        }
    }

    /// The straight line from `start` to `end` with `nodes` nodes
    /// ([`paths::line`]).
    ///
    /// # Errors
    /// The errors of [`paths::line`]; opposite directions at neighbouring
    /// nodes for [`DirectionRule::PerNode`].
    pub fn line(
        start: Vector3<f64>,
        end: Vector3<f64>,
        nodes: usize,
        rule: &DirectionRule,
    ) -> Result<Self> {
        let n = paths::line(start, end, nodes, rule)?;
        Self::build(Shape::Line { start, end }, rule, n)
    }

    /// Waypoints (2..=[`paths::MAX_NODES`] positions, m) joined by a
    /// polyline or a cubic spline. For the polyline the nodes are
    /// [`paths::waypoints`]; for the spline with [`DirectionRule::Tangent`]
    /// the node directions are the spline's tangents.
    ///
    /// # Errors
    /// The errors of [`paths::waypoints`]; a zero tangent of the spline at a
    /// node; opposite directions at neighbouring nodes where the direction
    /// is interpolated between them.
    pub fn waypoints(
        positions: &[Vector3<f64>],
        rule: &DirectionRule,
        interpolation: Interpolation,
    ) -> Result<Self> {
        let mut nodes = paths::waypoints(positions, rule)?;
        let shape = match interpolation {
            Interpolation::Polyline => Shape::Polyline,
            Interpolation::Spline => {
                let knots = (0..positions.len()).map(|i| i as f64).collect();
                let values = positions.iter().flat_map(|p| [p[0], p[1], p[2]]).collect();
                Shape::Spline(CubicSpline::new(knots, values, 3)?)
            }
        };
        if let (Shape::Spline(sp), DirectionRule::Tangent) = (&shape, rule) {
            for (i, n) in nodes.iter_mut().enumerate() {
                n.direction = spline_tangent(sp, i as f64).ok_or_else(|| {
                    Error::invalid(
                        format!("waypoints.positions[{i}]"),
                        format!("{:?}", positions[i].as_slice()),
                        "a point where the spline through the waypoints moves (its tangent there is zero)",
                    )
                })?;
            }
        }
        Self::build(shape, rule, nodes)
    }

    fn build(shape: Shape, rule: &DirectionRule, nodes: Vec<Node>) -> Result<Self> {
        let heading = match (rule, &shape) {
            (DirectionRule::Fixed(d), _) => Heading::Fixed(d.normalize()),
            (DirectionRule::Tangent, Shape::Polyline) => Heading::BetweenNodes,
            (DirectionRule::Tangent, _) => Heading::Tangent,
            (DirectionRule::PerNode(_), _) => Heading::BetweenNodes,
        };
        if heading == Heading::BetweenNodes {
            for (i, w) in nodes.windows(2).enumerate() {
                let turn = crate::frame::angle_between(&w[0].direction, &w[1].direction);
                if turn.is_nan() || turn > MAX_NODE_TURN {
                    return Err(Error::invalid(
                        format!("directions[{}]", i + 1),
                        format!("{:?}", w[1].direction.as_slice()),
                        format!(
                            "not opposite to directions[{i}] (the direction between two nodes turns on the great circle through both; angle {turn:.6} rad > {MAX_NODE_TURN:.6})"
                        ),
                    ));
                }
            }
        }
        Ok(TaskPath {
            shape,
            heading,
            nodes,
        })
    }

    /// The nodes, node i at `s = i` (unit directions).
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// `M`, the number of nodes (>= 2).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The largest path parameter, `M - 1`.
    pub fn end(&self) -> f64 {
        (self.nodes.len() - 1) as f64
    }

    /// What the path is: `arc`, `line`, `polyline` or `spline`.
    pub fn kind(&self) -> &'static str {
        match self.shape {
            Shape::Arc { .. } => "arc",
            Shape::Line { .. } => "line",
            Shape::Polyline => "polyline",
            Shape::Spline(_) => "spline",
        }
    }

    /// The target position (m) and unit direction at the path parameter
    /// `s`, clamped into `[0, M - 1]`; at `s = i` the node's. No allocation.
    pub fn pose(&self, s: f64) -> (Vector3<f64>, Vector3<f64>) {
        let s = s.clamp(0.0, self.end());
        let last = self.nodes.len() - 1;
        let i = (s.floor() as usize).min(last - 1);
        let f = s - i as f64;
        let position = match &self.shape {
            Shape::Arc { arc, normal } => {
                arc.centre + paths::rodrigues(normal, self.eta(arc, s)) * arc.radius
            }
            Shape::Line { start, end } => {
                if s >= self.end() {
                    *end
                } else {
                    start + (end - start) * (s / self.end())
                }
            }
            Shape::Polyline => {
                let (a, b) = (self.nodes[i].position, self.nodes[i + 1].position);
                if f == 0.0 {
                    a
                } else if f == 1.0 {
                    b
                } else {
                    a + (b - a) * f
                }
            }
            Shape::Spline(sp) => {
                let (mut y, mut d1, mut d2) = ([0.0; 3], [0.0; 3], [0.0; 3]);
                sp.eval_into(s, &mut y, &mut d1, &mut d2);
                Vector3::from(y)
            }
        };
        let direction = match self.heading {
            Heading::Fixed(d) => d,
            Heading::BetweenNodes => {
                great_circle(&self.nodes[i].direction, &self.nodes[i + 1].direction, f)
            }
            Heading::Tangent => match &self.shape {
                Shape::Arc { arc, .. } => arc.tangent(self.eta(arc, s)),
                Shape::Line { start, end } => (end - start).normalize(),
                Shape::Spline(sp) => spline_tangent(sp, s).unwrap_or(self.nodes[i].direction),
                Shape::Polyline => self.nodes[i].direction,
            },
        };
        (position, direction)
    }

    /// The central angle of the arc at `s` (rad), node i's at `s = i`.
    fn eta(&self, arc: &Arc, s: f64) -> f64 {
        arc.eta_start + (arc.eta_end - arc.eta_start) * (s / self.end())
    }
}

/// The unit tangent of a 3-D spline at `s` (`None` where it does not move).
fn spline_tangent(sp: &CubicSpline, s: f64) -> Option<Vector3<f64>> {
    let (mut y, mut d1, mut d2) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    sp.eval_into(s, &mut y, &mut d1, &mut d2);
    let d = Vector3::from(d1);
    let n = d.norm();
    (n > 0.0 && n.is_finite()).then(|| d / n)
}

/// The unit vector a fraction `f` of the way from `a` to `b` on the great
/// circle through them (`a` and `b` unit, not opposite): spherical linear
/// interpolation, `a` at `f = 0` and `b` at `f = 1`.
pub fn great_circle(a: &Vector3<f64>, b: &Vector3<f64>, f: f64) -> Vector3<f64> {
    if f == 0.0 {
        return *a;
    }
    if f == 1.0 {
        return *b;
    }
    let angle = crate::frame::angle_between(a, b);
    if angle < 1e-9 {
        return (a + (b - a) * f).normalize();
    }
    let s = angle.sin();
    let v = a * (((1.0 - f) * angle).sin() / s) + b * ((f * angle).sin() / s);
    v.normalize()
}
