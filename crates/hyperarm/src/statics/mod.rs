//! Statics and dynamics (not in the paper): what holding and moving the arm
//! costs. The mass model, the torques gravity and a payload ask of every
//! axis and of the active angles, the inverse dynamics of a motion, and the
//! cable tensions and motor torques that produce them. See `docs/statics.md`.
//!
//! - [`mass`]: [`LinkMass`] per segment (every link of a segment the same),
//!   [`Payload`] at the end, gravity; carried by the [`Arm`]
//!   ([`Arm::with_mass_model`], [`Arm::with_segment_mass`],
//!   [`Arm::with_gravity`]), defaults an aluminium tube per link.
//! - [`Arm::gravity_torques`], [`Arm::axis_gravity_torques`] (and `_into`
//!   with a [`StaticsWorkspace`], `_many` on all cores),
//!   [`Arm::potential_energy`], [`Arm::centre_of_mass`].
//! - [`Arm::inverse_dynamics`], [`Arm::axis_inverse_dynamics`]: recursive
//!   Newton-Euler over the full chain with eq. 1.
//! - [`CableModel::cable_tensions`] and friends ([`TensionLimits`],
//!   [`Shortfall`], [`TensionWorkspace`]), [`CableModel::motor_torques`],
//!   [`CableModel::cable_tensions_along`] ([`TensionPath`]).
//!
//! # Conventions
//!
//! - Torques are those that **hold** (or move) the arm, as Pinocchio's
//!   `computeGeneralizedGravity` and `rnea`: at rest `tau = dV/dq`, `V =
//!   -sum_b m_b g . c_b`. The torque gravity exerts is `-tau`.
//! - Axis torques are in DH-table order ([`Arm::dh_table`]); the torques on
//!   the active angles are `tau_active = C^T tau_axes` (eq. 1 and virtual
//!   work: an active angle drives one axis of every joint of its segment,
//!   the first axis of odd joints and the second of even ones for
//!   `theta_i1`).
//! - Cables pull: `-J_c^T t = tau` with `J_c = d l / d theta` the cable
//!   Jacobian ([`CableModel::cable_jacobian`]) and `t >= min_tension >= 0`.
//! - The gravity vector is in the world frame (default `(0, 0, -9.81)`).
//!
//! ```
//! use hyperarm::{Arm, CableModel, Payload};
//! use hyperarm::nalgebra::Vector3;
//! let arm = Arm::paper(); // default masses: a 50 x 2 mm aluminium tube per link
//! let theta = vec![[0.1, -0.05]; 5];
//! let payload = Payload::point(0.2, Vector3::new(0.0, 0.0, 0.02));
//! let tau = arm.gravity_torques(&theta, &payload).unwrap(); // (N, 2), N m
//! let cables = CableModel::default_for(&arm).unwrap();
//! let t = cables.cable_tensions(&theta, &payload, 5.0, f64::INFINITY).unwrap(); // (N, k), N
//! assert!(t.iter().all(|&x| x >= 5.0));
//! # let _ = tau;
//! ```
//!
//! [`Arm`]: crate::Arm
//! [`Arm::with_mass_model`]: crate::Arm::with_mass_model
//! [`Arm::with_segment_mass`]: crate::Arm::with_segment_mass
//! [`Arm::with_gravity`]: crate::Arm::with_gravity
//! [`Arm::gravity_torques`]: crate::Arm::gravity_torques
//! [`Arm::axis_gravity_torques`]: crate::Arm::axis_gravity_torques
//! [`Arm::potential_energy`]: crate::Arm::potential_energy
//! [`Arm::centre_of_mass`]: crate::Arm::centre_of_mass
//! [`Arm::inverse_dynamics`]: crate::Arm::inverse_dynamics
//! [`Arm::axis_inverse_dynamics`]: crate::Arm::axis_inverse_dynamics
//! [`Arm::dh_table`]: crate::Arm::dh_table
//! [`CableModel::cable_tensions`]: crate::CableModel::cable_tensions
//! [`CableModel::motor_torques`]: crate::CableModel::motor_torques
//! [`CableModel::cable_tensions_along`]: crate::CableModel::cable_tensions_along
//! [`CableModel::cable_jacobian`]: crate::CableModel::cable_jacobian

mod chain;
mod dynamics;
mod gravity;
pub mod mass;
mod path;
mod qp;
mod tensions;

pub use chain::StaticsWorkspace;
pub use mass::{
    LinkMass, MassModel, Payload, ALUMINIUM_DENSITY, DEFAULT_TUBE_RADIUS_PER_LINK,
    DEFAULT_TUBE_WALL_PER_LINK, MAX_COM_OFFSET, MAX_GRAVITY, MAX_MASS, STANDARD_GRAVITY,
};
pub use path::TensionPath;
pub use tensions::{Shortfall, TensionBound, TensionLimits, TensionWorkspace, DEFAULT_MIN_TENSION};
