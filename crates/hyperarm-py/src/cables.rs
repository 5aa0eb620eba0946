//! Bindings of the cable model: drive-cable lengths, Jacobian, motor
//! commands and joint angles from cable lengths, as methods of `Arm`.

use crate::convert::{self, guard, output, IntoPyResult};
use crate::{map_configs, pairs, per_segment, read_single, Configs, PyArm};
use hyperarm::cables::{CableModel, CableRouting, CableSolveOptions};
use hyperarm::Arm;
use pyo3::prelude::*;
use pyo3::types::PyDict;

const ROUTING_KEYS: [&str; 6] = ["count", "hole_radius", "offset", "h1", "h2", "drum_radius"];

/// Builds the cable model from the `cables=` argument of `Arm(...)`: None
/// for the defaults, or a dict with any of `count` (k), `hole_radius`,
/// `offset` (rad), `h1`, `h2`, `drum_radius` (m), each a number or one per segment.
pub fn routing_from_py(
    py: Python<'_>,
    arm: &Arm,
    obj: Option<&Bound<'_, PyAny>>,
) -> PyResult<CableModel> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return CableModel::default_for(arm).py_err(py);
    };
    let dict = obj.cast::<PyDict>().map_err(|_| {
        convert::raise(
            py,
            "InvalidParameterError",
            format!("cables must be a dict with keys {ROUTING_KEYS:?}, got {obj}"),
        )
    })?;
    for key in dict.keys() {
        let k: String = key.extract()?;
        if !ROUTING_KEYS.contains(&k.as_str()) {
            return Err(convert::raise(
                py,
                "InvalidParameterError",
                format!("cables.{k} is not a cable routing key; expected one of {ROUTING_KEYS:?}"),
            ));
        }
    }
    let n = arm.segment_count();
    let mut routing = match dict.get_item("count")? {
        None => CableRouting::default_for(arm),
        Some(c) => {
            let k: i64 = c.extract().map_err(|_| {
                convert::raise(
                    py,
                    "InvalidParameterError",
                    format!("cables.count must be an integer >= 3, got {c}"),
                )
            })?;
            if k < 3 {
                return Err(convert::raise(
                    py,
                    "InvalidParameterError",
                    format!("cables.count must be >= 3, got {k}"),
                ));
            }
            if k as u64 > hyperarm::cables::MAX_CABLES as u64 {
                return Err(convert::raise(
                    py,
                    "InvalidParameterError",
                    format!(
                        "cables.count must be <= {}, got {k}",
                        hyperarm::cables::MAX_CABLES
                    ),
                ));
            }
            CableRouting::with_cables(arm, k as usize)
        }
    };
    for key in &ROUTING_KEYS[1..] {
        if let Some(v) = dict.get_item(key)? {
            let values: Vec<f64> = per_segment(py, &v, n, &format!("cables.{key}"))?;
            for (seg, x) in routing.segments.iter_mut().zip(values) {
                match *key {
                    "hole_radius" => seg.hole_radius = x,
                    "offset" => seg.offset = x,
                    "h1" => seg.h1 = x,
                    "h2" => seg.h2 = x,
                    _ => seg.drum_radius = x,
                }
            }
        }
    }
    CableModel::new(arm, routing).py_err(py)
}

#[pymethods]
impl PyArm {
    /// k, the number of drive cables of every segment.
    #[getter]
    fn cables_per_segment(&self, py: Python<'_>) -> PyResult<usize> {
        guard(py, || Ok(self.cables.cables_per_segment()))
    }

    /// The cable routing as a dict: `count`, and per segment `hole_radius`,
    /// `offset` (rad), `h1`, `h2`, `drum_radius` (m) lists.
    #[getter]
    fn cable_routing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(py, || {
            let r = self.cables.routing();
            let d = PyDict::new(py);
            d.set_item("count", r.cables)?;
            d.set_item(
                "hole_radius",
                r.segments.iter().map(|s| s.hole_radius).collect::<Vec<_>>(),
            )?;
            d.set_item(
                "offset",
                r.segments.iter().map(|s| s.offset).collect::<Vec<_>>(),
            )?;
            d.set_item("h1", r.segments.iter().map(|s| s.h1).collect::<Vec<_>>())?;
            d.set_item("h2", r.segments.iter().map(|s| s.h2).collect::<Vec<_>>())?;
            d.set_item(
                "drum_radius",
                r.segments.iter().map(|s| s.drum_radius).collect::<Vec<_>>(),
            )?;
            Ok(d)
        })
    }

    /// Hole angles of every cable (rad), shape (N, k).
    fn cable_hole_angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let (n, k) = (self.n(), self.cables.cables_per_segment());
            let r = self.cables.routing();
            let data = (0..n)
                .flat_map(|i| (0..k).map(move |m| r.hole_angle(i, m)))
                .collect();
            output(py, data, vec![n, k])
        })
    }

    /// Cable lengths at the straight pose (m), shape (N, k).
    fn cable_rest_lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            output(
                py,
                self.cables.rest_lengths().to_vec(),
                vec![self.n(), self.cables.cables_per_segment()],
            )
        })
    }

    /// Drive-cable lengths (m): theta (N, 2) in rad -> (N, k), row i the k
    /// cables of segment i; (m, N, 2) -> (m, N, k).
    fn cable_lengths<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (n, k) = (self.n(), self.cables.cables_per_segment());
        let model = &self.cables;
        map_configs(py, theta, Configs::theta(&[n, 2]), &[n, k], |i, o| {
            model.cable_lengths_into(&pairs(i), o)
        })
    }

    /// Length changes from the straight pose (m), positive when a cable is paid
    /// out: theta (N, 2) in rad -> (N, k).
    fn cable_displacements<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.per_cable(py, theta, None, |m, t, _| m.cable_displacements(t))
    }

    /// d(cable length)/d(theta) in m/rad, analytic: theta (N, 2) in rad ->
    /// (N*k, 2N), rows cable `i*k + m`, columns `[theta_i1, theta_i2]` per segment.
    fn cable_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            let j = self.cables.cable_jacobian(&t).py_err(py)?;
            output(py, j, vec![self.cables.cable_count(), self.arm.dof()])
        })
    }

    /// Cable velocities (m/s) from joint velocities: (theta (N, 2) in rad,
    /// theta_dot (N, 2) in rad/s) -> (N, k).
    fn cable_velocities<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        theta_dot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.per_cable(py, theta, Some(theta_dot), |m, t, td| {
            m.cable_velocities(t, td)
        })
    }

    /// Motor angles (rad): cable displacement / drum radius, theta (N, 2) in
    /// rad -> (N, k).
    /// Positive when the cable is paid out.
    fn motor_angles<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.per_cable(py, theta, None, |m, t, _| m.motor_angles(t))
    }

    /// Motor speeds (rad/s), cable velocity / drum radius: (theta (N, 2) in
    /// rad, theta_dot (N, 2) in rad/s) -> (N, k).
    fn motor_speeds<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        theta_dot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.per_cable(py, theta, Some(theta_dot), |m, t, td| m.motor_speeds(t, td))
    }

    /// The active angles (N, 2) whose cable lengths fit `lengths` (m, (N, k))
    /// in the least-squares sense; with `return_residual=True` also the
    /// largest cable-length residual (m). Raises `InvalidParameterError` when
    /// no configuration fits within `tolerance` (m).
    #[pyo3(signature = (lengths, tolerance=1e-9, return_residual=false))]
    fn joint_angles_from_cables<'py>(
        &self,
        py: Python<'py>,
        lengths: &Bound<'py, PyAny>,
        tolerance: f64,
        return_residual: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let (n, k) = (self.n(), self.cables.cables_per_segment());
            let l = read_single(py, lengths, "lengths", &[n, k], "cable lengths, m")?;
            let options = CableSolveOptions {
                tolerance,
                ..CableSolveOptions::default()
            };
            let model = &self.cables;
            let fit = py
                .detach(|| model.joint_angles_from_cables_with(&l, &options))
                .py_err(py)?;
            let theta = output(py, fit.theta.as_flattened().to_vec(), vec![n, 2])?;
            if return_residual {
                Ok((theta, fit.residual).into_pyobject(py)?.into_any())
            } else {
                Ok(theta)
            }
        })
    }
}

impl PyArm {
    /// One (N, k) cable quantity of one configuration theta (N, 2), with the
    /// joint rates theta_dot (N, 2) when the quantity needs them.
    fn per_cable<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        theta_dot: Option<&Bound<'py, PyAny>>,
        f: impl FnOnce(&CableModel, &[[f64; 2]], &[[f64; 2]]) -> hyperarm::Result<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            let td = match theta_dot {
                Some(o) => self.read_pairs(py, o, "theta_dot", "active joint rates, rad/s")?,
                None => Vec::new(),
            };
            let v = f(&self.cables, &t, &td).py_err(py)?;
            output(py, v, vec![self.n(), self.cables.cables_per_segment()])
        })
    }
}
