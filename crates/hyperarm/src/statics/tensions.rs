//! Cable tensions that hold the arm: the balance `J_c^T t = -tau` through the
//! cable Jacobian on the active angles, every cable between a pretension and
//! a maximum, solved from the tip segment inwards; the motor torques.
//!
//! Sign convention: `tau` is the torque that holds (or moves) the arm, as
//! [`Arm::gravity_torques`] and [`Arm::inverse_dynamics`] return it. A cable
//! of tension `t` does the virtual work `-t dl` (it pulls; a lengthening
//! cable is pulled out against it), so its generalised force is `-J_c^T t`
//! and the balance is `-J_c^T t = tau`.

use super::chain::StaticsWorkspace;
use super::mass::Payload;
use super::qp::{check, least_norm, least_norm_3, Failure, Line};
use crate::arm::model::Arm;
use crate::cables::CableModel;
use crate::error::{check_finite, short, Error, Result};

/// The default pretension (N): the smallest tension of every cable when none
/// is given, enough to keep a cable taut on its drum and through its holes;
/// set it to the hardware's.
pub const DEFAULT_MIN_TENSION: f64 = 5.0;

/// Bounds on every cable tension (N): a pretension (cables only pull) and a
/// maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionLimits {
    /// The smallest tension of every cable (N): finite, >= 0.
    pub min_tension: f64,
    /// The largest tension of every cable (N): > `min_tension`; may be
    /// infinite (no maximum).
    pub max_tension: f64,
}

impl TensionLimits {
    /// Checked limits.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `min_tension` (finite, >= 0 N) or
    /// `max_tension` (not NaN, > `min_tension`).
    pub fn new(min_tension: f64, max_tension: f64) -> Result<Self> {
        let l = TensionLimits {
            min_tension,
            max_tension,
        };
        l.validate()?;
        Ok(l)
    }

    /// Checks the limits (as [`TensionLimits::new`]).
    ///
    /// # Errors
    /// As [`TensionLimits::new`].
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = (self.min_tension, self.max_tension);
        if !(lo.is_finite() && lo >= 0.0) {
            return Err(Error::invalid(
                "min_tension",
                short(lo),
                "finite and >= 0 N (cables only pull)",
            ));
        }
        if hi.is_nan() || hi <= lo {
            return Err(Error::invalid(
                "max_tension",
                short(hi),
                format!("> min_tension = {} N (may be infinite)", short(lo)),
            ));
        }
        Ok(())
    }
}

/// Which bound a cable would cross.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TensionBound {
    /// Below `min_tension`: the cable would have to slacken under its
    /// pretension, or push (a negative tension).
    Minimum,
    /// Above `max_tension`.
    Maximum,
}

/// Why no tensions within the limits hold a pose: the first segment, from the
/// tip inwards, whose cables cannot balance their load, and the cable of it
/// that would have to leave its bounds.
///
/// - [`TensionBound::Maximum`]: with every cable of the segment at least
///   `min_tension`, the smallest possible largest tension is `required`, on
///   cable `cable` (> `max_tension`).
/// - [`TensionBound::Minimum`]: no tensions of at least `min_tension`
///   balance the load whatever the maximum; cable `cable` (one of those
///   pulling against the load) would need `required` (< `min_tension`;
///   negative: it would have to push).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shortfall {
    /// Segment of the cable (0-based).
    pub segment: usize,
    /// Cable within its segment (0-based).
    pub cable: usize,
    /// The bound it would cross.
    pub bound: TensionBound,
    /// The tension it would need (N).
    pub required: f64,
    /// The bound (N).
    pub limit: f64,
}

impl Shortfall {
    /// How far beyond its bound the cable would have to go (N, > 0).
    pub fn excess(&self) -> f64 {
        (self.required - self.limit).abs()
    }

    /// The shortfall as an [`Error::CableTension`].
    pub fn to_error(&self) -> Error {
        Error::CableTension {
            field: match self.bound {
                TensionBound::Minimum => "min_tension",
                TensionBound::Maximum => "max_tension",
            }
            .to_string(),
            segment: self.segment,
            cable: self.cable,
            required: self.required,
            limit: self.limit,
        }
    }
}

/// The scratch memory of the tension solve of one cable model: the gravity
/// workspace, the cable lengths and Jacobian, the active torques and one
/// segment's generators. Build one per model (and per thread) and reuse it.
#[derive(Debug, Clone)]
pub struct TensionWorkspace {
    pub(crate) statics: StaticsWorkspace,
    lengths: Vec<f64>,
    pub(crate) jacobian: Vec<f64>,
    pub(crate) torques: Vec<[f64; 2]>,
    generators: Vec<[f64; 2]>,
}

impl TensionWorkspace {
    /// A workspace for `model`.
    pub fn new(model: &CableModel) -> Self {
        let (arm, nc) = (model.arm(), model.cable_count());
        TensionWorkspace {
            statics: StaticsWorkspace::new(arm),
            lengths: vec![0.0; nc],
            jacobian: vec![0.0; nc * arm.dof()],
            torques: vec![[0.0; 2]; arm.segment_count()],
            generators: vec![[0.0; 2]; model.cables_per_segment()],
        }
    }

    fn check(&self, model: &CableModel) -> Result<()> {
        self.statics.check(model.arm())?;
        if self.lengths.len() != model.cable_count()
            || self.generators.len() != model.cables_per_segment()
        {
            return Err(Error::shape(
                "workspace",
                format!(
                    "a workspace for {} cables (TensionWorkspace::new(&model))",
                    model.cable_count()
                ),
                format!("one for {}", self.lengths.len()),
            ));
        }
        Ok(())
    }
}

impl CableModel {
    /// The cable tensions (N) that hold the arm and `payload` at rest at
    /// `theta`, flat `(N, k)` row-major: `-J_c^T t = tau` with `tau` the
    /// holding torques of [`Arm::gravity_torques`], every tension in
    /// `[min_tension, max_tension]`. Among the tensions that do, the
    /// segment-by-segment least-norm ones (see
    /// [`CableModel::cable_tensions_for_torques_into`] and `docs/statics.md`).
    ///
    /// # Errors
    /// Bad `theta`, payload or limits; [`Error::CableTension`] when no
    /// tensions within the limits hold the pose (the cable, the tension it
    /// would need and the bound).
    pub fn cable_tensions(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        min_tension: f64,
        max_tension: f64,
    ) -> Result<Vec<f64>> {
        let limits = TensionLimits::new(min_tension, max_tension)?;
        let mut ws = TensionWorkspace::new(self);
        let mut out = vec![0.0; self.cable_count()];
        match self.cable_tensions_into(theta, payload, &limits, &mut ws, &mut out)? {
            None => Ok(out),
            Some(s) => Err(s.to_error()),
        }
    }

    /// The cable tensions (N, flat `(N, k)`) that produce the active torques
    /// `torques` (`(N, 2)`, N m, the holding convention: those of
    /// [`Arm::inverse_dynamics`] for a motion), every tension in
    /// `[min_tension, max_tension]`.
    ///
    /// # Errors
    /// As [`CableModel::cable_tensions`], with `torques` for the payload.
    pub fn cable_tensions_for_torques(
        &self,
        theta: &[[f64; 2]],
        torques: &[[f64; 2]],
        min_tension: f64,
        max_tension: f64,
    ) -> Result<Vec<f64>> {
        let limits = TensionLimits::new(min_tension, max_tension)?;
        self.arm.check_theta(theta)?;
        check_torques(self.arm(), torques)?;
        let mut ws = TensionWorkspace::new(self);
        let mut out = vec![0.0; self.cable_count()];
        match self.cable_tensions_for_torques_into(theta, torques, &limits, &mut ws, &mut out) {
            None => Ok(out),
            Some(s) => Err(s.to_error()),
        }
    }

    /// [`CableModel::cable_tensions`] into `out` (N k values) with a
    /// workspace, the outcome as a value: `Ok(None)` when `out` holds the
    /// tensions, `Ok(Some(shortfall))` when none within `limits` hold the
    /// pose. No allocation unless the input is bad.
    ///
    /// # Errors
    /// Bad `theta`, payload or limits, or `out` / `ws` of another model.
    pub fn cable_tensions_into(
        &self,
        theta: &[[f64; 2]],
        payload: &Payload,
        limits: &TensionLimits,
        ws: &mut TensionWorkspace,
        out: &mut [f64],
    ) -> Result<Option<Shortfall>> {
        limits.validate()?;
        ws.check(self)?;
        self.check_out(out)?;
        self.arm
            .gravity_torques_into(theta, payload, &mut ws.statics, &mut ws.torques)?;
        // moved out for the solve and back (no allocation)
        let torques = std::mem::take(&mut ws.torques);
        let outcome = self.cable_tensions_for_torques_into(theta, &torques, limits, ws, out);
        ws.torques = torques;
        Ok(outcome)
    }

    /// The tension solve for given active torques, no checks (`theta` and
    /// `torques` N finite pairs, valid `limits`, `ws` and `out` of this model):
    /// `None` when `out` holds the tensions, else the [`Shortfall`] (`out`
    /// then holds the segments solved, from the tip, and NaN for the others).
    /// Never allocates.
    ///
    /// The cables of segment i act on the angles of segments `0..=i` only
    /// (the Jacobian is block lower triangular), so the balance is solved from
    /// the tip inwards: segment i's k cables take what is left of the load on
    /// its two angles once the cables of the distal segments have acted,
    ///
    /// ```text
    /// -A_ii^T t_i = tau_i + sum_{j > i} A_ji^T t_j,
    /// ```
    ///
    /// `A_ji` the block of segment j's cables and segment i's angles; among
    /// the tensions in the limits that do it takes the least-norm ones: in
    /// closed form for three cables, by Newton's method on the dual for more
    /// (`docs/statics.md`).
    pub fn cable_tensions_for_torques_into(
        &self,
        theta: &[[f64; 2]],
        torques: &[[f64; 2]],
        limits: &TensionLimits,
        ws: &mut TensionWorkspace,
        out: &mut [f64],
    ) -> Option<Shortfall> {
        let (n, k, dof) = (
            self.arm.segment_count(),
            self.routing.cables,
            self.arm.dof(),
        );
        let (lo, hi) = (limits.min_tension, limits.max_tension);
        self.cable_lengths_and_jacobian_into(theta, &mut ws.lengths, &mut ws.jacobian);
        let jac = &ws.jacobian;
        out.fill(f64::NAN);
        for i in (0..n).rev() {
            let mut b = [-torques[i][0], -torques[i][1]];
            for c in (i + 1) * k..n * k {
                let row = &jac[c * dof + 2 * i..c * dof + 2 * i + 2];
                b[0] -= row[0] * out[c];
                b[1] -= row[1] * out[c];
            }
            for (m, g) in ws.generators.iter_mut().enumerate() {
                let c = i * k + m;
                *g = [jac[c * dof + 2 * i], jac[c * dof + 2 * i + 1]];
            }
            let t = &mut out[i * k..(i + 1) * k];
            let shortfall = |f: Failure| match f {
                Failure::AboveMax { cable, required } => Shortfall {
                    segment: i,
                    cable,
                    bound: TensionBound::Maximum,
                    required,
                    limit: hi,
                },
                Failure::BelowMin { cable, required } => Shortfall {
                    segment: i,
                    cable,
                    bound: TensionBound::Minimum,
                    required,
                    limit: lo,
                },
            };
            if k == 3 && least_norm_3(&ws.generators, b, lo, hi, t) == Line::Solved {
                continue;
            }
            if let Err(f) = check(&ws.generators, b, lo, hi) {
                t.fill(f64::NAN);
                return Some(shortfall(f));
            }
            if !least_norm(&ws.generators, b, lo, hi, t) {
                // on the very edge of feasibility: no finite multiplier
                t.fill(f64::NAN);
                return Some(shortfall(edge_failure(&ws.generators, b, lo, hi)));
            }
        }
        None
    }

    /// The motor torques (N m) of cable tensions (N), flat `(N, k)`: tension
    /// times the drum radius of the cable's segment.
    ///
    /// # Errors
    /// `tensions` not N k finite values.
    pub fn motor_torques(&self, tensions: &[f64]) -> Result<Vec<f64>> {
        self.check_out(tensions)?;
        check_finite("tensions", tensions)?;
        let mut out = vec![0.0; tensions.len()];
        self.motor_torques_into(tensions, &mut out);
        Ok(out)
    }

    /// [`CableModel::motor_torques`] into `out`, no checks (NaN stays NaN).
    pub fn motor_torques_into(&self, tensions: &[f64], out: &mut [f64]) {
        let k = self.routing.cables;
        for (c, (o, t)) in out.iter_mut().zip(tensions).enumerate() {
            *o = t * self.routing.segments[c / k].drum_radius;
        }
    }

    pub(crate) fn check_out(&self, out: &[f64]) -> Result<()> {
        let (n, k) = (self.arm.segment_count(), self.routing.cables);
        if out.len() != n * k {
            return Err(Error::shape(
                "tensions",
                format!("({n}, {k}) values, N k = {}", n * k),
                format!("{}", out.len()),
            ));
        }
        Ok(())
    }
}

/// Checks active torques: `(N, 2)`, finite.
pub(crate) fn check_torques(arm: &Arm, torques: &[[f64; 2]]) -> Result<()> {
    super::chain::check_pairs(arm, "torques", torques)
}

/// The failure to report for a problem that [`check`] passed within its
/// tolerance but that has no finite dual solution: the check again with the
/// bounds pulled in by a part in 1e-9.
fn edge_failure(a: &[[f64; 2]], b: [f64; 2], lo: f64, hi: f64) -> Failure {
    let span = if hi.is_finite() { hi - lo } else { lo.max(1.0) };
    let (lo2, hi2) = (lo + 1e-9 * span, hi - 1e-9 * span);
    check(a, b, lo2, hi2.max(lo2))
        .err()
        .unwrap_or(Failure::AboveMax {
            cable: 0,
            required: hi,
        })
}
