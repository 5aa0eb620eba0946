//! The tension objective (not in the paper): keep the cable tensions that
//! hold the arm within a maximum by the redundancy. Its cost is a smooth
//! penalty on the tensions above a fraction of the maximum,
//!
//! ```text
//! h(theta) = 1/2 sum_c ((t_c(theta) - t_on)^+ / (t_max - t_on))^2,
//! t_on = t_min + TENSION_ACTIVATION (t_max - t_min),
//! ```
//!
//! with `t_c` the tensions of [`CableModel::cable_tensions_into`] with no
//! maximum (so that they exist beyond it), and its gradient by forward
//! differences of those tensions (2N + 1 solves, a few microseconds each;
//! the segment problems are piecewise smooth in `theta`). See
//! `docs/statics.md#tension-limits-in-tracking`.

use crate::cables::CableModel;
use crate::error::{Error, Result};
use crate::statics::{Payload, TensionLimits, TensionWorkspace};

/// The fraction of the span from `min_tension` to `max_tension` at which
/// the tension penalty starts.
pub const TENSION_ACTIVATION: f64 = 0.8;

/// The step (rad) of the forward differences of the tension gradient.
pub const TENSION_STEP: f64 = 1e-7;

/// Keep the cable tensions within a maximum: the weight of the penalty
/// (rad^2/s: the null-space rate is `-weight grad h`), the cable model, the
/// payload and the limits the tensions are kept within.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionObjective {
    /// Weight (finite, >= 0; 0 is off).
    pub weight: f64,
    /// The cables of the tracked arm.
    pub model: CableModel,
    /// The payload held at the end.
    pub payload: Payload,
    /// The pretension and the maximum (finite) kept.
    pub limits: TensionLimits,
}

impl TensionObjective {
    /// Checks the weight, payload and limits; the maximum must be finite.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `objectives.tensions`,
    /// `objectives.min_tension`, `objectives.max_tension` or the payload
    /// field (`objectives.payload.mass`, ...).
    pub fn validate(&self) -> Result<()> {
        if !self.weight.is_finite() || self.weight < 0.0 {
            return Err(Error::invalid(
                "objectives.tensions",
                self.weight,
                "finite and >= 0",
            ));
        }
        let named = |e: Error| e.map_field(|f| format!("objectives.{f}"));
        self.limits.validate().map_err(named)?;
        if !self.limits.max_tension.is_finite() {
            return Err(Error::invalid(
                "objectives.max_tension",
                self.limits.max_tension,
                "finite N when the tensions are kept in tracking",
            ));
        }
        self.payload.validate().map_err(named)
    }
}

/// The buffers of the tension objective for one model: after
/// [`TensionPenalty::new`], [`TensionPenalty::gradient`] does not allocate.
#[derive(Debug, Clone)]
pub struct TensionPenalty {
    ws: TensionWorkspace,
    tensions: Vec<f64>,
    theta: Vec<[f64; 2]>,
}

impl TensionPenalty {
    /// Buffers for `model`.
    pub fn new(model: &CableModel) -> Self {
        TensionPenalty {
            ws: TensionWorkspace::new(model),
            tensions: vec![0.0; model.cable_count()],
            theta: vec![[0.0; 2]; model.arm().segment_count()],
        }
    }

    /// `h(theta)` (see the module doc); `None` when no tensions of at least
    /// the pretension hold the pose.
    pub fn value(&mut self, o: &TensionObjective, theta: &[[f64; 2]]) -> Option<f64> {
        let free = TensionLimits {
            min_tension: o.limits.min_tension,
            max_tension: f64::INFINITY,
        };
        let outcome =
            o.model
                .cable_tensions_into(theta, &o.payload, &free, &mut self.ws, &mut self.tensions);
        if !matches!(outcome, Ok(None)) {
            return None;
        }
        let (lo, hi) = (o.limits.min_tension, o.limits.max_tension);
        let on = lo + TENSION_ACTIVATION * (hi - lo);
        let span = hi - on;
        Some(
            0.5 * self
                .tensions
                .iter()
                .map(|t| ((t - on).max(0.0) / span).powi(2))
                .sum::<f64>(),
        )
    }

    /// `grad h` at `theta` into `out` (2N values, forward differences of
    /// step [`TENSION_STEP`]); zero where `h` is not defined. Returns `h`.
    pub fn gradient(
        &mut self,
        o: &TensionObjective,
        theta: &[[f64; 2]],
        out: &mut [f64],
    ) -> Option<f64> {
        out.fill(0.0);
        let h = self.value(o, theta)?;
        if h == 0.0 {
            // below the activation at theta: flat, as forward differences
            // of a one-sided square would make it
            return Some(h);
        }
        let mut moved = std::mem::take(&mut self.theta);
        moved.copy_from_slice(theta);
        for (k, g) in out.iter_mut().enumerate() {
            let x = &mut moved[k / 2][k % 2];
            let x0 = *x;
            *x = x0 + TENSION_STEP;
            if let Some(hk) = self.value(o, &moved) {
                *g = (hk - h) / TENSION_STEP;
            }
            moved[k / 2][k % 2] = x0;
        }
        self.theta = moved;
        Some(h)
    }
}
