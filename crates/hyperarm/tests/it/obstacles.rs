//! Obstacles: the distance functions against brute-force sampling,
//! their gradients against central differences, the links against the full
//! chain, the manipulability gradient, and the checks of bad inputs.
#![allow(clippy::unwrap_used, missing_docs)]

use crate::common::*;
use hyperarm::redundancy::links::LinkGeometry;
use hyperarm::redundancy::objectives::{joint_limit_gradient, joint_limit_value, Objectives};
use hyperarm::redundancy::obstacles::{closest_segment_segment, MAX_OBSTACLES};
use hyperarm::{
    paper_arc, track_with, Arm, Avoidance, Error, Frame, JointLimits, Obstacle, Redundancy,
    Segment, SolverCoordinates, TrackOptions,
};
use nalgebra::Vector3;

fn v3(rng: &mut Rng, lo: f64, hi: f64) -> Vector3<f64> {
    Vector3::new(
        rng.uniform(lo, hi),
        rng.uniform(lo, hi),
        rng.uniform(lo, hi),
    )
}

fn random_obstacle(rng: &mut Rng, kind: usize) -> Obstacle {
    match kind {
        0 => Obstacle::Sphere {
            center: v3(rng, -1.0, 1.0),
            radius: rng.uniform(0.05, 0.5),
        },
        1 => Obstacle::Capsule {
            a: v3(rng, -1.0, 1.0),
            b: v3(rng, -1.0, 1.0),
            radius: rng.uniform(0.05, 0.5),
        },
        _ => {
            let c = v3(rng, -0.8, 0.8);
            let h = v3(rng, 0.05, 0.6);
            Obstacle::Box {
                min: c - h,
                max: c + h,
            }
        }
    }
}

/// Brute-force distance from a point to a box surface (outside: to the
/// closest sample of the solid; inside: minus the distance to the nearest
/// face by sampling the faces).
fn brute_box(min: &Vector3<f64>, max: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    let n = 60;
    let inside = (0..3).all(|k| p[k] >= min[k] && p[k] <= max[k]);
    let mut best = f64::INFINITY;
    let lerp = |k: usize, i: usize| min[k] + (max[k] - min[k]) * i as f64 / n as f64;
    for i in 0..=n {
        for j in 0..=n {
            // the six faces
            for (fixed, a, b) in [(0, 1, 2), (1, 0, 2), (2, 0, 1)] {
                for side in [min[fixed], max[fixed]] {
                    let mut s = Vector3::zeros();
                    s[fixed] = side;
                    s[a] = lerp(a, i);
                    s[b] = lerp(b, j);
                    best = best.min((p - s).norm());
                }
            }
        }
    }
    if inside {
        -best
    } else {
        best
    }
}

#[test]
fn point_distances_match_brute_force() {
    let mut rng = Rng(81);
    for case in 0..30 {
        let o = random_obstacle(&mut rng, case % 3);
        let p = v3(&mut rng, -1.5, 1.5);
        let (d, n) = o.point_distance(&p);
        assert!((n.norm() - 1.0).abs() < 1e-12);
        let brute = match o {
            Obstacle::Sphere { center, radius } => (p - center).norm() - radius,
            Obstacle::Capsule { a, b, radius } => {
                (0..=4000)
                    .map(|i| (p - (a + (b - a) * (i as f64 / 4000.0))).norm())
                    .fold(f64::INFINITY, f64::min)
                    - radius
            }
            Obstacle::Box { min, max } => brute_box(&min, &max, &p),
        };
        // sampling error: half the diagonal of a cell of the face grid
        let tol = match o {
            Obstacle::Box { min, max } => {
                let cell = (max - min).max() / 60.0;
                cell * std::f64::consts::SQRT_2 / 2.0
            }
            _ => 1e-6,
        };
        assert!(
            d <= brute + 1e-12 && d >= brute - tol,
            "case {case} {o:?} p {p:?}: {d} vs brute {brute}"
        );
        // the gradient: a step along n changes d by the step
        let h = 1e-6;
        let (d2, _) = o.point_distance(&(p + n * h));
        assert!(((d2 - d) / h - 1.0).abs() < 1e-4, "case {case}");
    }
}

#[test]
fn segment_distances_match_brute_force_sampling() {
    let mut rng = Rng(7);
    let mut hits = 0;
    for case in 0..600 {
        let o = random_obstacle(&mut rng, case % 3);
        let p0 = v3(&mut rng, -1.5, 1.5);
        // some short segments, some long ones, some degenerate
        let p1 = match case % 7 {
            0 => p0,
            1 => p0 + v3(&mut rng, -0.01, 0.01),
            _ => v3(&mut rng, -1.5, 1.5),
        };
        let c = o.segment_distance(&p0, &p1);
        assert!((0.0..=1.0).contains(&c.t));
        assert!((c.point - (p0 + (p1 - p0) * c.t)).norm() < 1e-12);
        assert!((o.point_distance(&c.point).0 - c.distance).abs() < 1e-12);
        let n = 4000;
        let brute = (0..=n)
            .map(|i| {
                o.point_distance(&(p0 + (p1 - p0) * (i as f64 / n as f64)))
                    .0
            })
            .fold(f64::INFINITY, f64::min);
        // exact: never above a sample, and below it by at most the sampling
        // error (the sdf is 1-Lipschitz: half a sample spacing)
        let spacing = (p1 - p0).norm() / n as f64;
        assert!(
            c.distance <= brute + 1e-12 && c.distance >= brute - 0.5 * spacing - 1e-12,
            "case {case} {o:?} {p0:?} {p1:?}: {} vs {brute}",
            c.distance
        );
        if c.distance < 0.0 {
            hits += 1;
        }
    }
    assert!(hits > 30, "the cases include intersections ({hits})");
}

#[test]
fn segment_segment_closest_points_parallel_and_degenerate() {
    let z = Vector3::zeros();
    let x = Vector3::x();
    // parallel overlapping: distance 1
    let (t, s) = closest_segment_segment(
        &z,
        &x,
        &Vector3::new(0.5, 1.0, 0.0),
        &Vector3::new(2.0, 1.0, 0.0),
    );
    let d = ((x * t) - Vector3::new(0.5 + 1.5 * s, 1.0, 0.0)).norm();
    assert!((d - 1.0).abs() < 1e-12, "{t} {s}");
    // both degenerate
    assert_eq!(closest_segment_segment(&z, &z, &x, &x), (0.0, 0.0));
    // crossing segments: distance 0 and a unit normal
    let o = Obstacle::capsule([0.5, -1.0, 0.0], [0.5, 1.0, 0.0], 0.1);
    let c = o.segment_distance(&z, &x);
    assert!((c.distance + 0.1).abs() < 1e-12 && (c.normal.norm() - 1.0).abs() < 1e-12);
    assert!((c.normal.dot(&Vector3::z()).abs() - 1.0).abs() < 1e-12);
}

#[test]
fn segment_distance_gradient_matches_central_differences() {
    let mut rng = Rng(3);
    let h = 1e-6;
    let mut checked = 0;
    for case in 0..300 {
        let o = random_obstacle(&mut rng, case % 3);
        let p0 = v3(&mut rng, -1.5, 1.5);
        let p1 = v3(&mut rng, -1.5, 1.5);
        let c = o.segment_distance(&p0, &p1);
        for k in 0..3 {
            for (which, weight) in [(0, 1.0 - c.t), (1, c.t)] {
                let mut e = Vector3::zeros();
                e[k] = h;
                let (a, b) = if which == 0 {
                    (
                        o.segment_distance(&(p0 + e), &p1).distance,
                        o.segment_distance(&(p0 - e), &p1).distance,
                    )
                } else {
                    (
                        o.segment_distance(&p0, &(p1 + e)).distance,
                        o.segment_distance(&p0, &(p1 - e)).distance,
                    )
                };
                // skip kinks (edges of a box, a closest point switching ends)
                if ((a - c.distance) - (c.distance - b)).abs() > 1e-9 {
                    continue;
                }
                let fd = (a - b) / (2.0 * h);
                assert!(
                    (fd - weight * c.normal[k]).abs() < 1e-6,
                    "case {case} {o:?}: {fd} vs {}",
                    weight * c.normal[k]
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 1500, "{checked}");
}

fn obstacles_near(arm: &Arm, theta: &[[f64; 2]], rng: &mut Rng) -> Vec<Obstacle> {
    let pts: Vec<Vector3<f64>> = arm
        .joint_frames(theta)
        .unwrap()
        .iter()
        .map(|f| f.translation)
        .collect();
    let mut out = Vec::new();
    for kind in 0..3 {
        let p = pts[rng.uniform(1.0, (pts.len() - 1) as f64) as usize];
        let off = v3(rng, -0.15, 0.15);
        out.push(match kind {
            0 => Obstacle::Sphere {
                center: p + off,
                radius: 0.05,
            },
            1 => Obstacle::Capsule {
                a: p + off,
                b: p + off + v3(rng, -0.3, 0.3),
                radius: 0.04,
            },
            _ => Obstacle::Box {
                min: p + off - Vector3::new(0.05, 0.08, 0.03),
                max: p + off + Vector3::new(0.06, 0.04, 0.09),
            },
        });
    }
    out
}

#[test]
fn links_are_the_full_chain_joint_centres() {
    let mut rng = Rng(11);
    for (n, m) in [(5, 6), (3, 5), (1, 1), (4, 3)] {
        let arm = uniform_arm(n, m, 0.1);
        let theta = random_theta(&mut rng, n, 15f64.to_radians());
        let mut g = LinkGeometry::new(&arm);
        g.update(&arm, &theta);
        let frames = arm.joint_frames(&theta).unwrap();
        assert_eq!(g.points().len(), frames.len());
        for (p, f) in g.points().iter().zip(&frames) {
            assert!((p - f.translation).norm() < 1e-12);
        }
        // the velocity Jacobian of a link end point against central differences
        let h = 1e-7;
        for k in [0, g.links() / 2, g.links() - 1] {
            let x = g.link(k).1;
            let jac = g.point_jacobian(k, x);
            for (j, col) in jac.iter().enumerate() {
                let mut tp = theta.clone();
                let mut tm = theta.clone();
                tp[j / 2][j % 2] += h;
                tm[j / 2][j % 2] -= h;
                let fp = arm.joint_frames(&tp).unwrap()[k + 1].translation;
                let fm = arm.joint_frames(&tm).unwrap()[k + 1].translation;
                let fd = (fp - fm) / (2.0 * h);
                assert!((fd - col).norm() < 1e-7, "{n}x{m} link {k} col {j}");
            }
        }
    }
}

#[test]
fn the_largest_point_speed_is_that_of_the_fastest_joint_centre() {
    let mut rng = Rng(23);
    for (n, m) in [(5, 6), (3, 5), (4, 3), (1, 1)] {
        let arm = uniform_arm(n, m, 0.1);
        // one geometry for every configuration: nothing of the last one stays
        let mut g = LinkGeometry::new(&arm);
        for trial in 0..5 {
            let theta = random_theta(&mut rng, n, 15f64.to_radians());
            let rate: Vec<f64> = (0..2 * n).map(|_| rng.uniform(-1.0, 1.0)).collect();
            g.update(&arm, &theta);
            // the joint centres' speeds by central differences along the rates
            let h = 1e-7;
            let moved = |s: f64| -> Vec<[f64; 2]> {
                (theta.iter().zip(rate.chunks_exact(2)))
                    .map(|(t, r)| [t[0] + s * r[0], t[1] + s * r[1]])
                    .collect()
            };
            let fp = arm.joint_frames(&moved(h)).unwrap();
            let fm = arm.joint_frames(&moved(-h)).unwrap();
            let expected = (fp.iter().zip(&fm))
                .map(|(a, b)| ((a.translation - b.translation) / (2.0 * h)).norm())
                .fold(0.0, f64::max);
            let got = g.max_point_speed(&rate);
            assert!(
                (got - expected).abs() < 1e-6 * expected.max(1e-3),
                "{n}x{m} trial {trial}: {got} vs {expected}"
            );
            // the bound that needs no configuration is above it
            let bound = g.point_speed_bound(&rate);
            assert!(bound >= got, "{n}x{m} trial {trial}: bound {bound} < {got}");
        }
        // and met by the straight arm turning one pitch angle (parallel
        // axes, every joint's lever reaching the end along the arm)
        g.update(&arm, &vec![[0.0; 2]; n]);
        for i in 0..n {
            let mut rate = vec![0.0; 2 * n];
            rate[2 * i] = 0.7;
            let (got, bound) = (g.max_point_speed(&rate), g.point_speed_bound(&rate));
            assert!(
                (bound - got).abs() < 1e-12 * bound,
                "{n}x{m} segment {i}: {bound} vs {got}"
            );
        }
    }
}

#[test]
fn clearance_gradients_match_central_differences() {
    let mut rng = Rng(5);
    let arm = Arm::paper();
    let h = 1e-6;
    let mut checked = 0;
    for _ in 0..4 {
        let theta = random_theta(&mut rng, 5, 15f64.to_radians());
        let obstacles = obstacles_near(&arm, &theta, &mut rng);
        let c = arm.link_clearances(&theta, &obstacles, 0.02).unwrap();
        assert_eq!(c.len(), 30 * obstacles.len());
        // the closest pair per obstacle, where the gradient matters
        for (j, _) in obstacles.iter().enumerate() {
            let best = c
                .iter()
                .filter(|x| x.obstacle == j)
                .min_by(|a, b| a.contact.distance.total_cmp(&b.contact.distance))
                .unwrap();
            let idx = best.link * obstacles.len() + j;
            for m in 0..10 {
                let mut tp = theta.clone();
                let mut tm = theta.clone();
                tp[m / 2][m % 2] += h;
                tm[m / 2][m % 2] -= h;
                let dp = arm.link_clearances(&tp, &obstacles, 0.02).unwrap()[idx]
                    .contact
                    .distance;
                let dm = arm.link_clearances(&tm, &obstacles, 0.02).unwrap()[idx]
                    .contact
                    .distance;
                let d0 = best.contact.distance;
                if ((dp - d0) - (d0 - dm)).abs() > 1e-9 {
                    continue; // a kink
                }
                let fd = (dp - dm) / (2.0 * h);
                assert!(
                    (fd - best.gradient[m]).abs() < 1e-6,
                    "obstacle {j} link {} theta {m}: {fd} vs {}",
                    best.link,
                    best.gradient[m]
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 100, "{checked}");
    // min_clearance is the smallest of them
    let theta = random_theta(&mut rng, 5, 0.2);
    let obstacles = obstacles_near(&arm, &theta, &mut rng);
    let all = arm.link_clearances(&theta, &obstacles, 0.02).unwrap();
    let m = arm
        .min_clearance(&theta, &obstacles, 0.02)
        .unwrap()
        .unwrap();
    let least = all
        .iter()
        .map(|c| c.contact.distance)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(m.distance, least);
    assert!(arm.min_clearance(&theta, &[], 0.02).unwrap().is_none());
}

#[test]
fn manipulability_gradient_matches_central_differences() {
    let mut rng = Rng(19);
    for (n, m) in [(5, 6), (3, 5), (4, 2)] {
        let arm = uniform_arm(n, m, 0.1);
        for _ in 0..3 {
            let theta = random_theta(&mut rng, n, 15f64.to_radians());
            let (w, g) = arm.manipulability(&theta).unwrap();
            assert!(w > 0.0);
            let central = |k: usize, h: f64| {
                let mut tp = theta.clone();
                let mut tm = theta.clone();
                tp[k / 2][k % 2] += h;
                tm[k / 2][k % 2] -= h;
                (arm.manipulability(&tp).unwrap().0 - arm.manipulability(&tm).unwrap().0)
                    / (2.0 * h)
            };
            let scale = g.iter().fold(w, |m, v| m.max(v.abs()));
            for (k, &gk) in g.iter().enumerate() {
                // Richardson's extrapolation of two central differences
                // (error O(h^4) + rounding); the analytic gradient's
                // regularisation of G (1e-12 of its trace) leaves about 1e-9
                // of the scale at these poses
                let h = 1e-3;
                let fd = (4.0 * central(k, h / 2.0) - central(k, h)) / 3.0;
                assert!(
                    (fd - gk).abs() <= 1e-8 * scale,
                    "{n}x{m} theta {k}: {fd} vs {gk}"
                );
            }
        }
    }
}

#[test]
fn manipulability_is_the_product_of_the_pointing_singular_values() {
    let arm = Arm::paper();
    let mut rng = Rng(2);
    let theta = random_theta(&mut rng, 5, 0.25);
    let (w, _) = arm.manipulability(&theta).unwrap();
    // 5 rows: linear velocity and the angular rows across the end axis
    let cols = arm.joint_jacobian(&theta).unwrap();
    let a = arm.fk_joints(&theta).unwrap().z_axis();
    let b1 = hyperarm::tracking::perpendicular_axis(&a);
    let b2 = a.cross(&b1);
    let j = nalgebra::DMatrix::from_fn(5, 10, |r, c| {
        let col = &cols[c];
        let wv = Vector3::new(col[3], col[4], col[5]);
        match r {
            0..=2 => col[r],
            3 => b1.dot(&wv),
            _ => b2.dot(&wv),
        }
    });
    let sv = j.singular_values();
    let prod: f64 = sv.iter().product();
    assert!((prod - w).abs() < 1e-9 * w, "{prod} vs {w}");
    // the straight arm is singular (no motion along its axis)
    let (w0, g0) = arm.manipulability(&[[0.0; 2]; 5]).unwrap();
    assert!(w0 < 1e-6 && g0.iter().all(|v| v.is_finite()));
}

#[test]
fn the_manipulability_value_alone_is_the_one_with_the_gradient() {
    // the value alone comes from the joint walk, with the gradient from the
    // full chain's axes; also on an arm of mixed segments
    let mixed = Arm::new(
        vec![
            Segment {
                subsegments: 6,
                link_length: 0.1,
                limits: JointLimits::symmetric(0.4),
            },
            Segment {
                subsegments: 5,
                link_length: 0.07,
                limits: JointLimits::symmetric(0.4),
            },
            Segment {
                subsegments: 5,
                link_length: 0.12,
                limits: JointLimits::symmetric(0.4),
            },
            Segment {
                subsegments: 1,
                link_length: 0.2,
                limits: JointLimits::symmetric(0.4),
            },
        ],
        Frame::identity(),
    )
    .unwrap();
    let mut rng = Rng(9);
    for arm in [Arm::paper(), mixed] {
        let n = arm.segment_count();
        for trial in 0..50 {
            let theta = random_theta(&mut rng, n, [0.3, 0.01, 1e-6][trial % 3]);
            let (w, _) = arm.manipulability(&theta).unwrap();
            let v = arm
                .objective_values(&theta, None, None)
                .unwrap()
                .manipulability;
            assert!(
                (w - v).abs() <= 1e-9 * w + 1e-15,
                "{v} vs {w}, theta = {theta:?}"
            );
        }
    }
}

#[test]
fn joint_limit_cost_gradient_matches_central_differences() {
    let arm = Arm::paper();
    let mut rng = Rng(4);
    let theta = random_theta(&mut rng, 5, 0.25);
    let flat = theta.as_flattened().to_vec();
    let mut g = vec![0.0; 10];
    joint_limit_gradient(&arm, &flat, &mut g);
    // cost = dof / 2 * value
    let cost = |t: &[f64]| 5.0 * joint_limit_value(&arm, t);
    for k in 0..10 {
        let mut p = flat.clone();
        let mut m = flat.clone();
        p[k] += 1e-6;
        m[k] -= 1e-6;
        let fd = (cost(&p) - cost(&m)) / 2e-6;
        assert!((fd - g[k]).abs() < 1e-6, "{k}");
    }
    assert_eq!(joint_limit_value(&arm, &[0.0; 10]), 0.0);
    let at = vec![15f64.to_radians(); 10];
    assert!((joint_limit_value(&arm, &at) - 1.0).abs() < 1e-12);
}

fn message(e: Error) -> String {
    e.to_string()
}

#[test]
fn bad_obstacles_objectives_and_avoidance_are_typed_errors() {
    let arm = Arm::paper();
    let nodes = &paper_arc()[..2];
    let opts = TrackOptions::default();
    let run = |red: Redundancy| {
        track_with(&arm, nodes, &opts, &red)
            .map(|_| ())
            .unwrap_err()
    };
    let with_obstacle = |o: Obstacle| Redundancy {
        obstacles: vec![Obstacle::sphere([5.0, 0.0, 0.0], 0.1), o],
        ..Default::default()
    };
    let cases: Vec<(Redundancy, &str)> = vec![
        (
            with_obstacle(Obstacle::sphere([0.0, 0.0, 0.0], -1.0)),
            "obstacles[1].radius must be finite and > 0 m, got -1",
        ),
        (
            with_obstacle(Obstacle::sphere([0.0, f64::NAN, 0.0], 1.0)),
            "obstacles[1].center[1] must be finite, got NaN",
        ),
        (
            with_obstacle(Obstacle::capsule([0.0; 3], [1.0, 0.0, 0.0], 0.0)),
            "obstacles[1].radius must be finite and > 0 m, got 0",
        ),
        (
            with_obstacle(Obstacle::capsule([0.0; 3], [f64::INFINITY, 0.0, 0.0], 0.1)),
            "obstacles[1].b[0] must be finite, got inf",
        ),
        (
            with_obstacle(Obstacle::aabb([0.0, 1.0, 0.0], [1.0, 1.0, 1.0])),
            "obstacles[1].min[1] must be < max[1] = 1, got 1",
        ),
        (
            Redundancy {
                objectives: Objectives {
                    motion: -1.0,
                    ..Default::default()
                },
                ..Default::default()
            },
            "objectives.motion must be finite and >= 0, got -1",
        ),
        (
            Redundancy {
                objectives: Objectives {
                    manipulability: f64::NAN,
                    ..Default::default()
                },
                ..Default::default()
            },
            "objectives.manipulability must be finite and >= 0, got NaN",
        ),
        (
            Redundancy {
                objectives: Objectives {
                    posture: Some((1.0, vec![[0.0; 2]; 3])),
                    ..Default::default()
                },
                ..Default::default()
            },
            "objectives.posture_theta: expected (5, 2)",
        ),
        (
            Redundancy {
                avoidance: Avoidance {
                    link_radius: -0.01,
                    ..Default::default()
                },
                ..Default::default()
            },
            "avoidance.link_radius must be finite and >= 0 m, got -0.01",
        ),
        (
            Redundancy {
                avoidance: Avoidance {
                    activation: 0.0,
                    ..Default::default()
                },
                ..Default::default()
            },
            "avoidance.activation must be finite and > 0 m, got 0",
        ),
        (
            Redundancy {
                avoidance: Avoidance {
                    gain: f64::INFINITY,
                    ..Default::default()
                },
                ..Default::default()
            },
            "avoidance.gain must be finite and > 0 1/s, got inf",
        ),
        (
            Redundancy {
                obstacles: vec![Obstacle::sphere([5.0, 0.0, 0.0], 0.1); MAX_OBSTACLES + 1],
                ..Default::default()
            },
            "obstacles (count) must be <= 1000, got 1001",
        ),
    ];
    for (red, want) in cases {
        let e = run(red);
        assert!(
            matches!(
                e,
                Error::InvalidParameter { .. }
                    | Error::NonFinite { .. }
                    | Error::ShapeMismatch { .. }
            ),
            "{e:?}"
        );
        let m = message(e);
        assert!(m.contains(want), "{m:?} lacks {want:?}");
    }
    // objectives and obstacles need the joint coordinates
    let eq = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        ..Default::default()
    };
    let red = Redundancy {
        objectives: Objectives {
            joint_limits: 1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let m = message(track_with(&arm, nodes, &eq, &red).map(|_| ()).unwrap_err());
    assert!(
        m.contains("coordinates must be joint when secondary objectives"),
        "{m}"
    );
    // the distance functions check their inputs too
    let m = message(
        arm.link_clearances(&[[0.0; 2]; 5], &[Obstacle::sphere([0.0; 3], 0.1)], -1.0)
            .unwrap_err(),
    );
    assert!(
        m.contains("link_radius must be finite and >= 0 m, got -1"),
        "{m}"
    );
    let m = message(arm.manipulability(&[[0.0; 2]; 4]).unwrap_err());
    assert!(m.contains("theta: expected (5, 2)"), "{m}");
}
