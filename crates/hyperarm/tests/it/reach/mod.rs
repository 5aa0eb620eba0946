//! Reach: inverse kinematics (solve rates, failure reasons, determinism,
//! bad input) and the workspace map (soundness, dexterity, slices, files).

mod failures;
mod solve;
mod workspace;
