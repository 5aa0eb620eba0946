//! The inverse of the cable model: the active angles whose cable lengths
//! best fit measured ones, for state estimation.

use super::model::{CableModel, JointRotations};
use crate::error::{check_finite, Error, Result};
use crate::math::lstsq::levenberg_marquardt;
use crate::math::trig::wrap_angle;

/// Default largest cable-length residual (m) [`CableModel::joint_angles_from_cables`]
/// accepts: 1 nm.
pub const DEFAULT_CABLE_TOLERANCE: f64 = 1e-9;

/// Options of [`CableModel::joint_angles_from_cables_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableSolveOptions {
    /// Largest accepted cable-length residual, `max |l(theta) - l_measured|`
    /// over all cables (m). Default [`DEFAULT_CABLE_TOLERANCE`] (1 nm): exact
    /// lengths only; raise it for measured, noisy lengths.
    pub tolerance: f64,
    /// Iteration bound of each Levenberg-Marquardt stage (per segment, then
    /// all segments together). Default 100.
    pub max_iterations: usize,
}

impl Default for CableSolveOptions {
    fn default() -> Self {
        CableSolveOptions {
            tolerance: DEFAULT_CABLE_TOLERANCE,
            max_iterations: 100,
        }
    }
}

/// Active joint angles fitted to cable lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct CableFit {
    /// The N active pairs `[theta_i1, theta_i2]` (rad), wrapped into (-pi, pi].
    pub theta: Vec<[f64; 2]>,
    /// Whether `theta` lies within the joint limits of eq. 28: lengths no
    /// pose of the arm produces can still be fitted, by angles beyond them
    /// ([`crate::Arm::check_limits`] names the first such angle).
    pub within_limits: bool,
    /// `max |l(theta) - l_measured|` over all cables (m).
    pub residual: f64,
    /// The same, per segment over its k cables (m).
    pub segment_residuals: Vec<f64>,
    /// Levenberg-Marquardt iterations spent, all stages.
    pub iterations: usize,
}

impl CableModel {
    /// The active joint angles from cable lengths (m, (N, k) row-major) with
    /// the default options: see [`CableModel::joint_angles_from_cables_with`].
    pub fn joint_angles_from_cables(&self, lengths: &[f64]) -> Result<CableFit> {
        self.joint_angles_from_cables_with(lengths, &CableSolveOptions::default())
    }

    /// The active joint angles whose cable lengths best fit `lengths` (m,
    /// (N, k) row-major, referenced like [`CableModel::cable_lengths`]) in the
    /// least-squares sense, for state estimation.
    ///
    /// Cables of segment i depend on segments `0..=i` only, so the angles are
    /// first solved segment by segment from the base outwards (2 unknowns from
    /// k >= 3 lengths, Levenberg-Marquardt with the analytic Jacobian, started
    /// at the straight pose), then polished by Levenberg-Marquardt on all 2N
    /// angles and all N k lengths together (the least-squares fit when the
    /// lengths are noisy). The straight-pose start finds the solution near
    /// the straight pose; [`CableFit::within_limits`] says whether the result
    /// lies within the joint limits.
    ///
    /// Errors: a wrong number of lengths ([`Error::ShapeMismatch`]), a
    /// non-finite one ([`Error::NonFinite`]), bad options, and lengths no
    /// configuration fits within `options.tolerance`
    /// ([`Error::InvalidParameter`] on `lengths[i]`, i the segment with the
    /// largest residual, with the residual).
    pub fn joint_angles_from_cables_with(
        &self,
        lengths: &[f64],
        options: &CableSolveOptions,
    ) -> Result<CableFit> {
        let (n, k, dof, nc) = (
            self.arm.segment_count(),
            self.routing.cables,
            self.arm.dof(),
            self.cable_count(),
        );
        if lengths.len() != nc {
            return Err(Error::shape(
                "lengths",
                format!("({n}, {k}) = {nc} cable lengths, row-major (N = {n}, k = {k})"),
                format!("{} values", lengths.len()),
            ));
        }
        check_finite("lengths", lengths)?;
        if !options.tolerance.is_finite() || options.tolerance <= 0.0 {
            return Err(Error::invalid(
                "options.tolerance",
                options.tolerance,
                "finite and > 0 m",
            ));
        }
        if options.max_iterations == 0 {
            return Err(Error::invalid("options.max_iterations", 0, ">= 1"));
        }
        let (mut theta, mut iterations) =
            self.fit_segment_by_segment(lengths, options.max_iterations);
        // stage 2: all segments together, from the stage-1 result; if that
        // leaves more than the tolerance, also from the straight pose (stage 1
        // amplifies a proximal length error into the distal segments), and
        // keep the better fit.
        let (mut x, cost, it) = self.fit_all(theta.as_flattened(), lengths, options.max_iterations);
        iterations += it;
        if cost.sqrt() > options.tolerance {
            let (x0, cost0, it) = self.fit_all(&vec![0.0; dof], lengths, options.max_iterations);
            iterations += it;
            if cost0 < cost {
                x = x0;
            }
        }
        for (t, xs) in theta.iter_mut().zip(x.chunks_exact(2)) {
            *t = [wrap_angle(xs[0]), wrap_angle(xs[1])];
        }
        let (residual, segment_residuals) =
            self.check_residuals(&theta, lengths, options.tolerance)?;
        Ok(CableFit {
            within_limits: self.arm.check_limits(&theta).is_ok(),
            theta,
            residual,
            segment_residuals,
            iterations,
        })
    }

    /// Stage 1 of the fit: segment by segment from the base outwards (the
    /// cables of segment i depend on segments `0..=i` only), two angles from
    /// k lengths each, from the straight pose. The angles and the iterations.
    fn fit_segment_by_segment(
        &self,
        lengths: &[f64],
        max_iterations: usize,
    ) -> (Vec<[f64; 2]>, usize) {
        let (n, k) = (self.arm.segment_count(), self.routing.cables);
        let mut theta = vec![[0.0; 2]; n];
        let mut iterations = 0;
        let mut known = vec![0.0; k];
        let mut solved: Vec<JointRotations> = Vec::with_capacity(n);
        for (i, ti) in theta.iter_mut().enumerate() {
            for (m, kn) in known.iter_mut().enumerate() {
                let c = i * k + m;
                *kn = self.constant[i];
                for (s, rot) in solved.iter().enumerate() {
                    *kn += self.segment_pieces(s, rot, c).0;
                }
            }
            let mut x = [0.0; 2];
            let (it, _) = levenberg_marquardt(&mut x, k, max_iterations, |x, r, j| {
                let rot = JointRotations::new([x[0], x[1]]);
                for m in 0..k {
                    let c = i * k + m;
                    let (p, g) = self.own_piece(i, &rot, c);
                    r[m] = known[m] + p - lengths[c];
                    j[2 * m] = g[0];
                    j[2 * m + 1] = g[1];
                }
            });
            iterations += it;
            *ti = x;
            solved.push(JointRotations::new(x));
        }
        (theta, iterations)
    }

    /// The largest cable-length residual of `theta` against `lengths` and
    /// the largest per segment.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] on `lengths[i]` when the residual of
    /// segment i, the worst, is above `tolerance`.
    fn check_residuals(
        &self,
        theta: &[[f64; 2]],
        lengths: &[f64],
        tolerance: f64,
    ) -> Result<(f64, Vec<f64>)> {
        let k = self.routing.cables;
        let mut fitted = vec![0.0; self.cable_count()];
        self.cable_lengths_into(theta, &mut fitted);
        let segment_residuals: Vec<f64> = fitted
            .chunks_exact(k)
            .zip(lengths.chunks_exact(k))
            .map(|(f, m)| {
                f.iter()
                    .zip(m)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let (worst, residual) = segment_residuals
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0), |acc, (i, r)| if r > acc.1 { (i, r) } else { acc });
        if residual.is_nan() || residual > tolerance {
            return Err(Error::invalid(
                format!("lengths[{worst}]"),
                format!(
                    "{:?} m",
                    &lengths[worst * k..(worst + 1) * k]
                ),
                format!(
                    "consistent with the cable routing: the least-squares fit leaves a residual of {residual:.3e} m on the cables of segment {worst} (0-based), above the tolerance {:e} m",
                    tolerance
                ),
            ));
        }
        Ok((residual, segment_residuals))
    }

    /// Levenberg-Marquardt on all 2N angles and all N k lengths from `x0`:
    /// the angles, the final sum of squared residuals and the iterations.
    fn fit_all(
        &self,
        x0: &[f64],
        lengths: &[f64],
        max_iterations: usize,
    ) -> (Vec<f64>, f64, usize) {
        let nc = self.cable_count();
        let mut x = x0.to_vec();
        let mut th = vec![[0.0; 2]; self.arm.segment_count()];
        let (it, cost) = levenberg_marquardt(&mut x, nc, max_iterations, |x, r, j| {
            for (t, xs) in th.iter_mut().zip(x.chunks_exact(2)) {
                *t = [xs[0], xs[1]];
            }
            self.cable_lengths_and_jacobian_into(&th, r, j);
            for (rc, lc) in r.iter_mut().zip(lengths) {
                *rc -= lc;
            }
        });
        (x, cost, it)
    }
}
