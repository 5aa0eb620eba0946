//! The limits a motion must keep, in the user's units, and how each one
//! reads along a path `theta(s)` timed by `s(t)`.
//!
//! With `' = d/ds` and the path speed `sdot`, acceleration `sddot`:
//!
//! - an active angle moves at `theta' sdot` (rad/s) and accelerates at
//!   `theta' sddot + theta'' sdot^2` (rad/s^2);
//! - a drive cable of length `l(theta(s))` moves at `l' sdot` (m/s) and
//!   accelerates at `l' sddot + l'' sdot^2`, with `l' = J theta'` (the cable
//!   Jacobian) and `l'' = J theta'' + theta'^T H theta'`
//!   ([`crate::CableModel::cable_motion_into`]);
//! - its motor turns at the cable's speed and acceleration divided by the
//!   drum radius (rad/s, rad/s^2).
//!
//! A speed limit `|d1 sdot| <= V` bounds `sdot^2 <= (V / |d1|)^2`; an
//! acceleration limit `|d1 sddot + d2 sdot^2| <= A` is linear in
//! `(sddot, sdot^2)`: the two kinds of constraint of the time-optimal
//! parameterisation ([`super::topp`]).

use crate::arm::Arm;
use crate::cables::CableModel;
use crate::error::{short, Error, Result};

/// A limit for every active angle (or cable) alike, or one each.
#[derive(Debug, Clone, PartialEq)]
pub enum Bound {
    /// The same limit for all.
    All(f64),
    /// One limit each, in order (active angles `theta_1_1, theta_1_2, ...`;
    /// cables (N, k) row-major).
    Each(Vec<f64>),
}

/// The limits of a motion, each optional (`None`: not limited). Every value
/// must be finite and > 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionLimits {
    /// Largest active-angle speed `|theta_dot|` (rad/s): one value or 2N.
    pub velocity: Option<Bound>,
    /// Largest active-angle acceleration `|theta_ddot|` (rad/s^2): one
    /// value or 2N.
    pub acceleration: Option<Bound>,
    /// Largest drive-cable speed `|dl/dt|` (m/s): one value or N k.
    pub cable_speed: Option<Bound>,
    /// Largest motor speed, cable speed / drum radius (rad/s): one value or
    /// N k.
    pub motor_speed: Option<Bound>,
    /// Largest motor acceleration, cable acceleration / drum radius
    /// (rad/s^2): one value or N k.
    pub motor_acceleration: Option<Bound>,
}

/// Which limit a value is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LimitKind {
    /// Active-angle speed, [`MotionLimits::velocity`] (rad/s).
    Velocity,
    /// Active-angle acceleration, [`MotionLimits::acceleration`] (rad/s^2).
    Acceleration,
    /// Drive-cable speed, [`MotionLimits::cable_speed`] (m/s).
    CableSpeed,
    /// Motor speed, [`MotionLimits::motor_speed`] (rad/s).
    MotorSpeed,
    /// Motor acceleration, [`MotionLimits::motor_acceleration`] (rad/s^2).
    MotorAcceleration,
}

impl LimitKind {
    /// Every kind, in order.
    pub const ALL: [LimitKind; 5] = [
        LimitKind::Velocity,
        LimitKind::Acceleration,
        LimitKind::CableSpeed,
        LimitKind::MotorSpeed,
        LimitKind::MotorAcceleration,
    ];

    /// The option that sets it, e.g. `limits.motor_speed`.
    pub fn option(&self) -> &'static str {
        match self {
            LimitKind::Velocity => "limits.velocity",
            LimitKind::Acceleration => "limits.acceleration",
            LimitKind::CableSpeed => "limits.cable_speed",
            LimitKind::MotorSpeed => "limits.motor_speed",
            LimitKind::MotorAcceleration => "limits.motor_acceleration",
        }
    }

    /// Its unit.
    pub fn unit(&self) -> &'static str {
        match self {
            LimitKind::Velocity | LimitKind::MotorSpeed => "rad/s",
            LimitKind::Acceleration | LimitKind::MotorAcceleration => "rad/s^2",
            LimitKind::CableSpeed => "m/s",
        }
    }

    /// Whether it limits a speed (else an acceleration).
    pub fn is_speed(&self) -> bool {
        matches!(
            self,
            LimitKind::Velocity | LimitKind::CableSpeed | LimitKind::MotorSpeed
        )
    }

    /// Whether it limits a cable or its motor (else an active angle).
    pub fn is_cable(&self) -> bool {
        !matches!(self, LimitKind::Velocity | LimitKind::Acceleration)
    }

    /// What index `i` names: `theta[s][a]` for an active angle, `cable c
    /// (segment s, cable m)` for a cable or its motor, `k` cables per
    /// segment.
    pub fn describe(&self, i: usize, k: usize) -> String {
        match self {
            LimitKind::Velocity | LimitKind::Acceleration => {
                format!("active angle theta[{}][{}]", i / 2, i % 2)
            }
            LimitKind::CableSpeed => format!("cable {i} (segment {}, cable {})", i / k, i % k),
            _ => format!("motor of cable {i} (segment {}, cable {})", i / k, i % k),
        }
    }
}

/// One constrained quantity: an active angle or a cable, with its speed
/// and acceleration limits in the units of its own coordinate (rad or m;
/// motor limits multiplied by the drum radius), infinite where unset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Quantity {
    /// Active angle (flat index) or cable index.
    pub(crate) index: usize,
    pub(crate) cable: bool,
    /// The speed limit and which option set it (the tighter of cable speed
    /// and motor speed for a cable).
    pub(crate) speed: f64,
    pub(crate) speed_kind: LimitKind,
    pub(crate) accel: f64,
    pub(crate) accel_kind: LimitKind,
    /// The factor from the coordinate to the reported value (1, or 1 / drum
    /// radius for a motor).
    pub(crate) speed_scale: f64,
    pub(crate) accel_scale: f64,
}

impl MotionLimits {
    /// Whether no limit is set.
    pub fn is_empty(&self) -> bool {
        self.fields().iter().all(|(_, b)| b.is_none())
    }

    fn fields(&self) -> [(LimitKind, &Option<Bound>); 5] {
        [
            (LimitKind::Velocity, &self.velocity),
            (LimitKind::Acceleration, &self.acceleration),
            (LimitKind::CableSpeed, &self.cable_speed),
            (LimitKind::MotorSpeed, &self.motor_speed),
            (LimitKind::MotorAcceleration, &self.motor_acceleration),
        ]
    }

    /// The smallest active-angle speed and acceleration limits (rad/s,
    /// rad/s^2; infinite where unset).
    pub fn smallest_joint_limits(&self) -> (f64, f64) {
        let least = |b: &Option<Bound>| match b {
            None => f64::INFINITY,
            Some(Bound::All(v)) => *v,
            Some(Bound::Each(vs)) => vs.iter().copied().fold(f64::INFINITY, f64::min),
        };
        (least(&self.velocity), least(&self.acceleration))
    }

    /// Whether an acceleration limit is set (the time-optimal timing needs
    /// one).
    pub fn has_acceleration(&self) -> bool {
        self.acceleration.is_some() || self.motor_acceleration.is_some()
    }

    /// Checks every value: finite and > 0, one value or one per active
    /// angle (2N) or per cable (N k).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option and the entry
    /// (`limits.velocity[3] must be finite and > 0 rad/s, got 0`);
    /// [`Error::ShapeMismatch`] for a list of the wrong length.
    pub fn validate(&self, arm: &Arm, cables_per_segment: usize) -> Result<()> {
        for (kind, bound) in self.fields() {
            let Some(bound) = bound else { continue };
            let count = if kind.is_cable() {
                arm.segment_count() * cables_per_segment
            } else {
                arm.dof()
            };
            let rule = format!("finite and > 0 {}", kind.unit());
            match bound {
                Bound::All(v) => {
                    if !v.is_finite() || *v <= 0.0 {
                        return Err(Error::invalid(kind.option(), short(*v), rule));
                    }
                }
                Bound::Each(vs) => {
                    if vs.len() != count {
                        let what = if kind.is_cable() {
                            "one per cable, N k"
                        } else {
                            "one per active angle, 2N"
                        };
                        return Err(Error::shape(
                            kind.option(),
                            format!("1 value or {count} ({what})"),
                            vs.len().to_string(),
                        ));
                    }
                    if let Some(i) = vs.iter().position(|v| !v.is_finite() || *v <= 0.0) {
                        return Err(Error::invalid(
                            format!("{}[{i}]", kind.option()),
                            short(vs[i]),
                            rule,
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The constrained quantities: every active angle with a limit, then
    /// every cable with one (validated limits).
    pub(crate) fn quantities(&self, cables: &CableModel) -> Vec<Quantity> {
        let value = |b: &Option<Bound>, i: usize| match b {
            None => f64::INFINITY,
            Some(Bound::All(v)) => *v,
            Some(Bound::Each(vs)) => vs.get(i).copied().unwrap_or(f64::INFINITY),
        };
        let mut out = Vec::new();
        for j in 0..cables.arm().dof() {
            let (speed, accel) = (value(&self.velocity, j), value(&self.acceleration, j));
            if speed.is_finite() || accel.is_finite() {
                out.push(Quantity {
                    index: j,
                    cable: false,
                    speed,
                    speed_kind: LimitKind::Velocity,
                    accel,
                    accel_kind: LimitKind::Acceleration,
                    speed_scale: 1.0,
                    accel_scale: 1.0,
                });
            }
        }
        let k = cables.cables_per_segment();
        for c in 0..cables.cable_count() {
            let r = cables.routing().segments[c / k].drum_radius;
            let (cable, motor) = (value(&self.cable_speed, c), value(&self.motor_speed, c) * r);
            let accel = value(&self.motor_acceleration, c) * r;
            if cable.is_finite() || motor.is_finite() || accel.is_finite() {
                let motor_binds = motor < cable;
                out.push(Quantity {
                    index: c,
                    cable: true,
                    speed: cable.min(motor),
                    speed_kind: if motor_binds {
                        LimitKind::MotorSpeed
                    } else {
                        LimitKind::CableSpeed
                    },
                    accel,
                    accel_kind: LimitKind::MotorAcceleration,
                    speed_scale: if motor_binds { 1.0 / r } else { 1.0 },
                    accel_scale: 1.0 / r,
                });
            }
        }
        out
    }
}
