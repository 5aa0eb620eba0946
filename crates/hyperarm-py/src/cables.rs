//! Bindings of the cable model: drive-cable lengths, Jacobian, motor
//! commands and joint angles from cable lengths, as methods of `Arm`.

use crate::args;
use crate::arm::PyArm;
use crate::batch::{map_configs, Configs};
use crate::errors::{guard, raise, Class, IntoPyResult};
use crate::numpy_io::{output, pairs, read_single};
use hyperarm::cables::{CableModel, CableSolveOptions};
use pyo3::prelude::*;
use pyo3::types::PyDict;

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
            let data: Vec<f64> = (0..n)
                .flat_map(|i| (0..k).map(move |m| r.hole_angle(i, m)))
                .collect();
            output(py, &data, &[n, k])
        })
    }

    /// Cable lengths at the straight pose (m), shape (N, k).
    fn cable_rest_lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            output(
                py,
                self.cables.rest_lengths(),
                &[self.n(), self.cables.cables_per_segment()],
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
            output(py, &j, &[self.cables.cable_count(), self.arm.dof()])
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
    /// no configuration fits within `tolerance` (m), `JointLimitError` when
    /// the fit lies beyond the joint limits (unless `check_limits=False`).
    #[pyo3(signature = (lengths, tolerance=None, return_residual=None, check_limits=None))]
    fn joint_angles_from_cables<'py>(
        &self,
        py: Python<'py>,
        lengths: &Bound<'py, PyAny>,
        tolerance: Option<&Bound<'py, PyAny>>,
        return_residual: Option<&Bound<'py, PyAny>>,
        check_limits: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let tolerance = match tolerance.filter(|o| !o.is_none()) {
                Some(t) => args::number(py, "tolerance", t)?,
                None => hyperarm::cables::DEFAULT_CABLE_TOLERANCE,
            };
            let return_residual = match return_residual.filter(|o| !o.is_none()) {
                Some(r) => args::flag(py, "return_residual", r)?,
                None => false,
            };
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
            let check_limits = match check_limits.filter(|o| !o.is_none()) {
                Some(c) => args::flag(py, "check_limits", c)?,
                None => true,
            };
            if check_limits && !fit.within_limits {
                if let Err(e) = self.arm.check_limits(&fit.theta) {
                    return Err(raise(
                        py,
                        Class::JointLimit,
                        format!("lengths: no pose within the joint limits fits them (best fit: {e}; check_limits=False returns it)"),
                    ));
                }
            }
            let theta = output(py, fit.theta.as_flattened(), &[n, 2])?;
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
            output(py, &v, &[self.n(), self.cables.cables_per_segment()])
        })
    }
}
