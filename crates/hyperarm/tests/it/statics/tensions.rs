//! Cable tensions: the balance through the cable Jacobian, the bounds, the
//! least-norm choice against references written here (the line of solutions
//! of three cables, Dykstra's projections for any k and for the whole arm),
//! and the infeasible cases with their figures.

use crate::common::*;
use hyperarm::nalgebra::Vector3;
use hyperarm::{
    Arm, CableModel, CableRouting, Error, Payload, SegmentRouting, TensionBound, TensionLimits,
    TensionWorkspace,
};

const DEG15: f64 = 0.261_799_387_799_149_4;

/// `(J^T t)` on the active angles, flattened (J row-major (N k, 2N)).
fn jt(j: &[f64], t: &[f64], dof: usize) -> Vec<f64> {
    (0..dof)
        .map(|c| t.iter().enumerate().map(|(r, x)| j[r * dof + c] * x).sum())
        .collect()
}

/// Checks the balance `-J^T t = tau` and the bounds.
fn assert_holds(
    model: &CableModel,
    theta: &[[f64; 2]],
    tau: &[[f64; 2]],
    t: &[f64],
    lo: f64,
    hi: f64,
) {
    let j = model.cable_jacobian(theta).unwrap();
    let dof = model.arm().dof();
    let f = jt(&j, t, dof);
    let scale = t.iter().fold(1.0, |a: f64, b| a.max(b.abs())) * 0.1;
    for (a, b) in f.iter().zip(tau.as_flattened()) {
        assert!((a + b).abs() <= 1e-10 * scale, "{a} vs {}", -b);
    }
    assert!(t.iter().all(|&x| x >= lo && x <= hi), "{t:?}");
}

/// The three tensions of one segment on the line `t_p + s n` of solutions of
/// `A^T t = b` (A: 3 x 2): the least-norm point with every tension in
/// `[lo, hi]`, or `None`.
fn line_least_norm(a: &[[f64; 2]], b: [f64; 2], lo: f64, hi: f64) -> Option<[f64; 3]> {
    let (tp, n) = line(a, b);
    // the interval of s that keeps every tension within the bounds
    let (mut s_lo, mut s_hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for m in 0..3 {
        if n[m].abs() < 1e-300 {
            if tp[m] < lo - 1e-9 || tp[m] > hi + 1e-9 {
                return None;
            }
            continue;
        }
        let (x, y) = ((lo - tp[m]) / n[m], (hi - tp[m]) / n[m]);
        s_lo = s_lo.max(x.min(y));
        s_hi = s_hi.min(x.max(y));
    }
    if s_lo > s_hi + 1e-9 {
        return None;
    }
    let nn: f64 = n.iter().map(|x| x * x).sum();
    let s = (-(0..3).map(|m| tp[m] * n[m]).sum::<f64>() / nn).clamp(s_lo, s_hi);
    Some(std::array::from_fn(|m| tp[m] + s * n[m]))
}

/// The line of solutions of `A^T t = b`: the least-norm one and the null
/// direction of `A^T`.
fn line(a: &[[f64; 2]], b: [f64; 2]) -> ([f64; 3], [f64; 3]) {
    let c0 = [a[0][0], a[1][0], a[2][0]];
    let c1 = [a[0][1], a[1][1], a[2][1]];
    let n = [
        c0[1] * c1[2] - c0[2] * c1[1],
        c0[2] * c1[0] - c0[0] * c1[2],
        c0[0] * c1[1] - c0[1] * c1[0],
    ];
    let g = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let (g00, g01, g11) = (g(c0, c0), g(c0, c1), g(c1, c1));
    let det = g00 * g11 - g01 * g01;
    let l = [
        (g11 * b[0] - g01 * b[1]) / det,
        (g00 * b[1] - g01 * b[0]) / det,
    ];
    (std::array::from_fn(|m| c0[m] * l[0] + c1[m] * l[1]), n)
}

/// The blocks of the Jacobian: `a[m] = (J[c, 2s], J[c, 2s + 1])` for the
/// cables c of segment i.
fn block(j: &[f64], dof: usize, k: usize, i: usize, s: usize) -> Vec<[f64; 2]> {
    (0..k)
        .map(|m| {
            let c = i * k + m;
            [j[c * dof + 2 * s], j[c * dof + 2 * s + 1]]
        })
        .collect()
}

/// The loads left for segment i once the distal cables `t` act.
fn remaining(
    j: &[f64],
    dof: usize,
    k: usize,
    n: usize,
    i: usize,
    tau: [f64; 2],
    t: &[f64],
) -> [f64; 2] {
    let mut b = [-tau[0], -tau[1]];
    for c in (i + 1) * k..n * k {
        b[0] -= j[c * dof + 2 * i] * t[c];
        b[1] -= j[c * dof + 2 * i + 1] * t[c];
    }
    b
}

/// Dykstra's alternating projections onto `{A^T t = b}` and the box, from
/// 0: the least-norm point of their intersection.
fn dykstra(a: &[Vec<f64>], b: &[f64], lo: f64, hi: f64, iterations: usize) -> Vec<f64> {
    // a: the columns of A (each of length m), b: one value per column
    let m = a[0].len();
    let d = a.len();
    // Gram matrix and its inverse by Gauss-Jordan
    let mut g = vec![0.0; d * d];
    for i in 0..d {
        for j in 0..d {
            g[i * d + j] = (0..m).map(|r| a[i][r] * a[j][r]).sum();
        }
    }
    let ginv = invert(&g, d);
    let project = |x: &[f64]| -> Vec<f64> {
        let r: Vec<f64> = (0..d)
            .map(|i| (0..m).map(|k| a[i][k] * x[k]).sum::<f64>() - b[i])
            .collect();
        let y: Vec<f64> = (0..d)
            .map(|i| (0..d).map(|j| ginv[i * d + j] * r[j]).sum())
            .collect();
        (0..m)
            .map(|k| x[k] - (0..d).map(|i| a[i][k] * y[i]).sum::<f64>())
            .collect()
    };
    let (mut x, mut q) = (vec![0.0; m], vec![0.0; m]);
    for _ in 0..iterations {
        let y = project(&x);
        let z: Vec<f64> = y.iter().zip(&q).map(|(a, b)| a + b).collect();
        x = z.iter().map(|v| v.clamp(lo, hi)).collect();
        q = z.iter().zip(&x).map(|(a, b)| a - b).collect();
    }
    project(&x)
}

fn invert(g: &[f64], d: usize) -> Vec<f64> {
    let mut a = g.to_vec();
    let mut inv: Vec<f64> = (0..d * d)
        .map(|i| if i % (d + 1) == 0 { 1.0 } else { 0.0 })
        .collect();
    for c in 0..d {
        let p = (c..d)
            .max_by(|&x, &y| a[x * d + c].abs().total_cmp(&a[y * d + c].abs()))
            .unwrap();
        for k in 0..d {
            a.swap(c * d + k, p * d + k);
            inv.swap(c * d + k, p * d + k);
        }
        let piv = a[c * d + c];
        for k in 0..d {
            a[c * d + k] /= piv;
            inv[c * d + k] /= piv;
        }
        for r in 0..d {
            if r != c {
                let f = a[r * d + c];
                for k in 0..d {
                    a[r * d + k] -= f * a[c * d + k];
                    inv[r * d + k] -= f * inv[c * d + k];
                }
            }
        }
    }
    inv
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn payload() -> Payload {
    Payload::point(0.3, Vector3::new(0.0, 0.0, 0.02))
}

#[test]
fn tensions_balance_the_load_within_their_bounds_and_are_the_segment_least_norm() {
    let arm = Arm::paper();
    let model = CableModel::default_for(&arm).unwrap();
    let (n, k, dof) = (5, 3, 10);
    let mut rng = Rng(31);
    for case in 0..200 {
        let theta = random_theta(&mut rng, n, if case < 100 { 0.05 } else { DEG15 });
        let (lo, hi) = (if case % 2 == 0 { 0.0 } else { 10.0 }, f64::INFINITY);
        let t = model.cable_tensions(&theta, &payload(), lo, hi).unwrap();
        let tau = arm.gravity_torques(&theta, &payload()).unwrap();
        assert_holds(&model, &theta, &tau, &t, lo, hi);
        // the reference: tip inwards, each segment on its line of solutions
        let j = model.cable_jacobian(&theta).unwrap();
        let mut r = vec![0.0; n * k];
        for i in (0..n).rev() {
            let b = remaining(&j, dof, k, n, i, tau[i], &r);
            let s = line_least_norm(&block(&j, dof, k, i, i), b, lo, hi).unwrap();
            r[i * k..(i + 1) * k].copy_from_slice(&s);
        }
        for (a, b) in t.iter().zip(&r) {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
}

#[test]
fn with_more_cables_the_tensions_are_the_least_norm_by_projections() {
    let arm = uniform_arm(3, 4, 0.1);
    for cables in [4, 5, 7] {
        let model = CableModel::new(&arm, CableRouting::with_cables(&arm, cables)).unwrap();
        let (n, dof) = (3, 6);
        let mut rng = Rng(32 + cables as u64);
        for _ in 0..10 {
            let theta = random_theta(&mut rng, n, DEG15);
            let (lo, hi) = (2.0, 5000.0);
            let t = model.cable_tensions(&theta, &payload(), lo, hi).unwrap();
            let tau = arm.gravity_torques(&theta, &payload()).unwrap();
            assert_holds(&model, &theta, &tau, &t, lo, hi);
            let j = model.cable_jacobian(&theta).unwrap();
            let mut r = vec![0.0; n * cables];
            for i in (0..n).rev() {
                let b = remaining(&j, dof, cables, n, i, tau[i], &r);
                let a = block(&j, dof, cables, i, i);
                let cols = vec![
                    a.iter().map(|x| x[0]).collect(),
                    a.iter().map(|x| x[1]).collect(),
                ];
                let s = dykstra(&cols, &b, lo, hi, 20_000);
                r[i * cables..(i + 1) * cables].copy_from_slice(&s);
            }
            let scale = r.iter().fold(1.0, |a: f64, b| a.max(b.abs()));
            for (a, b) in t.iter().zip(&r) {
                assert!(
                    (a - b).abs() <= 1e-6 * scale,
                    "{a} vs {b} ({cables} cables)"
                );
            }
        }
    }
}

#[test]
fn the_segment_choice_is_never_below_the_least_norm_of_the_whole_arm() {
    // the whole problem (all N k tensions at once) by projections: the
    // tip-inwards choice is feasible for it, so never smaller
    let arm = Arm::paper();
    let model = CableModel::default_for(&arm).unwrap();
    let mut rng = Rng(33);
    let mut worst: f64 = 1.0;
    for _ in 0..20 {
        let theta = random_theta(&mut rng, 5, DEG15);
        let (lo, hi) = (5.0, f64::INFINITY);
        let t = model.cable_tensions(&theta, &payload(), lo, hi).unwrap();
        let tau = arm.gravity_torques(&theta, &payload()).unwrap();
        let j = model.cable_jacobian(&theta).unwrap();
        let cols: Vec<Vec<f64>> = (0..10)
            .map(|c| (0..15).map(|r| j[r * 10 + c]).collect())
            .collect();
        let b: Vec<f64> = tau.as_flattened().iter().map(|x| -x).collect();
        let global = dykstra(&cols, &b, lo, hi, 200_000);
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let ratio = norm(&t) / norm(&global);
        assert!(ratio >= 1.0 - 1e-6, "{ratio}");
        worst = worst.max(ratio);
    }
    // the price of solving segment by segment (docs/statics.md): finite,
    // printed for the record
    println!("tip-inwards / whole-arm least norm: at most {worst:.5}");
    assert!(worst.is_finite(), "{worst}");
}

#[test]
fn a_payload_too_heavy_for_the_maximum_names_the_cable_and_the_excess() {
    let arm = Arm::paper();
    let model = CableModel::default_for(&arm).unwrap();
    let theta = vec![[0.05, -0.03]; 5];
    let (lo, hi) = (5.0, 2000.0);
    assert!(model
        .cable_tensions(&theta, &Payload::none(), lo, f64::INFINITY)
        .is_ok());
    let heavy = Payload::point(20.0, Vector3::new(0.05, 0.0, 0.0));
    let mut ws = TensionWorkspace::new(&model);
    let mut out = vec![0.0; 15];
    let limits = TensionLimits::new(lo, hi).unwrap();
    let s = model
        .cable_tensions_into(&theta, &heavy, &limits, &mut ws, &mut out)
        .unwrap()
        .expect("too heavy");
    assert_eq!(s.bound, TensionBound::Maximum);
    assert!(s.required > hi && s.limit == hi);
    assert!((s.excess() - (s.required - hi)).abs() < 1e-9);
    // the segments beyond it are solved, it and those before it are not
    assert!(out[s.segment * 3..].iter().skip(3).all(|x| x.is_finite()));
    assert!(out[..(s.segment + 1) * 3].iter().all(|x| x.is_nan()));
    // `required` is the smallest largest tension of that segment: the
    // reference is the least-max point of its line of solutions
    let j = model.cable_jacobian(&theta).unwrap();
    let tau = arm.gravity_torques(&theta, &heavy).unwrap();
    let i = s.segment;
    let b = remaining(&j, 10, 3, 5, i, tau[i], &out);
    let (tp, nv) = line(&block(&j, 10, 3, i, i), b);
    let mut best = f64::INFINITY;
    // candidates: where two tensions cross, or one sits at lo
    let mut cands = Vec::new();
    for p in 0..3 {
        if nv[p] != 0.0 {
            cands.push((lo - tp[p]) / nv[p]);
        }
        for q in 0..3 {
            if p != q && nv[p] != nv[q] {
                cands.push((tp[q] - tp[p]) / (nv[p] - nv[q]));
            }
        }
    }
    for sv in cands {
        let t: Vec<f64> = (0..3).map(|m| tp[m] + sv * nv[m]).collect();
        if t.iter().all(|&x| x >= lo - 1e-9) {
            best = best.min(t.iter().cloned().fold(f64::MIN, f64::max));
        }
    }
    assert!(
        (s.required - best).abs() <= 1e-9 * best,
        "{} vs {best}",
        s.required
    );
    // the cable named takes that tension at the least-max point
    let err = model.cable_tensions(&theta, &heavy, lo, hi).unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(err, Error::CableTension { ref field, segment, cable, .. }
            if field == "max_tension" && segment == s.segment && cable == s.cable),
        "{text}"
    );
    assert!(
        text.contains(&format!("cable {} of segment {}", s.cable, s.segment)),
        "{text}"
    );
    assert!(text.contains("above max_tension = 2000 N by"), "{text}");
    // just above the figure that segment is held
    let more = TensionLimits::new(lo, s.required * (1.0 + 1e-9)).unwrap();
    let after = model
        .cable_tensions_into(&theta, &heavy, &more, &mut ws, &mut out)
        .unwrap();
    assert!(after.is_none_or(|a| a.segment < s.segment), "{after:?}");
}

/// A routing that loses force closure when bent: small holes far from the
/// joint centre (`tan(t/2) > r / h` turns every cable's pitch gradient the
/// same way).
fn over_centre(arm: &Arm) -> CableModel {
    let segments = (0..arm.segment_count())
        .map(|i| SegmentRouting {
            hole_radius: 0.001,
            offset: i as f64 * 0.3,
            h1: 0.02,
            h2: 0.02,
            drum_radius: 0.01,
        })
        .collect();
    CableModel::new(
        arm,
        CableRouting {
            cables: 3,
            segments,
        },
    )
    .unwrap()
}

#[test]
fn a_pose_where_a_cable_would_have_to_push_says_which_and_how_hard() {
    let arm = uniform_arm(1, 1, 0.1);
    let model = over_centre(&arm);
    let theta = [[0.2, 0.0]];
    let j = model.cable_jacobian(&theta).unwrap();
    // every cable's pitch gradient is negative: pulling only bends it further
    assert!((0..3).all(|c| j[c * 2] < 0.0));
    let err = model
        .cable_tensions(&theta, &Payload::none(), 1.0, f64::INFINITY)
        .unwrap_err();
    let Error::CableTension {
        ref field,
        segment,
        required,
        limit,
        ..
    } = err
    else {
        panic!("{err}")
    };
    assert_eq!((field.as_str(), segment, limit), ("min_tension", 0, 1.0));
    assert!(required < 0.0);
    let text = err.to_string();
    assert!(
        text.contains("(it would have to push)") && text.contains("below min_tension = 1 N"),
        "{text}"
    );
    // the reference: the largest smallest tension on the line of solutions
    let tau = arm.gravity_torques(&theta, &Payload::none()).unwrap();
    let (tp, nv) = line(&block(&j, 2, 3, 0, 0), [-tau[0][0], -tau[0][1]]);
    let mut best = f64::NEG_INFINITY;
    for p in 0..3 {
        for q in 0..3 {
            if p != q && nv[p] != nv[q] {
                let s = (tp[q] - tp[p]) / (nv[p] - nv[q]);
                best = best.max((0..3).map(|m| tp[m] + s * nv[m]).fold(f64::MAX, f64::min));
            }
        }
    }
    assert!(
        (required - best).abs() <= 1e-9 * best.abs(),
        "{required} vs {best}"
    );
    // straight, or with the default routing, it is held
    assert!(model
        .cable_tensions(&[[0.0, 0.0]], &Payload::none(), 1.0, f64::INFINITY)
        .is_ok());
    let default = CableModel::default_for(&arm).unwrap();
    assert!(default
        .cable_tensions(&theta, &Payload::none(), 1.0, f64::INFINITY)
        .is_ok());
}

#[test]
fn with_no_load_every_cable_sits_at_the_pretension() {
    let model = CableModel::default_for(&Arm::paper()).unwrap();
    let t = model
        .cable_tensions(&[[0.0; 2]; 5], &Payload::none(), 7.5, 100.0)
        .unwrap();
    assert!(t.iter().all(|&x| (x - 7.5).abs() < 1e-12), "{t:?}");
    let weightless = Arm::paper().with_gravity(Vector3::zeros()).unwrap();
    let model = CableModel::default_for(&weightless).unwrap();
    let mut rng = Rng(34);
    let theta = random_theta(&mut rng, 5, DEG15);
    let t = model
        .cable_tensions(&theta, &Payload::none(), 0.0, f64::INFINITY)
        .unwrap();
    assert!(t.iter().all(|&x| x == 0.0), "{t:?}");
}

#[test]
fn motor_torques_are_tension_times_drum_radius() {
    let arm = uniform_arm(2, 3, 0.1);
    let mut routing = CableRouting::default_for(&arm);
    routing.segments[1].drum_radius = 0.025;
    let model = CableModel::new(&arm, routing).unwrap();
    let t: Vec<f64> = (0..6).map(|i| 10.0 + i as f64).collect();
    let m = model.motor_torques(&t).unwrap();
    for (c, (a, b)) in m.iter().zip(&t).enumerate() {
        assert_eq!(*a, b * if c < 3 { 0.01 } else { 0.025 });
    }
    let err = model.motor_torques(&t[..5]).unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "tensions"));
}

#[test]
fn along_a_path_each_configuration_is_the_single_call() {
    let arm = Arm::paper();
    let model = CableModel::default_for(&arm).unwrap();
    let mut rng = Rng(35);
    let configs = 25;
    let mut theta: Vec<[f64; 2]> = (0..configs)
        .flat_map(|_| random_theta(&mut rng, 5, 0.03))
        .collect();
    // one configuration (fully bent) that needs more than all the others:
    // a maximum between the two makes it the only one not held
    theta[50..55].copy_from_slice(&[[DEG15, DEG15]; 5]);
    let lo = 5.0;
    let largest = |th: &[[f64; 2]]| {
        let t = model
            .cable_tensions(th, &payload(), lo, f64::INFINITY)
            .unwrap();
        t.iter().fold(0.0, |a: f64, &b| a.max(b))
    };
    let bent = largest(&theta[50..55]);
    let others = theta
        .chunks_exact(5)
        .enumerate()
        .filter(|(c, _)| *c != 10)
        .fold(0.0, |a: f64, (_, th)| a.max(largest(th)));
    assert!(bent > others, "{bent} vs {others}");
    let hi = 0.5 * (bent + others);
    let path = model
        .cable_tensions_along(&theta, &payload(), lo, hi)
        .unwrap();
    assert_eq!(path.configurations, configs);
    let again = model
        .cable_tensions_along(&theta, &payload(), lo, hi)
        .unwrap();
    assert_eq!(bits(&path.tensions), bits(&again.tensions));
    assert_eq!(path.shortfalls, again.shortfalls);
    for (c, th) in theta.chunks_exact(5).enumerate() {
        let tq = &path.torques[c * 5..(c + 1) * 5];
        assert_eq!(tq, arm.gravity_torques(th, &payload()).unwrap().as_slice());
        let ts = &path.tensions[c * 15..(c + 1) * 15];
        match model.cable_tensions(th, &payload(), lo, hi) {
            Ok(t) => {
                assert_eq!(ts, t.as_slice());
                assert!(path.shortfalls[c].is_none());
            }
            Err(e) => assert_eq!(path.shortfalls[c].unwrap().to_error(), e),
        }
        let drum = |c: usize| model.routing().segments[c / 3].drum_radius;
        let m: Vec<f64> = ts.iter().enumerate().map(|(c, t)| t * drum(c)).collect();
        assert_eq!(bits(&path.motor_torques[c * 15..(c + 1) * 15]), bits(&m));
    }
    assert_eq!(path.first_shortfall().map(|s| s.0), Some(10));
    assert!(!path.is_feasible());
    // a motion at rest is the static path
    let zero = vec![[0.0; 2]; theta.len()];
    let moving = model
        .cable_tensions_along_motion(&theta, &zero, &zero, &payload(), lo, hi)
        .unwrap();
    for (a, b) in moving.tensions.iter().zip(&path.tensions) {
        assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0) || (a.is_nan() && b.is_nan()));
    }
    // and a real motion balances the inverse dynamics
    let td: Vec<[f64; 2]> = (0..theta.len())
        .map(|_| [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)])
        .collect();
    let tdd: Vec<[f64; 2]> = (0..theta.len())
        .map(|_| [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)])
        .collect();
    let moving = model
        .cable_tensions_along_motion(&theta, &td, &tdd, &payload(), lo, f64::INFINITY)
        .unwrap();
    for c in 0..configs {
        let r = c * 5..(c + 1) * 5;
        let tau = arm
            .inverse_dynamics(
                &theta[r.clone()],
                &td[r.clone()],
                &tdd[r.clone()],
                &payload(),
            )
            .unwrap();
        assert_eq!(&moving.torques[r.clone()], tau.as_slice());
        assert_holds(
            &model,
            &theta[r],
            &tau,
            &moving.tensions[c * 15..(c + 1) * 15],
            lo,
            f64::INFINITY,
        );
    }
}

#[test]
fn bad_limits_and_inputs_are_typed_errors() {
    let model = CableModel::default_for(&Arm::paper()).unwrap();
    let theta = [[0.0; 2]; 5];
    let p = Payload::none();
    for (lo, hi, field) in [
        (-1.0, 10.0, "min_tension"),
        (f64::NAN, 10.0, "min_tension"),
        (f64::INFINITY, f64::INFINITY, "min_tension"),
        (5.0, 5.0, "max_tension"),
        (5.0, f64::NAN, "max_tension"),
    ] {
        let err = model.cable_tensions(&theta, &p, lo, hi).unwrap_err();
        assert!(
            matches!(err, Error::InvalidParameter { field: ref f, .. } if f == field),
            "{err}"
        );
    }
    let err = model.cable_tensions(&theta[..2], &p, 0.0, 1.0).unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "theta"));
    let err = model
        .cable_tensions_for_torques(&theta, &[[0.0, f64::NAN]; 5], 0.0, 1.0)
        .unwrap_err();
    assert!(matches!(err, Error::NonFinite { ref field, index: 1, .. } if field == "torques"));
    let err = model
        .cable_tensions_along(&theta[..3], &p, 0.0, 1.0)
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "theta"));
    let other = CableModel::default_for(&uniform_arm(2, 2, 0.1)).unwrap();
    let mut ws = TensionWorkspace::new(&other);
    let mut out = vec![0.0; 15];
    let limits = TensionLimits::new(0.0, 1.0).unwrap();
    let err = model
        .cable_tensions_into(&theta, &p, &limits, &mut ws, &mut out)
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { ref field, .. } if field == "workspace"));
}
