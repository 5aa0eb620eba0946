//! The tension problem of one segment: its k cables balance a torque on its
//! two active angles,
//!
//! ```text
//! minimise 1/2 |t|^2  subject to  sum_m a_m t_m = b,  lo <= t_m <= hi,
//! ```
//!
//! with `a_m` the row of cable m in the segment's own 2-column block of the
//! cable Jacobian (m/rad), `b` the torque to balance (N m), `t` in N.
//! Feasibility is decided exactly, in closed form, from the support function
//! of the zonotope `{A^T t : lo <= t <= hi}` (its edges are parallel to the
//! generators `a_m`, so their normals are the only directions to check); the
//! least-norm tensions of three cables (the default routing) are found in
//! closed form on the line of balancing tensions ([`least_norm_3`]); for
//! more cables by Newton's method on the two-variable dual (`t = clamp(A
//! lambda, lo, hi)`), which ends once it has the active set ([`least_norm`]).

/// Why one segment's problem has no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Failure {
    /// Even with every cable at least `lo`, the smallest possible largest
    /// tension is `required` (> `hi`), on cable `cable`.
    AboveMax { cable: usize, required: f64 },
    /// No tensions of at least `lo` balance the torque: cable `cable` would
    /// need the tension `required` (< `lo`; negative means pushing).
    BelowMin { cable: usize, required: f64 },
}

/// Most Newton steps on the dual.
const MAX_STEPS: usize = 100;
/// Most halvings of one step in the line search.
const MAX_HALVINGS: usize = 60;

#[inline(always)]
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Decides whether the problem has a solution; if not, says which bound a
/// cable would cross and what tension it would need.
///
/// For a unit normal `d` of an edge, `d . b` must not exceed the support
/// `sum_m max(lo d.a_m, hi d.a_m)`. With the largest tension `T` free, the
/// support is `lo sum_m d.a_m + (T - lo) P(d)`, `P(d) = sum_m (d.a_m)^+`, so
/// the smallest possible largest tension is `T* = lo + max_d (d.b - lo sum_m
/// d.a_m) / P(d)` over the normals with `P > 0`. A normal with `P = 0` (no
/// cable pulls along it) that `b` still points beyond cannot be met by
/// pulling at all: the cables against it would have to go down to
/// `-d.b / Q(d)`, `Q(d) = sum_m |d.a_m|`.
pub(crate) fn check(a: &[[f64; 2]], b: [f64; 2], lo: f64, hi: f64) -> Result<(), Failure> {
    let amax = a
        .iter()
        .map(|x| x[0].abs().max(x[1].abs()))
        .fold(0.0, f64::max);
    if amax == 0.0 {
        // no cable acts on the joint: only a zero torque is balanced
        if b[0] != 0.0 || b[1] != 0.0 {
            return Err(Failure::BelowMin {
                cable: 0,
                required: f64::NEG_INFINITY,
            });
        }
        return Ok(());
    }
    let tiny = 1e-12 * amax;
    let mut worst_max: Option<(f64, usize)> = None;
    let mut worst_min: Option<(f64, usize)> = None;
    for g in a {
        let norm = g[0].hypot(g[1]);
        if norm <= tiny {
            continue;
        }
        for sign in [1.0, -1.0] {
            let d = [-g[1] * sign / norm, g[0] * sign / norm];
            match edge(a, d, dot(d, b), lo, hi, tiny) {
                Some(Failure::BelowMin { cable, required })
                    if worst_min.is_none_or(|w| required < w.0) =>
                {
                    worst_min = Some((required, cable));
                }
                Some(Failure::AboveMax { cable, required })
                    if worst_max.is_none_or(|w| required > w.0) =>
                {
                    worst_max = Some((required, cable));
                }
                _ => {}
            }
        }
    }
    if let Some((required, cable)) = worst_min {
        return Err(Failure::BelowMin { cable, required });
    }
    if let Some((required, cable)) = worst_max {
        return Err(Failure::AboveMax { cable, required });
    }
    Ok(())
}

/// The check of [`check`] along one unit normal `d` (`db = d . b`): `None`
/// when `b` is within the support along `d`. Components `|d . a_m| <= tiny`
/// count as zero (the generator the normal is made from).
fn edge(a: &[[f64; 2]], d: [f64; 2], db: f64, lo: f64, hi: f64, tiny: f64) -> Option<Failure> {
    let (mut sum, mut pos, mut neg) = (0.0, 0.0, 0.0);
    // the cables pulling most along d and against it
    let (mut along, mut against) = ((0.0, 0), (0.0, 0));
    for (m, x) in a.iter().enumerate() {
        let da = dot(d, *x);
        if da.abs() <= tiny {
            continue;
        }
        sum += da;
        if da > 0.0 {
            pos += da;
            if da > along.0 {
                along = (da, m);
            }
        } else {
            neg -= da;
            if -da > against.0 {
                against = (-da, m);
            }
        }
    }
    let slack = |rhs: f64| 1e-12 * (db.abs() + rhs.abs() + lo.abs() * neg);
    if pos == 0.0 {
        // no cable pulls along d: those against it would have to go below lo
        let rhs = lo * sum;
        if db > rhs + slack(rhs) {
            let required = if neg > 0.0 {
                -db / neg
            } else {
                f64::NEG_INFINITY
            };
            return Some(Failure::BelowMin {
                cable: against.1,
                required,
            });
        }
        return None;
    }
    if hi.is_finite() {
        let rhs = lo * sum + (hi - lo) * pos;
        if db > rhs + slack(rhs) {
            return Some(Failure::AboveMax {
                cable: along.1,
                required: lo + (db - lo * sum) / pos,
            });
        }
    }
    None
}

/// How the closed form of three cables ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Line {
    /// `t` holds the least-norm tensions.
    Solved,
    /// No point of the line lies within the bounds, or the two columns of
    /// `A` are (nearly) parallel: decide with [`check`] and [`least_norm`].
    Undecided,
}

/// The least-norm tensions of three cables in closed form: the balancing
/// tensions form the line `t = t_p + s n`, `t_p = A (A^T A)^-1 b` the
/// least-norm solution without bounds and `n` the unit null vector of `A^T`
/// (the cross product of its two columns), orthogonal to `t_p`. So `|t|^2 =
/// |t_p|^2 + s^2`, and the bounds cut the line to an interval of `s`: the
/// answer is its point nearest 0. No iteration, no allocation.
pub(crate) fn least_norm_3(a: &[[f64; 2]], b: [f64; 2], lo: f64, hi: f64, t: &mut [f64]) -> Line {
    let (c0, c1) = ([a[0][0], a[1][0], a[2][0]], [a[0][1], a[1][1], a[2][1]]);
    let n = [
        c0[1] * c1[2] - c0[2] * c1[1],
        c0[2] * c1[0] - c0[0] * c1[2],
        c0[0] * c1[1] - c0[1] * c1[0],
    ];
    let g = [
        c0[0] * c0[0] + c0[1] * c0[1] + c0[2] * c0[2],
        c0[0] * c1[0] + c0[1] * c1[1] + c0[2] * c1[2],
        c1[0] * c1[0] + c1[1] * c1[1] + c1[2] * c1[2],
    ];
    // |c0 x c1|^2 = det(A^T A): small means the columns are (nearly) parallel
    let det = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if det.is_nan() || det <= 1e-20 * g[0] * g[2] {
        return Line::Undecided;
    }
    let l = [
        (g[2] * b[0] - g[1] * b[1]) / det,
        (g[0] * b[1] - g[1] * b[0]) / det,
    ];
    let norm = det.sqrt();
    let (mut s_lo, mut s_hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let tp: [f64; 3] = std::array::from_fn(|m| a[m][0] * l[0] + a[m][1] * l[1]);
    for (&p, &nm) in tp.iter().zip(&n) {
        let nm = nm / norm;
        if nm == 0.0 {
            if p < lo || p > hi {
                return Line::Undecided;
            }
            continue;
        }
        let (x, y) = ((lo - p) / nm, (hi - p) / nm);
        let (x, y) = if nm > 0.0 { (x, y) } else { (y, x) };
        s_lo = s_lo.max(x);
        s_hi = s_hi.min(y);
    }
    if s_lo.is_nan() || s_hi.is_nan() || s_lo > s_hi {
        return Line::Undecided;
    }
    let s = 0.0f64.clamp(s_lo, s_hi);
    let mut top = lo;
    for (tm, (p, nm)) in t.iter_mut().zip(tp.iter().zip(n)) {
        *tm = (p + s * nm / norm).clamp(lo, hi);
        top = top.max(*tm);
    }
    // a cable at a bound within round-off (of the distal loads, carried in
    // b) sits on it, as the dual's stopping rule leaves it
    let snap = 1e-12 * top;
    for tm in t.iter_mut() {
        if *tm - lo <= snap {
            *tm = lo;
        } else if hi - *tm <= snap {
            *tm = hi;
        }
    }
    Line::Solved
}

/// `Phi(x)`, the integral of `clamp(x, lo, hi)`: the dual's terms.
#[inline(always)]
fn phi(x: f64, lo: f64, hi: f64) -> f64 {
    if x <= lo {
        lo * x - 0.5 * lo * lo
    } else if x >= hi {
        hi * x - 0.5 * hi * hi
    } else {
        0.5 * x * x
    }
}

/// The dual `psi(lambda) = sum_m Phi(a_m . lambda) - b . lambda` (convex,
/// its gradient `A^T clamp(A lambda) - b`).
fn psi(a: &[[f64; 2]], b: [f64; 2], lo: f64, hi: f64, l: [f64; 2]) -> f64 {
    a.iter().map(|x| phi(dot(*x, l), lo, hi)).sum::<f64>() - dot(b, l)
}

/// Solves `H x = r` for the symmetric 2x2 `H = [[h00, h01], [h01, h11]]`,
/// regularised by `mu` when (nearly) singular.
#[inline(always)]
fn solve2(h: [f64; 3], r: [f64; 2], mu: f64) -> [f64; 2] {
    let (mut h00, h01, mut h11) = (h[0], h[1], h[2]);
    let mut det = h00 * h11 - h01 * h01;
    if det <= 1e-12 * (h00 + h11) * (h00 + h11) {
        h00 += mu;
        h11 += mu;
        det = h00 * h11 - h01 * h01;
    }
    [
        (h11 * r[0] - h01 * r[1]) / det,
        (h00 * r[1] - h01 * r[0]) / det,
    ]
}

/// The least-norm tensions of a feasible problem ([`check`] passed) into
/// `t`; `false` if Newton's method did not settle (a problem on the very
/// edge of feasibility), `t` then holds its last iterate.
///
/// Each step solves `H dl = -F` with `H = sum_free a_m a_m^T` (the cables
/// strictly between their bounds) and `F = A^T t - b`, then halves it until
/// the dual decreases (Armijo).
pub(crate) fn least_norm(a: &[[f64; 2]], b: [f64; 2], lo: f64, hi: f64, t: &mut [f64]) -> bool {
    let mut gram = [0.0; 3];
    for x in a {
        gram[0] += x[0] * x[0];
        gram[1] += x[0] * x[1];
        gram[2] += x[1] * x[1];
    }
    let mu = 1e-9 * (gram[0] + gram[2]);
    // start: the least-norm tensions with no bounds, A (A^T A)^-1 b
    let mut l = solve2(gram, b, mu);
    let bscale = b[0].abs().max(b[1].abs());
    for _ in 0..MAX_STEPS {
        let mut f = [-b[0], -b[1]];
        let mut h = [0.0; 3];
        let mut scale = bscale;
        for (x, tm) in a.iter().zip(t.iter_mut()) {
            let y = dot(*x, l);
            *tm = y.clamp(lo, hi);
            f[0] += x[0] * *tm;
            f[1] += x[1] * *tm;
            scale = scale.max(x[0].abs().max(x[1].abs()) * tm.abs());
            if y > lo && y < hi {
                h[0] += x[0] * x[0];
                h[1] += x[0] * x[1];
                h[2] += x[1] * x[1];
            }
        }
        if f[0].abs().max(f[1].abs()) <= 1e-12 * scale {
            return true;
        }
        let step = solve2(h, [-f[0], -f[1]], mu);
        let slope = dot(f, step);
        let base = psi(a, b, lo, hi, l);
        let mut s = 1.0;
        for _ in 0..MAX_HALVINGS {
            let trial = [l[0] + s * step[0], l[1] + s * step[1]];
            if psi(a, b, lo, hi, trial) <= base + 1e-4 * s * slope {
                break;
            }
            s *= 0.5;
        }
        l = [l[0] + s * step[0], l[1] + s * step[1]];
    }
    false
}
