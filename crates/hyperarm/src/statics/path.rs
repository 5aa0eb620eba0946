//! Cable tensions and motor torques along a sequence of configurations (the
//! nodes or samples of a trajectory), at rest or along a motion, one
//! configuration per task on all cores.

use super::mass::Payload;
use super::tensions::{Shortfall, TensionLimits, TensionWorkspace};
use crate::cables::CableModel;
use crate::error::{check_finite, Error, Result};
use rayon::prelude::*;

/// Cable tensions along a sequence of K configurations; every vector is
/// flat, configuration after configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionPath {
    /// K, the number of configurations.
    pub configurations: usize,
    /// The torques the cables balance on the active angles (N m), `(K, N, 2)`:
    /// the holding torques at rest, or the inverse dynamics of the motion.
    pub torques: Vec<[f64; 2]>,
    /// Cable tensions (N), `(K, N, k)`; NaN for the segments of a
    /// configuration that could not be held (see [`TensionPath::shortfalls`]).
    pub tensions: Vec<f64>,
    /// Motor torques (N m), tension times drum radius, `(K, N, k)`.
    pub motor_torques: Vec<f64>,
    /// Per configuration, `None` when it is held, else why not.
    pub shortfalls: Vec<Option<Shortfall>>,
}

impl TensionPath {
    /// Whether every configuration is held within the limits.
    pub fn is_feasible(&self) -> bool {
        self.shortfalls.iter().all(Option::is_none)
    }

    /// The first configuration that cannot be held, and why.
    pub fn first_shortfall(&self) -> Option<(usize, Shortfall)> {
        self.shortfalls
            .iter()
            .enumerate()
            .find_map(|(i, s)| s.map(|s| (i, s)))
    }

    /// The largest tension of the configurations that are held (N); 0 if
    /// there is none.
    pub fn max_tension(&self) -> f64 {
        self.tensions
            .iter()
            .filter(|t| !t.is_nan())
            .fold(0.0, |a, &t| a.max(t))
    }
}

impl CableModel {
    /// The cable tensions that hold the arm and `payload` at rest at each of
    /// K configurations (`theta`: K sets of N active pairs, one after the
    /// other), as [`CableModel::cable_tensions`] per configuration; a
    /// configuration that cannot be held is reported in
    /// [`TensionPath::shortfalls`], not as an error. Deterministic: each
    /// configuration gives the single call's numbers whatever the threads.
    ///
    /// # Errors
    /// `theta` not a whole number of finite configurations, a bad payload or
    /// bad limits.
    pub fn cable_tensions_along(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        min_tension: f64,
        max_tension: f64,
    ) -> Result<TensionPath> {
        let limits = TensionLimits::new(min_tension, max_tension)?;
        let k = self.check_path("theta", theta, theta.len())?;
        payload.validate()?;
        Ok(self.along(
            k,
            &limits,
            |ws, i, torques| {
                let t = &theta[i * torques.len()..(i + 1) * torques.len()];
                self.arm()
                    .gravity_torques_unchecked(t, payload, &mut ws.statics, torques);
            },
            theta,
        ))
    }

    /// The cable tensions that move the arm and `payload` along a motion:
    /// at each of K configurations `theta` with rates `theta_dot` (rad/s)
    /// and accelerations `theta_ddot` (rad/s^2), all three K sets of N pairs,
    /// the tensions that produce the torques of [`crate::Arm::inverse_dynamics`].
    ///
    /// # Errors
    /// As [`CableModel::cable_tensions_along`]; `theta_dot` or `theta_ddot`
    /// of another shape than `theta`, or not finite.
    pub fn cable_tensions_along_motion(
        &self,
        theta: &[[f64; 2]],
        theta_dot: &[[f64; 2]],
        theta_ddot: &[[f64; 2]],
        payload: &Payload,
        min_tension: f64,
        max_tension: f64,
    ) -> Result<TensionPath> {
        let limits = TensionLimits::new(min_tension, max_tension)?;
        let k = self.check_path("theta", theta, theta.len())?;
        self.check_path("theta_dot", theta_dot, theta.len())?;
        self.check_path("theta_ddot", theta_ddot, theta.len())?;
        payload.validate()?;
        Ok(self.along(
            k,
            &limits,
            |ws, i, torques| {
                let n = torques.len();
                let r = i * n..(i + 1) * n;
                let (t, td, tdd) = (&theta[r.clone()], &theta_dot[r.clone()], &theta_ddot[r]);
                self.arm().inverse_dynamics_unchecked(
                    t,
                    td,
                    tdd,
                    payload,
                    &mut ws.statics,
                    torques,
                );
            },
            theta,
        ))
    }

    /// Checks a batch of `expected` active pairs: a whole number of
    /// configurations, finite; returns K.
    fn check_path(&self, field: &str, v: &[[f64; 2]], expected: usize) -> Result<usize> {
        let n = self.arm().segment_count();
        if v.len() != expected || !v.len().is_multiple_of(n) {
            return Err(Error::shape(
                field,
                format!("K configurations of N = {n} active pairs, as many as theta"),
                format!("({}, 2)", v.len()),
            ));
        }
        check_finite(field, v.as_flattened())?;
        Ok(v.len() / n)
    }

    /// The tensions of K configurations whose torques `torques_of(ws, i,
    /// out)` writes, one configuration per task.
    fn along(
        &self,
        k: usize,
        limits: &TensionLimits,
        torques_of: impl Fn(&mut TensionWorkspace, usize, &mut [[f64; 2]]) + Sync,
        theta: &[[f64; 2]],
    ) -> TensionPath {
        let (n, nc) = (self.arm().segment_count(), self.cable_count());
        let mut torques = vec![[0.0; 2]; k * n];
        let mut tensions = vec![0.0; k * nc];
        let mut shortfalls = vec![None; k];
        torques
            .par_chunks_exact_mut(n)
            .zip(tensions.par_chunks_exact_mut(nc))
            .zip(shortfalls.par_iter_mut())
            .enumerate()
            .for_each_init(
                || TensionWorkspace::new(self),
                |ws, (i, ((tq, t), s))| {
                    torques_of(ws, i, tq);
                    let th = &theta[i * n..(i + 1) * n];
                    *s = self.cable_tensions_for_torques_into(th, tq, limits, ws, t);
                },
            );
        let mut motor_torques = vec![0.0; k * nc];
        for (m, t) in motor_torques
            .chunks_exact_mut(nc)
            .zip(tensions.chunks_exact(nc))
        {
            self.motor_torques_into(t, m);
        }
        TensionPath {
            configurations: k,
            torques,
            tensions,
            motor_torques,
            shortfalls,
        }
    }
}
