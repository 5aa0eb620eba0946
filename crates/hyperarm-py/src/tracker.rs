//! The resolved-rate loop one step at a time (eqs. 13-19), for control loops
//! written in Python: the class `hyperarm._core.Tracker` over the core's
//! [`Tracker`], which keeps its buffers from step to step.

use crate::convert::{self, guard, output, IntoPyResult};
use crate::tracking::{options_from_py, redundancy_from_py};
use crate::{read_single_into, PyArm};
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::Node;
use hyperarm::tracking::{SolverCoordinates, StepErrors, Tracker};
use hyperarm::Error;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The resolved-rate loop of `hyperarm.track` one step at a time, for
/// control loops: build it once, then `step` runs in the Rust core without
/// allocating but for the returned state. See the Python class
/// `hyperarm.Tracker`.
#[pyclass(name = "Tracker", module = "hyperarm._core", subclass)]
pub struct PyTracker {
    lp: Tracker,
    arm: Py<PyArm>,
    last: Option<StepErrors>,
}

/// `(position, direction)` as a target node; a bad one is an error naming
/// the argument.
fn node_of(
    py: Python<'_>,
    position: &Bound<'_, PyAny>,
    direction: &Bound<'_, PyAny>,
) -> PyResult<Node> {
    let (mut buf, mut owned) = ([0.0; convert::ONE_MAX], Vec::new());
    let spec = ("position", &[3][..], "a point, m");
    let p = Vector3::from_column_slice(read_single_into(py, position, spec, &mut buf, &mut owned)?);
    let spec = ("direction", &[3][..], "a direction");
    let d =
        Vector3::from_column_slice(read_single_into(py, direction, spec, &mut buf, &mut owned)?);
    Node::new(p, d)
        .map_err(|e| match e {
            Error::InvalidParameter { field, value, rule } => Error::InvalidParameter {
                field: field.replace("node.", ""),
                value,
                rule,
            },
            other => other,
        })
        .py_err(py)
}

impl PyTracker {
    fn dof(&self) -> usize {
        self.lp.arm().dof()
    }

    /// Reads a state `x` (2N,) and calls `f` with the tracker and a copy of
    /// the state to update.
    fn with_state<T>(
        &mut self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        f: impl FnOnce(&mut Tracker, &mut [f64]) -> PyResult<T>,
    ) -> PyResult<T> {
        let dof = self.dof();
        let what = match self.lp.options().coordinates {
            SolverCoordinates::Joint => "the state: theta flattened, rad",
            SolverCoordinates::Equivalent => "the state: q = [beta_1, alpha_1, ...], rad",
        };
        let (mut buf, mut owned) = ([0.0; convert::ONE_MAX], Vec::new());
        let state = read_single_into(py, x, ("x", &[dof], what), &mut buf, &mut owned)?;
        f(&mut self.lp, state)
    }

    /// [`PyTracker::with_state`] with the target node of `(position,
    /// direction)`, under [`guard`].
    fn with_target<T>(
        &mut self,
        py: Python<'_>,
        [x, position, direction]: [&Bound<'_, PyAny>; 3],
        f: impl FnOnce(&mut Tracker, &mut [f64], &Node) -> PyResult<T>,
    ) -> PyResult<T> {
        guard(py, || {
            let node = node_of(py, position, direction)?;
            self.with_state(py, x, |t, x| f(t, x, &node))
        })
    }

    /// The state `x` as a new array.
    fn state_out<'py>(py: Python<'py>, x: &[f64]) -> Bound<'py, PyAny> {
        convert::new_array(py, &[x.len()], false, |o| o.copy_from_slice(x))
    }
}

#[pymethods]
impl PyTracker {
    /// Tracker(arm, options, objectives=None, obstacles=None, avoidance=None):
    /// the options, objectives, obstacles and avoidance of `hyperarm.track`.
    #[new]
    #[pyo3(signature = (arm, options, objectives=None, obstacles=None, avoidance=None))]
    fn new(
        py: Python<'_>,
        arm: &Bound<'_, PyArm>,
        options: &Bound<'_, PyDict>,
        objectives: Option<&Bound<'_, PyDict>>,
        obstacles: Option<&Bound<'_, PyAny>>,
        avoidance: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        guard(py, || {
            let a = arm.get();
            let opts = options_from_py(py, a, options)?;
            let red = redundancy_from_py(py, a, objectives, obstacles, avoidance)?;
            let lp = Tracker::with_redundancy(&a.arm, opts, red).py_err(py)?;
            Ok(PyTracker {
                lp,
                arm: arm.clone().unbind(),
                last: None,
            })
        })
    }

    /// The arm.
    #[getter]
    fn arm(&self, py: Python<'_>) -> Py<PyArm> {
        self.arm.clone_ref(py)
    }

    /// The coordinates of the state: "joint" (theta flattened,
    /// theta_1_1, theta_1_2, ...) or "equivalent" (q = [beta_1, alpha_1, ...]).
    #[getter]
    fn coordinates(&self) -> &'static str {
        match self.lp.options().coordinates {
            SolverCoordinates::Joint => "joint",
            SolverCoordinates::Equivalent => "equivalent",
        }
    }

    /// The tracking step dt (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.lp.options().dt
    }

    /// Whether the secondary objectives act in the following steps (True
    /// at first; `track` turns them off for the approach and on for the
    /// first half of each node's steps). Obstacles are avoided either way.
    #[getter]
    fn objectives_active(&self) -> bool {
        self.lp.objectives_active()
    }

    #[setter]
    fn set_objectives_active(&mut self, on: bool) {
        self.lp.set_objectives_active(on);
    }

    /// The errors (position in m, direction in rad) of the state the last
    /// `step` started from, on the equivalent model; None before the first.
    #[getter]
    fn last_errors(&self) -> Option<(f64, f64)> {
        self.last.map(|e| (e.pos_err, e.dir_err))
    }

    /// The start state (2N,): the option `start` (or the straight arm) in
    /// the state's coordinates.
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let x = self.lp.initial_state();
            Ok(Self::state_out(py, &x))
        })
    }

    /// One Euler step of eq. 19 from the state `x` (2N,) towards the target
    /// `position` (3,) in m with the unit `direction` (3,) (normalised), with
    /// the tracking gain, dt and solver, the joint limits enforced: returns
    /// the next state (2N,); `last_errors` holds the errors at `x`.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        position: &Bound<'py, PyAny>,
        direction: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (out, e) = self.with_target(py, [x, position, direction], |t, x, node| {
            let e = t.step(x, node).py_err(py)?;
            Ok((Self::state_out(py, x), e))
        })?;
        self.last = Some(e);
        Ok(out)
    }

    /// The approach of `hyperarm.track` from the state `x` to the target:
    /// steps with the approach gain, dt and damping until the errors are
    /// within the tolerances, the loop stalls, or `approach_max_iterations`;
    /// returns (the state reached, the steps taken, whether it met the
    /// tolerances).
    fn approach<'py>(
        &mut self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        position: &Bound<'py, PyAny>,
        direction: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, usize, bool)> {
        self.with_target(py, [x, position, direction], |t, x, node| {
            let (steps, ok) = py.detach(|| t.approach(x, node)).py_err(py)?;
            Ok((Self::state_out(py, x), steps, ok))
        })
    }

    /// The errors of the state `x` against the target on the equivalent
    /// model, no step: (position in m, direction in rad).
    fn measure(
        &mut self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        position: &Bound<'_, PyAny>,
        direction: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, f64)> {
        let e = self.with_target(py, [x, position, direction], |t, x, node| {
            t.measure(x, node).py_err(py)
        })?;
        Ok((e.pos_err, e.dir_err))
    }

    /// The real active angles theta (N, 2) of the state `x`, in rad.
    fn theta<'py>(
        &mut self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let theta = self.with_state(py, x, |t, x| t.theta_of(x).py_err(py))?;
            let n = theta.len();
            output(py, theta.as_flattened().to_vec(), vec![n, 2])
        })
    }

    /// The equivalent coordinates q = [beta_1, alpha_1, ...] (2N,) of the
    /// state `x`, in rad.
    fn q<'py>(&mut self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let q = self.with_state(py, x, |t, x| t.q_of(x).py_err(py))?;
            Ok(Self::state_out(py, &q))
        })
    }

    /// Sets the state (2N,) the `motion` objective pulls towards (`track`
    /// sets it to each node's start).
    fn set_motion_reference(&mut self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<()> {
        guard(py, || {
            self.with_state(py, x, |t, x| t.set_motion_reference(x).py_err(py))
        })
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTracker>()
}
