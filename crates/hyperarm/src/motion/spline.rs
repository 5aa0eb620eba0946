//! The cubic spline through the knots of a phase: a vector-valued `y(s)`,
//! twice continuously differentiable (C2), through given values at
//! strictly increasing knots `s_0 < ... < s_{K-1}`, with the not-a-knot end
//! conditions (the third derivative is continuous at `s_1` and `s_{K-2}`, so
//! the first two and the last two intervals are one cubic each).
//!
//! Between knots `s_i` and `s_{i+1}`, `h = s_{i+1} - s_i`,
//! `A = (s_{i+1} - s) / h`, `B = 1 - A`, with the second derivatives `M_i`
//! at the knots:
//!
//! `y = A y_i + B y_{i+1} + ((A^3 - A) M_i + (B^3 - B) M_{i+1}) h^2 / 6`,
//!
//! and the `M_i` solve the tridiagonal system of C2 continuity
//! `h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1})`,
//! `d_i = (y_{i+1} - y_i) / h_i`, closed by the end conditions. Three knots
//! give one parabola, two a straight line. The error of interpolating a
//! smooth function is `O(h^4)` everywhere, the ends included (natural end
//! conditions, `M = 0`, would be `O(h^2)` near the ends).

use crate::error::{check_finite, Error, Result};

/// A vector-valued cubic spline `y(s)` of dimension `dim`, C2, through its
/// knots (not-a-knot ends). Immutable; evaluation does not allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    dim: usize,
    /// `y` at the knots, `K x dim` row-major.
    values: Vec<f64>,
    /// `d2y/ds2` at the knots, `K x dim` row-major.
    second: Vec<f64>,
}

impl CubicSpline {
    /// The spline through `values` (`K x dim` row-major) at `knots` (`K >= 2`,
    /// finite, strictly increasing).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for fewer than two knots, `dim == 0` or
    /// knots not strictly increasing; [`Error::ShapeMismatch`] for `values`
    /// of the wrong length; [`Error::NonFinite`] for a non-finite knot or
    /// value.
    pub fn new(knots: Vec<f64>, values: Vec<f64>, dim: usize) -> Result<Self> {
        let k = knots.len();
        if k < 2 {
            return Err(Error::invalid("spline.knots (count)", k, ">= 2"));
        }
        if dim == 0 {
            return Err(Error::invalid("spline.dim", dim, ">= 1"));
        }
        if values.len() != k * dim {
            return Err(Error::shape(
                "spline.values",
                format!("{} values ({k} knots x {dim})", k * dim),
                values.len().to_string(),
            ));
        }
        check_finite("spline.knots", &knots)?;
        check_finite("spline.values", &values)?;
        if let Some(i) = (1..k).find(|&i| knots[i] <= knots[i - 1]) {
            return Err(Error::invalid(
                format!("spline.knots[{i}]"),
                knots[i],
                format!("> spline.knots[{}] = {}", i - 1, knots[i - 1]),
            ));
        }
        let second = second_derivatives(&knots, &values, dim);
        Ok(CubicSpline {
            knots,
            dim,
            values,
            second,
        })
    }

    /// The knots `s_0 < ... < s_{K-1}`.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The dimension of `y`.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// `y` at knot `i` (`dim` values). Panics if `i >= K`.
    pub fn knot_value(&self, i: usize) -> &[f64] {
        &self.values[i * self.dim..(i + 1) * self.dim]
    }

    /// The first and last knot.
    pub fn range(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// The index `i` of the interval `[s_i, s_{i+1}]` holding `s` (the first
    /// or last interval for `s` outside the knots).
    pub fn interval(&self, s: f64) -> usize {
        let k = self.knots.len();
        self.knots.partition_point(|&x| x <= s).clamp(1, k - 1) - 1
    }

    /// `y(s)`, `y'(s)` and `y''(s)` into `y`, `d1`, `d2` (`dim` values
    /// each); `s` outside the knots continues the end cubics. No allocation.
    pub fn eval_into(&self, s: f64, y: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        let i = self.interval(s);
        let (s0, s1) = (self.knots[i], self.knots[i + 1]);
        let h = s1 - s0;
        let a = (s1 - s) / h;
        let b = (s - s0) / h;
        let (ca, cb) = ((a * a * a - a) * h * h / 6.0, (b * b * b - b) * h * h / 6.0);
        let (da, db) = (
            -(3.0 * a * a - 1.0) * h / 6.0,
            (3.0 * b * b - 1.0) * h / 6.0,
        );
        let d = self.dim;
        let (v0, v1) = (&self.values[i * d..], &self.values[(i + 1) * d..]);
        let (m0, m1) = (&self.second[i * d..], &self.second[(i + 1) * d..]);
        for j in 0..d.min(y.len()).min(d1.len()).min(d2.len()) {
            y[j] = a * v0[j] + b * v1[j] + ca * m0[j] + cb * m1[j];
            d1[j] = (v1[j] - v0[j]) / h + da * m0[j] + db * m1[j];
            d2[j] = a * m0[j] + b * m1[j];
        }
    }

    /// `y'''` on interval `i` (constant there) into `d3` (`dim` values).
    pub fn third_into(&self, i: usize, d3: &mut [f64]) {
        let d = self.dim;
        let h = self.knots[i + 1] - self.knots[i];
        for (j, o) in d3.iter_mut().enumerate().take(d) {
            *o = (self.second[(i + 1) * d + j] - self.second[i * d + j]) / h;
        }
    }
}

/// The second derivatives `M` at the knots (`K x dim`): the not-a-knot
/// system for four knots or more, one parabola for three, zero for two.
fn second_derivatives(s: &[f64], y: &[f64], dim: usize) -> Vec<f64> {
    let k = s.len();
    let mut m = vec![0.0; k * dim];
    if k == 2 {
        return m;
    }
    let h: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
    let slope = |i: usize, j: usize| (y[(i + 1) * dim + j] - y[i * dim + j]) / h[i];
    if k == 3 {
        for j in 0..dim {
            let c = 2.0 * (slope(1, j) - slope(0, j)) / (h[0] + h[1]);
            for i in 0..3 {
                m[i * dim + j] = c;
            }
        }
        return m;
    }
    // rows 1..=K-2 in M_1..M_{K-2}; M_0 and M_{K-1} substituted by the
    // not-a-knot conditions
    let n = k - 2;
    let (mut sub, mut diag, mut sup) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for r in 0..n {
        let (a, b) = (h[r], h[r + 1]);
        sub[r] = a;
        diag[r] = 2.0 * (a + b);
        sup[r] = b;
    }
    let (h0, h1) = (h[0], h[1]);
    diag[0] += h0 * (1.0 + h0 / h1);
    sup[0] -= h0 * h0 / h1;
    let (a, b) = (h[k - 3], h[k - 2]);
    diag[n - 1] += b * (1.0 + b / a);
    sub[n - 1] -= b * b / a;
    // Thomas elimination (diagonally dominant), once for every dimension
    let mut c = vec![0.0; n];
    let mut piv = vec![0.0; n];
    piv[0] = diag[0];
    for r in 1..n {
        c[r] = sub[r] / piv[r - 1];
        piv[r] = diag[r] - c[r] * sup[r - 1];
    }
    let mut x = vec![0.0; n];
    for j in 0..dim {
        for r in 0..n {
            let rhs = 6.0 * (slope(r + 1, j) - slope(r, j));
            x[r] = if r == 0 { rhs } else { rhs - c[r] * x[r - 1] };
        }
        x[n - 1] /= piv[n - 1];
        for r in (0..n - 1).rev() {
            x[r] = (x[r] - sup[r] * x[r + 1]) / piv[r];
        }
        for r in 0..n {
            m[(r + 1) * dim + j] = x[r];
        }
        m[j] = x[0] + h0 / h1 * (x[0] - x[1]);
        m[(k - 1) * dim + j] = x[n - 1] + b / a * (x[n - 1] - x[n - 2]);
    }
    m
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn eval(sp: &CubicSpline, s: f64) -> (f64, f64, f64) {
        let (mut y, mut d1, mut d2) = ([0.0], [0.0], [0.0]);
        sp.eval_into(s, &mut y, &mut d1, &mut d2);
        (y[0], d1[0], d2[0])
    }

    #[test]
    fn a_cubic_is_reproduced_exactly() {
        // not-a-knot reproduces every cubic, on uneven knots too
        let f = |s: f64| 0.3 - 1.2 * s + 0.7 * s * s - 0.25 * s * s * s;
        let knots = vec![0.0, 0.4, 1.0, 1.3, 2.2, 3.0];
        let values = knots.iter().map(|&s| f(s)).collect();
        let sp = CubicSpline::new(knots, values, 1).unwrap();
        for k in 0..=60 {
            let s = 3.0 * k as f64 / 60.0;
            let (y, d1, d2) = eval(&sp, s);
            assert!((y - f(s)).abs() < 1e-13, "{s}");
            assert!((d1 - (-1.2 + 1.4 * s - 0.75 * s * s)).abs() < 1e-12);
            assert!((d2 - (1.4 - 1.5 * s)).abs() < 1e-12);
        }
    }

    #[test]
    fn three_knots_a_parabola_two_a_line() {
        let sp = CubicSpline::new(vec![0.0, 1.0, 3.0], vec![1.0, 2.0, 10.0], 1).unwrap();
        // y = 1 + s^2: through (0, 1), (1, 2), (3, 10)
        let (y, d1, d2) = eval(&sp, 2.0);
        assert!((y - 5.0).abs() < 1e-13 && (d1 - 4.0).abs() < 1e-13 && (d2 - 2.0).abs() < 1e-13);
        let sp = CubicSpline::new(vec![0.0, 2.0], vec![1.0, 5.0], 1).unwrap();
        assert_eq!(eval(&sp, 1.0), (3.0, 2.0, 0.0));
    }

    #[test]
    fn bad_knots_are_named() {
        let e = CubicSpline::new(vec![0.0, 1.0, 1.0], vec![0.0; 3], 1).unwrap_err();
        assert_eq!(
            e.to_string(),
            "spline.knots[2] must be > spline.knots[1] = 1, got 1"
        );
        let e = CubicSpline::new(vec![0.0], vec![0.0], 1).unwrap_err();
        assert_eq!(e.to_string(), "spline.knots (count) must be >= 2, got 1");
    }
}
