//! Bindings of paths (eqs. 25-27), resolved-rate tracking (eqs. 13-19) and
//! time scaling. Options come as a dict with Python names; unknown keys are
//! an error naming the key.

use crate::convert::{self, guard, output, read, IntoPyResult};
use crate::{pairs, read_single, PyArm};
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::{self, DirectionRule, Node};
use hyperarm::timing::{self, Profile};
use hyperarm::tracking::{self, Gains, Limits, RateSolver, SolverCoordinates, Task, TrackOptions};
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
    let rule = direction_rule(py, direction)?;
    let n = paths::line(
        vec3(py, start, "start")?,
        vec3(py, end, "end")?,
        count(py, nodes, "nodes")?,
        &rule,
    )
    .py_err(py)?;
    nodes_out(py, &n)
}

/// Nodes at given positions (k, 3): (positions, directions).
#[pyfunction]
fn path_waypoints<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    direction: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let rule = direction_rule(py, direction)?;
    let n = paths::waypoints(&points(py, positions, "positions")?, &rule).py_err(py)?;
    nodes_out(py, &n)
}

/// The paper's arc (eq. 27, 101 nodes, the default direction rule).
#[pyfunction]
fn path_paper_arc(py: Python<'_>) -> PyResult<(Bound<'_, PyAny>, Bound<'_, PyAny>)> {
    nodes_out(py, &paths::paper_arc())
}

const OPTION_KEYS: [&str; 22] = [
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

/// Track options from a dict of Python names (see `hyperarm.track`).
fn options_from_py(py: Python<'_>, arm: &PyArm, d: &Bound<'_, PyDict>) -> PyResult<TrackOptions> {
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
            "pointing" => Task::Pointing,
            _ => Task::Full,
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
            _ => Limits::Eq29,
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
        let t = read_single(py, &s, "start", &[arm.n(), 2], "active angles, rad")?;
        o.start = Some(pairs(&t));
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
    Ok(o)
}

/// Runs the tracking loop in the core (GIL released) and returns its result
/// as a dict of arrays.
#[pyfunction]
fn track<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    positions: &Bound<'py, PyAny>,
    directions: &Bound<'py, PyAny>,
    options: &Bound<'py, PyDict>,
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
        let arm_model = &a.arm;
        let r = py
            .detach(|| tracking::track(arm_model, &nodes, &opts))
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
        let failures = PyList::empty(py);
        for f in &r.failures {
            failures.append((f.node, f.pos_err, f.dir_err, f.reason.clone()))?;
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
}

/// Registers the functions of this file in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(path_arc, m)?)?;
    m.add_function(wrap_pyfunction!(path_line, m)?)?;
    m.add_function(wrap_pyfunction!(path_waypoints, m)?)?;
    m.add_function(wrap_pyfunction!(path_paper_arc, m)?)?;
    m.add_function(wrap_pyfunction!(track, m)?)?;
    m.add_function(wrap_pyfunction!(resample, m)?)?;
    m.add("TRACK_OPTIONS", OPTION_KEYS.to_vec())?;
    Ok(())
}
