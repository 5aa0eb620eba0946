//! Bindings of paths (eqs. 25-27), resolved-rate tracking (eqs. 13-19) and
//! time scaling. Options come as a dict with Python names; unknown keys are
//! an error naming the key.

use crate::convert::{self, guard, output, read, IntoPyResult};
use crate::{read_single, PyArm};
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::{self, DirectionRule, Node};
use hyperarm::redundancy::objectives::Objectives;
use hyperarm::redundancy::obstacles::{Avoidance, Obstacle};
use hyperarm::timing::{self, Profile};
use hyperarm::tracking::{
    self, Gains, Limits, RateSolver, Redundancy, SolverCoordinates, TaskRows, TrackOptions,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

fn vec3(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector3<f64>> {
    let v = read_single(py, obj, name, &[3], "a 3-vector, m")?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn points(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vector3<f64>>> {
    let input = read(py, obj, name)?;
    if input.shape.len() != 2 || input.shape[1] != 3 {
        return Err(convert::raise(
            py,
            "ShapeError",
            format!("{name}: expected shape (k, 3), got {}", input.describe()),
        ));
    }
    convert::batch_shape(py, &input, name, &[3], "points, m")?;
    Ok(input
        .data
        .chunks_exact(3)
        .map(|c| Vector3::new(c[0], c[1], c[2]))
        .collect())
}

/// A direction rule: "tangent", a 3-vector (fixed), or a (k, 3) array (per node).
fn direction_rule(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<DirectionRule> {
    if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_string();
        return match s.as_str() {
            "tangent" => Ok(DirectionRule::Tangent),
            _ => Err(convert::raise(
                py,
                "InvalidParameterError",
                format!("direction must be \"tangent\", a 3-vector or one unit vector per node, got {s:?}"),
            )),
        };
    }
    let input = read(py, obj, "direction")?;
    match input.shape.as_slice() {
        [3] => {
            convert::batch_shape(py, &input, "direction", &[3], "a direction vector")?;
            let d = &input.data;
            Ok(DirectionRule::Fixed(Vector3::new(d[0], d[1], d[2])))
        }
        [_, 3] => Ok(DirectionRule::PerNode(points(py, obj, "direction")?)),
        _ => Err(convert::raise(
            py,
            "ShapeError",
            format!(
                "direction: expected \"tangent\", shape (3,) or (k, 3), got {}",
                input.describe()
            ),
        )),
    }
}

fn nodes_out<'py>(
    py: Python<'py>,
    nodes: &[Node],
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let k = nodes.len();
    let p = nodes
        .iter()
        .flat_map(|n| n.position.iter().copied().collect::<Vec<_>>())
        .collect();
    let d = nodes
        .iter()
        .flat_map(|n| n.direction.iter().copied().collect::<Vec<_>>())
        .collect();
    Ok((output(py, p, vec![k, 3])?, output(py, d, vec![k, 3])?))
}

fn count(py: Python<'_>, v: i64, name: &str) -> PyResult<usize> {
    if v < 0 {
        return Err(convert::raise(
            py,
            "InvalidParameterError",
            format!("{name} must be >= 2, got {v}"),
        ));
    }
    Ok(v as usize)
}

/// Nodes of the spatial arc of eqs. 25-26: (positions (k, 3), directions (k, 3)).
#[pyfunction]
#[pyo3(signature = (centre, normal, radius, eta_start, eta_end, nodes, direction))]
#[allow(clippy::too_many_arguments)]
fn path_arc<'py>(
    py: Python<'py>,
    centre: &Bound<'py, PyAny>,
    normal: &Bound<'py, PyAny>,
    radius: &Bound<'py, PyAny>,
    eta_start: f64,
    eta_end: f64,
    nodes: i64,
    direction: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let rule = direction_rule(py, direction)?;
        let n = paths::arc(
            vec3(py, centre, "centre")?,
            vec3(py, normal, "normal")?,
            vec3(py, radius, "radius")?,
            eta_start,
            eta_end,
            count(py, nodes, "nodes")?,
            &rule,
        )
        .py_err(py)?;
        nodes_out(py, &n)
    })
}

/// Nodes of a straight line: (positions (k, 3), directions (k, 3)).
#[pyfunction]
fn path_line<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    nodes: i64,
    direction: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let rule = direction_rule(py, direction)?;
        let n = paths::line(
            vec3(py, start, "start")?,
            vec3(py, end, "end")?,
            count(py, nodes, "nodes")?,
            &rule,
        )
        .py_err(py)?;
        nodes_out(py, &n)
    })
}

/// Nodes at given positions (k, 3): (positions, directions).
#[pyfunction]
fn path_waypoints<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    direction: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let rule = direction_rule(py, direction)?;
        let n = paths::waypoints(&points(py, positions, "positions")?, &rule).py_err(py)?;
        nodes_out(py, &n)
    })
}

/// The paper's arc (eq. 27, 101 nodes, the default direction rule).
#[pyfunction]
fn path_paper_arc(py: Python<'_>) -> PyResult<(Bound<'_, PyAny>, Bound<'_, PyAny>)> {
    guard(py, || nodes_out(py, &paths::paper_arc()))
}

const OPTION_KEYS: [&str; 23] = [
    "coordinates",
    "task",
    "solver",
    "damping",
    "max_damping",
    "threshold",
    "limits",
    "gain",
    "gain_position",
    "gain_direction",
    "dt",
    "node_time",
    "stop_at_tolerance",
    "tol_pos",
    "tol_dir",
    "start",
    "release_saturated",
    "approach_gain",
    "approach_dt",
    "approach_max_iterations",
    "approach_damping",
    "approach_restarts",
    "time_limit",
];

fn choice<'a>(py: Python<'_>, key: &str, v: &'a str, allowed: &[&'a str]) -> PyResult<&'a str> {
    if allowed.contains(&v) {
        Ok(v)
    } else {
        Err(convert::raise(
            py,
            "InvalidParameterError",
            format!("{key} must be one of {allowed:?}, got {v:?}"),
        ))
    }
}

fn extract<'py, T: FromPyObjectOwned<'py>>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    key: &str,
    what: &str,
) -> PyResult<Option<T>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => v.extract::<T>().map(Some).map_err(|_| {
            convert::raise(
                py,
                "InvalidParameterError",
                format!("{key} must be {what}, got {v}"),
            )
        }),
    }
}

fn iterations(py: Python<'_>, key: &str, v: i64) -> PyResult<usize> {
    if v < 0 {
        return Err(convert::raise(
            py,
            "InvalidParameterError",
            format!("{key} must be >= 0, got {v}"),
        ));
    }
    Ok(v as usize)
}

/// Secondary objectives, obstacles and avoidance settings from their Python
/// forms (see `hyperarm.track`).
pub(crate) fn redundancy_from_py(
    py: Python<'_>,
    arm: &PyArm,
    objectives: Option<&Bound<'_, PyDict>>,
    obstacles: Option<&Bound<'_, PyAny>>,
    avoidance: Option<&Bound<'_, PyDict>>,
) -> PyResult<Redundancy> {
    Ok(Redundancy {
        objectives: objectives_from_py(py, arm, objectives)?,
        obstacles: obstacles_from_py(py, obstacles)?,
        avoidance: avoidance_from_py(py, avoidance)?,
    })
}

/// Track options from a dict of Python names (see `hyperarm.track`).
pub(crate) fn options_from_py(
    py: Python<'_>,
    arm: &PyArm,
    d: &Bound<'_, PyDict>,
) -> PyResult<TrackOptions> {
    for key in d.keys() {
        let k: String = key.extract()?;
        if !OPTION_KEYS.contains(&k.as_str()) {
            return Err(convert::raise(
                py,
                "InvalidParameterError",
                format!("{k} is not a tracking option; expected one of {OPTION_KEYS:?}"),
            ));
        }
    }
    let mut o = TrackOptions::default();
    if let Some(s) = extract::<String>(py, d, "coordinates", "a string")? {
        o.coordinates = match choice(py, "coordinates", &s, &["joint", "equivalent"])? {
            "joint" => SolverCoordinates::Joint,
            _ => SolverCoordinates::Equivalent,
        };
    }
    if let Some(s) = extract::<String>(py, d, "task", "a string")? {
        o.task = match choice(py, "task", &s, &["pointing", "full"])? {
            "pointing" => TaskRows::Pointing,
            _ => TaskRows::Full,
        };
    }
    let damping = extract::<f64>(py, d, "damping", "a number")?;
    if let Some(s) = extract::<String>(py, d, "solver", "a string")? {
        o.solver = match choice(py, "solver", &s, &["dls", "pinv", "adaptive"])? {
            "pinv" => RateSolver::PseudoInverse,
            "dls" => RateSolver::DampedLeastSquares {
                damping: damping.unwrap_or(1e-4),
            },
            _ => RateSolver::AdaptiveDamping {
                max_damping: extract::<f64>(py, d, "max_damping", "a number")?.unwrap_or(0.05),
                threshold: extract::<f64>(py, d, "threshold", "a number")?.unwrap_or(0.05),
            },
        };
    } else if let Some(l) = damping {
        o.solver = RateSolver::DampedLeastSquares { damping: l };
    }
    if let Some(s) = extract::<String>(py, d, "limits", "a string")? {
        o.limits = match choice(py, "limits", &s, &["exact", "eq29"])? {
            "exact" => Limits::Exact,
            _ => Limits::PaperBox,
        };
    }
    if let Some(g) = extract::<f64>(py, d, "gain", "a number")? {
        o.gains = Gains::uniform(g);
    }
    if let Some(g) = extract::<f64>(py, d, "gain_position", "a number")? {
        o.gains.position = g;
    }
    if let Some(g) = extract::<f64>(py, d, "gain_direction", "a number")? {
        o.gains.direction = g;
    }
    if let Some(v) = extract::<f64>(py, d, "dt", "a number")? {
        o.dt = v;
    }
    if let Some(v) = extract::<f64>(py, d, "node_time", "a number")? {
        o.node_time = v;
    }
    if let Some(v) = extract::<bool>(py, d, "stop_at_tolerance", "True or False")? {
        o.stop_at_tolerance = v;
    }
    if let Some(v) = extract::<f64>(py, d, "tol_pos", "a number")? {
        o.tol_pos = v;
    }
    if let Some(v) = extract::<f64>(py, d, "tol_dir", "a number")? {
        o.tol_dir = v;
    }
    if let Some(v) = extract::<bool>(py, d, "release_saturated", "True or False")? {
        o.release_saturated = v;
    }
    if let Some(s) = d.get_item("start")?.filter(|s| !s.is_none()) {
        o.start = Some(arm.read_pairs(py, &s, "start", "active angles, rad")?);
    }
    if let Some(g) = extract::<f64>(py, d, "approach_gain", "a number")? {
        o.approach.gains = Gains::uniform(g);
    }
    if let Some(v) = extract::<f64>(py, d, "approach_dt", "a number")? {
        o.approach.dt = v;
    }
    if let Some(v) = extract::<i64>(py, d, "approach_max_iterations", "an integer")? {
        o.approach.max_iterations = iterations(py, "approach_max_iterations", v)?;
    }
    if let Some(v) = extract::<f64>(py, d, "approach_damping", "a number")? {
        o.approach.solver = RateSolver::DampedLeastSquares { damping: v };
    }
    if let Some(v) = extract::<i64>(py, d, "approach_restarts", "an integer")? {
        o.approach.restarts = iterations(py, "approach_restarts", v)?;
    }
    o.time_limit = extract::<f64>(py, d, "time_limit", "a number of seconds or None")?;
    Ok(o)
}

/// Keys of the `objectives` dict of `track`.
const OBJECTIVE_KEYS: [&str; 5] = [
    "joint_limits",
    "posture",
    "posture_theta",
    "manipulability",
    "motion",
];

/// Keys of the `avoidance` dict of `track`.
const AVOIDANCE_KEYS: [&str; 5] = ["link_radius", "clearance", "margin", "activation", "gain"];

fn invalid(py: Python<'_>, message: String) -> PyErr {
    convert::raise(py, "InvalidParameterError", message)
}

fn check_keys(py: Python<'_>, d: &Bound<'_, PyDict>, what: &str, allowed: &[&str]) -> PyResult<()> {
    for key in d.keys() {
        let k: String = key
            .extract()
            .map_err(|_| invalid(py, format!("{what}: keys must be strings, got {key}")))?;
        if !allowed.contains(&k.as_str()) {
            return Err(invalid(
                py,
                format!("{what}.{k} is not a known key; expected one of {allowed:?}"),
            ));
        }
    }
    Ok(())
}

fn number(py: Python<'_>, d: &Bound<'_, PyDict>, what: &str, key: &str) -> PyResult<Option<f64>> {
    extract::<f64>(py, d, key, "a number").map_err(|_| {
        let v = d
            .get_item(key)
            .ok()
            .flatten()
            .map_or("?".to_string(), |v| v.to_string());
        invalid(py, format!("{what}.{key} must be a number, got {v}"))
    })
}

fn objectives_from_py(
    py: Python<'_>,
    arm: &PyArm,
    d: Option<&Bound<'_, PyDict>>,
) -> PyResult<Objectives> {
    let mut o = Objectives::default();
    let Some(d) = d else {
        return Ok(o);
    };
    check_keys(py, d, "objectives", &OBJECTIVE_KEYS)?;
    let w = |k: &str| number(py, d, "objectives", k);
    o.joint_limits = w("joint_limits")?.unwrap_or(0.0);
    o.manipulability = w("manipulability")?.unwrap_or(0.0);
    o.motion = w("motion")?.unwrap_or(0.0);
    let posture = w("posture")?;
    let theta = match d.get_item("posture_theta")?.filter(|v| !v.is_none()) {
        Some(t) => {
            Some(arm.read_pairs(py, &t, "objectives.posture_theta", "active angles, rad")?)
        }
        None => None,
    };
    if theta.is_some() && posture.is_none() {
        return Err(invalid(
            py,
            "objectives.posture_theta is given without objectives.posture (its weight)".into(),
        ));
    }
    if let Some(wp) = posture {
        o.posture = Some((wp, theta.unwrap_or_else(|| vec![[0.0; 2]; arm.n()])));
    }
    Ok(o)
}

fn obstacle_from_py(py: Python<'_>, i: usize, obj: &Bound<'_, PyAny>) -> PyResult<Obstacle> {
    let name = format!("obstacles[{i}]");
    let d = obj.cast::<PyDict>().map_err(|_| {
        invalid(
            py,
            format!("{name} must be a dict with a \"shape\" key, got {obj}"),
        )
    })?;
    let shape: String = match d.get_item("shape")? {
        Some(v) => v
            .extract()
            .map_err(|_| invalid(py, format!("{name}.shape must be a string, got {v}")))?,
        None => {
            return Err(invalid(
                py,
                format!("{name}.shape is required: \"sphere\", \"capsule\" or \"box\""),
            ))
        }
    };
    let keys: &[&str] = match shape.as_str() {
        "sphere" => &["shape", "center", "radius"],
        "capsule" => &["shape", "a", "b", "radius"],
        "box" => &["shape", "min", "max"],
        _ => {
            return Err(invalid(
                py,
                format!(
                    "{name}.shape must be one of [\"sphere\", \"capsule\", \"box\"], got {shape:?}"
                ),
            ))
        }
    };
    check_keys(py, d, &name, keys)?;
    let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(k)?
            .ok_or_else(|| invalid(py, format!("{name}.{k} is required for shape = {shape:?}")))
    };
    let v3 = |k: &str| -> PyResult<Vector3<f64>> {
        let v = read_single(py, &get(k)?, &format!("{name}.{k}"), &[3], "a 3-vector, m")?;
        Ok(Vector3::new(v[0], v[1], v[2]))
    };
    let radius = || -> PyResult<f64> {
        let r = get("radius")?;
        r.extract::<f64>()
            .map_err(|_| invalid(py, format!("{name}.radius must be a number, got {r}")))
    };
    let o = match shape.as_str() {
        "sphere" => Obstacle::Sphere {
            center: v3("center")?,
            radius: radius()?,
        },
        "capsule" => Obstacle::Capsule {
            a: v3("a")?,
            b: v3("b")?,
            radius: radius()?,
        },
        _ => Obstacle::Box {
            min: v3("min")?,
            max: v3("max")?,
        },
    };
    o.validate(&name).py_err(py)?;
    Ok(o)
}

fn obstacles_from_py(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Obstacle>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Vec::new());
    };
    if obj.cast::<PyDict>().is_ok() || obj.cast::<PyString>().is_ok() {
        return Err(invalid(
            py,
            format!("obstacles must be a list of dicts, got {obj}"),
        ));
    }
    let items = obj
        .try_iter()
        .map_err(|_| invalid(py, format!("obstacles must be a list of dicts, got {obj}")))?;
    let mut out = Vec::new();
    for (i, item) in items.enumerate() {
        out.push(obstacle_from_py(py, i, &item?)?);
    }
    Ok(out)
}

fn avoidance_from_py(py: Python<'_>, d: Option<&Bound<'_, PyDict>>) -> PyResult<Avoidance> {
    let mut a = Avoidance::default();
    let Some(d) = d else {
        return Ok(a);
    };
    check_keys(py, d, "avoidance", &AVOIDANCE_KEYS)?;
    let w = |k: &str| number(py, d, "avoidance", k);
    if let Some(v) = w("link_radius")? {
        a.link_radius = v;
    }
    if let Some(v) = w("clearance")? {
        a.clearance = v;
    }
    if let Some(v) = w("margin")? {
        a.margin = v;
    }
    if let Some(v) = w("activation")? {
        a.activation = v;
    }
    if let Some(v) = w("gain")? {
        a.gain = v;
    }
    a.validate().py_err(py)?;
    Ok(a)
}

/// The clearance of every link (capsules of `link_radius`) to every obstacle
/// at the active angles `theta` (N, 2): (distances (links, obstacles) m,
/// gradients (links, obstacles, N, 2) m/rad, closest points (links,
/// obstacles, 3) m, normals (links, obstacles, 3)).
#[pyfunction]
#[pyo3(signature = (arm, theta, obstacles, link_radius=0.0))]
#[allow(clippy::type_complexity)]
fn link_clearances<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    theta: &Bound<'py, PyAny>,
    obstacles: &Bound<'py, PyAny>,
    link_radius: f64,
) -> PyResult<(
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
)> {
    guard(py, || {
        let a = arm.get();
        let t = a.read_theta(py, theta)?;
        let obs = obstacles_from_py(py, Some(obstacles))?;
        let c = a.arm.link_clearances(&t, &obs, link_radius).py_err(py)?;
        let links = a.arm.axis_count() / 2;
        let (n, m) = (a.n(), obs.len());
        let d = c.iter().map(|x| x.contact.distance).collect();
        let g = c.iter().flat_map(|x| x.gradient.clone()).collect();
        let p = c
            .iter()
            .flat_map(|x| x.contact.point.iter().copied().collect::<Vec<_>>())
            .collect();
        let nn = c
            .iter()
            .flat_map(|x| x.contact.normal.iter().copied().collect::<Vec<_>>())
            .collect();
        Ok((
            output(py, d, vec![links, m])?,
            output(py, g, vec![links, m, n, 2])?,
            output(py, p, vec![links, m, 3])?,
            output(py, nn, vec![links, m, 3])?,
        ))
    })
}

/// The manipulability `w` of the pointing task at `theta` (N, 2) and its
/// analytic gradient `d w / d theta` (N, 2).
#[pyfunction]
fn manipulability<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    theta: &Bound<'py, PyAny>,
) -> PyResult<(f64, Bound<'py, PyAny>)> {
    guard(py, || {
        let a = arm.get();
        let t = a.read_theta(py, theta)?;
        let (w, g) = a.arm.manipulability(&t).py_err(py)?;
        Ok((w, output(py, g, vec![a.n(), 2])?))
    })
}

/// Runs the tracking loop in the core (GIL released) and returns its result
/// as a dict of arrays.
#[pyfunction]
#[pyo3(signature = (arm, positions, directions, options, objectives=None, obstacles=None, avoidance=None))]
#[allow(clippy::too_many_arguments)]
fn track<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    positions: &Bound<'py, PyAny>,
    directions: &Bound<'py, PyAny>,
    options: &Bound<'py, PyDict>,
    objectives: Option<&Bound<'py, PyDict>>,
    obstacles: Option<&Bound<'py, PyAny>>,
    avoidance: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(py, || {
        let a = arm.get();
        let p = points(py, positions, "positions")?;
        let d = points(py, directions, "directions")?;
        if p.len() != d.len() {
            return Err(convert::raise(
                py,
                "ShapeError",
                format!(
                    "directions: expected ({}, 3) (one per position), got ({}, 3)",
                    p.len(),
                    d.len()
                ),
            ));
        }
        let nodes: Vec<Node> = p
            .iter()
            .zip(&d)
            .enumerate()
            .map(|(i, (p, d))| {
                Node::new(*p, *d).map_err(|e| match e {
                    hyperarm::Error::InvalidParameter { value, rule, .. } => {
                        hyperarm::Error::InvalidParameter {
                            field: format!("directions[{i}]"),
                            value,
                            rule,
                        }
                    }
                    other => other,
                })
            })
            .collect::<Result<_, _>>()
            .py_err(py)?;
        let opts = options_from_py(py, a, options)?;
        let red = redundancy_from_py(py, a, objectives, obstacles, avoidance)?;
        let arm_model = &a.arm;
        let r = py
            .detach(|| tracking::track_with(arm_model, &nodes, &opts, &red))
            .py_err(py)?;
        let k = r.nodes.len();
        let n = arm_model.segment_count();
        let out = PyDict::new(py);
        let col = |f: &dyn Fn(&tracking::NodeResult) -> Vec<f64>| -> Vec<f64> {
            r.nodes.iter().flat_map(f).collect()
        };
        out.set_item("q", output(py, col(&|x| x.q.clone()), vec![k, 2 * n])?)?;
        out.set_item(
            "theta",
            output(py, col(&|x| x.theta.as_flattened().to_vec()), vec![k, n, 2])?,
        )?;
        out.set_item(
            "position",
            output(
                py,
                col(&|x| x.position.iter().copied().collect()),
                vec![k, 3],
            )?,
        )?;
        out.set_item(
            "direction",
            output(
                py,
                col(&|x| x.direction.iter().copied().collect()),
                vec![k, 3],
            )?,
        )?;
        out.set_item("pos_err", output(py, col(&|x| vec![x.pos_err]), vec![k])?)?;
        out.set_item("dir_err", output(py, col(&|x| vec![x.dir_err]), vec![k])?)?;
        out.set_item(
            "iterations",
            r.nodes.iter().map(|x| x.iterations).collect::<Vec<_>>(),
        )?;
        out.set_item(
            "reached",
            r.nodes.iter().map(|x| x.reached).collect::<Vec<_>>(),
        )?;
        out.set_item(
            "within_limits",
            r.nodes.iter().map(|x| x.within_limits).collect::<Vec<_>>(),
        )?;
        out.set_item("approach_iterations", r.approach_iterations)?;
        out.set_item("approach_restarts", r.approach_restarts)?;
        out.set_item("approach_converged", r.approach_converged)?;
        out.set_item("limit_violations", r.limit_violations)?;
        out.set_item("all_within_limits", r.all_within_limits)?;
        let obj = PyDict::new(py);
        obj.set_item(
            "joint_limits",
            output(py, col(&|x| vec![x.objectives.joint_limits]), vec![k])?,
        )?;
        obj.set_item(
            "posture",
            output(py, col(&|x| vec![x.objectives.posture]), vec![k])?,
        )?;
        obj.set_item(
            "manipulability",
            output(py, col(&|x| vec![x.objectives.manipulability]), vec![k])?,
        )?;
        obj.set_item(
            "motion",
            output(py, col(&|x| vec![x.objectives.motion]), vec![k])?,
        )?;
        out.set_item("objectives", obj)?;
        if red.obstacles.is_empty() {
            out.set_item("min_clearance", py.None())?;
            out.set_item("clearance_link", py.None())?;
            out.set_item("clearance_obstacle", py.None())?;
        } else {
            let c = |f: &dyn Fn(&hyperarm::Clearance) -> f64| -> Vec<f64> {
                r.nodes
                    .iter()
                    .map(|x| x.clearance.as_ref().map_or(f64::NAN, f))
                    .collect()
            };
            out.set_item("min_clearance", output(py, c(&|x| x.distance), vec![k])?)?;
            out.set_item(
                "clearance_link",
                r.nodes
                    .iter()
                    .map(|x| x.clearance.map_or(0, |c| c.link))
                    .collect::<Vec<_>>(),
            )?;
            out.set_item(
                "clearance_obstacle",
                r.nodes
                    .iter()
                    .map(|x| x.clearance.map_or(0, |c| c.obstacle))
                    .collect::<Vec<_>>(),
            )?;
        }
        let failures = PyList::empty(py);
        for f in &r.failures {
            failures.append((
                f.node,
                f.pos_err,
                f.dir_err,
                f.reason.clone(),
                f.contact.map(|c| c.link),
                f.contact.map(|c| c.obstacle),
                f.contact.map(|c| c.distance),
            ))?;
        }
        out.set_item("failures", failures)?;
        out.set_item("ok", r.ok)?;
        out.set_item("node_time", r.node_time)?;
        out.set_item("total_iterations", r.total_iterations)?;
        out.set_item("steps_per_node", opts.steps_per_node())?;
        Ok(out)
    })
}

/// Samples per-node rows (k, m) at `rate` Hz with a time-scaling profile
/// ("linear", "trapezoidal", "quintic"): (t (s,), values (s, m), rates (s, m)).
#[pyfunction]
#[pyo3(signature = (rows, node_time, rate, profile="linear", accel_fraction=0.25))]
fn resample<'py>(
    py: Python<'py>,
    rows: &Bound<'py, PyAny>,
    node_time: f64,
    rate: f64,
    profile: &str,
    accel_fraction: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let input = read(py, rows, "rows")?;
        if input.shape.len() != 2 {
            return Err(convert::raise(
                py,
                "ShapeError",
                format!("rows: expected shape (nodes, m), got {}", input.describe()),
            ));
        }
        let m = input.shape[1];
        let nodes: Vec<Vec<f64>> = input.data.chunks(m.max(1)).map(|c| c.to_vec()).collect();
        let p = match choice(
            py,
            "profile",
            profile,
            &["linear", "trapezoidal", "quintic"],
        )? {
            "linear" => Profile::Linear,
            "quintic" => Profile::Quintic,
            _ => Profile::Trapezoidal { accel_fraction },
        };
        let s = timing::resample(&nodes, node_time, rate, p).py_err(py)?;
        let count = s.t.len();
        Ok((
            output(py, s.t, vec![count])?,
            output(py, s.values.concat(), vec![count, m])?,
            output(py, s.rates.concat(), vec![count, m])?,
        ))
    })
}

/// Registers the functions of this file in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(path_arc, m)?)?;
    m.add_function(wrap_pyfunction!(path_line, m)?)?;
    m.add_function(wrap_pyfunction!(path_waypoints, m)?)?;
    m.add_function(wrap_pyfunction!(path_paper_arc, m)?)?;
    m.add_function(wrap_pyfunction!(track, m)?)?;
    m.add_function(wrap_pyfunction!(resample, m)?)?;
    m.add_function(wrap_pyfunction!(link_clearances, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability, m)?)?;
    m.add("OBJECTIVE_KEYS", OBJECTIVE_KEYS.to_vec())?;
    m.add("AVOIDANCE_KEYS", AVOIDANCE_KEYS.to_vec())?;
    m.add("TRACK_OPTIONS", OPTION_KEYS.to_vec())?;
    Ok(())
}
