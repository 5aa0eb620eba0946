//! The C2 time law through a time-optimal profile: the profile's path
//! acceleration `u = sddot` is constant on every grid interval and jumps at
//! the grid points; here it is blended locally, in the state `x = sdot^2`,
//! so that `sddot` is continuous while the law stays on the profile
//! everywhere else.
//!
//! Around a grid point `s_k` where the profile moves (`x_k > 0`), over
//! `[s_k - w, s_k + w]` with `w` = [`BLEND_FRACTION`] of the shorter
//! neighbouring grid interval, `u(s)` runs linearly from `u_{k-1}` to
//! `u_k`, so `x(s) = x_k - 2 u_{k-1} w + 2 u_{k-1} r + (u_k - u_{k-1}) r^2 /
//! (2 w)` (`r = s - s_k + w`): `x` and `x' = 2 u` are continuous, and at
//! both ends of the window `x` is the profile's (the window changes `x`
//! only inside, by at most `|u_k - u_{k-1}| w / 2`, at `s_k`). Between the
//! windows `u` is the profile's constant, so the law is the profile there
//! exactly. The time across a window half is `int ds / sqrt(x(s))`
//! (Gauss-Legendre, 5 points; `x` is positive and smooth there).
//!
//! At a grid point at rest (`x_k = 0`: the ends, and every node with
//! stops) `sddot` must be 0 as well: over the first (last) `w` of the
//! neighbouring interval the law is the quintic from rest, zero
//! acceleration, to the profile's state `sdot = sqrt(2 |u| w)`,
//! `sddot = u`, taking [`REST_STRETCH`] times the time the constant
//! acceleration takes; its peak acceleration is then 1.05 `|u|` (the
//! repair of [`super::optimal`] lowers the limits of that interval by the
//! excess).
//!
//! The law's knots are the window ends and every grid point, so each
//! interval of the law lies within one grid interval or one window; the
//! grid points whose limits govern it come with the law (for the repair).

use super::timelaw::TimeLaw;
use super::topp::ToppProfile;

/// The half-width of a blend window as a fraction of the shorter grid
/// interval beside its grid point (windows never overlap: at most half of
/// an interval is blended).
pub const BLEND_FRACTION: f64 = 0.25;

/// The quintic from (or to) rest takes this many times the time of the
/// constant acceleration over the same distance (its peak acceleration is
/// then 1.05 times that constant, the least over the stretch).
pub const REST_STRETCH: f64 = 1.2;

/// Gauss-Legendre nodes and weights on `[0, 1]`, 5 points.
const GAUSS: [(f64, f64); 5] = [
    (0.046_910_077_030_668, 0.118_463_442_528_095),
    (0.230_765_344_947_158, 0.239_314_335_249_683),
    (0.5, 0.284_444_444_444_444),
    (0.769_234_655_052_842, 0.239_314_335_249_683),
    (0.953_089_922_969_332, 0.118_463_442_528_095),
];

/// A C2 law through a profile, and per interval of the law the first and
/// last grid point whose limits govern its samples.
#[derive(Debug, Clone)]
pub(crate) struct Blended {
    pub(crate) law: TimeLaw,
    pub(crate) governed_by: Vec<[usize; 2]>,
}

/// The knots being laid, and the grid points of each interval between.
struct Knots {
    knots: Vec<[f64; 4]>,
    governed_by: Vec<[usize; 2]>,
}

impl Knots {
    fn last(&self) -> [f64; 4] {
        self.knots[self.knots.len() - 1]
    }

    /// A knot `dt` after the last, governed by grid points `g`.
    fn push(&mut self, dt: f64, s: f64, v: f64, a: f64, g: [usize; 2]) {
        let t = self.last()[0] + dt;
        self.knots.push([t, s, v, a]);
        self.governed_by.push(g);
    }

    /// A knot at the end of a constant-acceleration piece from the last.
    fn constant(&mut self, s: f64, v: f64, a: f64, g: [usize; 2]) {
        let [_, s0, v0, _] = self.last();
        self.push(2.0 * (s - s0) / (v0 + v), s, v, a, g);
    }
}

/// The blended law through `p` on `grid` (the profile's grid).
pub(crate) fn law(grid: &[f64], p: &ToppProfile) -> Blended {
    let n = grid.len();
    let mut k = Knots {
        knots: vec![[0.0, grid[0], 0.0, 0.0]],
        governed_by: Vec::new(),
    };
    for i in 0..n {
        let rest = p.x[i] <= 0.0 || i == 0 || i == n - 1;
        if rest {
            at_rest(&mut k, grid, p, i);
        } else {
            blend(&mut k, grid, p, i);
        }
    }
    Blended {
        law: TimeLaw::new(&k.knots),
        governed_by: k.governed_by,
    }
}

/// The pieces into and out of rest at grid point `i`.
fn at_rest(k: &mut Knots, grid: &[f64], p: &ToppProfile, i: usize) {
    let n = grid.len();
    if i > 0 {
        // constant deceleration up to w before, then the quintic to rest
        let (u, w) = (p.u[i - 1], BLEND_FRACTION * (grid[i] - grid[i - 1]));
        let v = (-2.0 * u * w).max(0.0).sqrt();
        k.constant(grid[i] - w, v, u, [i - 1, i]);
        k.push(rest_time(v, u), grid[i], 0.0, 0.0, [i - 1, i]);
    }
    if i + 1 < n {
        let (u, w) = (p.u[i], BLEND_FRACTION * (grid[i + 1] - grid[i]));
        let v = (2.0 * u * w).max(0.0).sqrt();
        k.push(rest_time(v, u), grid[i] + w, v, u, [i, i + 1]);
    }
}

/// The time of the quintic between rest and the speed `v` at the
/// acceleration `u` (0 for a zero speed: the profile does not move).
fn rest_time(v: f64, u: f64) -> f64 {
    if v > 0.0 && u != 0.0 {
        REST_STRETCH * v / u.abs()
    } else {
        0.0
    }
}

/// The blend window around the moving grid point `i`: the constant piece
/// up to it, its two halves.
fn blend(k: &mut Knots, grid: &[f64], p: &ToppProfile, i: usize) {
    let (u0, u1) = (p.u[i - 1], p.u[i]);
    let w = BLEND_FRACTION * (grid[i] - grid[i - 1]).min(grid[i + 1] - grid[i]);
    let du = u1 - u0;
    let x_left = p.x[i] - 2.0 * u0 * w;
    // x at r = s - (s_i - w) in [0, 2w]
    let x = |r: f64| (x_left + 2.0 * u0 * r + du * r * r / (2.0 * w)).max(0.0);
    let time = |r0: f64| {
        GAUSS
            .iter()
            .map(|(q, c)| c * w / x(r0 + q * w).sqrt())
            .sum::<f64>()
    };
    k.constant(grid[i] - w, x(0.0).sqrt(), u0, [i - 1, i]);
    k.push(time(0.0), grid[i], x(w).sqrt(), 0.5 * (u0 + u1), [i, i]);
    k.push(time(w), grid[i] + w, x(2.0 * w).sqrt(), u1, [i, i]);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trapezoid: accelerate, cruise, brake; the blended law ends where
    /// the profile does, at rest, with a continuous acceleration within
    /// 1.05 of the profile's.
    #[test]
    fn a_trapezoid_is_blended_locally() {
        let grid: Vec<f64> = (0..=10).map(|i| i as f64 * 0.1).collect();
        let mut u = vec![0.0; 10];
        u[..3].fill(1.0);
        u[7..].fill(-1.0);
        let mut x = vec![0.0; 11];
        for i in 0..10 {
            x[i + 1] = x[i] + 2.0 * 0.1 * u[i];
        }
        let p = ToppProfile {
            controllable: x.clone(),
            x,
            u,
        };
        let b = law(&grid, &p);
        assert_eq!(b.governed_by.len(), b.law.knot_times().len() - 1);
        let d = b.law.duration();
        let (mut peak, mut last) = (0.0f64, 0.0);
        for j in 0..=10_000 {
            let [s, v, a] = b.law.eval(d * j as f64 / 10_000.0);
            assert!(v >= -1e-12 && s <= 1.0 + 1e-12);
            assert!((a - last).abs() < 0.01, "{a} {last}");
            peak = peak.max(a.abs());
            last = a;
        }
        assert!(peak <= 1.051, "{peak}");
        assert_eq!(b.law.eval(d), [1.0, 0.0, 0.0]);
        // the trapezoid: ramps to the speed sqrt(0.6) at 1, a cruise of 0.4
        let v = 0.6f64.sqrt();
        let trapezoid = 2.0 * v + 0.4 / v;
        assert!(d > trapezoid && d < 1.05 * trapezoid, "{d} {trapezoid}");
    }
}
