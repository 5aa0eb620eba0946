//! Statics and dynamics: the mass model, gravity and payload torques,
//! inverse dynamics and cable tensions, each against a reference written
//! here on top of the existing kinematics.

mod dynamics;
mod gravity;
mod mass;
mod reference;
mod tensions;
mod tracking;
