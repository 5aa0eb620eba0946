//! Cable space: drive-cable lengths, their Jacobian, motor commands and the
//! inverse (active joint angles from measured cable lengths).
//!
//! The paper stops at joint angles (eq. 24); a cable-driven arm is commanded
//! in cable displacements. This module is the model of that last step. It is
//! **not** from the paper: the routing below is a documented default of this
//! library, every part of it configurable through [`CableRouting`]. See
//! `docs/cables.md` for a drawing.
//!
//! # Routing
//!
//! - Segment i (0-based) is driven by `k` cables ([`CableRouting::cables`],
//!   default 3, any `k >= 3`), cable m in a hole at angle
//!   `phi_im = offset_i + 2 pi m / k` about the arm axis (from the x-axis of
//!   the local frame towards its y-axis) and radius `r_i`.
//! - Every cable runs from the base, straight along the arm, through the
//!   holes of every universal joint of segments `0..i` (all their joints,
//!   active and passive), and ends on the distal disk of the **first**
//!   (active) joint of segment i. Its hole has the same angle and radius in
//!   every disk it passes (the proximal disks carry holes for the cables of
//!   all distal segments).
//! - Every universal joint has two disks: one on the proximal link at `h1`
//!   before the joint centre and one on the distal link at `h2` after it
//!   (`h1`, `h2` of the joint's segment). The joint centre is the origin of
//!   the frame before the joint's rotation (the end of the previous link).
//!
//! # Lengths
//!
//! Across a joint with rotation `R` (`Ry(theta_1) Rx(theta_2)` for odd joints,
//! `Rx(theta_2) Ry(theta_1)` for even ones, eq. 1) the cable is straight from
//! the lower-disk hole `a = [r cos phi, r sin phi, -h1]` to the upper-disk hole
//! `b = [r cos phi, r sin phi, h2]`, both in the joint's local frame, so the
//! piece is `|R b - a|` (docs/cables.md); between two joints it runs
//! parallel to the rigid link, a constant `L - h2 - h1'`. A cable's length is
//! the sum, measured from the lower disk of the arm's first joint (`h1` of
//! segment 0 below the base frame) to its termination. At the straight pose
//! the cable of segment i is `h1_0 + sum_{s < i} n_s L_s + h2_i` long (its rest
//! length). A piece depends only on its own joint's rotation, so a cable of
//! segment i depends on the angles of segments `0..=i` only.
//!
//! # Shapes
//!
//! Cable quantities are flat, row-major `(N, k)`: entry `i * k + m` is cable m
//! of segment i. The cable Jacobian is flat, row-major `(N k, 2N)`, columns
//! `d/d theta_i1, d/d theta_i2` per segment as in [`crate::Arm::joint_jacobian`].
//!
//! ```
//! use hyperarm::{Arm, CableModel};
//! let arm = Arm::paper();
//! let cables = CableModel::default_for(&arm).unwrap(); // 3 cables per segment
//! let theta = vec![[0.1, -0.05]; 5];
//! let lengths = cables.cable_lengths(&theta).unwrap(); // 15 lengths (m)
//! let fit = cables.joint_angles_from_cables(&lengths).unwrap();
//! assert!((fit.theta[3][1] - theta[3][1]).abs() < 1e-10);
//! ```

mod fit;
mod model;
mod routing;

pub use fit::{CableFit, CableSolveOptions, DEFAULT_CABLE_TOLERANCE};
pub use model::{CableModel, CableState};
pub use routing::{
    CableRouting, SegmentRouting, DEFAULT_CABLES, DEFAULT_DISK_OFFSET_PER_LINK,
    DEFAULT_DRUM_RADIUS, DEFAULT_HOLE_RADIUS_PER_LINK, MAX_CABLES, MAX_RADIUS, MIN_DRUM_RADIUS,
    MIN_HOLE_RADIUS_PER_LINK,
};
