//! Beyond the paper: secondary objectives, obstacles and avoidance settings
//! from their Python forms (see `hyperarm.track`), the link clearances and
//! the manipulability, and the defaults and keys Python reads.

use crate::args;
use crate::arm::PyArm;
use crate::errors::{guard, invalid, IntoPyResult};
use crate::numpy_io::{output, read_single};
use crate::statics::read_payload;
use hyperarm::nalgebra::Vector3;
use hyperarm::redundancy::objectives::Objectives;
use hyperarm::redundancy::obstacles::{Avoidance, Obstacle};
use hyperarm::redundancy::tensions::TensionObjective;
use hyperarm::redundancy::Redundancy;
use hyperarm::TensionLimits;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// The obstacle shapes and the keys of each, as named in the `obstacles`
/// dicts.
const SHAPES: [(&str, &[&str]); 3] = [
    ("sphere", &["center", "radius"]),
    ("capsule", &["a", "b", "radius"]),
    ("box", &["min", "max"]),
];

/// The secondary objectives, as named in the `objectives` dict.
const OBJECTIVES: [&str; 5] = [
    "joint_limits",
    "posture",
    "manipulability",
    "motion",
    "tensions",
];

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

/// Keys of the `objectives` dict of `track`.
const OBJECTIVE_KEYS: [&str; 9] = [
    "joint_limits",
    "posture",
    "posture_theta",
    "manipulability",
    "motion",
    "tensions",
    "min_tension",
    "max_tension",
    "payload",
];

/// Keys of the `avoidance` dict of `track`.
const AVOIDANCE_KEYS: [&str; 5] = ["link_radius", "clearance", "margin", "activation", "gain"];

fn check_keys(py: Python<'_>, d: &Bound<'_, PyDict>, what: &str, allowed: &[&str]) -> PyResult<()> {
    for key in d.keys() {
        let k: String = key
            .cast::<PyString>()
            .map(|s| s.to_string())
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
    match d.get_item(key)?.filter(|v| !v.is_none()) {
        None => Ok(None),
        Some(v) => args::number(py, &format!("{what}.{key}"), &v).map(Some),
    }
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
            "objectives.posture_theta is given without objectives.posture (its weight)",
        ));
    }
    if let Some(wp) = posture {
        o.posture = Some((wp, theta.unwrap_or_else(|| vec![[0.0; 2]; arm.n()])));
    }
    o.tensions = tension_objective(py, arm, d)?;
    Ok(o)
}

/// The tension objective of `objectives`: the weight `tensions`, the
/// `max_tension` it keeps (N, required), the pretension `min_tension`
/// (default `DEFAULT_MIN_TENSION`) and the `payload` (as in
/// `Arm.cable_tensions`), with the arm's cable model.
fn tension_objective(
    py: Python<'_>,
    arm: &PyArm,
    d: &Bound<'_, PyDict>,
) -> PyResult<Option<Box<TensionObjective>>> {
    let weight = number(py, d, "objectives", "tensions")?;
    let others = ["min_tension", "max_tension", "payload"];
    let Some(weight) = weight else {
        for k in others {
            if d.get_item(k)?.is_some_and(|v| !v.is_none()) {
                return Err(invalid(
                    py,
                    format!("objectives.{k} is given without objectives.tensions (its weight)"),
                ));
            }
        }
        return Ok(None);
    };
    let Some(max_tension) = number(py, d, "objectives", "max_tension")? else {
        return Err(invalid(
            py,
            "objectives.max_tension (N) is required with objectives.tensions",
        ));
    };
    let min_tension =
        number(py, d, "objectives", "min_tension")?.unwrap_or(hyperarm::DEFAULT_MIN_TENSION);
    let limits = TensionLimits::new(min_tension, max_tension)
        .map_err(|e| e.map_field(|f| format!("objectives.{f}")))
        .py_err(py)?;
    let payload = read_payload(py, d.get_item("payload")?.as_ref())?;
    Ok(Some(Box::new(TensionObjective {
        weight,
        model: arm.cables.clone(),
        payload,
        limits,
    })))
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
        Some(v) => args::text(py, &format!("{name}.shape"), &v)?,
        None => {
            return Err(invalid(
                py,
                format!("{name}.shape is required: \"sphere\", \"capsule\" or \"box\""),
            ))
        }
    };
    let Some((_, shape_keys)) = SHAPES.iter().find(|(s, _)| *s == shape) else {
        let names: Vec<&str> = SHAPES.iter().map(|(s, _)| *s).collect();
        return Err(invalid(
            py,
            format!("{name}.shape must be one of {names:?}, got {shape:?}"),
        ));
    };
    let keys: Vec<&str> = std::iter::once("shape")
        .chain(shape_keys.iter().copied())
        .collect();
    check_keys(py, d, &name, &keys)?;
    let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(k)?
            .ok_or_else(|| invalid(py, format!("{name}.{k} is required for shape = {shape:?}")))
    };
    let v3 = |k: &str| -> PyResult<Vector3<f64>> {
        let v = read_single(py, &get(k)?, &format!("{name}.{k}"), &[3], "a 3-vector, m")?;
        Ok(Vector3::new(v[0], v[1], v[2]))
    };
    let radius =
        || -> PyResult<f64> { args::number(py, &format!("{name}.radius"), &get("radius")?) };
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
#[allow(clippy::type_complexity)]
fn link_clearances<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    theta: &Bound<'py, PyAny>,
    obstacles: &Bound<'py, PyAny>,
    link_radius: &Bound<'py, PyAny>,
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
        let link_radius = args::number(py, "link_radius", link_radius)?;
        let c = a.arm.link_clearances(&t, &obs, link_radius).py_err(py)?;
        let links = a.arm.axis_count() / 2;
        let (n, m) = (a.n(), obs.len());
        let d: Vec<f64> = c.iter().map(|x| x.contact.distance).collect();
        let g: Vec<f64> = c.iter().flat_map(|x| x.gradient.clone()).collect();
        let p: Vec<f64> = c
            .iter()
            .flat_map(|x| x.contact.point.iter().copied().collect::<Vec<_>>())
            .collect();
        let nn: Vec<f64> = c
            .iter()
            .flat_map(|x| x.contact.normal.iter().copied().collect::<Vec<_>>())
            .collect();
        Ok((
            output(py, &d, &[links, m])?,
            output(py, &g, &[links, m, n, 2])?,
            output(py, &p, &[links, m, 3])?,
            output(py, &nn, &[links, m, 3])?,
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
        Ok((w, output(py, &g, &[a.n(), 2])?))
    })
}

/// Registers the functions and the defaults: `OBJECTIVES`,
/// `OBJECTIVE_KEYS`, `AVOIDANCE_KEYS`, `AVOIDANCE_DEFAULTS` (the core's
/// `Avoidance::default()`).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(link_clearances, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability, m)?)?;
    m.add("OBJECTIVES", OBJECTIVES.to_vec())?;
    let shapes = PyDict::new(m.py());
    for (s, keys) in SHAPES {
        shapes.set_item(s, keys.to_vec())?;
    }
    m.add("OBSTACLE_SHAPES", shapes)?;
    m.add("OBJECTIVE_KEYS", OBJECTIVE_KEYS.to_vec())?;
    m.add("AVOIDANCE_KEYS", AVOIDANCE_KEYS.to_vec())?;
    let a = Avoidance::default();
    let d = PyDict::new(m.py());
    for (k, v) in [
        ("link_radius", a.link_radius),
        ("clearance", a.clearance),
        ("margin", a.margin),
        ("activation", a.activation),
        ("gain", a.gain),
    ] {
        d.set_item(k, v)?;
    }
    m.add("AVOIDANCE_DEFAULTS", d)?;
    Ok(())
}
