//! Reach: inverse kinematics of one target or many (`ik`, on all cores, the
//! GIL released, Ctrl-C stops it), the options read strictly and their
//! defaults exported (`IK_DEFAULTS`), and the class `Workspace` (the voxel
//! map, built on all cores, stoppable).

use crate::args;
use crate::arm::PyArm;
use crate::errors::{guard, invalid, raise, Class, IntoPyResult};
use crate::interrupt::interruptible;
use crate::numpy_io::{batch_shape, new_array, output, read};
use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::reach::{
    IkFailure, IkOptions, IkResult, IkSolver, IkTarget, Workspace, WorkspaceOptions,
    MAX_IK_ITERATIONS, MAX_IK_RESTARTS, MAX_SEED_POSES,
};
use hyperarm::Frame;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

/// The keys of the options of `ik`.
const IK_KEYS: [&str; 7] = [
    "tol_pos",
    "tol_dir",
    "max_iterations",
    "max_restarts",
    "time_limit",
    "seed_poses",
    "diagnose",
];

/// The options of `ik` from a dict of the keys of [`IK_KEYS`] (missing:
/// the core's default).
fn ik_options(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<IkOptions> {
    let mut o = IkOptions::default();
    for (key, v) in d.iter() {
        let k: String = args::text(py, "option name", &key)?;
        match k.as_str() {
            "tol_pos" => o.tol_pos = args::number(py, &k, &v)?,
            "tol_dir" => o.tol_dir = args::number(py, &k, &v)?,
            "max_iterations" => {
                o.max_iterations = args::count(py, &k, &v, MAX_IK_ITERATIONS)?;
            }
            "max_restarts" => o.max_restarts = args::count(py, &k, &v, MAX_IK_RESTARTS)?,
            "seed_poses" => o.seed_poses = args::count(py, &k, &v, MAX_SEED_POSES)?,
            "time_limit" => {
                o.time_limit = if v.is_none() {
                    None
                } else {
                    Some(args::number(py, &k, &v)?)
                };
            }
            "diagnose" => o.diagnose = args::flag(py, &k, &v)?,
            _ => {
                return Err(invalid(
                    py,
                    format!("{k} is not an option of ik; expected one of {IK_KEYS:?}"),
                ))
            }
        }
    }
    Ok(o)
}

/// `IK_DEFAULTS`: the core's defaults of the options of `ik`.
fn ik_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let o = IkOptions::default();
    let d = PyDict::new(py);
    d.set_item("tol_pos", o.tol_pos)?;
    d.set_item("tol_dir", o.tol_dir)?;
    d.set_item("max_iterations", o.max_iterations)?;
    d.set_item("max_restarts", o.max_restarts)?;
    d.set_item("time_limit", o.time_limit)?;
    d.set_item("seed_poses", o.seed_poses)?;
    d.set_item("diagnose", o.diagnose)?;
    Ok(d)
}

/// `k` items of shape `core` from `obj` (one item or a batch of them);
/// the values and `k` (`None`: one item, not a batch).
fn items(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    core: &[usize],
    what: &str,
) -> PyResult<(Vec<f64>, Option<usize>)> {
    let input = read(py, obj, name)?;
    let batch = batch_shape(py, &input, name, core, what)?;
    Ok((input.data, batch.first().copied()))
}

/// The targets of `ik` from the positions and, at most one of them, the
/// directions or the rotations.
fn targets(
    py: Python<'_>,
    positions: &Bound<'_, PyAny>,
    directions: Option<&Bound<'_, PyAny>>,
    rotations: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Vec<IkTarget>, bool)> {
    let (p, kp) = items(py, positions, "position", &[3], "end positions, m")?;
    let k = kp.unwrap_or(1);
    let count = |name: &str, kx: Option<usize>| -> PyResult<()> {
        if kx != kp {
            let want = kp.map_or("one".to_string(), |k| format!("{k} (one per position)"));
            return Err(raise(
                py,
                Class::Shape,
                format!(
                    "{name}: expected {want}, got {}",
                    kx.map_or("one".to_string(), |k| k.to_string())
                ),
            ));
        }
        Ok(())
    };
    let pos = |i: usize| Vector3::new(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    let name_of = |e: hyperarm::Error, i: usize| {
        e.map_field(|f| {
            let f = f.trim_start_matches("target.").to_string();
            if kp.is_some() {
                format!("{f}[{i}]")
            } else {
                f
            }
        })
    };
    let mut out = Vec::with_capacity(k);
    match (directions, rotations) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                py,
                "direction and orientation are both given; give one (the end z-axis, or the whole rotation)",
            ))
        }
        (Some(d), None) => {
            let (d, kd) = items(py, d, "direction", &[3], "end z-axis directions")?;
            count("direction", kd)?;
            for i in 0..k {
                let a = Vector3::new(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
                out.push(IkTarget::pointing(pos(i), a).map_err(|e| name_of(e, i)).py_err(py)?);
            }
        }
        (None, Some(r)) => {
            let (r, kr) = items(py, r, "orientation", &[3, 3], "end rotation matrices")?;
            count("orientation", kr)?;
            for i in 0..k {
                let m = Matrix3::from_row_slice(&r[9 * i..9 * i + 9]);
                let f = Frame::new(m, pos(i));
                let t = IkTarget::pose(&f).map_err(|e| name_of(e, i).renamed("rotation", "orientation"));
                out.push(t.py_err(py)?);
            }
        }
        (None, None) => {
            for i in 0..k {
                out.push(IkTarget::position_only(pos(i)).map_err(|e| name_of(e, i)).py_err(py)?);
            }
        }
    }
    Ok((out, kp.is_none()))
}

/// The failure's kind and figures as a dict (`None` when solved).
fn failure_dict<'py>(py: Python<'py>, f: &IkFailure) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", f.kind())?;
    d.set_item("message", f.to_string())?;
    match *f {
        IkFailure::BeyondReach { distance, reach } => {
            d.set_item("distance", distance)?;
            d.set_item("reach", reach)?;
        }
        IkFailure::OutsideWorkspace { distance, nearest } => {
            d.set_item("distance", distance)?;
            d.set_item("nearest", nearest.to_vec())?;
        }
        IkFailure::DirectionUnreachable { angle, pose } => {
            d.set_item("angle", angle)?;
            d.set_item("pose", pose)?;
        }
        IkFailure::NotConverged {
            pos_err,
            dir_err,
            attempts,
        } => {
            d.set_item("pos_err", pos_err)?;
            d.set_item("dir_err", dir_err)?;
            d.set_item("attempts", attempts)?;
        }
        IkFailure::TimeLimit {
            limit,
            pos_err,
            dir_err,
        } => {
            d.set_item("limit", limit)?;
            d.set_item("pos_err", pos_err)?;
            d.set_item("dir_err", dir_err)?;
        }
        _ => {}
    }
    Ok(d)
}

/// The results as a dict of arrays, one row per target.
fn results_dict<'py>(py: Python<'py>, n: usize, rs: &[IkResult]) -> PyResult<Bound<'py, PyDict>> {
    let k = rs.len();
    let out = PyDict::new(py);
    let flat = |f: &dyn Fn(&IkResult) -> Vec<f64>| -> Vec<f64> { rs.iter().flat_map(f).collect() };
    let col = |f: &dyn Fn(&IkResult) -> f64| -> Vec<f64> { rs.iter().map(f).collect() };
    out.set_item(
        "theta",
        output(py, &flat(&|r| r.theta.as_flattened().to_vec()), &[k, n, 2])?,
    )?;
    out.set_item("q", output(py, &flat(&|r| r.q.clone()), &[k, 2 * n])?)?;
    out.set_item(
        "ok",
        PyArray1::from_vec(py, rs.iter().map(|r| r.ok).collect()),
    )?;
    out.set_item("pos_err", output(py, &col(&|r| r.pos_err), &[k])?)?;
    out.set_item("dir_err", output(py, &col(&|r| r.dir_err), &[k])?)?;
    let ints = |f: &dyn Fn(&IkResult) -> usize| {
        PyArray1::from_vec(py, rs.iter().map(|r| f(r) as i64).collect())
    };
    out.set_item("iterations", ints(&|r| r.iterations))?;
    out.set_item("restarts", ints(&|r| r.restarts))?;
    out.set_item("time", output(py, &col(&|r| r.time), &[k])?)?;
    let reasons = PyList::empty(py);
    for r in rs {
        match &r.reason {
            Some(f) => reasons.append(failure_dict(py, f)?)?,
            None => reasons.append(py.None())?,
        }
    }
    out.set_item("reason", reasons)?;
    Ok(out)
}

/// The last solver built, reused while the arm and the options (but the
/// warm start) stay the same: its seed table costs thousands of full-chain
/// evaluations, a solve tens.
static LAST_SOLVER: Mutex<Option<IkSolver>> = Mutex::new(None);

/// A solver of `arm` with `options`: a clone of the last one when it has the
/// same arm and options (the seed table shared), else a new one.
fn cached_solver(arm: &hyperarm::Arm, options: IkOptions) -> hyperarm::Result<IkSolver> {
    let same = |s: &IkSolver| {
        s.arm() == arm
            && IkOptions {
                seed: None,
                ..s.options().clone()
            } == IkOptions {
                seed: None,
                ..options.clone()
            }
    };
    let mut last = LAST_SOLVER.lock().unwrap_or_else(|e| e.into_inner());
    let mut solver = match last.as_ref().filter(|s| same(s)) {
        Some(s) => s.clone(),
        None => {
            let fresh = IkSolver::new(
                arm,
                IkOptions {
                    seed: None,
                    ..options.clone()
                },
            )?;
            *last = Some(fresh.clone());
            fresh
        }
    };
    drop(last);
    solver.set_seed(options.seed)?;
    solver.set_workspace(None)?;
    Ok(solver)
}

/// Inverse kinematics of one target or a batch (see `hyperarm.ik`): a dict
/// of arrays with one row per target, and whether the input was one target.
#[pyfunction]
#[pyo3(signature = (arm, positions, directions=None, rotations=None, seed=None, workspace=None, options=None))]
#[allow(clippy::too_many_arguments)]
fn ik<'py>(
    py: Python<'py>,
    arm: &Bound<'py, PyArm>,
    positions: &Bound<'py, PyAny>,
    directions: Option<&Bound<'py, PyAny>>,
    rotations: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    workspace: Option<&Bound<'py, PyWorkspace>>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyDict>, bool)> {
    guard(py, || {
        let a = arm.get();
        let mut o = match options {
            Some(d) => ik_options(py, d)?,
            None => IkOptions::default(),
        };
        if let Some(s) = seed.filter(|s| !s.is_none()) {
            o.seed = Some(a.read_pairs(py, s, "seed", "active angles of the warm start, rad")?);
        }
        let (ts, one) = targets(py, positions, directions, rotations)?;
        let mut solver = cached_solver(&a.arm, o).py_err(py)?;
        if let Some(w) = workspace {
            solver
                .set_workspace(Some(Arc::clone(&w.get().map)))
                .py_err(py)?;
        }
        let stop = AtomicBool::new(false);
        let rs = interruptible(py, &stop, || solver.solve_many_until(&ts, &stop))?.py_err(py)?;
        Ok((results_dict(py, a.n(), &rs)?, one))
    })
}

/// The workspace map of an arm (see `hyperarm.workspace`).
#[pyclass(name = "Workspace", module = "hyperarm._core", frozen)]
pub struct PyWorkspace {
    map: Arc<Workspace>,
}

/// (k, 3) points from `obj` (one point or many); and whether one.
fn points(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<Vector3<f64>>, bool)> {
    let (p, k) = items(py, obj, "points", &[3], "points, m")?;
    let v = p
        .chunks_exact(3)
        .map(|c| Vector3::new(c[0], c[1], c[2]))
        .collect();
    Ok((v, k.is_none()))
}

#[pymethods]
impl PyWorkspace {
    /// Builds the map (see `hyperarm.workspace`).
    #[staticmethod]
    #[pyo3(signature = (arm, resolution, samples=None, direction_bins=None, seed=None, max_memory=None))]
    fn build(
        py: Python<'_>,
        arm: &Bound<'_, PyArm>,
        resolution: &Bound<'_, PyAny>,
        samples: Option<&Bound<'_, PyAny>>,
        direction_bins: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        max_memory: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(py, || {
            let mut o = WorkspaceOptions::default();
            let h = args::number(py, "resolution", resolution)?;
            let big = u64::MAX as usize;
            if let Some(v) = samples.filter(|v| !v.is_none()) {
                o.samples = args::count(py, "samples", v, big)? as u64;
            }
            if let Some(v) = direction_bins.filter(|v| !v.is_none()) {
                o.direction_bins = args::count(py, "direction_bins", v, 1 << 20)?;
            }
            if let Some(v) = seed.filter(|v| !v.is_none()) {
                o.seed = args::count(py, "seed", v, big)? as u64;
            }
            if let Some(v) = max_memory.filter(|v| !v.is_none()) {
                o.max_memory = args::count(py, "max_memory", v, big)? as u64;
            }
            let a = &arm.get().arm;
            let stop = AtomicBool::new(false);
            let map =
                interruptible(py, &stop, || Workspace::build_until(a, h, &o, &stop))?.py_err(py)?;
            Ok(PyWorkspace { map: Arc::new(map) })
        })
    }

    /// A map from the bytes of `to_bytes`.
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: &Bound<'_, PyBytes>) -> PyResult<Self> {
        guard(py, || {
            let map = Workspace::from_bytes(data.as_bytes()).py_err(py)?;
            Ok(PyWorkspace { map: Arc::new(map) })
        })
    }

    /// The map in the workspace file format.
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.map.to_bytes())
    }

    /// The side of a voxel (m).
    #[getter]
    fn resolution(&self) -> f64 {
        self.map.resolution()
    }

    /// The low corner of voxel (0, 0, 0) (m).
    #[getter]
    fn origin(&self) -> [f64; 3] {
        self.map.origin()
    }

    /// Voxels along x, y, z.
    #[getter]
    fn dims(&self) -> [usize; 3] {
        self.map.dims()
    }

    /// Direction bins of the dexterity.
    #[getter]
    fn direction_bins(&self) -> usize {
        self.map.direction_bins()
    }

    /// Configurations sampled.
    #[getter]
    fn samples(&self) -> u64 {
        self.map.samples()
    }

    /// Reached voxels.
    #[getter]
    fn reached_voxels(&self) -> usize {
        self.map.reached_voxels()
    }

    /// Volume of the reached voxels (m^3).
    #[getter]
    fn volume(&self) -> f64 {
        self.map.volume()
    }

    /// The reach of the map's arm (m).
    #[getter]
    fn reach(&self) -> f64 {
        self.map.reach()
    }

    /// The box of the reached voxels, or None.
    #[getter]
    fn bounds(&self) -> Option<([f64; 3], [f64; 3])> {
        self.map.bounds()
    }

    /// Whether the map is of `arm`.
    fn matches(&self, arm: &Bound<'_, PyArm>) -> bool {
        self.map.matches(&arm.get().arm)
    }

    /// Whether each point's voxel is reached: a bool or a (k,) bool array.
    fn contains<'py>(
        &self,
        py: Python<'py>,
        points_: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let (p, one) = points(py, points_)?;
            let v: Vec<bool> = p.iter().map(|x| self.map.contains(x)).collect();
            if one {
                return Ok(v[0].into_pyobject(py)?.to_owned().into_any());
            }
            Ok(PyArray1::from_vec(py, v).into_any())
        })
    }

    /// The dexterity of each point's voxel: a float or a (k,) array.
    fn dexterity<'py>(
        &self,
        py: Python<'py>,
        points_: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let (p, one) = points(py, points_)?;
            if one {
                return Ok(self.map.dexterity(&p[0]).into_pyobject(py)?.into_any());
            }
            new_array(py, &[p.len()], p.len() > 4096, |o| {
                for (o, x) in o.iter_mut().zip(&p) {
                    *o = self.map.dexterity(x);
                }
            })
        })
    }

    /// The reached voxels: their centres (m, 3) and dexterities (m,); at
    /// most `max_points` of them, evenly spaced in the map's order.
    #[pyo3(signature = (max_points=None))]
    fn voxels<'py>(
        &self,
        py: Python<'py>,
        max_points: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        guard(py, || {
            let max = match max_points.filter(|v| !v.is_none()) {
                Some(v) => args::count(py, "max_points", v, usize::MAX)?,
                None => usize::MAX,
            };
            let (c, d) = self.map.reached_centres_at_most(max);
            Ok((
                output(py, c.as_flattened(), &[d.len(), 3])?,
                output(py, &d, &[d.len()])?,
            ))
        })
    }

    /// The plane through the base axis at `azimuth` (rad): a dict of its
    /// fields, `dexterity` a (rows, columns) array.
    fn slice<'py>(
        &self,
        py: Python<'py>,
        azimuth: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(py, || {
            let az = args::number(py, "azimuth", azimuth)?;
            if !az.is_finite() {
                return Err(invalid(py, format!("azimuth must be finite, got {az}")));
            }
            let s = self.map.slice(az);
            let d = PyDict::new(py);
            d.set_item("azimuth", s.azimuth)?;
            d.set_item("resolution", s.resolution)?;
            d.set_item("centre", s.centre.to_vec())?;
            d.set_item("radial", s.radial.to_vec())?;
            d.set_item("axis", s.axis.to_vec())?;
            d.set_item("origin", s.origin.to_vec())?;
            d.set_item(
                "dexterity",
                output(py, &s.dexterity, &[s.dims[1], s.dims[0]])?,
            )?;
            Ok(d)
        })
    }
}

/// Registers `ik`, `Workspace` and `IK_DEFAULTS`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(ik, m)?)?;
    m.add_class::<PyWorkspace>()?;
    m.add("IK_DEFAULTS", ik_defaults(m.py())?)?;
    m.add("IK_OPTIONS", IK_KEYS.to_vec())?;
    Ok(())
}
