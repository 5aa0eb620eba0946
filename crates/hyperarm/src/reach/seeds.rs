//! Where the attempts of a solve start: a table of poses spread over the
//! joint box by a low-discrepancy sequence, with their end frames, from
//! which the ones nearest the target are picked, then further points of the
//! same sequence.
//!
//! The sequence is the Kronecker sequence of Roberts ("R_d"): point k of
//! the 2N-dimensional unit cube is `frac(1/2 + k a)`, `a_i = phi^-i` with
//! `phi` the positive root of `x^(2N+1) = x + 1` (the golden ratio for one
//! dimension); point 0 is the centre of the box (the straight arm for
//! symmetric limits). It fills the box evenly in any dimension, with no
//! random generator, so a solve is reproducible.

use super::target::{IkTarget, Orientation};
use crate::arm::model::Arm;

/// How many of the nearest table poses a solve tries before it goes on
/// with the sequence.
pub(crate) const NEAREST: usize = 8;

/// The end of a table pose: position, z-axis and x-axis (world frame).
#[derive(Debug, Clone, Copy)]
struct End {
    p: [f64; 3],
    z: [f64; 3],
    x: [f64; 3],
}

/// The seed table of one arm.
#[derive(Debug, Clone)]
pub(crate) struct SeedTable {
    segments: usize,
    lower: Vec<f64>,
    width: Vec<f64>,
    /// The increments `a_i` of the sequence.
    step: Vec<f64>,
    /// `count` poses of N pairs each.
    theta: Vec<[f64; 2]>,
    ends: Vec<End>,
}

/// The positive root of `x^(d+1) = x + 1` by Newton's method from 2.
fn generalised_golden_ratio(d: usize) -> f64 {
    let e = (d + 1) as f64;
    let mut x: f64 = 2.0;
    for _ in 0..200 {
        let f = x.powf(e) - x - 1.0;
        let df = e * x.powf(e - 1.0) - 1.0;
        let next = x - f / df;
        if (next - x).abs() <= 1e-16 * x {
            return next;
        }
        x = next;
    }
    x
}

impl SeedTable {
    /// The table of `count` poses of `arm` (points 0..count of the
    /// sequence) and their end frames by the full chain.
    pub(crate) fn new(arm: &Arm, count: usize) -> Self {
        let dof = arm.dof();
        let phi = generalised_golden_ratio(dof);
        let mut step = Vec::with_capacity(dof);
        let mut a = 1.0;
        for _ in 0..dof {
            a /= phi;
            step.push(a);
        }
        let lower: Vec<f64> = arm.segments().iter().flat_map(|s| s.limits.lower).collect();
        let width: Vec<f64> = arm
            .segments()
            .iter()
            .flat_map(|s| [0, 1].map(|k| s.limits.upper[k] - s.limits.lower[k]))
            .collect();
        let n = arm.segment_count();
        let mut table = SeedTable {
            segments: n,
            lower,
            width,
            step,
            theta: vec![[0.0; 2]; count * n],
            ends: Vec::with_capacity(count),
        };
        let mut theta = vec![[0.0; 2]; n];
        for k in 0..count {
            table.sequence_into(k as u64, &mut theta);
            table.theta[k * n..(k + 1) * n].copy_from_slice(&theta);
            let f = arm.fk_joints_unchecked(&theta);
            let col = |c: usize| [0, 1, 2].map(|r| f.rotation[(r, c)]);
            table.ends.push(End {
                p: f.translation.into(),
                z: col(2),
                x: col(0),
            });
        }
        table
    }

    /// The number of table poses.
    pub(crate) fn len(&self) -> usize {
        self.ends.len()
    }

    /// Table pose `k` (N pairs).
    pub(crate) fn pose(&self, k: usize) -> &[[f64; 2]] {
        &self.theta[k * self.segments..(k + 1) * self.segments]
    }

    /// Point `k` of the sequence, in the joint box, into `theta`.
    pub(crate) fn sequence_into(&self, k: u64, theta: &mut [[f64; 2]]) {
        let kf = k as f64;
        for (i, t) in theta.as_flattened_mut().iter_mut().enumerate() {
            let u = (0.5 + kf * self.step[i]).fract();
            *t = self.lower[i] + self.width[i] * u;
        }
    }

    /// The table poses nearest `target` into `out`, nearest first: by the
    /// distance `|p - p_t|^2 + s^2 |z - a_t|^2` (pointing, 5 rows), with
    /// `+ s^2 |x - x_t|^2` for a pose (6 rows), `|p - p_t|^2` alone for 3
    /// rows; `s` (m/rad) weighs the chord between two unit axes, about
    /// their angle when it is small.
    pub(crate) fn nearest(&self, target: &IkTarget, rows: usize, s: f64, out: &mut Nearest) {
        let pt: [f64; 3] = (*target.position()).into();
        let zero = [0.0; 3];
        let (zt, xt, wz, wx) = match (rows, target.orientation()) {
            (5, Orientation::Direction(a)) => ((*a).into(), zero, s * s, 0.0),
            (6, Orientation::Rotation(r)) => {
                let col = |c: usize| [0, 1, 2].map(|k| r[(k, c)]);
                (col(2), col(0), s * s, s * s)
            }
            _ => (zero, zero, 0.0, 0.0),
        };
        let d2 = |a: &[f64; 3], b: &[f64; 3]| {
            (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
        };
        out.len = 0;
        for (k, e) in self.ends.iter().enumerate() {
            let mut d = d2(&e.p, &pt);
            if wz > 0.0 {
                d += wz * d2(&e.z, &zt);
            }
            if wx > 0.0 {
                d += wx * d2(&e.x, &xt);
            }
            out.offer(k, d);
        }
    }
}

/// The indices of the nearest table poses, nearest first (at most
/// [`NEAREST`]; no allocation).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Nearest {
    index: [usize; NEAREST],
    distance: [f64; NEAREST],
    len: usize,
}

impl Nearest {
    pub(crate) fn new() -> Self {
        Nearest {
            index: [0; NEAREST],
            distance: [f64::INFINITY; NEAREST],
            len: 0,
        }
    }

    /// Keeps pose `k` at distance `d` if it is among the nearest so far
    /// (ties: the lower index first).
    fn offer(&mut self, k: usize, d: f64) {
        if self.len == NEAREST && d >= self.distance[NEAREST - 1] {
            return;
        }
        let mut i = self.len.min(NEAREST - 1);
        while i > 0 && self.distance[i - 1] > d {
            self.distance[i] = self.distance[i - 1];
            self.index[i] = self.index[i - 1];
            i -= 1;
        }
        self.distance[i] = d;
        self.index[i] = k;
        self.len = (self.len + 1).min(NEAREST);
    }

    /// The kept indices, nearest first.
    pub(crate) fn indices(&self) -> &[usize] {
        &self.index[..self.len]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_golden_ratio_of_one_dimension_is_the_golden_ratio() {
        let g = generalised_golden_ratio(1);
        assert!((g - (1.0 + 5f64.sqrt()) / 2.0).abs() < 1e-14, "{g}");
        let g2 = generalised_golden_ratio(2);
        assert!((g2.powi(3) - g2 - 1.0).abs() < 1e-14, "{g2}");
    }

    #[test]
    fn nearest_keeps_the_smallest_in_order() {
        let mut n = Nearest::new();
        let d = [5.0, 3.0, 9.0, 1.0, 3.0, 7.0, 0.5, 8.0, 2.0, 6.0, 4.0];
        for (k, v) in d.iter().enumerate() {
            n.offer(k, *v);
        }
        // sorted: 0.5(6) 1(3) 2(8) 3(1) 3(4) 4(10) 5(0) 6(9)
        assert_eq!(n.indices(), &[6, 3, 8, 1, 4, 10, 0, 9]);
    }

    #[test]
    fn the_sequence_starts_at_the_centre_and_stays_in_the_box() {
        let arm = Arm::paper();
        let t = SeedTable::new(&arm, 64);
        assert!(t.pose(0).iter().flatten().all(|v| v.abs() < 1e-15));
        let lim = 15f64.to_radians();
        for k in 0..64 {
            assert!(t.pose(k).iter().flatten().all(|v| v.abs() <= lim));
        }
        // every coordinate's values over the table spread over the box:
        // the largest gap between sorted values is small
        for i in 0..arm.dof() {
            let mut v: Vec<f64> = (0..64).map(|k| t.pose(k).as_flattened()[i]).collect();
            v.sort_by(f64::total_cmp);
            let gap = v.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
            assert!(gap < 0.1 * 2.0 * lim, "coordinate {i}: gap {gap}");
        }
    }
}
