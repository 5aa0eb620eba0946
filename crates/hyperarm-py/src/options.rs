//! The options of `hyperarm.track` and `hyperarm.Tracker`: one table of
//! their Python names, kinds and places in the core's `TrackOptions`, from
//! which the options are read (strictly, with the messages users see), the
//! defaults are exported (`TRACK_DEFAULTS`, from `TrackOptions::default()`),
//! and the core's errors are renamed to the keywords the user typed.

use crate::args;
use crate::arm::PyArm;
use crate::errors::invalid;
use hyperarm::tracking::{
    Choice, Gains, Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions, MAX_ITERATIONS,
    MAX_RESTARTS,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The kind of an option's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// A real number.
    Number,
    /// A real number or None.
    OptionalNumber,
    /// An integer >= 0.
    Count,
    /// True or False.
    Flag,
    /// One of a few names.
    Choice,
    /// Active angles (N, 2), or None.
    Theta,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Number => "number",
            Kind::OptionalNumber => "number or None",
            Kind::Count => "integer",
            Kind::Flag => "flag",
            Kind::Choice => "choice",
            Kind::Theta => "theta",
        }
    }
}

/// One option: its Python name, kind, the core's name of its field (for
/// the errors), and whether it is one of the defaults a run records.
struct Spec {
    key: &'static str,
    kind: Kind,
    core: &'static str,
    default: bool,
}

const fn spec(key: &'static str, kind: Kind, core: &'static str, default: bool) -> Spec {
    Spec {
        key,
        kind,
        core,
        default,
    }
}

/// Every option, in the order they are applied (a later one refines an
/// earlier one: `gain_position` after `gain`).
const SPECS: [Spec; 23] = [
    spec("coordinates", Kind::Choice, "coordinates", true),
    spec("task", Kind::Choice, "task", true),
    spec("solver", Kind::Choice, "solver", true),
    spec("damping", Kind::Number, "solver.damping", true),
    spec("max_damping", Kind::Number, "solver.max_damping", false),
    spec("threshold", Kind::Number, "solver.threshold", false),
    spec("limits", Kind::Choice, "limits", true),
    spec("gain", Kind::Number, "gains", true),
    spec("gain_position", Kind::Number, "gains.position", false),
    spec("gain_direction", Kind::Number, "gains.direction", false),
    spec("dt", Kind::Number, "dt", true),
    spec("node_time", Kind::Number, "node_time", true),
    spec("stop_at_tolerance", Kind::Flag, "stop_at_tolerance", true),
    spec("tol_pos", Kind::Number, "tol_pos", true),
    spec("tol_dir", Kind::Number, "tol_dir", true),
    spec("start", Kind::Theta, "start", false),
    spec("release_saturated", Kind::Flag, "release_saturated", true),
    spec("approach_gain", Kind::Number, "approach.gains", true),
    spec("approach_dt", Kind::Number, "approach.dt", true),
    spec(
        "approach_max_iterations",
        Kind::Count,
        "approach.max_iterations",
        true,
    ),
    spec(
        "approach_damping",
        Kind::Number,
        "approach.solver.damping",
        true,
    ),
    spec("approach_restarts", Kind::Count, "approach.restarts", true),
    spec("time_limit", Kind::OptionalNumber, "time_limit", true),
];

/// The names of a choice option.
fn choices(key: &str) -> Vec<&'static str> {
    match key {
        "coordinates" => SolverCoordinates::names(),
        "task" => TaskRows::names(),
        "solver" => RateSolver::NAMES.to_vec(),
        _ => Limits::names(),
    }
}

/// The options a call gave (by key), for naming them in errors.
pub(crate) struct Given(Vec<&'static str>);

impl Given {
    /// The Python name of the core field `field`: the keyword the user
    /// typed (`gain`, or `gain_position` when that was given).
    pub(crate) fn python_name(&self, field: String) -> String {
        let (base, index) = match field.find('[') {
            Some(i) => field.split_at(i),
            None => (field.as_str(), ""),
        };
        let matching = SPECS.iter().filter(|s| {
            s.core == base
                || base
                    .strip_prefix(s.core)
                    .is_some_and(|r| r.starts_with('.'))
        });
        // the most specific option the user gave, else the first one
        let mut best: Option<&Spec> = None;
        for s in matching {
            let given = self.0.contains(&s.key);
            let better = match best {
                None => true,
                Some(b) => given && (!self.0.contains(&b.key) || s.core.len() > b.core.len()),
            };
            if better {
                best = Some(s);
            }
        }
        match best {
            Some(s) => format!("{}{index}", s.key),
            None => field,
        }
    }
}

/// Track options from a dict of Python names (see `hyperarm.track`); None
/// values are left at their defaults. The keys given, for the errors.
pub(crate) fn options_from_py(
    py: Python<'_>,
    arm: &PyArm,
    d: &Bound<'_, PyDict>,
) -> PyResult<(TrackOptions, Given)> {
    let keys: Vec<&str> = SPECS.iter().map(|s| s.key).collect();
    for key in d.keys() {
        let k = args::text(py, "a tracking option's name", &key)?;
        if !keys.contains(&k.as_str()) {
            return Err(invalid(
                py,
                format!("{k} is not a tracking option; expected one of {keys:?}"),
            ));
        }
    }
    let mut o = TrackOptions::default();
    let mut given = Vec::new();
    let mut solver: Option<String> = None;
    let mut solver_params = [None; 3];
    for s in &SPECS {
        let Some(v) = d.get_item(s.key)?.filter(|v| !v.is_none()) else {
            continue;
        };
        given.push(s.key);
        let number = || args::number(py, s.key, &v);
        match s.key {
            "solver" => solver = Some(choice(py, s.key, &v)?),
            "damping" => solver_params[0] = Some(number()?),
            "max_damping" => solver_params[1] = Some(number()?),
            "threshold" => solver_params[2] = Some(number()?),
            "start" => o.start = Some(arm.read_pairs(py, &v, "start", "active angles, rad")?),
            _ => set(py, &mut o, s, &v)?,
        }
    }
    let [damping, max_damping, threshold] = solver_params;
    o.solver = match solver {
        Some(name) => RateSolver::from_name(&name, damping, max_damping, threshold)
            .map_err(|e| invalid(py, e.to_string()))?,
        None => match damping {
            Some(damping) => RateSolver::DampedLeastSquares { damping },
            None => o.solver,
        },
    };
    Ok((o, Given(given)))
}

/// A choice option's name, checked against its names.
fn choice(py: Python<'_>, key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    let name = args::text(py, key, v)?;
    let names = choices(key);
    if !names.contains(&name.as_str()) {
        return Err(invalid(
            py,
            format!("{key} must be one of {names:?}, got {name:?}"),
        ));
    }
    Ok(name)
}

/// Sets option `s` of `o` from the Python value `v`.
fn set(py: Python<'_>, o: &mut TrackOptions, s: &Spec, v: &Bound<'_, PyAny>) -> PyResult<()> {
    let number = || args::number(py, s.key, v);
    let flag = || args::flag(py, s.key, v);
    let parse = |e: hyperarm::Error| invalid(py, e.to_string());
    match s.key {
        "coordinates" => {
            o.coordinates = SolverCoordinates::parse(&choice(py, s.key, v)?).map_err(parse)?
        }
        "task" => o.task = TaskRows::parse(&choice(py, s.key, v)?).map_err(parse)?,
        "limits" => o.limits = Limits::parse(&choice(py, s.key, v)?).map_err(parse)?,
        "gain" => o.gains = Gains::uniform(number()?),
        "gain_position" => o.gains.position = number()?,
        "gain_direction" => o.gains.direction = number()?,
        "dt" => o.dt = number()?,
        "node_time" => o.node_time = number()?,
        "stop_at_tolerance" => o.stop_at_tolerance = flag()?,
        "tol_pos" => o.tol_pos = number()?,
        "tol_dir" => o.tol_dir = number()?,
        "release_saturated" => o.release_saturated = flag()?,
        "approach_gain" => o.approach.gains = Gains::uniform(number()?),
        "approach_dt" => o.approach.dt = number()?,
        "approach_max_iterations" => {
            o.approach.max_iterations = args::count(py, s.key, v, MAX_ITERATIONS)?
        }
        "approach_damping" => {
            o.approach.solver = RateSolver::DampedLeastSquares { damping: number()? }
        }
        "approach_restarts" => o.approach.restarts = args::count(py, s.key, v, MAX_RESTARTS)?,
        _ => {
            let seconds = number().map_err(|_| args::wrong(py, s.key, args::Want::NumberOrNone, v));
            o.time_limit = Some(seconds?)
        }
    }
    Ok(())
}

/// The Python value of option `key` in `o` (for the defaults).
fn get<'py>(py: Python<'py>, o: &TrackOptions, key: &str) -> PyResult<Bound<'py, PyAny>> {
    let damping = |s: &RateSolver| match *s {
        RateSolver::DampedLeastSquares { damping } => damping,
        _ => RateSolver::DAMPING,
    };
    Ok(match key {
        "coordinates" => name_of::<SolverCoordinates>(o.coordinates)
            .into_pyobject(py)?
            .into_any(),
        "task" => name_of::<TaskRows>(o.task).into_pyobject(py)?.into_any(),
        "solver" => o.solver.name().into_pyobject(py)?.into_any(),
        "damping" => damping(&o.solver).into_pyobject(py)?.into_any(),
        "limits" => name_of::<Limits>(o.limits).into_pyobject(py)?.into_any(),
        "gain" => o.gains.position.into_pyobject(py)?.into_any(),
        "dt" => o.dt.into_pyobject(py)?.into_any(),
        "node_time" => o.node_time.into_pyobject(py)?.into_any(),
        "stop_at_tolerance" => o.stop_at_tolerance.into_pyobject(py)?.to_owned().into_any(),
        "tol_pos" => o.tol_pos.into_pyobject(py)?.into_any(),
        "tol_dir" => o.tol_dir.into_pyobject(py)?.into_any(),
        "release_saturated" => o.release_saturated.into_pyobject(py)?.to_owned().into_any(),
        "approach_gain" => o.approach.gains.position.into_pyobject(py)?.into_any(),
        "approach_dt" => o.approach.dt.into_pyobject(py)?.into_any(),
        "approach_max_iterations" => o.approach.max_iterations.into_pyobject(py)?.into_any(),
        "approach_damping" => damping(&o.approach.solver).into_pyobject(py)?.into_any(),
        "approach_restarts" => o.approach.restarts.into_pyobject(py)?.into_any(),
        _ => o.time_limit.into_pyobject(py)?.into_any(),
    })
}

/// The name of a choice value.
fn name_of<T: Choice + PartialEq>(v: T) -> &'static str {
    T::CHOICES
        .iter()
        .find(|(_, c)| *c == v)
        .map_or("", |(n, _)| n)
}

/// Registers the option table: `TRACK_OPTIONS` (the names, in order),
/// `TRACK_OPTION_KINDS`, `TRACK_CHOICES` and `TRACK_DEFAULTS` (the paper
/// scenario, from the core's `TrackOptions::default()`).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let keys = PyList::new(py, SPECS.iter().map(|s| s.key))?;
    let kinds = PyDict::new(py);
    let defaults = PyDict::new(py);
    let choice_lists = PyDict::new(py);
    let d = TrackOptions::default();
    for s in &SPECS {
        kinds.set_item(s.key, s.kind.name())?;
        if s.default {
            defaults.set_item(s.key, get(py, &d, s.key)?)?;
        }
        if s.kind == Kind::Choice {
            choice_lists.set_item(s.key, choices(s.key))?;
        }
    }
    m.add("TRACK_OPTIONS", keys)?;
    m.add("TRACK_OPTION_KINDS", kinds)?;
    m.add("TRACK_CHOICES", choice_lists)?;
    m.add("TRACK_DEFAULTS", defaults)?;
    Ok(())
}
