//! Bindings of the motion: one planned trajectory from the start pose
//! through every node, sampled at a control rate, with its report; the
//! motion options read strictly under their Python names, and their
//! defaults exported once (`MOTION_DEFAULTS`).

use crate::args;
use crate::arm::PyArm;
use crate::errors::{guard, invalid, IntoPyResult};
use crate::interrupt::interruptible;
use crate::numpy_io::{new_arrays, output, read_single, vec3};
use crate::paths::points;
use crate::redundancy::redundancy_from_py;
use hyperarm::motion::{
    Bound as Limit, Column, Interpolation, LimitExcess, Motion, MotionLimits, MotionOptions, Phase,
    Planner, SampleColumns, TaskPath, Timing, TimingKind,
};
use hyperarm::paths::{Arc, DirectionRule};
use hyperarm::tracking::{Choice, TrackOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::time::Instant;

/// The Python option of each limit, and the core's field.
const LIMIT_NAMES: [(&str, &str); 5] = [
    ("max_joint_speed", "limits.velocity"),
    ("max_joint_accel", "limits.acceleration"),
    ("max_cable_speed", "limits.cable_speed"),
    ("max_motor_speed", "limits.motor_speed"),
    ("max_motor_accel", "limits.motor_acceleration"),
];

/// Every key `options` may hold.
const KEYS: [&str; 17] = [
    "rate",
    "timing",
    "node_time",
    "stops",
    "approach_time",
    "tol_pos",
    "tol_dir",
    "limit_tolerance",
    "fail_on_limit",
    "interpolation",
    "grid_per_interval",
    "max_refinements",
    "max_joint_speed",
    "max_joint_accel",
    "max_cable_speed",
    "max_motor_speed",
    "max_motor_accel",
];

/// The Python name of a core field (`limits.velocity[3]` is
/// `max_joint_speed[3]`).
fn python_name(field: String) -> String {
    for (py, core) in LIMIT_NAMES {
        if let Some(rest) = field.strip_prefix(core) {
            return format!("{py}{rest}");
        }
    }
    field
}

/// `text` with every core limit name replaced by its Python option.
fn python_text(text: String) -> String {
    LIMIT_NAMES
        .iter()
        .fold(text, |t, (py, core)| t.replace(core, py))
}

/// A core error under the Python names: its field and its rule.
fn python_error(e: hyperarm::Error) -> hyperarm::Error {
    match e.map_field(python_name) {
        hyperarm::Error::InvalidParameter { field, value, rule } => {
            hyperarm::Error::InvalidParameter {
                field,
                value,
                rule: python_text(rule),
            }
        }
        other => other,
    }
}

/// A limit: a number (all alike) or a list (one each).
fn limit(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<Limit>> {
    if v.is_none() {
        return Ok(None);
    }
    if let Ok(x) = args::number(py, name, v) {
        return Ok(Some(Limit::All(x)));
    }
    let list: Vec<Bound<'_, PyAny>> = v
        .try_iter()
        .map_err(|_| {
            invalid(
                py,
                format!("{name} must be a number or a list of numbers, got {v}"),
            )
        })?
        .collect::<PyResult<_>>()?;
    let values = list
        .iter()
        .enumerate()
        .map(|(i, x)| args::number(py, &format!("{name}[{i}]"), x))
        .collect::<PyResult<Vec<f64>>>()?;
    Ok(Some(Limit::Each(values)))
}

/// The motion options from `options` (unknown keys are errors), with the
/// arm's cable routing.
fn options_from_py(
    py: Python<'_>,
    a: &PyArm,
    options: &Bound<'_, PyDict>,
) -> PyResult<(MotionOptions, Interpolation)> {
    let mut o = MotionOptions {
        routing: Some(a.cables.routing().clone()),
        ..MotionOptions::default()
    };
    let mut interpolation = Interpolation::default();
    let mut node_time = None;
    let mut optimal = false;
    let mut limits = MotionLimits::default();
    for (k, v) in options.iter() {
        let key = args::text(py, "a motion option", &k)?;
        let num = |name: &str| args::number(py, name, &v);
        let cnt = |name: &str| args::integer_in(py, name, &v, (0, i64::MAX)).map(|x| x as usize);
        match key.as_str() {
            "rate" => o.rate = num("rate")?,
            "timing" => {
                let name = args::text(py, "timing", &v)?;
                optimal = TimingKind::parse(&name).py_err(py)? == TimingKind::Optimal;
            }
            "node_time" => node_time = Some(num("node_time")?),
            "stops" => o.stops = args::flag(py, "stops", &v)?,
            "approach_time" if v.is_none() => o.approach_time = None,
            "approach_time" => o.approach_time = Some(num("approach_time")?),
            "tol_pos" => o.tol_pos = num("tol_pos")?,
            "tol_dir" => o.tol_dir = num("tol_dir")?,
            "limit_tolerance" => o.limit_tolerance = num("limit_tolerance")?,
            "fail_on_limit" => o.fail_on_limit = args::flag(py, "fail_on_limit", &v)?,
            "interpolation" => {
                interpolation =
                    Interpolation::parse(&args::text(py, "interpolation", &v)?).py_err(py)?
            }
            "grid_per_interval" => o.grid_per_interval = cnt("grid_per_interval")?,
            "max_refinements" => o.max_refinements = cnt("max_refinements")?,
            "max_joint_speed" => limits.velocity = limit(py, &key, &v)?,
            "max_joint_accel" => limits.acceleration = limit(py, &key, &v)?,
            "max_cable_speed" => limits.cable_speed = limit(py, &key, &v)?,
            "max_motor_speed" => limits.motor_speed = limit(py, &key, &v)?,
            "max_motor_accel" => limits.motor_acceleration = limit(py, &key, &v)?,
            _ => {
                return Err(invalid(
                    py,
                    format!("{key} is not a motion option; expected one of {KEYS:?}"),
                ))
            }
        }
    }
    o.limits = limits;
    o.timing = if optimal {
        Timing::TimeOptimal
    } else {
        Timing::NodeTime(node_time.unwrap_or(0.1))
    };
    Ok((o, interpolation))
}

/// The task path from the description of a Python `Path`: `kind` ("arc",
/// "line", "waypoints"), its parameters and nodes, `rule` ("tangent",
/// "fixed", "per-node").
fn path_from_py(
    py: Python<'_>,
    path: &Bound<'_, PyDict>,
    interpolation: Interpolation,
) -> PyResult<TaskPath> {
    let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        path.get_item(k)?
            .ok_or_else(|| invalid(py, format!("path: missing {k}")))
    };
    let directions = points(py, &get("directions")?, "directions")?;
    let rule = match args::text(py, "path.rule", &get("rule")?)?.as_str() {
        "tangent" => DirectionRule::Tangent,
        "fixed" => DirectionRule::Fixed(directions[0]),
        _ => DirectionRule::PerNode(directions.clone()),
    };
    let kind = args::text(py, "path.kind", &get("kind")?)?;
    let p = match kind.as_str() {
        "arc" => TaskPath::arc(
            Arc {
                centre: vec3(py, &get("centre")?, "centre")?,
                normal: vec3(py, &get("normal")?, "normal")?,
                radius: vec3(py, &get("radius")?, "radius")?,
                eta_start: args::number(py, "eta_start", &get("eta_start")?)?,
                eta_end: args::number(py, "eta_end", &get("eta_end")?)?,
                nodes: directions.len(),
            },
            &rule,
        ),
        "line" => TaskPath::line(
            vec3(py, &get("start")?, "start")?,
            vec3(py, &get("end")?, "end")?,
            directions.len(),
            &rule,
        ),
        _ => TaskPath::waypoints(
            &points(py, &get("positions")?, "positions")?,
            &DirectionRule::PerNode(directions),
            interpolation,
        ),
    };
    p.py_err(py)
}

/// Checks the motion `options` for `arm` and a path of `nodes` nodes
/// before any tracking ([`MotionOptions::validate_for_nodes`]): the errors
/// of `plan_motion`'s options, under the Python names.
#[pyfunction]
fn check_motion_options(
    py: Python<'_>,
    arm: &Bound<'_, PyArm>,
    options: &Bound<'_, PyDict>,
    nodes: usize,
) -> PyResult<()> {
    guard(py, || {
        let a = arm.get();
        let (opts, _) = options_from_py(py, a, options)?;
        opts.validate_for_nodes(&a.arm, nodes)
            .map_err(python_error)
            .py_err(py)
    })
}

/// Plans the motion through the node angles `theta` (k, N, 2) of a run
/// along `path` from `start` (N, 2; None: the straight arm), with the
/// motion `options`, and samples it at the rate: a dict of arrays, the
/// report and the planning time (s, the core's plan alone).
#[pyfunction]
#[pyo3(signature = (arm, path, theta, start, options, obstacles=None, avoidance=None))]
#[allow(clippy::too_many_arguments)]
fn plan_motion<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    path: &Bound<'py, PyDict>,
    theta: &Bound<'py, PyAny>,
    start: Option<&Bound<'py, PyAny>>,
    options: &Bound<'py, PyDict>,
    obstacles: Option<&Bound<'py, PyAny>>,
    avoidance: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(py, || {
        let a = arm.get();
        let (opts, interpolation) = options_from_py(py, a, options)?;
        let task = path_from_py(py, path, interpolation)?;
        let n = a.n();
        let k = task.node_count();
        let flat = read_single(py, theta, "theta", &[k, n, 2], "node angles, rad")?;
        let nodes: Vec<Vec<[f64; 2]>> = flat
            .chunks_exact(2 * n)
            .map(|c| c.chunks_exact(2).map(|p| [p[0], p[1]]).collect())
            .collect();
        let track = TrackOptions {
            start: match start.filter(|s| !s.is_none()) {
                Some(s) => Some(a.read_pairs(py, s, "start", "start pose, rad")?),
                None => None,
            },
            ..TrackOptions::default()
        };
        let red = redundancy_from_py(py, a, None, obstacles, avoidance)?;
        let rate = opts.rate;
        let mut planner = Planner::new(&a.arm, track, red, opts)
            .map_err(python_error)
            .py_err(py)?;
        let stop = planner.stop_flag();
        let (m, elapsed) = interruptible(py, &stop, || {
            let t0 = Instant::now();
            let m = planner.plan_nodes(&task, &nodes);
            (m, t0.elapsed().as_secs_f64())
        })?;
        let m = m.map_err(python_error).py_err(py)?;
        let out = PyDict::new(py);
        out.set_item("report", report_dict(py, &m)?)?;
        out.set_item("plan_time", elapsed)?;
        out.set_item("rate", rate)?;
        out.set_item("motion", PyMotion { motion: m, rate })?;
        Ok(out)
    })
}

/// A planned motion (see `hyperarm.motion.Motion`): its samples at the
/// rate it was planned for, evaluated when asked.
#[pyclass(name = "Motion", module = "hyperarm._core", frozen)]
pub struct PyMotion {
    motion: Motion,
    rate: f64,
}

#[pymethods]
impl PyMotion {
    /// The motion at every sample of its rate as numpy arrays (samples
    /// first): every array in one pass of the core on all cores, the GIL
    /// released.
    fn samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(py, || samples_dict(py, &self.motion, self.rate))
    }
}

/// The motion sampled at `rate` (Hz) as numpy arrays (samples first),
/// written once by the core ([`Motion::samples_into`]).
fn samples_dict<'py>(py: Python<'py>, m: &Motion, rate: f64) -> PyResult<Bound<'py, PyDict>> {
    let len = m.sample_count(rate).py_err(py)?;
    let (n, k) = (m.arm().segment_count(), m.cables().cables_per_segment());
    let shapes = Column::ALL.map(|c| c.shape(len, n, k));
    let mut phase = vec![Phase::Approach; len];
    let mut clearance = vec![0.0; if m.has_obstacles() { len } else { 0 }];
    let arrays = new_arrays(py, shapes.each_ref().map(Vec::as_slice), |numbers| {
        let columns = SampleColumns {
            numbers,
            phase: &mut phase,
            clearance: &mut clearance,
        };
        m.samples_into(rate, columns)
    })?;
    let out = PyDict::new(py);
    for (c, a) in Column::ALL.into_iter().zip(arrays) {
        out.set_item(c.name(), a)?;
    }
    let codes: Vec<f64> = phase.iter().map(|p| f64::from(p.code())).collect();
    out.set_item("phase", output(py, &codes, &[len])?)?;
    Ok(out)
}

/// One limit excess as a dict (the Python option names).
fn excess_dict<'py>(py: Python<'py>, e: &LimitExcess, k: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("option", python_name(e.kind.option().to_string()))?;
    d.set_item("what", e.kind.describe(e.index, k))?;
    d.set_item("index", e.index)?;
    d.set_item("t", e.at.t)?;
    d.set_item("phase", e.at.phase.name())?;
    d.set_item("value", e.value)?;
    d.set_item("limit", e.limit)?;
    d.set_item("ratio", e.ratio)?;
    d.set_item("samples", e.samples)?;
    d.set_item("message", python_text(e.describe(k)))?;
    Ok(d)
}

/// The report as a dict (SI units).
fn report_dict<'py>(py: Python<'py>, m: &Motion) -> PyResult<Bound<'py, PyDict>> {
    let r = m.report();
    let k = m.cables().cables_per_segment();
    let d = PyDict::new(py);
    d.set_item("duration", r.duration)?;
    d.set_item("approach_duration", r.approach_duration)?;
    d.set_item(
        "node_times",
        output(py, &r.node_times, &[r.node_times.len()])?,
    )?;
    d.set_item("samples", r.samples)?;
    d.set_item("max_pos_deviation", r.deviation.position)?;
    d.set_item("max_pos_deviation_t", r.deviation.position_at.t)?;
    d.set_item("max_dir_deviation", r.deviation.direction)?;
    d.set_item("max_dir_deviation_t", r.deviation.direction_at.t)?;
    d.set_item("node_pos_err", r.node_pos_err)?;
    d.set_item("node_dir_err", r.node_dir_err)?;
    d.set_item("tol_pos", r.tol_pos)?;
    d.set_item("tol_dir", r.tol_dir)?;
    d.set_item("within_tolerance", r.within_tolerance)?;
    d.set_item("inserted_knots", r.inserted_knots)?;
    d.set_item("refinement_rounds", r.refinement_rounds)?;
    d.set_item("joint_limit_excess", r.joint_limit_excess)?;
    d.set_item("limits_ok", r.limits.ok())?;
    d.set_item("max_limit_ratio", r.limits.max_ratio)?;
    d.set_item("required_node_time", r.limits.required_node_time)?;
    d.set_item("required_approach_time", r.limits.required_approach_time)?;
    let list = PyList::empty(py);
    for e in &r.limits.excesses {
        list.append(excess_dict(py, e, k)?)?;
    }
    d.set_item("limit_excesses", list)?;
    d.set_item("min_clearance", r.min_clearance.map(|(c, _)| c.distance))?;
    d.set_item("clearance_violations", r.clearance_violations)?;
    d.set_item("ok", r.ok())?;
    Ok(d)
}

/// The core's motion defaults, once, for Python.
fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let o = MotionOptions::default();
    let d = PyDict::new(py);
    d.set_item("rate", o.rate)?;
    d.set_item("timing", "node_time")?;
    d.set_item(
        "node_time",
        match o.timing {
            Timing::NodeTime(t) => t,
            Timing::TimeOptimal => f64::NAN,
        },
    )?;
    d.set_item("stops", o.stops)?;
    d.set_item("approach_time", py.None())?;
    d.set_item("tol_pos", o.tol_pos)?;
    d.set_item("tol_dir", o.tol_dir)?;
    d.set_item("limit_tolerance", o.limit_tolerance)?;
    d.set_item("fail_on_limit", o.fail_on_limit)?;
    d.set_item("interpolation", "polyline")?;
    d.set_item("grid_per_interval", o.grid_per_interval)?;
    d.set_item("max_refinements", o.max_refinements)?;
    for (name, _) in LIMIT_NAMES {
        d.set_item(name, py.None())?;
    }
    Ok(d)
}

/// Registers the functions and `MOTION_DEFAULTS` in the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_motion, m)?)?;
    m.add_class::<PyMotion>()?;
    m.add_function(wrap_pyfunction!(check_motion_options, m)?)?;
    m.add("MOTION_DEFAULTS", defaults(m.py())?)?;
    let choices = PyDict::new(m.py());
    choices.set_item("timing", TimingKind::names())?;
    choices.set_item("interpolation", Interpolation::names())?;
    m.add("MOTION_CHOICES", choices)?;
    m.add(
        "DEFAULT_APPROACH_SPEED",
        hyperarm::motion::DEFAULT_APPROACH_SPEED,
    )?;
    Ok(())
}
