//! The task of a step and its rates: the task columns and the desired end
//! velocity `K_p [dp; dO]` (eqs. 13-17), and the rates that resolve it
//! (eq. 18) by the solver of [`RateSolver`].

use super::options::{Gains, RateSolver, TaskRows};
use crate::frame::{perpendicular_axis, Frame};
use crate::math::linalg::{eig_solve5, eig_solve6, gram, ldl_solve, rates_of};
use crate::math::simd::fused_fn;
use crate::paths::Node;
use nalgebra::Vector3;

/// The task columns of a step and the rates solved from them; every buffer
/// has one entry per coordinate (2N).
#[derive(Debug, Clone)]
pub(crate) struct TaskRates {
    /// The Jacobian columns in the task's rows (5 or 6 used).
    pub(crate) task_cols: Vec<[f64; 6]>,
    /// The task columns projected into the null space of constraints.
    pub(crate) projected_cols: Vec<[f64; 6]>,
    /// Whether each coordinate takes part in the solve (false: saturated).
    pub(crate) free: Vec<bool>,
    /// The rates (rad/s).
    pub(crate) rate: Vec<f64>,
}

impl TaskRates {
    /// Buffers for `dof` coordinates.
    pub(crate) fn new(dof: usize) -> Self {
        TaskRates {
            task_cols: vec![[0.0; 6]; dof],
            projected_cols: vec![[0.0; 6]; dof],
            free: vec![true; dof],
            rate: vec![0.0; dof],
        }
    }

    /// Fills the task columns from the Jacobian columns `cols` at `frame`
    /// and returns the desired task velocity `K_p [dp; dO]` (eqs. 13-16) in
    /// the task's rows; `d_o` is the direction deviation of eq. 15 at `frame`.
    #[inline(always)]
    pub(crate) fn load(
        &mut self,
        rows: TaskRows,
        (cols, frame, d_o): (&[[f64; 6]], &Frame, &Vector3<f64>),
        target: &Node,
        gains: &Gains,
    ) -> [f64; 6] {
        let a_e = frame.z_axis();
        let dp = (target.position - frame.translation) * gains.position;
        let d_o = d_o * gains.direction;
        let mut e = [dp[0], dp[1], dp[2], d_o[0], d_o[1], d_o[2]];
        match rows {
            TaskRows::Full => self.task_cols.copy_from_slice(cols),
            TaskRows::Pointing => {
                let b1 = perpendicular_axis(&a_e);
                let b2 = a_e.cross(&b1);
                for (t, c) in self.task_cols.iter_mut().zip(cols) {
                    let w = Vector3::new(c[3], c[4], c[5]);
                    *t = [c[0], c[1], c[2], b1.dot(&w), b2.dot(&w), 0.0];
                }
                e[3] = b1.dot(&d_o);
                e[4] = b2.dot(&d_o);
                e[5] = 0.0;
            }
        }
        e
    }
}

/// `solve_gram5` / `solve_gram6`: `y` of `(A + damping) y = e` from `A`, the
/// task velocity and the solver.
pub(crate) type GramSolve<const M: usize> = fn(&[[f64; M]; M], &[f64; 6], &RateSolver) -> [f64; M];

/// `$name`: the rates `rate_k = tcol_k . y` of `(A + damping) y = e` for the
/// task columns `tcols` (first `$m` rows; columns with `free[k] == false`
/// left out, their rate 0), `A` the [`gram`] of the free columns; `$gname`:
/// `y` from `A` for the solver of eq. 18.
macro_rules! solve_rates {
    ($name:ident, $gname:ident, $ename:ident, $m:expr) => {
        fused_fn! {
            pub(crate) fn $name(
                tcols: &[[f64; 6]],
                free: &[bool],
                e: &[f64; 6],
                solver: &RateSolver,
                rate: &mut [f64],
            ) {
                let y = $gname(&gram::<$m>(tcols, free), e, solver);
                rates_of(&y, tcols, free, rate);
            }
        }

        #[inline(always)]
        pub(crate) fn $gname(g: &[[f64; $m]; $m], e: &[f64; 6], solver: &RateSolver) -> [f64; $m] {
            match *solver {
                RateSolver::PseudoInverse => $ename(g, e, None),
                RateSolver::DampedLeastSquares { damping } => {
                    ldl_solve::<$m>(g, damping * damping, e).unwrap_or_else(|| $ename(g, e, None))
                }
                RateSolver::AdaptiveDamping {
                    max_damping,
                    threshold,
                } => $ename(g, e, Some((max_damping, threshold))),
            }
        }
    };
}

solve_rates!(solve_rates5, solve_gram5, eig_solve5, 5);
solve_rates!(solve_rates6, solve_gram6, eig_solve6, 6);

/// [`solve_rates5`] or [`solve_rates6`] for the task's rows.
pub(crate) fn solve_rates(
    rows: TaskRows,
    tcols: &[[f64; 6]],
    free: &[bool],
    e: &[f64; 6],
    solver: &RateSolver,
    rate: &mut [f64],
) {
    match rows {
        TaskRows::Pointing => solve_rates5(tcols, free, e, solver, rate),
        TaskRows::Full => solve_rates6(tcols, free, e, solver, rate),
    }
}
