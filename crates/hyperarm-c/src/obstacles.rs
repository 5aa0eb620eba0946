//! Obstacles and the avoidance settings in C layout (beyond the paper:
//! spheres, capsules and axis-aligned boxes the links keep clear of, in the
//! tracker's steps and in a planned motion), read into the core's
//! [`Redundancy`] (which checks every value).

use crate::ffi::{input, value};
use crate::status::{CResult, Failure};
use hyperarm::{Avoidance, Obstacle, Redundancy};

/// Values of `HyperarmObstacle.kind`.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmObstacleKind {
    /// A ball: centre `a`, `radius`.
    Sphere = 0,
    /// The points within `radius` of the segment `a`-`b`.
    Capsule = 1,
    /// The axis-aligned box `a <= x <= b` (`a`: lower corner, `b`: upper).
    Box = 2,
}

/// An obstacle in world coordinates (m): a `HyperarmObstacleKind` and the
/// fields it uses (the others are ignored).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HyperarmObstacle {
    /// A `HyperarmObstacleKind` value.
    pub kind: u32,
    /// Sphere: the centre; capsule: the first end of the axis; box: the
    /// lower corner (m).
    pub a: [f64; 3],
    /// Capsule: the second end of the axis; box: the upper corner, above
    /// `a` in every coordinate (m).
    pub b: [f64; 3],
    /// Sphere and capsule: the radius (m, > 0).
    pub radius: f64,
}

/// How the links keep clear of the obstacles (the core's defaults by
/// `hyperarm_avoidance_default`: the links' axes, no clearance, a 1 mm
/// margin, constraints within 5 cm, a damper gain of 20 1/s).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmAvoidance {
    /// Radius of the links' capsules (m, >= 0).
    pub link_radius: f64,
    /// Smallest distance allowed between a link's capsule and an obstacle
    /// (m, >= 0).
    pub clearance: f64,
    /// What the constraints add to `clearance` (m, >= 0).
    pub margin: f64,
    /// Pairs closer than `clearance + margin + activation` are constrained
    /// (m, > 0).
    pub activation: f64,
    /// Gain of the velocity damper (1/s, > 0).
    pub gain: f64,
}

impl From<&Avoidance> for HyperarmAvoidance {
    fn from(a: &Avoidance) -> Self {
        HyperarmAvoidance {
            link_radius: a.link_radius,
            clearance: a.clearance,
            margin: a.margin,
            activation: a.activation,
            gain: a.gain,
        }
    }
}

impl HyperarmAvoidance {
    fn to_core(self) -> Avoidance {
        Avoidance {
            link_radius: self.link_radius,
            clearance: self.clearance,
            margin: self.margin,
            activation: self.activation,
            gain: self.gain,
        }
    }
}

impl HyperarmObstacle {
    /// The core's obstacle; `i` names it in errors (`obstacles[i].kind`).
    fn to_core(self, i: usize) -> CResult<Obstacle> {
        Ok(match self.kind {
            0 => Obstacle::sphere(self.a, self.radius),
            1 => Obstacle::capsule(self.a, self.b, self.radius),
            2 => Obstacle::aabb(self.a, self.b),
            k => {
                return Err(Failure::invalid(
                    &format!("obstacles[{i}].kind"),
                    k,
                    "a HyperarmObstacleKind: 0 (sphere), 1 (capsule) or 2 (box)",
                ))
            }
        })
    }
}

/// The core's redundancy of `len` obstacles at `obstacles` (NULL with
/// `len` 0: none) kept clear of with `avoidance` (NULL: the defaults); the
/// core's checks name `obstacles[i].radius`, `avoidance.gain`, ...
///
/// # Safety
/// `obstacles` is NULL or points to `len` obstacles; `avoidance` is NULL
/// or valid.
pub(crate) unsafe fn redundancy(
    obstacles: *const HyperarmObstacle,
    len: usize,
    avoidance: *const HyperarmAvoidance,
) -> CResult<Redundancy> {
    let list = if len == 0 && obstacles.is_null() {
        &[]
    } else {
        // SAFETY: as the function's contract.
        unsafe { input(obstacles, len, "obstacles", len, "HyperarmObstacle values") }?
    };
    let avoidance = if avoidance.is_null() {
        Avoidance::default()
    } else {
        // SAFETY: as above.
        unsafe { value(avoidance, "avoidance") }?.to_core()
    };
    Ok(Redundancy {
        obstacles: list
            .iter()
            .enumerate()
            .map(|(i, o)| o.to_core(i))
            .collect::<CResult<_>>()?,
        avoidance,
        ..Redundancy::default()
    })
}

/// Fills `*out` with the default avoidance settings (the core's).
///
/// # Safety
/// `out` points to writable settings.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_avoidance_default(
    out: *mut HyperarmAvoidance,
) -> crate::status::HyperarmStatus {
    crate::status::guard(|| {
        // SAFETY: as the function's contract, checked for NULL.
        *unsafe { crate::ffi::place(out, "out") }? = (&Avoidance::default()).into();
        Ok(())
    })
}
