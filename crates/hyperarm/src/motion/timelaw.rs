//! The time law `s(t)` of a phase: a quintic Hermite spline through knots
//! `(t_k, s_k, sdot_k, sddot_k)`, so `s`, `sdot` and `sddot` are continuous
//! (C2) and the jerk is bounded. With a C2 path `theta(s)` the active
//! angles are then C2 in time: `theta_dot = theta' sdot` and
//! `theta_ddot = theta' sddot + theta'' sdot^2` are continuous.
//!
//! On `[t_k, t_{k+1}]`, `h = t_{k+1} - t_k`, `tau = (t - t_k) / h`, the
//! quintic with `P = s_{k+1} - s_k`, `V_i = sdot_i h`, `A_i = sddot_i h^2`:
//!
//! `s = s_k + V_0 tau + A_0 tau^2 / 2 + c_3 tau^3 + c_4 tau^4 + c_5 tau^5`,
//! `c_3 = 10 P - 6 V_0 - 4 V_1 - (3 A_0 - A_1) / 2`,
//! `c_4 = -15 P + 8 V_0 + 7 V_1 + (3 A_0 - 2 A_1) / 2`,
//! `c_5 = 6 P - 3 (V_0 + V_1) - (A_0 - A_1) / 2`.
//!
//! Constant speed between two knots of equal speed and zero acceleration
//! is reproduced exactly (`c_3 = c_4 = c_5 = 0`), and so is constant
//! acceleration.

/// A quintic Hermite time law. Immutable; evaluation does not allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeLaw {
    t: Vec<f64>,
    /// `[s_k, V_0, A_0 / 2, c_3, c_4, c_5]` per interval, and its `h`.
    coef: Vec<([f64; 6], f64)>,
    /// The last knot's `(s, sdot, sddot)`.
    end: [f64; 3],
}

/// `(s, sdot, sddot)` at a time.
pub type PathState = [f64; 3];

impl TimeLaw {
    /// The law through `knots` `(t, s, sdot, sddot)` with increasing `t`
    /// (checked by the callers); one knot is a law that stays put.
    pub(crate) fn new(knots: &[[f64; 4]]) -> TimeLaw {
        let coef = knots
            .windows(2)
            .map(|w| {
                let ([t0, s0, v0, a0], [t1, s1, v1, a1]) = (w[0], w[1]);
                let h = t1 - t0;
                let (p, v0, v1, a0, a1) = (s1 - s0, v0 * h, v1 * h, a0 * h * h, a1 * h * h);
                (
                    [
                        s0,
                        v0,
                        0.5 * a0,
                        10.0 * p - 6.0 * v0 - 4.0 * v1 - 0.5 * (3.0 * a0 - a1),
                        -15.0 * p + 8.0 * v0 + 7.0 * v1 + 0.5 * (3.0 * a0 - 2.0 * a1),
                        6.0 * p - 3.0 * (v0 + v1) - 0.5 * (a0 - a1),
                    ],
                    h,
                )
            })
            .collect();
        let last = knots[knots.len() - 1];
        TimeLaw {
            t: knots.iter().map(|k| k[0]).collect(),
            coef,
            end: [last[1], last[2], last[3]],
        }
    }

    /// The duration, last knot time minus first (s).
    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// The knot times (s).
    pub fn knot_times(&self) -> &[f64] {
        &self.t
    }

    /// The time of the first knot at or after the path parameter `s` (the
    /// last knot's time beyond them).
    pub fn time_of_knot(&self, s: f64) -> f64 {
        let i = self.coef.partition_point(|(c, _)| c[0] < s);
        self.t[i.min(self.t.len() - 1)]
    }

    /// `(s, sdot, sddot)` at time `t` (s), clamped into the law's span.
    pub fn eval(&self, t: f64) -> PathState {
        let n = self.t.len();
        if n < 2 || t >= self.t[n - 1] {
            return self.end;
        }
        let i = self.t.partition_point(|&x| x <= t).clamp(1, n - 1) - 1;
        let (c, h) = &self.coef[i];
        let tau = ((t - self.t[i]) / h).max(0.0);
        let s = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        let ds =
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
        let dds = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        [s, ds / h, dds / (h * h)]
    }

    /// The same law slowed by `factor` (> 1): `s_new(t) = s(t / factor)`, so
    /// every speed is divided by `factor` and every acceleration by its
    /// square.
    pub(crate) fn slowed(&self, factor: f64) -> TimeLaw {
        TimeLaw {
            t: self.t.iter().map(|t| t * factor).collect(),
            coef: self.coef.iter().map(|(c, h)| (*c, h * factor)).collect(),
            end: [
                self.end[0],
                self.end[1] / factor,
                self.end[2] / (factor * factor),
            ],
        }
    }
}
