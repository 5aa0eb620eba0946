//! Exact signed distances between a segment (a link's axis) and an
//! obstacle. Every obstacle's signed distance function is convex, so its
//! minimum over a segment is found exactly:
//! - sphere: the projection of the centre onto the segment;
//! - capsule: the closest points of two segments (Ericson, *Real-Time
//!   Collision Detection*, 5.1.9), parallel segments included;
//! - box: `sdf` along the segment is piecewise `sqrt(quadratic)` outside the
//!   box and piecewise linear inside, with pieces that change where the
//!   segment crosses a face plane; the minimum is at an end, at a crossing, at
//!   the minimiser of one of the quadratics, or where two of the six face
//!   distances are equal. Every such candidate (at most 30) is evaluated.
//!

use nalgebra::Vector3;

/// The closest approach of a segment to an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Signed distance from the segment to the obstacle's surface (m;
    /// negative: the segment enters the obstacle this deep).
    pub distance: f64,
    /// Parameter of the closest point on the segment, `x = p0 + t (p1 - p0)`.
    pub t: f64,
    /// The closest point on the segment (m).
    pub point: Vector3<f64>,
    /// The gradient of the distance with respect to the closest point: with
    /// `x = p0 + t (p1 - p0)`, `d distance / d p0 = (1 - t) normal` and
    /// `d distance / d p1 = t normal`. The unit gradient of the obstacle's
    /// signed distance at `point`, except for a segment inside a box whose
    /// deepest point lies where two face distances cross: there the
    /// combination of the two faces' normals (shorter than 1).
    pub normal: Vector3<f64>,
}

pub(crate) fn norm_dir(v: &Vector3<f64>, fallback: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let d = v.norm();
    if d > 0.0 {
        (d, v / d)
    } else {
        (0.0, *fallback)
    }
}

/// A unit vector perpendicular to `u` (the x axis for a zero `u`).
pub(crate) fn any_perpendicular(u: &Vector3<f64>) -> Vector3<f64> {
    if u.norm() == 0.0 {
        return Vector3::x();
    }
    crate::frame::perpendicular_axis(&u.normalize())
}

/// Parameter in [0, 1] of the point of segment `a`-`b` closest to `p`.
pub(crate) fn project(a: &Vector3<f64>, b: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    let u = b - a;
    let uu = u.dot(&u);
    if uu > 0.0 {
        ((p - a).dot(&u) / uu).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Parameters `(t, s)` of the closest points of the segments `p0`-`p1` and
/// `q0`-`q1` (Ericson 5.1.9; for parallel segments one of the closest pairs).
pub fn closest_segment_segment(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> (f64, f64) {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    if a == 0.0 && e == 0.0 {
        return (0.0, 0.0);
    }
    if a == 0.0 {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(&r);
    if e == 0.0 {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(&d2);
    let denom = a * e - b * b;
    let mut t = if denom > 1e-14 * a * e {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut s = (b * t + f) / e;
    if s < 0.0 {
        s = 0.0;
        t = (-c / a).clamp(0.0, 1.0);
    } else if s > 1.0 {
        s = 1.0;
        t = ((b - c) / a).clamp(0.0, 1.0);
    }
    (t, s)
}

/// Exact signed distance of an axis-aligned box and its unit gradient.
pub(crate) fn box_sdf(
    min: &Vector3<f64>,
    max: &Vector3<f64>,
    p: &Vector3<f64>,
) -> (f64, Vector3<f64>) {
    let mut out = Vector3::zeros();
    let mut inside = true;
    for k in 0..3 {
        if p[k] < min[k] {
            out[k] = p[k] - min[k];
            inside = false;
        } else if p[k] > max[k] {
            out[k] = p[k] - max[k];
            inside = false;
        }
    }
    if !inside {
        let d = out.norm();
        return (d, out / d);
    }
    // inside (or on the surface): the nearest face
    let mut best = f64::NEG_INFINITY;
    let mut n = Vector3::x();
    for k in 0..3 {
        for (q, sign) in [(min[k] - p[k], -1.0), (p[k] - max[k], 1.0)] {
            if q > best {
                best = q;
                n = Vector3::zeros();
                n[k] = sign;
            }
        }
    }
    (best, n)
}

/// Exact closest approach of the segment `p0`-`p1` to a box (module docs):
/// the signed distance is piecewise smooth in the segment parameter `t`, so
/// its minimum is at one of the candidates of [`segment_box_candidates`].
pub(crate) fn segment_box(
    min: &Vector3<f64>,
    max: &Vector3<f64>,
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
) -> Contact {
    let u = p1 - p0;
    let lines = face_lines(min, max, p0, &u);
    let mut cand = [0.0f64; 32];
    let nc = segment_box_candidates(min, max, p0, &u, &lines, &mut cand);
    let mut best = Contact {
        distance: f64::INFINITY,
        t: 0.0,
        point: *p0,
        normal: Vector3::x(),
    };
    for &t in &cand[..nc] {
        let x = p0 + u * t;
        let (d, n) = box_sdf(min, max, &x);
        if d < best.distance {
            best = Contact {
                distance: d,
                t,
                point: x,
                normal: n,
            };
        }
    }
    if best.distance < 0.0 && best.t > 0.0 && best.t < 1.0 {
        if let Some(n) = kink_normal(&lines, &best) {
            best.normal = n;
        }
    }
    best
}

/// The six face distances along the segment inside the box, linear in `t`:
/// `(value at 0, slope)` of `sign (p0_k + t u_k) - sign bound_k`.
fn face_lines(
    min: &Vector3<f64>,
    max: &Vector3<f64>,
    p0: &Vector3<f64>,
    u: &Vector3<f64>,
) -> [(f64, f64); 6] {
    let mut lines = [(0.0f64, 0.0f64); 6];
    for k in 0..3 {
        lines[2 * k] = (min[k] - p0[k], -u[k]);
        lines[2 * k + 1] = (p0[k] - max[k], u[k]);
    }
    lines
}

/// The parameters where the minimum of the box distance along `p0 + t u`
/// can lie: the ends, the face-plane crossings, the minimum of the squared
/// distance on each piece outside, and the pairwise crossings of the face
/// distances inside. Their count, in `cand`.
fn segment_box_candidates(
    min: &Vector3<f64>,
    max: &Vector3<f64>,
    p0: &Vector3<f64>,
    u: &Vector3<f64>,
    lines: &[(f64, f64); 6],
    cand: &mut [f64; 32],
) -> usize {
    let mut nc = 0;
    let mut push = |t: f64| {
        if t.is_finite() && (0.0..=1.0).contains(&t) && nc < cand.len() {
            cand[nc] = t;
            nc += 1;
        }
    };
    push(0.0);
    push(1.0);
    // face-plane crossings: where a piece of sdf changes
    let mut breaks = [0.0f64; 8];
    let mut nb = 0;
    breaks[nb] = 0.0;
    nb += 1;
    for k in 0..3 {
        if u[k] != 0.0 {
            for bound in [min[k], max[k]] {
                let t = (bound - p0[k]) / u[k];
                if t > 0.0 && t < 1.0 {
                    breaks[nb] = t;
                    nb += 1;
                    push(t);
                }
            }
        }
    }
    breaks[nb] = 1.0;
    nb += 1;
    breaks[..nb].sort_by(f64::total_cmp);
    // outside: per piece the squared distance is a quadratic in t
    for w in breaks[..nb].windows(2) {
        let (ta, tb) = (w[0], w[1]);
        let tm = 0.5 * (ta + tb);
        let pm = p0 + u * tm;
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..3 {
            let bound = if pm[k] < min[k] {
                min[k]
            } else if pm[k] > max[k] {
                max[k]
            } else {
                continue;
            };
            num -= u[k] * (p0[k] - bound);
            den += u[k] * u[k];
        }
        if den > 0.0 {
            push((num / den).clamp(ta, tb));
        }
    }
    // inside: sdf is the largest of the six face distances; their crossings
    for i in 0..6 {
        for j in i + 1..6 {
            let ds = lines[i].1 - lines[j].1;
            if ds != 0.0 {
                push((lines[j].0 - lines[i].0) / ds);
            }
        }
    }
    nc
}

/// Inside the box, at a crossing of two face distances (a kink in `t`): the
/// distance changes with the ends of the segment as the combination of the
/// two faces' normals whose slopes along the segment cancel.
fn kink_normal(lines: &[(f64, f64); 6], best: &Contact) -> Option<Vector3<f64>> {
    let tie = 1e-12 * (1.0 + best.distance.abs());
    let (mut up, mut down) = (None::<(f64, usize)>, None::<(f64, usize)>);
    for (i, (v0, slope)) in lines.iter().enumerate() {
        if (v0 + slope * best.t - best.distance).abs() <= tie {
            if *slope > 0.0 && up.is_none_or(|(s, _)| *slope > s) {
                up = Some((*slope, i));
            } else if *slope < 0.0 && down.is_none_or(|(s, _)| *slope < s) {
                down = Some((*slope, i));
            }
        }
    }
    let ((si, i), (sj, j)) = (up?, down?);
    let face = |i: usize| {
        let mut n = Vector3::zeros();
        n[i / 2] = if i.is_multiple_of(2) { -1.0 } else { 1.0 };
        n
    };
    let (wi, wj) = (-sj / (si - sj), si / (si - sj));
    Some(face(i) * wi + face(j) * wj)
}
