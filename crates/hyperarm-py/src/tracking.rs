//! Bindings of resolved-rate tracking (eqs. 13-19): a whole run in the core,
//! its result with the field names of the Python record `TrackResult`, and
//! the per-node time scaling.

use crate::args;
use crate::arm::PyArm;
use crate::errors::{guard, raise, Class, IntoPyResult};
use crate::interrupt::interruptible;
use crate::numpy_io::{output, read};
use crate::options::{options_from_py, Given};
use crate::paths::points;
use crate::redundancy::redundancy_from_py;
use hyperarm::paths::Node;
use hyperarm::timing::{self, Profile};
use hyperarm::tracking::{NodeResult, TrackResult, Tracker};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The Python name of a field of the nodes: `positions[i]` and
/// `directions[i]` for the core's `nodes[i].position` and `.direction`.
fn node_field(field: String) -> String {
    let Some(rest) = field.strip_prefix("nodes[") else {
        return field.replace("nodes (count)", "positions (count)");
    };
    match rest.split_once("].") {
        Some((i, "position")) => format!("positions[{i}]"),
        Some((i, "direction")) => format!("directions[{i}]"),
        _ => field,
    }
}

/// Runs the tracking loop in the core (GIL released, Ctrl-C stops it) and
/// returns its result as a dict with the field names of `TrackResult`.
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
            return Err(raise(
                py,
                Class::Shape,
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
            .map(|(&position, &direction)| Node {
                position,
                direction,
            })
            .collect();
        let (opts, given) = options_from_py(py, a, options)?;
        let red = redundancy_from_py(py, a, objectives, obstacles, avoidance)?;
        let name =
            |e: hyperarm::Error, given: &Given| e.map_field(|f| given.python_name(node_field(f)));
        let mut tracker = Tracker::with_redundancy(&a.arm, opts, red)
            .map_err(|e| name(e, &given))
            .py_err(py)?;
        let stop = tracker.stop_flag();
        let r = interruptible(py, &stop, || tracker.track(&nodes))?
            .map_err(|e| name(e, &given))
            .py_err(py)?;
        result_dict(
            py,
            a,
            &r,
            tracker.options().steps_per_node(),
            !tracker.redundancy().is_none_or(|s| s.obstacles.is_empty()),
        )
    })
}

/// The fields of `TrackResult` from the core's result.
fn result_dict<'py>(
    py: Python<'py>,
    a: &PyArm,
    r: &TrackResult,
    steps_per_node: usize,
    obstacles: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (k, n) = (r.nodes.len(), a.n());
    let out = PyDict::new(py);
    let col =
        |f: &dyn Fn(&NodeResult) -> Vec<f64>| -> Vec<f64> { r.nodes.iter().flat_map(f).collect() };
    let ints =
        |f: &dyn Fn(&NodeResult) -> i64| PyArray1::from_vec(py, r.nodes.iter().map(f).collect());
    let flags =
        |f: &dyn Fn(&NodeResult) -> bool| PyArray1::from_vec(py, r.nodes.iter().map(f).collect());
    out.set_item("q", output(py, &col(&|x| x.q.clone()), &[k, 2 * n])?)?;
    out.set_item(
        "theta",
        output(py, &col(&|x| x.theta.as_flattened().to_vec()), &[k, n, 2])?,
    )?;
    out.set_item(
        "position",
        output(py, &col(&|x| x.position.iter().copied().collect()), &[k, 3])?,
    )?;
    out.set_item(
        "direction",
        output(
            py,
            &col(&|x| x.direction.iter().copied().collect()),
            &[k, 3],
        )?,
    )?;
    out.set_item("pos_err", output(py, &col(&|x| vec![x.pos_err]), &[k])?)?;
    out.set_item("dir_err", output(py, &col(&|x| vec![x.dir_err]), &[k])?)?;
    out.set_item("iterations", ints(&|x| x.iterations as i64))?;
    out.set_item("reached", flags(&|x| x.reached))?;
    out.set_item("within_limits", flags(&|x| x.within_limits))?;
    out.set_item("approach_iterations", r.approach_iterations)?;
    out.set_item("approach_restarts", r.approach_restarts)?;
    out.set_item("approach_converged", r.approach_converged)?;
    out.set_item("limit_violations", r.limit_violations)?;
    out.set_item("all_within_limits", r.all_within_limits)?;
    out.set_item("objectives", objectives_dict(py, r)?)?;
    clearance_items(py, r, obstacles, &out)?;
    out.set_item("failures", failures_list(py, r)?)?;
    out.set_item("ok", r.ok)?;
    out.set_item("node_time", r.node_time)?;
    out.set_item("total_iterations", r.total_iterations)?;
    out.set_item("steps_per_node", steps_per_node)?;
    Ok(out)
}

/// The per-node values of the null-space objectives, one array each.
fn objectives_dict<'py>(py: Python<'py>, r: &TrackResult) -> PyResult<Bound<'py, PyDict>> {
    let k = r.nodes.len();
    let col =
        |f: &dyn Fn(&NodeResult) -> Vec<f64>| -> Vec<f64> { r.nodes.iter().flat_map(f).collect() };
    let obj = PyDict::new(py);
    obj.set_item(
        "joint_limits",
        output(py, &col(&|x| vec![x.objectives.joint_limits]), &[k])?,
    )?;
    obj.set_item(
        "posture",
        output(py, &col(&|x| vec![x.objectives.posture]), &[k])?,
    )?;
    obj.set_item(
        "manipulability",
        output(py, &col(&|x| vec![x.objectives.manipulability]), &[k])?,
    )?;
    obj.set_item(
        "motion",
        output(py, &col(&|x| vec![x.objectives.motion]), &[k])?,
    )?;
    Ok(obj)
}

/// `min_clearance`, `clearance_link`, `clearance_obstacle` per node (None
/// without obstacles).
fn clearance_items(
    py: Python<'_>,
    r: &TrackResult,
    obstacles: bool,
    out: &Bound<'_, PyDict>,
) -> PyResult<()> {
    let k = r.nodes.len();
    let ints =
        |f: &dyn Fn(&NodeResult) -> i64| PyArray1::from_vec(py, r.nodes.iter().map(f).collect());
    if obstacles {
        let c = |f: &dyn Fn(&hyperarm::Clearance) -> f64| -> Vec<f64> {
            r.nodes
                .iter()
                .map(|x| x.clearance.as_ref().map_or(f64::NAN, f))
                .collect()
        };
        out.set_item("min_clearance", output(py, &c(&|x| x.distance), &[k])?)?;
        out.set_item(
            "clearance_link",
            ints(&|x| x.clearance.map_or(0, |c| c.link as i64)),
        )?;
        out.set_item(
            "clearance_obstacle",
            ints(&|x| x.clearance.map_or(0, |c| c.obstacle as i64)),
        )?;
    } else {
        for key in ["min_clearance", "clearance_link", "clearance_obstacle"] {
            out.set_item(key, py.None())?;
        }
    }
    Ok(())
}

/// The failed nodes, one dict each (the fields of `Failure`).
fn failures_list<'py>(py: Python<'py>, r: &TrackResult) -> PyResult<Bound<'py, PyList>> {
    let failures = PyList::empty(py);
    for f in &r.failures {
        let d = PyDict::new(py);
        d.set_item("node", f.node)?;
        d.set_item("pos_err", f.pos_err)?;
        d.set_item("dir_err", f.dir_err)?;
        d.set_item("reason", &f.reason)?;
        d.set_item("link", f.contact.map(|c| c.link))?;
        d.set_item("obstacle", f.contact.map(|c| c.obstacle))?;
        d.set_item("distance", f.contact.map(|c| c.distance))?;
        failures.append(d)?;
    }
    Ok(failures)
}

/// The time-scaling profile named by `profile` and `accel_fraction`, or
/// the core's defaults (`RESAMPLE_DEFAULTS`) for those not given.
fn profile_from_py(
    py: Python<'_>,
    profile: Option<&Bound<'_, PyAny>>,
    accel_fraction: Option<&Bound<'_, PyAny>>,
) -> PyResult<Profile> {
    let profile = match profile.filter(|p| !p.is_none()) {
        Some(p) => args::text(py, "profile", p)?,
        None => timing::DEFAULT_PROFILE.into(),
    };
    let accel_fraction = match accel_fraction.filter(|a| !a.is_none()) {
        Some(a) => args::number(py, "accel_fraction", a)?,
        None => timing::DEFAULT_ACCEL_FRACTION,
    };
    Profile::from_name(&profile, accel_fraction).py_err(py)
}

/// The number of samples `resample` gives for `nodes` nodes `node_time`
/// apart at `rate` Hz with the profile: its checks, before the rows exist.
#[pyfunction]
#[pyo3(signature = (nodes, node_time, rate, profile=None, accel_fraction=None))]
fn resample_count(
    py: Python<'_>,
    nodes: usize,
    node_time: &Bound<'_, PyAny>,
    rate: &Bound<'_, PyAny>,
    profile: Option<&Bound<'_, PyAny>>,
    accel_fraction: Option<&Bound<'_, PyAny>>,
) -> PyResult<usize> {
    guard(py, || {
        let node_time = args::number(py, "node_time", node_time)?;
        let rate = args::number(py, "rate", rate)?;
        let p = profile_from_py(py, profile, accel_fraction)?;
        timing::sample_count(nodes, node_time, rate, &p).py_err(py)
    })
}

/// Samples per-node rows (k, m) at `rate` Hz with a time-scaling profile
/// (`RESAMPLE_PROFILES`, default and accel fraction in `RESAMPLE_DEFAULTS`):
/// (t (s,), values (s, m), rates (s, m)).
#[pyfunction]
#[pyo3(signature = (rows, node_time, rate, profile=None, accel_fraction=None))]
fn resample<'py>(
    py: Python<'py>,
    rows: &Bound<'py, PyAny>,
    node_time: &Bound<'py, PyAny>,
    rate: &Bound<'py, PyAny>,
    profile: Option<&Bound<'py, PyAny>>,
    accel_fraction: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    guard(py, || {
        let node_time = args::number(py, "node_time", node_time)?;
        let rate = args::number(py, "rate", rate)?;
        let p = profile_from_py(py, profile, accel_fraction)?;
        let input = read(py, rows, "rows")?;
        if input.shape.len() != 2 {
            return Err(raise(
                py,
                Class::Shape,
                format!("rows: expected shape (nodes, m), got {}", input.describe()),
            ));
        }
        let m = input.shape[1];
        let nodes: Vec<Vec<f64>> = input.data.chunks(m.max(1)).map(|c| c.to_vec()).collect();
        let s = timing::resample(&nodes, node_time, rate, p).py_err(py)?;
        let count = s.t.len();
        Ok((
            output(py, &s.t, &[count])?,
            output(py, &s.values.concat(), &[count, m])?,
            output(py, &s.rates.concat(), &[count, m])?,
        ))
    })
}

/// Registers the functions of this file in the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(track, m)?)?;
    m.add_function(wrap_pyfunction!(resample, m)?)?;
    m.add_function(wrap_pyfunction!(resample_count, m)?)?;
    m.add("RESAMPLE_PROFILES", timing::PROFILE_NAMES.to_vec())?;
    let defaults = PyDict::new(m.py());
    defaults.set_item("profile", timing::DEFAULT_PROFILE)?;
    defaults.set_item("accel_fraction", timing::DEFAULT_ACCEL_FRACTION)?;
    m.add("RESAMPLE_DEFAULTS", defaults)?;
    Ok(())
}
