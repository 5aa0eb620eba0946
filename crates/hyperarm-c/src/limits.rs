//! The motion limits in C layout: each kind one value for all active
//! angles (or cables, or motors) or an array of one per active angle (2N)
//! or per cable (N k) with its length, read into the core's
//! [`MotionLimits`] (which checks every value and every length).

use crate::ffi::input;
use crate::status::{CResult, Failure};
use hyperarm::error::short;
use hyperarm::motion::{Bound, MotionLimits};

/// One limit kind: `value` for all alike, or `len` values at `values`, one
/// each (`value` then 0). `value` 0 and `len` 0: not limited; any limit
/// given must be finite and > 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmLimit {
    /// The limit of all alike, in the kind's unit (0: none, or `values`).
    pub value: f64,
    /// NULL, or `len` limits: one per active angle (2N, in the order
    /// `theta_1_1, theta_1_2, ..., theta_N_2`) or one per drive cable (N k,
    /// segment by segment, cable by cable). Read while planning only.
    pub values: *const f64,
    /// The number of `values` (0: `value` applies).
    pub len: usize,
}

impl HyperarmLimit {
    /// Not limited.
    pub const NONE: HyperarmLimit = HyperarmLimit {
        value: 0.0,
        values: std::ptr::null(),
        len: 0,
    };

    /// The core's bound (`None`: not limited); `field` names it in errors
    /// (`limits.velocity`).
    ///
    /// # Safety
    /// `values` is NULL or points to `len` readable doubles.
    unsafe fn to_core(self, field: &str) -> CResult<Option<Bound>> {
        if self.len == 0 {
            return Ok((self.value != 0.0).then_some(Bound::All(self.value)));
        }
        if self.value != 0.0 {
            let rule = format!("0 when {field}.len = {} gives one limit each", self.len);
            return Err(Failure::invalid(
                &format!("{field}.value"),
                short(self.value),
                &rule,
            ));
        }
        let name = format!("{field}.values");
        // SAFETY: as the function's contract; the core checks the length.
        let v = unsafe { input(self.values, self.len, &name, self.len, "one limit each") }?;
        Ok(Some(Bound::Each(v.to_vec())))
    }
}

impl Default for HyperarmLimit {
    fn default() -> Self {
        HyperarmLimit::NONE
    }
}

/// Speed and acceleration limits of a motion, each a `HyperarmLimit` (one
/// value, or one per active angle or per cable). The core checks them:
/// `limits.velocity[3] must be finite and > 0 rad/s, got 0`,
/// `limits.cable_speed: expected 1 value or 15 (one per cable, N k), got 4`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HyperarmMotionLimits {
    /// Largest active-angle speed (rad/s): one value or 2N.
    pub velocity: HyperarmLimit,
    /// Largest active-angle acceleration (rad/s^2): one value or 2N.
    pub acceleration: HyperarmLimit,
    /// Largest drive-cable speed (m/s): one value or N k.
    pub cable_speed: HyperarmLimit,
    /// Largest motor speed, cable speed / drum radius (rad/s): one value or
    /// N k.
    pub motor_speed: HyperarmLimit,
    /// Largest motor acceleration (rad/s^2): one value or N k.
    pub motor_acceleration: HyperarmLimit,
}

impl HyperarmMotionLimits {
    /// The core's limits of one value each (`Bound::All`; a list has no C
    /// layout of its own to point to): the defaults' conversion.
    pub(crate) fn from_core(l: &MotionLimits) -> Self {
        let one = |b: &Option<Bound>| match b {
            Some(Bound::All(v)) => HyperarmLimit {
                value: *v,
                ..HyperarmLimit::NONE
            },
            _ => HyperarmLimit::NONE,
        };
        HyperarmMotionLimits {
            velocity: one(&l.velocity),
            acceleration: one(&l.acceleration),
            cable_speed: one(&l.cable_speed),
            motor_speed: one(&l.motor_speed),
            motor_acceleration: one(&l.motor_acceleration),
        }
    }

    /// The core's limits.
    ///
    /// # Safety
    /// Every `values` is NULL or points to its `len` readable doubles.
    pub(crate) unsafe fn to_core(self) -> CResult<MotionLimits> {
        // SAFETY: as the function's contract.
        unsafe {
            Ok(MotionLimits {
                velocity: self.velocity.to_core("limits.velocity")?,
                acceleration: self.acceleration.to_core("limits.acceleration")?,
                cable_speed: self.cable_speed.to_core("limits.cable_speed")?,
                motor_speed: self.motor_speed.to_core("limits.motor_speed")?,
                motor_acceleration: self
                    .motor_acceleration
                    .to_core("limits.motor_acceleration")?,
            })
        }
    }
}
