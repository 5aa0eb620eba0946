//! Nonlinear least squares for the cable fit: Levenberg-Marquardt over a
//! small dense Cholesky solve, on caller-sized buffers.

/// Levenberg-Marquardt (Marquardt's diagonal scaling) minimising `|r(x)|^2`,
/// `eval(x, r, J)` filling the `rows` residuals and their Jacobian (row-major,
/// `rows x x.len()`). Stops on a negligible step, a step that lowers the cost
/// by less than 1e-8 of it, a stall or `max_iterations`; returns the
/// iterations spent and the final `|r|^2`.
pub(crate) fn levenberg_marquardt<F>(
    x: &mut [f64],
    rows: usize,
    max_iterations: usize,
    mut eval: F,
) -> (usize, f64)
where
    F: FnMut(&[f64], &mut [f64], &mut [f64]),
{
    let n = x.len();
    let sq = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>();
    let (mut r, mut j) = (vec![0.0; rows], vec![0.0; rows * n]);
    let (mut r_new, mut j_new) = (vec![0.0; rows], vec![0.0; rows * n]);
    let (mut a, mut g, mut damped) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n * n]);
    let (mut step, mut x_new) = (vec![0.0; n], vec![0.0; n]);
    eval(x, &mut r, &mut j);
    let mut cost = sq(&r);
    let mut lambda = 1e-6;
    let mut it = 0;
    while it < max_iterations && cost > 0.0 {
        it += 1;
        normal_equations(&j, &r, &mut a, &mut g);
        let scale = (0..n)
            .map(|p| a[p * n + p])
            .fold(f64::MIN_POSITIVE, f64::max);
        let mut accepted = None;
        for _ in 0..30 {
            damped.copy_from_slice(&a);
            for p in 0..n {
                damped[p * n + p] += lambda * (a[p * n + p] + 1e-12 * scale);
            }
            if !cholesky_solve(&mut damped, &g, &mut step, n) {
                lambda *= 10.0;
                continue;
            }
            for p in 0..n {
                x_new[p] = x[p] - step[p];
            }
            eval(&x_new, &mut r_new, &mut j_new);
            let c_new = sq(&r_new);
            if c_new <= cost {
                accepted = Some(c_new);
                lambda = (lambda * 0.1).max(1e-12);
                break;
            }
            lambda *= 10.0;
        }
        let Some(c_new) = accepted else {
            break;
        };
        x.copy_from_slice(&x_new);
        let reduction = cost - c_new;
        cost = c_new;
        std::mem::swap(&mut r, &mut r_new);
        std::mem::swap(&mut j, &mut j_new);
        // converged: a negligible step, or one that barely lowers the cost
        // (at the minimum, or at the rounding floor of exact lengths)
        let size = sq(&step).sqrt();
        if size <= 1e-15 * (1.0 + sq(x).sqrt()) || reduction <= 1e-8 * (cost + reduction) {
            break;
        }
    }
    (it, cost)
}

/// Solves `M s = g` for a symmetric positive definite `n x n` `M` (row-major,
/// overwritten by its Cholesky factor). False when `M` is not positive
/// definite.
fn cholesky_solve(m: &mut [f64], g: &[f64], s: &mut [f64], n: usize) -> bool {
    for p in 0..n {
        for q in 0..=p {
            let mut v = m[p * n + q];
            for t in 0..q {
                v -= m[p * n + t] * m[q * n + t];
            }
            if p == q {
                if v.is_nan() || v <= 0.0 {
                    return false;
                }
                m[p * n + p] = v.sqrt();
            } else {
                m[p * n + q] = v / m[q * n + q];
            }
        }
    }
    // L y = g, then L^T s = y
    for p in 0..n {
        let mut v = g[p];
        for t in 0..p {
            v -= m[p * n + t] * s[t];
        }
        s[p] = v / m[p * n + p];
    }
    for p in (0..n).rev() {
        let mut v = s[p];
        for t in p + 1..n {
            v -= m[t * n + p] * s[t];
        }
        s[p] = v / m[p * n + p];
    }
    true
}

/// The normal equations of a least-squares step: `A = J^T J` (`n x n`,
/// row-major) and `g = J^T r`, for `J` row-major with `n = g.len()` columns.
fn normal_equations(j: &[f64], r: &[f64], a: &mut [f64], g: &mut [f64]) {
    let n = g.len();
    a.fill(0.0);
    g.fill(0.0);
    for (row, rc) in j.chunks_exact(n).zip(r) {
        for p in 0..n {
            if row[p] == 0.0 {
                continue;
            }
            g[p] += row[p] * rc;
            for q in p..n {
                a[p * n + q] += row[p] * row[q];
            }
        }
    }
    for p in 0..n {
        for q in 0..p {
            a[p * n + q] = a[q * n + p];
        }
    }
}
