//! Small dense solvers of the rate equations (eq. 18) and of the null-space
//! projection: the Gram matrix `J J^T` of the free task columns, its
//! `L D L^T` factorization, and the pseudo-inverse by the eigen-decomposition.
//!
//! They are const-generic in the task rows (5 or 6), allocate nothing and
//! fuse their multiply-adds ([`Lanes::mul_add`]), so every SIMD width and the
//! scalar path give the same numbers bit for bit.

use crate::math::simd::{fused_fn, strided, Lanes, MAX_LANES};
use nalgebra::{Matrix5, Matrix6, SymmetricEigen, Vector5, Vector6};

/// Eigenvalues of `J J^T` below this fraction of the largest one are treated
/// as zero by the pseudo-inverse (singular values below `1e-7` of the largest).
pub const PINV_TOLERANCE: f64 = 1e-14;

/// The null-space projection of the objectives solves with `J_f J_f^T`
/// factored when its least eigenvalue is shown above this fraction of its
/// trace (a condition number below 1e8, where the factorization and the
/// eigen-decomposition agree to rounding), else by the eigen-decomposition.
pub(crate) const DIRECT_PROJECTION: f64 = 1e-8;

fused_fn! {
    /// The lower triangle of `A = sum_k t_k t_k^T` over the free task columns
    /// (first `M` entries of each): the columns of `A` eight rows at a time in
    /// AVX-512 lanes, or four in AVX2 lanes, where the CPU has them; the same
    /// numbers as one entry at a time (every entry is the same fused
    /// multiply-adds in the same order).
    #[inline(always)]
    pub(crate) fn gram<const M: usize>(tcols: &[[f64; 6]], free: &[bool]) -> [[f64; M]; M] [V] {
        gram_lanes::<V, M>(tcols, free)
    }
}

/// [`gram`] with rows `b V::LANES ..` of column c of `A` in one `V`.
#[inline(always)]
pub(crate) fn gram_lanes<V: Lanes, const M: usize>(
    tcols: &[[f64; 6]],
    free: &[bool],
) -> [[f64; M]; M] {
    let blocks = M.div_ceil(V::LANES);
    let mut acc = [[V::splat(0.0); 6]; 6];
    let mut t8 = [0.0; 2 * MAX_LANES];
    for (t, _) in tcols.iter().zip(free).filter(|(_, f)| **f) {
        t8[..6].copy_from_slice(t);
        for (b, row) in acc.iter_mut().enumerate().take(blocks) {
            let tv = strided::<V>(&t8, 1, b * V::LANES);
            for (a, &tc) in row.iter_mut().zip(&t[..M]) {
                *a = tv.mul_add(V::splat(tc), *a);
            }
        }
    }
    let mut a = [[0.0; M]; M];
    let mut lane = [0.0; MAX_LANES];
    for (b, row) in acc.iter().enumerate().take(blocks) {
        for (c, v) in row.iter().enumerate().take(M) {
            v.store(&mut lane);
            for (j, &x) in lane.iter().enumerate().take(V::LANES) {
                let r = b * V::LANES + j;
                if r < M && c <= r {
                    a[r][c] = x;
                }
            }
        }
    }
    a
}

/// The factorization `A + d2 I = L D L^T` (L unit lower triangular, D
/// diagonal) of [`ldl_factor`].
pub(crate) struct Ldl<const M: usize> {
    /// `L_ik` below the diagonal.
    l: [[f64; M]; M],
    /// `1 / D_j`.
    inv: [f64; M],
}

/// Factors `A + d2 I = L D L^T`, `A` given by its lower triangle; `None` if
/// it is not numerically positive definite. As stable as Cholesky for a
/// positive definite matrix, with one division and no square root per row
/// on the chain of dependent operations.
#[inline(always)]
pub(crate) fn ldl_factor<const M: usize>(a: &[[f64; M]; M], d2: f64) -> Option<Ldl<M>> {
    // ld[i][k] = L_ik D_k, l[i][k] = L_ik (k < i), inv[j] = 1 / D_j; every
    // loop has a constant trip count (the ones below the triangle skipped
    // by their condition) and no early exit, so that it unrolls to
    // straight-line code
    let mut ld = [[0.0f64; M]; M];
    let mut l = [[0.0f64; M]; M];
    let mut inv = [0.0; M];
    let mut positive = true;
    for j in 0..M {
        for i in 0..M {
            if i >= j {
                let mut v = if i == j { a[j][j] + d2 } else { a[i][j] };
                for k in 0..M {
                    if k < j {
                        v = (-ld[i][k]).mul_add(l[j][k], v);
                    }
                }
                ld[i][j] = v;
            }
        }
        let dj = ld[j][j];
        positive &= dj > 0.0 && dj < f64::INFINITY;
        inv[j] = 1.0 / dj;
        for i in 0..M {
            if i > j {
                l[i][j] = ld[i][j] * inv[j];
            }
        }
    }
    positive.then_some(Ldl { l, inv })
}

impl<const M: usize> Ldl<M> {
    /// `y` of `L D L^T y = e` (the first `M` entries of `e`).
    #[inline(always)]
    pub(crate) fn solve(&self, e: &[f64; 6]) -> [f64; M] {
        let (l, inv) = (&self.l, &self.inv);
        // L z = e, D w = z, L^T y = w
        let mut y = [0.0; M];
        for i in 0..M {
            let mut v = e[i];
            for k in 0..M {
                if k < i {
                    v = (-l[i][k]).mul_add(y[k], v);
                }
            }
            y[i] = v;
        }
        for i in (0..M).rev() {
            let mut v = y[i] * inv[i];
            for k in (0..M).rev() {
                if k > i {
                    v = (-l[k][i]).mul_add(y[k], v);
                }
            }
            y[i] = v;
        }
        y
    }

    /// A lower bound of the smallest eigenvalue of `L D L^T`: `min D /
    /// |L^-1|_F^2`, from `|(L D L^T)^-1|_2 <= |L^-1|_2^2 / min D`.
    pub(crate) fn least_eigenvalue_bound(&self) -> f64 {
        // column j of X = L^-1 (unit lower triangular) solves L x = e_j:
        // x_i = -sum_{j <= k < i} L_ik x_k below the diagonal
        let mut frob = 0.0;
        for j in 0..M {
            let mut x = [0.0f64; M];
            x[j] = 1.0;
            for i in j + 1..M {
                x[i] = -(j..i).map(|k| self.l[i][k] * x[k]).sum::<f64>();
            }
            frob += x.iter().map(|v| v * v).sum::<f64>();
        }
        let inv_max = self.inv.iter().fold(0.0f64, |m, &v| m.max(v));
        1.0 / (inv_max * frob)
    }
}

/// Solves `(A + d2 I) y = e` by [`ldl_factor`], `A` given by its lower
/// triangle; `None` if `A + d2 I` is not numerically positive definite.
#[inline(always)]
pub(crate) fn ldl_solve<const M: usize>(
    a: &[[f64; M]; M],
    d2: f64,
    e: &[f64; 6],
) -> Option<[f64; M]> {
    ldl_factor(a, d2).map(|f| f.solve(e))
}

/// The rate `t . y` of a free task column `t` from the solve's `y`.
#[inline(always)]
pub(crate) fn rate_of<const M: usize>(t: &[f64; 6], y: &[f64; M]) -> f64 {
    (1..M).fold(t[0] * y[0], |s, i| t[i].mul_add(y[i], s))
}

/// The rates `rate_k = tcol_k . y` of the free columns (0 for fixed ones).
#[inline(always)]
pub(crate) fn rates_of<const M: usize>(
    y: &[f64; M],
    tcols: &[[f64; 6]],
    free: &[bool],
    rate: &mut [f64],
) {
    for ((r, t), f) in rate.iter_mut().zip(tcols).zip(free) {
        *r = if *f { rate_of(t, y) } else { 0.0 };
    }
}

/// The task columns projected into the null space of orthonormal rows `basis`
/// (each of `tcols.len()` entries): `J P = J - sum_u (J u) u^T`, into `pcols`.
pub(crate) fn project_columns(tcols: &[[f64; 6]], basis: &[f64], pcols: &mut [[f64; 6]]) {
    pcols.copy_from_slice(tcols);
    for b in basis.chunks_exact(tcols.len()) {
        let mut ju = [0.0; 6];
        for (t, bv) in tcols.iter().zip(b) {
            for r in 0..6 {
                ju[r] += t[r] * bv;
            }
        }
        for (p, bv) in pcols.iter_mut().zip(b) {
            for r in 0..6 {
                p[r] -= ju[r] * bv;
            }
        }
    }
}

/// `A <- A - t t^T` for a task column `t` taken out of the solve (lower
/// triangle).
#[inline(always)]
pub(crate) fn gram_remove<const M: usize>(a: &mut [[f64; M]; M], t: &[f64; 6]) {
    for r in 0..M {
        for c in 0..=r {
            a[r][c] = (-t[r]).mul_add(t[c], a[r][c]);
        }
    }
}

/// Gram-Schmidt: `u` less its projections on the orthonormal rows of
/// `basis` (each `u.len()` long), then normalised; `each(j, d)` receives the
/// projection `d = b_j . u` on each row in turn. `Some(|u|)` before the
/// normalisation, or `None` (u left unnormalised) when what is left is
/// within `1e-9` of the norm `u` had: dependent on the rows.
#[inline]
pub(crate) fn orthonormalize(
    u: &mut [f64],
    basis: &[f64],
    mut each: impl FnMut(usize, f64),
) -> Option<f64> {
    let norm0 = u.iter().map(|v| v * v).sum::<f64>().sqrt();
    for (j, b) in basis.chunks_exact(u.len()).enumerate() {
        let d: f64 = b.iter().zip(u.iter()).map(|(a, c)| a * c).sum();
        for (uv, bv) in u.iter_mut().zip(b) {
            *uv -= d * bv;
        }
        each(j, d);
    }
    let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm > 1e-9 * norm0 && norm > 0.0 {
        for uv in u.iter_mut() {
            *uv /= norm;
        }
        return Some(norm);
    }
    None
}

/// `eig_solve5` / `eig_solve6`: the solve of `A y = e` by the
/// eigen-decomposition, for 5 and 6 task rows.
macro_rules! eig_solve {
    ($ename:ident, $mat:ty, $vec:ty, $m:expr) => {
        /// `y` of `A y = e` (first `$m` entries of `e`) by the
        /// eigen-decomposition of `A`, given by its lower triangle `g`: the
        /// pseudo-inverse (eigenvalues below [`PINV_TOLERANCE`] times the
        /// largest dropped), or with `damping2 = Some((max_damping,
        /// threshold))` adaptive damping. Zeros if the decomposition fails.
        pub(crate) fn $ename(
            g: &[[f64; $m]; $m],
            e: &[f64; 6],
            damping2: Option<(f64, f64)>,
        ) -> [f64; $m] {
            let a = <$mat>::from_fn(|r, c| g[r.max(c)][r.min(c)]);
            let rhs = <$vec>::from_fn(|r, _| e[r]);
            let Some(eig) = SymmetricEigen::try_new(a, f64::EPSILON, 10_000) else {
                return [0.0; $m];
            };
            let mu = &eig.eigenvalues;
            let mu_max = mu.max().max(0.0);
            let l2 = match damping2 {
                Some((lmax, thr)) => {
                    let smin = mu.min().max(0.0).sqrt();
                    if smin < thr {
                        lmax * lmax * (1.0 - (smin / thr).powi(2))
                    } else {
                        0.0
                    }
                }
                None => 0.0,
            };
            let cut = PINV_TOLERANCE * mu_max;
            let mut y = <$vec>::zeros();
            for i in 0..$m {
                let d = mu[i] + l2;
                if d > cut && d > 0.0 {
                    let v = eig.eigenvectors.column(i);
                    y += v * (v.dot(&rhs) / d);
                }
            }
            std::array::from_fn(|i| y[i])
        }
    };
}

eig_solve!(eig_solve5, Matrix5<f64>, Vector5<f64>, 5);
eig_solve!(eig_solve6, Matrix6<f64>, Vector6<f64>, 6);

/// `z -= (J_f)^+ J_f z` for the task columns `tcols` (first `$m` rows,
/// columns with `free[k] == false` left out, their `z` set to 0): the exact
/// projection of `z` onto the null space of the task, with `(J_f J_f^T)^+`
/// (eigenvalues below [`PINV_TOLERANCE`] times the largest dropped). Where
/// [`Ldl::least_eigenvalue_bound`] shows every eigenvalue above
/// [`DIRECT_PROJECTION`] times the trace (so above the tolerance: the
/// pseudo-inverse is the inverse), by the factorization of [`ldl_factor`];
/// else by the eigen-decomposition of the rate solvers (`eig_solve5`,
/// `eig_solve6`).
macro_rules! project_out {
    ($name:ident, $ename:ident, $m:expr) => {
        fused_fn! {
            pub(crate) fn $name(tcols: &[[f64; 6]], free: &[bool], z: &mut [f64]) {
                let mut v = [0.0; 6];
                for ((t, f), zk) in tcols.iter().zip(free).zip(z.iter_mut()) {
                    if !*f {
                        *zk = 0.0;
                        continue;
                    }
                    for r in 0..$m {
                        v[r] = t[r].mul_add(*zk, v[r]);
                    }
                }
                let g = gram::<$m>(tcols, free);
                let trace: f64 = (0..$m).map(|r| g[r][r]).sum();
                let y = match ldl_factor(&g, 0.0) {
                    Some(f) if f.least_eigenvalue_bound() > DIRECT_PROJECTION * trace => f.solve(&v),
                    _ => $ename(&g, &v, None),
                };
                for ((t, f), zk) in tcols.iter().zip(free).zip(z.iter_mut()) {
                    if *f {
                        *zk -= rate_of(t, &y);
                    }
                }
            }
        }
    };
}

project_out!(project_out5, eig_solve5, 5);
project_out!(project_out6, eig_solve6, 6);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_simd_gram_gives_the_scalar_numbers_bit_for_bit() {
        crate::math::simd::for_each_width!(gram_lanes_match);
    }

    /// [`gram_lanes`] in `V` lanes against `A` entry by entry, for 5 and 6
    /// rows, column counts 0 to 13 and every kind of free mask.
    fn gram_lanes_match<V: Lanes>() {
        let mut next = crate::math::simd::test_numbers(0x5851_f42d_4c95_7f2d);
        for k in 0..14 {
            for trial in 0..20 {
                let scale = [1.0, 1e-9, 1e6, 0.0][trial % 4];
                let tcols: Vec<[f64; 6]> = (0..k)
                    .map(|_| std::array::from_fn(|_| next() * scale))
                    .collect();
                let free: Vec<bool> = (0..k).map(|_| trial < 2 || next() > -0.2).collect();
                check::<V, 5>(&tcols, &free);
                check::<V, 6>(&tcols, &free);
            }
        }
    }

    #[test]
    fn ldl_solve_matches_a_reference_solve() {
        let mut next = crate::math::simd::test_numbers(0x2545_f491_4f6c_dd1d);
        for trial in 0..300 {
            // A = sum of k outer products: rank k, singular for k < 5
            let k = trial % 12;
            let tcols: Vec<[f64; 6]> = (0..k).map(|_| std::array::from_fn(|_| next())).collect();
            let free = vec![true; k];
            let a = gram::<5>(&tcols, &free);
            let d2 = [0.0, 1e-8, 1e-2, 1.0][trial % 4];
            let e: [f64; 6] = std::array::from_fn(|_| next());
            let m = Matrix5::from_fn(|r, c| a[r.max(c)][r.min(c)] + if r == c { d2 } else { 0.0 });
            let rhs = Vector5::from_fn(|r, _| e[r]);
            let Some(y) = ldl_solve::<5>(&a, d2, &e) else {
                // only a singular matrix may be refused
                assert!(k < 5 && d2 == 0.0, "trial {trial}: refused");
                continue;
            };
            let ev = m.symmetric_eigenvalues();
            if ev.min() < 1e-12 * ev.max() {
                // numerically singular: any finite answer
                assert!(y.iter().all(|v| v.is_finite()), "trial {trial}");
                continue;
            }
            let cond = ev.max() / ev.min();
            let reference = m.cholesky().expect("positive definite").solve(&rhs);
            let y = Vector5::from_fn(|r, _| y[r]);
            let err = (y - reference).norm() / reference.norm();
            assert!(
                err < 1e-15 * cond.max(1.0) * 10.0,
                "trial {trial}: {err:e}, cond {cond:e}"
            );
        }
        // not positive definite
        let mut a = [[0.0; 5]; 5];
        for (i, row) in a.iter_mut().enumerate() {
            row[i] = if i == 3 { -1.0 } else { 1.0 };
        }
        assert!(ldl_solve::<5>(&a, 0.0, &[1.0; 6]).is_none());
        a[3][3] = f64::NAN;
        assert!(ldl_solve::<5>(&a, 0.0, &[1.0; 6]).is_none());
        a[3][3] = f64::INFINITY;
        assert!(ldl_solve::<5>(&a, 0.0, &[1.0; 6]).is_none());
    }

    #[test]
    fn the_least_eigenvalue_bound_is_below_the_least_eigenvalue() {
        let mut next = crate::math::simd::test_numbers(0x9e6c_63d0_676a_9a99);
        for trial in 0..400 {
            let k = 5 + trial % 8;
            // columns of very different sizes: condition numbers up to ~1e12
            let tcols: Vec<[f64; 6]> = (0..k)
                .map(|j| std::array::from_fn(|_| next() * 10f64.powi(-(j as i32 % 7))))
                .collect();
            let a = gram::<5>(&tcols, &vec![true; k]);
            let m = Matrix5::from_fn(|r, c| a[r.max(c)][r.min(c)]);
            let least = m.symmetric_eigenvalues().min();
            let Some(f) = ldl_factor(&a, 0.0) else {
                continue;
            };
            let bound = f.least_eigenvalue_bound();
            assert!(
                bound > 0.0 && bound <= least * (1.0 + 1e-6),
                "trial {trial}: {bound:e} > {least:e}"
            );
        }
    }

    #[test]
    fn the_null_space_projection_is_the_pseudo_inverse_one() {
        // both ways of project_out (the factorization where the bound
        // allows it, else the eigen-decomposition) against z - J^+ J z by
        // the SVD, on full-rank, ill-conditioned and rank-deficient columns
        let mut next = crate::math::simd::test_numbers(0x4f1b_bdcb_3b4d_1a2b);
        let (mut direct, mut eigen) = (0, 0);
        for trial in 0..600 {
            let k = trial % 13;
            let spread = [0, 2, 9][trial % 3];
            let tcols: Vec<[f64; 6]> = (0..k)
                .map(|j| {
                    std::array::from_fn(|_| next() * 10f64.powi(-((j % 5) as i32 * spread / 4)))
                })
                .collect();
            let free: Vec<bool> = (0..k).map(|_| trial % 4 == 0 || next() > -0.3).collect();
            let z0: Vec<f64> = (0..k).map(|_| next()).collect();
            for m in [5, 6] {
                let mut z = z0.clone();
                if m == 5 {
                    project_out5(&tcols, &free, &mut z);
                } else {
                    project_out6(&tcols, &free, &mut z);
                }
                let cols: Vec<usize> = (0..k).filter(|&j| free[j]).collect();
                if cols.is_empty() {
                    assert!(z.iter().all(|&v| v == 0.0), "trial {trial}");
                    continue;
                }
                let j = nalgebra::DMatrix::from_fn(m, cols.len(), |r, c| tcols[cols[c]][r]);
                let zf = nalgebra::DVector::from_fn(cols.len(), |i, _| z0[cols[i]]);
                let svd = j.clone().svd(true, true);
                let smax = svd.singular_values.max();
                let cut = 1e-7 * smax;
                let smin = svd
                    .singular_values
                    .iter()
                    .copied()
                    .filter(|&v| v > cut)
                    .fold(smax, f64::min);
                let want = &zf - &svd.pseudo_inverse(cut).expect("svd") * (&j * &zf);
                let (g5, g6) = (gram::<5>(&tcols, &free), gram::<6>(&tcols, &free));
                let trace: f64 = (0..m).map(|r| g6[r][r]).sum();
                let bound = match m {
                    5 => ldl_factor(&g5, 0.0).map(|f| f.least_eigenvalue_bound()),
                    _ => ldl_factor(&g6, 0.0).map(|f| f.least_eigenvalue_bound()),
                };
                let by_ldl = bound.is_some_and(|b| b > DIRECT_PROJECTION * trace);
                if by_ldl {
                    direct += 1;
                } else {
                    eigen += 1;
                }
                // the rounding of either way: about eps times the condition
                // number of J J^T
                let size = z0.iter().map(|v| v.abs()).sum::<f64>().max(1.0);
                let tol = 1e-13 * (1.0 + (smax / smin).powi(2)) * size;
                for (i, &c) in cols.iter().enumerate() {
                    assert!(
                        (z[c] - want[i]).abs() <= tol,
                        "trial {trial}, {m} rows, column {c}: {} vs {} ({})",
                        z[c],
                        want[i],
                        if by_ldl { "factorization" } else { "eigen" }
                    );
                }
                for (j, &f) in free.iter().enumerate() {
                    if !f {
                        assert_eq!(z[j], 0.0, "trial {trial}: a fixed column's rate");
                    }
                }
            }
        }
        // both ways are exercised
        assert!(
            direct > 100 && eigen > 100,
            "{direct} by factorization, {eigen} by eigen"
        );
    }

    fn check<V: Lanes, const M: usize>(tcols: &[[f64; 6]], free: &[bool]) {
        let mut expected = [[0.0f64; M]; M];
        for (t, _) in tcols.iter().zip(free).filter(|(_, f)| **f) {
            for r in 0..M {
                for c in 0..=r {
                    expected[r][c] = t[r].mul_add(t[c], expected[r][c]);
                }
            }
        }
        let bits = |a: &[[f64; M]; M]| {
            a.as_flattened()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        let got = gram_lanes::<V, M>(tcols, free);
        assert_eq!(bits(&got), bits(&expected), "{} lanes, M = {M}", V::LANES);
        assert_eq!(bits(&gram::<M>(tcols, free)), bits(&expected), "M = {M}");
    }
}
