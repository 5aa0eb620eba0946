//! The numerics the kinematics and the solvers share: SIMD lanes, the
//! trigonometric kernels, and small dense solvers.
//!
//! - [`simd`]: the kernels' number type, one `f64` or four (AVX2) or eight
//!   (AVX-512) lanes, bit for bit the scalar numbers, and the run-time
//!   dispatch to the widest one the CPU has.
//! - [`trig`]: sine and cosine with one argument reduction, arctangent,
//!   angle wrapping.
//! - `linalg`: the Gram matrix, `L D L^T` and eigen-decomposition solves of
//!   the rate equations (eq. 18) and the null-space projection.
//! - `lstsq`: Levenberg-Marquardt for the cable fit.

pub(crate) mod linalg;
pub(crate) mod lstsq;
pub mod simd;
pub mod trig;
