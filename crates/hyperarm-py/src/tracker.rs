//! The resolved-rate loop one step at a time (eqs. 13-19), for control loops
//! written in Python: the class `hyperarm._core.Tracker` over the core's
//! [`Tracker`], which keeps its buffers from step to step. Calls from
//! several threads take turns (a lock); a long approach stops on Ctrl-C.

use crate::args;
use crate::arm::PyArm;
use crate::errors::{guard, IntoPyResult};
use crate::interrupt::interruptible;
use crate::numpy_io::{self, output, read_single_into};
use crate::options::{options_from_py, Given};
use crate::redundancy::redundancy_from_py;
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::Node;
use hyperarm::tracking::{Choice, SolverCoordinates, StepErrors, Tracker};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Mutex, MutexGuard, TryLockError};

/// The tracker and the errors of the state its last step started from.
struct Loop {
    tracker: Tracker,
    last: Option<StepErrors>,
}

/// The resolved-rate loop of `hyperarm.track` one step at a time, for
/// control loops: build it once, then `step` runs in the Rust core without
/// allocating but for the returned state. See the Python class
/// `hyperarm.Tracker`.
#[pyclass(name = "Tracker", module = "hyperarm._core", subclass, frozen)]
pub struct PyTracker {
    lp: Mutex<Loop>,
    arm: Py<PyArm>,
    /// The keywords the options were given with, for the errors.
    given: Given,
    dt: f64,
    coordinates: SolverCoordinates,
}

/// `(position, direction)` as a target node; a bad one is an error naming
/// the argument.
fn node_of(
    py: Python<'_>,
    position: &Bound<'_, PyAny>,
    direction: &Bound<'_, PyAny>,
) -> PyResult<Node> {
    let (mut buf, mut owned) = ([0.0; numpy_io::ONE_MAX], Vec::new());
    let spec = ("position", &[3][..], "a point, m");
    let p = Vector3::from_column_slice(read_single_into(py, position, spec, &mut buf, &mut owned)?);
    let spec = ("direction", &[3][..], "a direction");
    let d =
        Vector3::from_column_slice(read_single_into(py, direction, spec, &mut buf, &mut owned)?);
    Node::new(p, d)
        .map_err(|e| e.renamed("node.", ""))
        .py_err(py)
}

impl PyTracker {
    /// The loop, waiting (with the GIL released) while another thread uses it.
    fn lock(&self, py: Python<'_>) -> MutexGuard<'_, Loop> {
        loop {
            match self.lp.try_lock() {
                Ok(l) => return l,
                Err(TryLockError::Poisoned(p)) => return p.into_inner(),
                Err(TryLockError::WouldBlock) => py.detach(|| drop(self.lp.lock())),
            }
        }
    }

    fn dof(&self, py: Python<'_>) -> usize {
        self.arm.bind(py).get().arm.dof()
    }

    /// Reads a state `x` (2N,) and calls `f` with the loop and a copy of
    /// the state to update.
    fn with_state<T>(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        f: impl FnOnce(&mut Loop, &mut [f64]) -> PyResult<T>,
    ) -> PyResult<T> {
        let what = match self.coordinates {
            SolverCoordinates::Joint => "the state: theta flattened, rad",
            SolverCoordinates::Equivalent => "the state: q = [beta_1, alpha_1, ...], rad",
        };
        let (mut buf, mut owned) = ([0.0; numpy_io::ONE_MAX], Vec::new());
        let state = read_single_into(py, x, ("x", &[self.dof(py)], what), &mut buf, &mut owned)?;
        f(&mut self.lock(py), state)
    }

    /// [`PyTracker::with_state`] with the target node of `(position,
    /// direction)`, under [`guard`].
    fn with_target<T>(
        &self,
        py: Python<'_>,
        [x, position, direction]: [&Bound<'_, PyAny>; 3],
        f: impl FnOnce(&mut Loop, &mut [f64], &Node) -> PyResult<T>,
    ) -> PyResult<T> {
        guard(py, || {
            let node = node_of(py, position, direction)?;
            self.with_state(py, x, |lp, x| f(lp, x, &node))
        })
    }

    /// The state `x` as a new array.
    fn state_out<'py>(py: Python<'py>, x: &[f64]) -> PyResult<Bound<'py, PyAny>> {
        output(py, x, &[x.len()])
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
            let (opts, given) = options_from_py(py, a, options)?;
            let red = redundancy_from_py(py, a, objectives, obstacles, avoidance)?;
            let tracker = Tracker::with_redundancy(&a.arm, opts, red)
                .map_err(|e| e.map_field(|f| given.python_name(f)))
                .py_err(py)?;
            Ok(PyTracker {
                dt: tracker.options().dt,
                coordinates: tracker.options().coordinates,
                lp: Mutex::new(Loop {
                    tracker,
                    last: None,
                }),
                arm: arm.clone().unbind(),
                given,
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
        SolverCoordinates::CHOICES
            .iter()
            .find(|(_, c)| *c == self.coordinates)
            .map_or("joint", |(n, _)| n)
    }

    /// The tracking step dt (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// Whether the secondary objectives act in the following steps (True
    /// at first; `track` turns them off for the approach and on for the
    /// first half of each node's steps). Obstacles are avoided either way.
    #[getter]
    fn objectives_active(&self, py: Python<'_>) -> bool {
        self.lock(py).tracker.objectives_active()
    }

    #[setter]
    fn set_objectives_active(&self, py: Python<'_>, on: &Bound<'_, PyAny>) -> PyResult<()> {
        let on = args::flag(py, "objectives_active", on)?;
        self.lock(py).tracker.set_objectives_active(on);
        Ok(())
    }

    /// The errors (position in m, direction in rad) of the state the last
    /// `step` started from, on the equivalent model; None before the first.
    #[getter]
    fn last_errors(&self, py: Python<'_>) -> Option<(f64, f64)> {
        self.lock(py).last.map(|e| (e.pos_err, e.dir_err))
    }

    /// The start state (2N,): the option `start` (or the straight arm) in
    /// the state's coordinates.
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let x = self.lock(py).tracker.initial_state();
            Self::state_out(py, &x)
        })
    }

    /// One Euler step of eq. 19 from the state `x` (2N,) towards the target
    /// `position` (3,) in m with the unit `direction` (3,) (normalised), with
    /// the tracking gain, dt and solver, the joint limits enforced: returns
    /// the next state (2N,); `last_errors` holds the errors at `x`.
    fn step<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        position: &Bound<'py, PyAny>,
        direction: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.with_target(py, [x, position, direction], |lp, x, node| {
            let e = lp.tracker.step(x, node).py_err(py)?;
            lp.last = Some(e);
            Self::state_out(py, x)
        })
    }

    /// The approach of `hyperarm.track` from the state `x` to the target:
    /// steps with the approach gain, dt and damping until the errors are
    /// within the tolerances, the loop stalls, or `approach_max_iterations`;
    /// returns (the state reached, the steps taken, whether it met the
    /// tolerances).
    fn approach<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        position: &Bound<'py, PyAny>,
        direction: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, usize, bool)> {
        self.with_target(py, [x, position, direction], |lp, x, node| {
            let tracker = &mut lp.tracker;
            let stop = tracker.stop_flag();
            let (steps, ok) = interruptible(py, &stop, || tracker.approach(x, node))?
                .map_err(|e| e.map_field(|f| self.given.python_name(f)))
                .py_err(py)?;
            Ok((Self::state_out(py, x)?, steps, ok))
        })
    }

    /// The errors of the state `x` against the target on the equivalent
    /// model, no step: (position in m, direction in rad).
    fn measure(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        position: &Bound<'_, PyAny>,
        direction: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, f64)> {
        let e = self.with_target(py, [x, position, direction], |lp, x, node| {
            lp.tracker.measure(x, node).py_err(py)
        })?;
        Ok((e.pos_err, e.dir_err))
    }

    /// The real active angles theta (N, 2) of the state `x`, in rad.
    fn theta<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let theta = self.with_state(py, x, |lp, x| lp.tracker.theta_of(x).py_err(py))?;
            output(py, theta.as_flattened(), &[theta.len(), 2])
        })
    }

    /// The equivalent coordinates q = [beta_1, alpha_1, ...] (2N,) of the
    /// state `x`, in rad.
    fn q<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let q = self.with_state(py, x, |lp, x| lp.tracker.q_of(x).py_err(py))?;
            Self::state_out(py, &q)
        })
    }

    /// Sets the state (2N,) the `motion` objective pulls towards (`track`
    /// sets it to each node's start).
    fn set_motion_reference(&self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<()> {
        guard(py, || {
            self.with_state(py, x, |lp, x| lp.tracker.set_motion_reference(x).py_err(py))
        })
    }
}

/// Registers the class.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTracker>()
}
