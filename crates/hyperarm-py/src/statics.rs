//! Bindings of the statics: the mass model (read by `Arm(...)`), gravity
//! and payload torques, inverse dynamics, cable tensions and motor torques,
//! as methods of `Arm`.

use crate::args;
use crate::arm::PyArm;
use crate::batch::{map_configs_by_lanes, Configs};
use crate::errors::{guard, invalid, raise, Class, IntoPyResult};
use crate::numpy_io::{as_pairs, batch_shape, output, read, read_single};
use hyperarm::nalgebra::{Matrix3, Vector3};
use hyperarm::{Arm, CableModel, LinkMass, Payload, StaticsWorkspace, TensionPath};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The payload of `payload=`: `None` (none), a mass in kg (a point at the
/// end-frame origin), or a mapping with `mass` (kg), and optionally `com`
/// (m, end frame) and `inertia` (kg m^2 about the centre, end axes).
pub(crate) fn read_payload(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Payload> {
    let Some(o) = obj.filter(|o| !o.is_none()) else {
        return Ok(Payload::none());
    };
    let payload = if let Ok(d) = o.cast::<PyDict>() {
        for key in d.keys() {
            let k: String = key.str()?.extract()?;
            if !["mass", "com", "inertia"].contains(&k.as_str()) {
                return Err(invalid(
                    py,
                    format!("payload: unknown key {k:?}; expected mass, com, inertia"),
                ));
            }
        }
        let mass = match d.get_item("mass")? {
            Some(m) => args::number(py, "payload.mass", &m)?,
            None => return Err(invalid(py, "payload: missing key \"mass\" (kg)")),
        };
        let com = match d.get_item("com")? {
            Some(c) => {
                let v = read_single(py, &c, "payload.com", &[3], "m, end frame")?;
                Vector3::new(v[0], v[1], v[2])
            }
            None => Vector3::zeros(),
        };
        let inertia = match d.get_item("inertia")? {
            Some(i) => {
                Matrix3::from_row_slice(&read_single(py, &i, "payload.inertia", &[3, 3], "kg m^2")?)
            }
            None => Matrix3::zeros(),
        };
        Payload { mass, com, inertia }
    } else {
        Payload::point(args::number(py, "payload", o)?, Vector3::zeros())
    };
    payload.validate().py_err(py)?;
    Ok(payload)
}

/// A tension bound of `min_tension=` / `max_tension=` (N), or `default`.
fn read_bound(
    py: Python<'_>,
    name: &str,
    obj: Option<&Bound<'_, PyAny>>,
    default: f64,
) -> PyResult<f64> {
    match obj.filter(|o| !o.is_none()) {
        None => Ok(default),
        Some(o) => args::number(py, name, o),
    }
}

/// The `payload=` and the bounds of `min_tension=` and `max_tension=` (N)
/// of a tension call: the pretension [`hyperarm::DEFAULT_MIN_TENSION`] and
/// no maximum when not given.
fn read_tension_bounds(
    py: Python<'_>,
    payload: Option<&Bound<'_, PyAny>>,
    min_tension: Option<&Bound<'_, PyAny>>,
    max_tension: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Payload, (f64, f64))> {
    let payload = read_payload(py, payload)?;
    Ok((
        payload,
        (
            read_bound(
                py,
                "min_tension",
                min_tension,
                hyperarm::DEFAULT_MIN_TENSION,
            )?,
            read_bound(py, "max_tension", max_tension, f64::INFINITY)?,
        ),
    ))
}

/// The shortfall of a path as a dict (or `None`).
fn shortfall_dict<'py>(
    py: Python<'py>,
    s: Option<hyperarm::Shortfall>,
) -> PyResult<Bound<'py, PyAny>> {
    let Some(s) = s else {
        return Ok(py.None().into_bound(py));
    };
    let d = PyDict::new(py);
    d.set_item("segment", s.segment)?;
    d.set_item("cable", s.cable)?;
    let bound = match s.bound {
        hyperarm::TensionBound::Minimum => "min_tension",
        hyperarm::TensionBound::Maximum => "max_tension",
    };
    d.set_item("bound", bound)?;
    d.set_item("required", s.required)?;
    d.set_item("limit", s.limit)?;
    d.set_item("excess", s.excess())?;
    d.set_item("message", s.to_error().to_string())?;
    Ok(d.into_any())
}

impl PyArm {
    /// Gravity-type torques of one configuration or a batch: `core` values
    /// per configuration from `kernel(ws, theta, out)`.
    fn map_statics<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        out_core: &[usize],
        kernel: impl Fn(&Arm, &mut StaticsWorkspace, &[[f64; 2]], &mut [f64]) + Sync,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (n, arm) = (self.n(), &self.arm);
        let (in_len, out_len) = (2 * n, out_core.iter().product::<usize>());
        map_configs_by_lanes(
            py,
            theta,
            Configs::theta(&[n, 2]),
            out_core,
            || StaticsWorkspace::new(arm),
            |ws, i, o| {
                for (i, o) in i.chunks_exact(in_len).zip(o.chunks_exact_mut(out_len)) {
                    kernel(arm, ws, as_pairs(i), o);
                }
            },
        )
    }

    /// The three motion arrays of one configuration (N, 2) or of a batch
    /// (k, N, 2), all of one shape: the batch shape and the data.
    fn read_motion(
        &self,
        py: Python<'_>,
        motion: [&Bound<'_, PyAny>; 3],
    ) -> PyResult<(Vec<usize>, [Vec<f64>; 3])> {
        let n = self.n();
        let mut shape: Option<Vec<usize>> = None;
        let mut data: [Vec<f64>; 3] = Default::default();
        let fields = [
            ("theta", "active angles, rad"),
            ("theta_dot", "active rates, rad/s"),
            ("theta_ddot", "active accelerations, rad/s^2"),
        ];
        for ((obj, (name, what)), d) in motion.iter().zip(fields).zip(&mut data) {
            let input = read(py, obj, name)?;
            let batch = batch_shape(py, &input, name, &[n, 2], what)?;
            match &shape {
                Some(b) if *b != batch => {
                    return Err(invalid(
                        py,
                        format!(
                            "{name}: must have the shape of theta, {:?}, got {:?}",
                            [b.as_slice(), &[n, 2]].concat(),
                            input.shape
                        ),
                    ))
                }
                Some(_) => {}
                None => shape = Some(batch),
            }
            *d = input.data;
        }
        Ok((shape.unwrap_or_default(), data))
    }

    /// The tensions of K configurations `theta` (K, N, 2) as a core path.
    fn tension_path(
        &self,
        py: Python<'_>,
        theta: &Bound<'_, PyAny>,
        payload: &Payload,
        (lo, hi): (f64, f64),
    ) -> PyResult<(Vec<usize>, TensionPath)> {
        let n = self.n();
        let input = read(py, theta, "theta")?;
        let batch = batch_shape(py, &input, "theta", &[n, 2], "active angles, rad")?;
        let t = as_pairs(&input.data);
        let model: &CableModel = &self.cables;
        let path = py
            .detach(|| model.cable_tensions_along(t, payload, lo, hi))
            .py_err(py)?;
        Ok((batch, path))
    }

    /// The tensions of a motion: K configurations with their rates and
    /// accelerations, each (K, N, 2), through the inverse dynamics.
    fn motion_path(
        &self,
        py: Python<'_>,
        motion: [&Bound<'_, PyAny>; 3],
        payload: &Payload,
        (lo, hi): (f64, f64),
    ) -> PyResult<TensionPath> {
        let (_, data) = self.read_motion(py, motion)?;
        let (t, td, tdd) = (as_pairs(&data[0]), as_pairs(&data[1]), as_pairs(&data[2]));
        let model: &CableModel = &self.cables;
        py.detach(|| model.cable_tensions_along_motion(t, td, tdd, payload, lo, hi))
            .py_err(py)
    }
}

#[pymethods]
impl PyArm {
    /// Link masses per segment (kg, (N,)); every link of a segment the same.
    #[getter]
    fn link_masses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let m: Vec<f64> = self
                .arm
                .mass_model()
                .segments
                .iter()
                .map(|l| l.mass)
                .collect();
            output(py, &m, &[self.n()])
        })
    }

    /// Link centres of mass per segment (m, (N, 3)), in the link frame (origin
    /// at the joint centre, z along the link).
    #[getter]
    fn link_coms<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let c: Vec<f64> = self
                .arm
                .mass_model()
                .segments
                .iter()
                .flat_map(|l| l.com.iter().copied().collect::<Vec<_>>())
                .collect();
            output(py, &c, &[self.n(), 3])
        })
    }

    /// Link inertias about their centres per segment (kg m^2, (N, 3, 3)), in
    /// the link axes.
    #[getter]
    fn link_inertias<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let c: Vec<f64> = self
                .arm
                .mass_model()
                .segments
                .iter()
                .flat_map(|l: &LinkMass| l.inertia.transpose().iter().copied().collect::<Vec<_>>())
                .collect();
            output(py, &c, &[self.n(), 3, 3])
        })
    }

    /// The gravity vector (m/s^2, (3,)) in the world frame.
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let g = self.arm.mass_model().gravity;
            output(py, &[g[0], g[1], g[2]], &[3])
        })
    }

    /// The torques that hold the arm (and `payload`) at rest against gravity,
    /// on the active angles: theta (N, 2) rad -> (N, 2) N m, `C^T tau_axes`
    /// (eq. 1, virtual work); (k, N, 2) -> (k, N, 2) on all cores. The torque
    /// gravity exerts is the negative.
    #[pyo3(signature = (theta, payload=None))]
    fn gravity_torques<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        payload: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p = guard(py, || read_payload(py, payload))?;
        self.map_statics(py, theta, &[self.n(), 2], |arm, ws, t, o| {
            arm.gravity_torques_unchecked(t, &p, ws, o.as_chunks_mut::<2>().0)
        })
    }

    /// The holding torques on every axis of the real chain in DH-table order:
    /// theta (N, 2) rad -> (2 sum n_i,) N m; (k, N, 2) -> (k, 2 sum n_i).
    #[pyo3(signature = (theta, payload=None))]
    fn axis_gravity_torques<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        payload: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p = guard(py, || read_payload(py, payload))?;
        self.map_statics(py, theta, &[self.arm.axis_count()], |arm, ws, t, o| {
            // the checks were made when the batch was read
            let _ = arm.axis_gravity_torques_into(t, &p, ws, o);
        })
    }

    /// Inverse dynamics on the active angles (recursive Newton-Euler on the
    /// full chain with eq. 1): theta (N, 2) rad, theta_dot (N, 2) rad/s,
    /// theta_ddot (N, 2) rad/s^2 -> the drive torques (N, 2) N m,
    /// `M q_ddot + C q_dot + g` as Pinocchio's `rnea`; (k, N, 2) each (e.g.
    /// a motion's `theta`, `theta_dot`, `theta_ddot`) -> (k, N, 2) on all
    /// cores.
    #[pyo3(signature = (theta, theta_dot, theta_ddot, payload=None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        theta_dot: &Bound<'py, PyAny>,
        theta_ddot: &Bound<'py, PyAny>,
        payload: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let p = read_payload(py, payload)?;
            let (mut shape, [t, td, tdd]) = self.read_motion(py, [theta, theta_dot, theta_ddot])?;
            let (t, td, tdd) = (as_pairs(&t), as_pairs(&td), as_pairs(&tdd));
            let mut out = vec![[0.0; 2]; t.len()];
            let arm = &self.arm;
            py.detach(|| arm.inverse_dynamics_many(t, td, tdd, &p, &mut out))
                .py_err(py)?;
            shape.extend([self.n(), 2]);
            output(py, out.as_flattened(), &shape)
        })
    }

    /// Inverse dynamics on every axis (DH-table order): (2 sum n_i,) N m for
    /// the axis rates and accelerations of eq. 1; (k, N, 2) each -> (k, 2
    /// sum n_i) on all cores.
    #[pyo3(signature = (theta, theta_dot, theta_ddot, payload=None))]
    fn axis_inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        theta_dot: &Bound<'py, PyAny>,
        theta_ddot: &Bound<'py, PyAny>,
        payload: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let p = read_payload(py, payload)?;
            let (mut shape, [t, td, tdd]) = self.read_motion(py, [theta, theta_dot, theta_ddot])?;
            let (t, td, tdd) = (as_pairs(&t), as_pairs(&td), as_pairs(&tdd));
            let axes = self.arm.axis_count();
            let mut out = vec![0.0; t.len() / self.n() * axes];
            let arm = &self.arm;
            py.detach(|| arm.axis_inverse_dynamics_many(t, td, tdd, &p, &mut out))
                .py_err(py)?;
            shape.push(axes);
            output(py, &out, &shape)
        })
    }

    /// The cable tensions (N) that hold the arm and `payload` at rest:
    /// theta (N, 2) rad -> (N, k), `-J_c^T t = tau`, every tension in
    /// `[min_tension, max_tension]`, segment by segment from the tip the
    /// least-norm ones; (K, N, 2) -> (K, N, k) on all cores. Raises
    /// `CableTensionError` naming the cable, the tension it would need and
    /// the bound when no tensions hold the pose (in a batch, the first such
    /// configuration).
    #[pyo3(signature = (theta, payload=None, min_tension=None, max_tension=None))]
    fn cable_tensions<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        payload: Option<&Bound<'py, PyAny>>,
        min_tension: Option<&Bound<'py, PyAny>>,
        max_tension: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let (p, (lo, hi)) = read_tension_bounds(py, payload, min_tension, max_tension)?;
            let (batch, path) = self.tension_path(py, theta, &p, (lo, hi))?;
            if let Some((i, s)) = path.first_shortfall() {
                let at = if batch.is_empty() {
                    String::new()
                } else {
                    format!("theta[{i}]: ")
                };
                return Err(raise(
                    py,
                    Class::CableTension,
                    format!("{at}{}", s.to_error()),
                ));
            }
            let mut shape = batch;
            shape.extend([self.n(), self.cables.cables_per_segment()]);
            output(py, &path.tensions, &shape)
        })
    }

    /// Tensions, torques and motor torques along K configurations (K, N, 2):
    /// a dict with `torques` (K, N, 2) N m, `tensions` (K, N, k) N (NaN for
    /// the segments of a configuration that cannot be held), `motor_torques`
    /// (K, N, k) N m, `feasible` (list of K bools) and `shortfalls` (per
    /// configuration `None` or a dict: `segment`, `cable`, `bound`,
    /// `required`, `limit`, `excess`, `message`). With `theta_dot` (rad/s)
    /// and `theta_ddot` (rad/s^2), each (K, N, 2), the torques are the
    /// inverse dynamics of that motion instead of the holding torques.
    #[pyo3(signature = (theta, payload=None, min_tension=None, max_tension=None, theta_dot=None, theta_ddot=None))]
    #[allow(clippy::too_many_arguments)]
    fn cable_tensions_along<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        payload: Option<&Bound<'py, PyAny>>,
        min_tension: Option<&Bound<'py, PyAny>>,
        max_tension: Option<&Bound<'py, PyAny>>,
        theta_dot: Option<&Bound<'py, PyAny>>,
        theta_ddot: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(py, || {
            let (p, (lo, hi)) = read_tension_bounds(py, payload, min_tension, max_tension)?;
            let (n, k) = (self.n(), self.cables.cables_per_segment());
            let given = |o: Option<&Bound<'py, PyAny>>| o.filter(|o| !o.is_none()).cloned();
            let path = match (given(theta_dot), given(theta_ddot)) {
                (None, None) => self.tension_path(py, theta, &p, (lo, hi))?.1,
                (Some(td), Some(tdd)) => self.motion_path(py, [theta, &td, &tdd], &p, (lo, hi))?,
                _ => {
                    return Err(invalid(
                        py,
                        "theta_dot and theta_ddot: give both (a motion) or neither (at rest)",
                    ))
                }
            };
            let kc = path.configurations;
            let d = PyDict::new(py);
            d.set_item(
                "torques",
                output(py, path.torques.as_flattened(), &[kc, n, 2])?,
            )?;
            d.set_item("tensions", output(py, &path.tensions, &[kc, n, k])?)?;
            d.set_item(
                "motor_torques",
                output(py, &path.motor_torques, &[kc, n, k])?,
            )?;
            let feasible: Vec<bool> = path.shortfalls.iter().map(Option::is_none).collect();
            d.set_item("feasible", feasible)?;
            let list = PyList::empty(py);
            for s in &path.shortfalls {
                list.append(shortfall_dict(py, *s)?)?;
            }
            d.set_item("shortfalls", list)?;
            Ok(d)
        })
    }

    /// The cable tensions (N, (N, k)) that produce given active torques
    /// `torques` (N, 2) N m (the holding convention, e.g. of
    /// `inverse_dynamics`) at theta (N, 2) rad.
    #[pyo3(signature = (theta, torques, min_tension=None, max_tension=None))]
    fn cable_tensions_for_torques<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        torques: &Bound<'py, PyAny>,
        min_tension: Option<&Bound<'py, PyAny>>,
        max_tension: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            let tau = self.read_pairs(py, torques, "torques", "active torques, N m")?;
            let (_, (lo, hi)) = read_tension_bounds(py, None, min_tension, max_tension)?;
            let ts = self
                .cables
                .cable_tensions_for_torques(&t, &tau, lo, hi)
                .map_err(|e| match e {
                    e @ hyperarm::Error::CableTension { .. } => {
                        raise(py, Class::CableTension, e.to_string())
                    }
                    e => crate::errors::to_py(py, e),
                })?;
            output(py, &ts, &[self.n(), self.cables.cables_per_segment()])
        })
    }

    /// Motor torques (N m, (N, k)): cable tensions (N, (N, k)) times the drum
    /// radius of each cable's segment.
    fn motor_torques<'py>(
        &self,
        py: Python<'py>,
        tensions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let (n, k) = (self.n(), self.cables.cables_per_segment());
            let t = read_single(py, tensions, "tensions", &[n, k], "cable tensions, N")?;
            let m = self.cables.motor_torques(&t).py_err(py)?;
            output(py, &m, &[n, k])
        })
    }

    /// The centre of mass (m, (3,), world) of the arm and `payload` at theta.
    #[pyo3(signature = (theta, payload=None))]
    fn centre_of_mass<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        payload: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let p = read_payload(py, payload)?;
            let t = self.read_theta(py, theta)?;
            let c = self.arm.centre_of_mass(&t, &p).py_err(py)?;
            output(py, &[c[0], c[1], c[2]], &[3])
        })
    }

    /// The total mass of the links and `payload` (kg).
    #[pyo3(signature = (payload=None))]
    fn total_mass(&self, py: Python<'_>, payload: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
        guard(py, || Ok(self.arm.total_mass(&read_payload(py, payload)?)))
    }
}

/// Registers the statics constants.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DEFAULT_MIN_TENSION", hyperarm::DEFAULT_MIN_TENSION)?;
    m.add("STANDARD_GRAVITY", hyperarm::statics::STANDARD_GRAVITY)?;
    Ok(())
}
