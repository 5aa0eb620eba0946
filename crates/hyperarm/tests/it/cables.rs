//! The cable model against closed forms, an independent world-frame
//! computation, finite differences, symmetry and its own inverse.
#![allow(clippy::unwrap_used)]

use crate::common::*;
use hyperarm::cables::DEFAULT_CABLE_TOLERANCE;
use hyperarm::{
    Arm, CableModel, CableRouting, CableSolveOptions, Error, Frame, JointLimits, Segment,
    SegmentRouting,
};
use nalgebra::Vector3;
use std::f64::consts::PI;

const DEG15: f64 = 0.261_799_387_799_149_4;

fn seg(n: usize, l: f64) -> Segment {
    Segment {
        subsegments: n,
        link_length: l,
        limits: JointLimits::symmetric(DEG15),
    }
}

fn routing(k: usize, segs: Vec<SegmentRouting>) -> CableRouting {
    CableRouting {
        cables: k,
        segments: segs,
    }
}

fn sr(r: f64, offset: f64, h1: f64, h2: f64) -> SegmentRouting {
    SegmentRouting {
        hole_radius: r,
        offset,
        h1,
        h2,
        drum_radius: 0.01,
    }
}

/// Independent reference: the cable as a polyline through its hole points,
/// placed in the world with `Arm::joint_frames`.
fn world_lengths(model: &CableModel, theta: &[[f64; 2]]) -> Vec<f64> {
    let arm = model.arm();
    let r = model.routing();
    let k = r.cables;
    let frames: Vec<Frame> = arm.joint_frames(theta).unwrap();
    // global joint index -> (segment, link length)
    let mut joints = Vec::new();
    for (s, seg) in arm.segments().iter().enumerate() {
        for _ in 0..seg.subsegments {
            joints.push((s, seg.link_length));
        }
    }
    let mut out = Vec::new();
    for i in 0..arm.segment_count() {
        let first_of_i: usize = arm.segments()[..i].iter().map(|s| s.subsegments).sum();
        for m in 0..k {
            let phi = r.hole_angle(i, m);
            let rad = r.segments[i].hole_radius;
            let (x, y) = (rad * phi.cos(), rad * phi.sin());
            let mut pts: Vec<Vector3<f64>> = Vec::new();
            for (g, &(s, l)) in joints.iter().enumerate().take(first_of_i + 1) {
                let (h1, h2) = (r.segments[s].h1, r.segments[s].h2);
                let before = &frames[g];
                let after = &frames[g + 1];
                let centre = before.translation;
                pts.push(before.rotation * Vector3::new(x, y, -h1) + before.translation);
                // the distal link's frame at the joint centre
                assert!(
                    (after.translation - (centre + after.rotation * Vector3::new(0.0, 0.0, l)))
                        .norm()
                        < 1e-12
                );
                pts.push(after.rotation * Vector3::new(x, y, h2) + centre);
            }
            out.push(pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum());
        }
    }
    out
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// A few arms with their routings: the paper's with defaults, odd n, N = 1,
/// unequal segments with k = 4 and k = 5 and uneven offsets.
fn arms() -> Vec<(&'static str, CableModel)> {
    let paper = Arm::paper();
    let odd = uniform_arm(3, 5, 0.05);
    let single = uniform_arm(1, 4, 0.1);
    let single_joint = uniform_arm(1, 1, 0.1);
    let mixed = Arm::new(
        vec![seg(2, 0.12), seg(3, 0.08), seg(1, 0.1), seg(4, 0.06)],
        Frame::identity(),
    )
    .unwrap();
    let mixed_routing = routing(
        4,
        vec![
            sr(0.03, 0.1, 0.01, 0.02),
            sr(0.025, 0.5, 0.015, 0.005),
            sr(0.02, -0.3, 0.0, 0.02),
            sr(0.018, 1.0, 0.01, 0.01),
        ],
    );
    let five = uniform_arm(2, 3, 0.1);
    vec![
        ("paper 5x6", CableModel::default_for(&paper).unwrap()),
        ("3x5 L=0.05", CableModel::default_for(&odd).unwrap()),
        ("1x4", CableModel::default_for(&single).unwrap()),
        ("1x1", CableModel::default_for(&single_joint).unwrap()),
        ("mixed k=4", CableModel::new(&mixed, mixed_routing).unwrap()),
        (
            "2x3 k=5",
            CableModel::new(&five, CableRouting::with_cables(&five, 5)).unwrap(),
        ),
    ]
}

#[test]
fn defaults_are_documented_values() {
    let arm = Arm::paper();
    let r = CableRouting::default_for(&arm);
    assert_eq!(r.cables, 3);
    assert_eq!(r.segments.len(), 5);
    for (i, s) in r.segments.iter().enumerate() {
        assert!((s.hole_radius - 0.02).abs() < 1e-15);
        assert!((s.h1 - 0.01).abs() < 1e-15 && (s.h2 - 0.01).abs() < 1e-15);
        assert_eq!(s.drum_radius, 0.01);
        assert!((s.offset - i as f64 * 2.0 * PI / 15.0).abs() < 1e-15);
    }
    // the 15 holes are 24 deg apart
    let mut angles: Vec<f64> = (0..5)
        .flat_map(|i| (0..3).map(move |m| (i, m)))
        .map(|(i, m)| r.hole_angle(i, m).rem_euclid(2.0 * PI))
        .collect();
    angles.sort_by(f64::total_cmp);
    for w in angles.windows(2) {
        assert!((w[1] - w[0] - 24f64.to_radians()).abs() < 1e-12);
    }
}

#[test]
fn single_axis_bend_matches_closed_form() {
    // one joint: the cable of segment 0 is exactly the one piece
    let arm = uniform_arm(1, 1, 0.1);
    let (r, h) = (0.02, 0.01);
    let model = CableModel::new(&arm, routing(4, vec![sr(r, 0.0, h, h)])).unwrap();
    for t in [-0.5, -DEG15, -0.1, -1e-3, 0.0, 1e-3, 0.1, DEG15, 0.5] {
        let (c, s) = ((t / 2.0f64).cos(), (t / 2.0f64).sin());
        // about y: a positive pitch brings +z towards +x, the hole at phi = 0
        // (on +x) shortens, the opposite one (phi = pi) lengthens
        let l = model.cable_lengths(&[[t, 0.0]]).unwrap();
        assert!((l[0] - 2.0 * (h * c - r * s)).abs() < 1e-15, "t={t} {l:?}");
        assert!((l[2] - 2.0 * (h * c + r * s)).abs() < 1e-15, "t={t} {l:?}");
        // holes on the bending axis (phi = +-pi/2) see only the h term
        assert!((l[1] - 2.0 * h * c).abs() < 1e-15 && (l[3] - 2.0 * h * c).abs() < 1e-15);
        // about x: +z goes towards -y, the hole at phi = pi/2 (+y) lengthens
        let l = model.cable_lengths(&[[0.0, t]]).unwrap();
        assert!((l[1] - 2.0 * (h * c + r * s)).abs() < 1e-15, "t={t} {l:?}");
        assert!((l[3] - 2.0 * (h * c - r * s)).abs() < 1e-15, "t={t} {l:?}");
        assert!((l[0] - 2.0 * h * c).abs() < 1e-15 && (l[2] - 2.0 * h * c).abs() < 1e-15);
    }
}

/// Per crossing, for any hole angle: a pitch bend t gives 2 (h cos(t/2) - r cos(phi) sin(t/2)),
/// a yaw bend 2 (h cos(t/2) + r sin(phi) sin(t/2)). Bending segment 0 of the
/// paper arm alone, the cables of segments 1..4 cross its 6 joints.
#[test]
fn single_axis_bend_per_crossing_on_the_paper_arm() {
    let arm = Arm::paper();
    let model = CableModel::default_for(&arm).unwrap();
    let (r, h) = (0.02, 0.01);
    let rest = model.rest_lengths().to_vec();
    for t in [-DEG15, -0.07, 0.03, DEG15] {
        let (c, s) = ((t / 2.0f64).cos(), (t / 2.0f64).sin());
        for (axis, theta0) in [(0, [t, 0.0]), (1, [0.0, t])] {
            let mut theta = vec![[0.0; 2]; 5];
            theta[0] = theta0;
            let l = model.cable_lengths(&theta).unwrap();
            for i in 0..5 {
                let crossings = if i == 0 { 1.0 } else { 6.0 };
                for m in 0..3 {
                    let phi = model.routing().hole_angle(i, m);
                    let per = if axis == 0 {
                        2.0 * (h * c - r * phi.cos() * s)
                    } else {
                        2.0 * (h * c + r * phi.sin() * s)
                    };
                    let expect = rest[i * 3 + m] + crossings * (per - 2.0 * h);
                    assert!(
                        (l[i * 3 + m] - expect).abs() < 1e-14,
                        "t={t} axis {axis} cable ({i},{m})"
                    );
                }
            }
        }
    }
}

#[test]
fn lengths_match_world_frame_polyline() {
    let mut rng = Rng(61);
    for (name, model) in arms() {
        let n = model.arm().segment_count();
        for _ in 0..40 {
            let theta = random_theta(&mut rng, n, 0.6);
            let a = model.cable_lengths(&theta).unwrap();
            let b = world_lengths(&model, &theta);
            assert!(max_diff(&a, &b) < 1e-13, "{name}: {}", max_diff(&a, &b));
        }
    }
}

#[test]
fn straight_pose_gives_rest_lengths() {
    for (name, model) in arms() {
        let arm = model.arm();
        let n = arm.segment_count();
        let k = model.cables_per_segment();
        let l = model.cable_lengths(&vec![[0.0; 2]; n]).unwrap();
        assert_eq!(l, model.rest_lengths(), "{name}");
        let r = model.routing();
        for i in 0..n {
            let links: f64 = arm.segments()[..i]
                .iter()
                .map(|s| s.subsegments as f64 * s.link_length)
                .sum();
            let expect = r.segments[0].h1 + links + r.segments[i].h2;
            for m in 0..k {
                assert!((l[i * k + m] - expect).abs() < 1e-15, "{name} ({i},{m})");
            }
        }
        assert!(model
            .cable_displacements(&vec![[0.0; 2]; n])
            .unwrap()
            .iter()
            .all(|d| d.abs() < 1e-15));
        assert!(model
            .motor_angles(&vec![[0.0; 2]; n])
            .unwrap()
            .iter()
            .all(|d| d.abs() < 1e-13));
    }
    // the paper arm's cables: 0.02, 0.62, 1.22, 1.82, 2.42 m
    let m = CableModel::default_for(&Arm::paper()).unwrap();
    for i in 0..5 {
        assert!((m.rest_lengths()[3 * i] - (0.02 + 0.6 * i as f64)).abs() < 1e-14);
    }
}

#[test]
fn jacobian_matches_central_differences() {
    let mut rng = Rng(7);
    let step = 1e-6;
    let mut worst: f64 = 0.0;
    for (name, model) in arms() {
        let n = model.arm().segment_count();
        let dof = 2 * n;
        let nc = model.cable_count();
        for trial in 0..20 {
            let theta = if trial == 0 {
                vec![[0.0; 2]; n]
            } else {
                random_theta(&mut rng, n, DEG15 * 2.0)
            };
            let jac = model.cable_jacobian(&theta).unwrap();
            assert_eq!(jac.len(), nc * dof);
            for q in 0..dof {
                let mut tp = theta.clone();
                let mut tm = theta.clone();
                tp[q / 2][q % 2] += step;
                tm[q / 2][q % 2] -= step;
                let lp = model.cable_lengths(&tp).unwrap();
                let lm = model.cable_lengths(&tm).unwrap();
                for c in 0..nc {
                    let fd = (lp[c] - lm[c]) / (2.0 * step);
                    let e = (jac[c * dof + q] - fd).abs();
                    worst = worst.max(e);
                    assert!(
                        e < 1e-8,
                        "{name} cable {c} col {q}: {} vs {fd}",
                        jac[c * dof + q]
                    );
                    // lower block triangular: cables of segment i ignore segments > i
                    if q / 2 > c / model.cables_per_segment() {
                        assert_eq!(jac[c * dof + q], 0.0);
                    }
                }
            }
        }
    }
    assert!(worst > 0.0);
}

#[test]
fn straight_pose_jacobian_in_closed_form() {
    // d l / d theta at rest: -n r cos(phi) per pitch column, +n r sin(phi) per yaw
    let model = CableModel::default_for(&Arm::paper()).unwrap();
    let j = model.cable_jacobian(&[[0.0; 2]; 5]).unwrap();
    for i in 0..5 {
        for m in 0..3 {
            let c = i * 3 + m;
            let phi = model.routing().hole_angle(i, m);
            for s in 0..5 {
                let cross = if s < i {
                    6.0
                } else if s == i {
                    1.0
                } else {
                    0.0
                };
                assert!((j[c * 10 + 2 * s] + cross * 0.02 * phi.cos()).abs() < 1e-15);
                assert!((j[c * 10 + 2 * s + 1] - cross * 0.02 * phi.sin()).abs() < 1e-15);
            }
        }
    }
}

#[test]
fn moving_one_segment_changes_only_its_own_and_distal_cables() {
    let mut rng = Rng(99);
    for (name, model) in arms() {
        let n = model.arm().segment_count();
        let k = model.cables_per_segment();
        for _ in 0..20 {
            let theta = random_theta(&mut rng, n, DEG15);
            let l0 = model.cable_lengths(&theta).unwrap();
            for i in 0..n {
                let mut t = theta.clone();
                t[i][0] += rng.uniform(0.02, 0.05);
                t[i][1] -= rng.uniform(0.02, 0.05);
                let l1 = model.cable_lengths(&t).unwrap();
                for s in 0..n {
                    let d = max_diff(&l0[s * k..(s + 1) * k], &l1[s * k..(s + 1) * k]);
                    if s < i {
                        assert_eq!(d, 0.0, "{name}: segment {i} moved cables of segment {s}");
                    } else {
                        assert!(
                            d > 1e-4,
                            "{name}: segment {i} moved cables of segment {s} by only {d}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn own_cables_cross_only_the_active_joint() {
    // changing the number of passive joints of segment 1 leaves the cables of
    // segments 0 and 1 unchanged and changes those of segment 2
    let a = Arm::new(
        vec![seg(6, 0.1), seg(3, 0.1), seg(6, 0.1)],
        Frame::identity(),
    )
    .unwrap();
    let b = Arm::new(
        vec![seg(6, 0.1), seg(5, 0.1), seg(6, 0.1)],
        Frame::identity(),
    )
    .unwrap();
    let ma = CableModel::default_for(&a).unwrap();
    let mb = CableModel::default_for(&b).unwrap();
    let mut rng = Rng(3);
    for _ in 0..20 {
        let theta = random_theta(&mut rng, 3, DEG15);
        let la = ma.cable_lengths(&theta).unwrap();
        let lb = mb.cable_lengths(&theta).unwrap();
        assert!(max_diff(&la[..6], &lb[..6]) < 1e-15);
        assert!(max_diff(&la[6..], &lb[6..]) > 1e-3);
    }
}

#[test]
fn mirror_symmetric_configurations_give_mirrored_lengths() {
    // k = 4, offset 0 (distinct radii so segments do not share holes):
    // holes at 0, 90, 180, 270 deg in every segment
    let arm = Arm::paper();
    let segs = (0..5)
        .map(|i| sr(0.02 + 0.002 * i as f64, 0.0, 0.01, 0.01))
        .collect();
    let model = CableModel::new(&arm, routing(4, segs)).unwrap();
    // bending segment 0 about x by t vs -t swaps the cables at 90 and 270 deg
    for t in [0.05, DEG15] {
        let mut tp = vec![[0.0; 2]; 5];
        tp[0][1] = t;
        let mut tm = tp.clone();
        tm[0][1] = -t;
        let lp = model.cable_lengths(&tp).unwrap();
        let lm = model.cable_lengths(&tm).unwrap();
        for i in 0..5 {
            let c = 4 * i;
            assert!((lp[c] - lm[c]).abs() < 1e-15 && (lp[c + 2] - lm[c + 2]).abs() < 1e-15);
            assert!((lp[c + 1] - lm[c + 3]).abs() < 1e-15 && (lp[c + 3] - lm[c + 1]).abs() < 1e-15);
            assert!((lp[c + 1] - lp[c + 3]).abs() > 1e-3);
        }
    }
    // any configuration: the mirror y -> -y maps (t1, t2) to (t1, -t2) and
    // hole m to (4 - m) % 4; the mirror x -> -x maps it to (-t1, t2), m to (6 - m) % 4
    let mut rng = Rng(11);
    for _ in 0..50 {
        let theta = random_theta(&mut rng, 5, DEG15);
        let l = model.cable_lengths(&theta).unwrap();
        let my: Vec<[f64; 2]> = theta.iter().map(|t| [t[0], -t[1]]).collect();
        let mx: Vec<[f64; 2]> = theta.iter().map(|t| [-t[0], t[1]]).collect();
        let ly = model.cable_lengths(&my).unwrap();
        let lx = model.cable_lengths(&mx).unwrap();
        for i in 0..5 {
            for m in 0..4 {
                assert!((ly[4 * i + m] - l[4 * i + (4 - m) % 4]).abs() < 1e-14);
                assert!((lx[4 * i + m] - l[4 * i + (6 - m) % 4]).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn inverse_recovers_theta_over_random_configurations() {
    let mut rng = Rng(2025);
    for (name, model) in arms() {
        let n = model.arm().segment_count();
        let mut worst: f64 = 0.0;
        let mut worst_res: f64 = 0.0;
        let mut max_it = 0;
        for trial in 0..200 {
            let theta = if trial == 0 {
                vec![[0.0; 2]; n]
            } else {
                random_theta(&mut rng, n, DEG15)
            };
            let l = model.cable_lengths(&theta).unwrap();
            let fit = model.joint_angles_from_cables(&l).unwrap();
            for (a, b) in fit.theta.iter().zip(&theta) {
                worst = worst.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs());
            }
            worst_res = worst_res.max(fit.residual);
            max_it = max_it.max(fit.iterations);
            assert_eq!(fit.segment_residuals.len(), n);
        }
        assert!(worst < 1e-10, "{name}: worst angle error {worst:e} rad");
        assert!(worst_res < 1e-12, "{name}: worst residual {worst_res:e} m");
        eprintln!("{name}: worst angle error {worst:.1e} rad, residual {worst_res:.1e} m, at most {max_it} iterations");
    }
}

fn cost(model: &CableModel, theta: &[[f64; 2]], l: &[f64]) -> f64 {
    let f = model.cable_lengths(theta).unwrap();
    f.iter().zip(l).map(|(a, b)| (a - b) * (a - b)).sum()
}

#[test]
fn inverse_of_noisy_lengths_is_the_least_squares_fit() {
    let model = CableModel::default_for(&Arm::paper()).unwrap();
    let mut rng = Rng(5);
    let opts = CableSolveOptions {
        tolerance: 1e-5,
        ..Default::default()
    };
    for _ in 0..20 {
        let theta = random_theta(&mut rng, 5, DEG15);
        let mut l = model.cable_lengths(&theta).unwrap();
        for x in l.iter_mut() {
            *x += rng.uniform(-1e-6, 1e-6);
        }
        // the default (exact) tolerance refuses them
        assert!(model.joint_angles_from_cables(&l).is_err());
        let fit = model.joint_angles_from_cables_with(&l, &opts).unwrap();
        assert!(fit.residual < 2e-6, "{}", fit.residual);
        // at least as good as the truth, and a stationary point: J^T r = 0
        assert!(cost(&model, &fit.theta, &l) <= cost(&model, &theta, &l));
        let fitted = model.cable_lengths(&fit.theta).unwrap();
        let j = model.cable_jacobian(&fit.theta).unwrap();
        let rn: f64 = (0..15)
            .map(|c| (fitted[c] - l[c]).powi(2))
            .sum::<f64>()
            .sqrt();
        for q in 0..10 {
            let g: f64 = (0..15).map(|c| j[c * 10 + q] * (fitted[c] - l[c])).sum();
            let col: f64 = (0..15).map(|c| j[c * 10 + q].powi(2)).sum::<f64>().sqrt();
            // relative to the Cauchy-Schwarz bound |column| |r|
            assert!(
                g.abs() < 1e-7 * col * rn,
                "gradient {g:e} vs {:e}",
                col * rn
            );
        }
        // segment 0 is well determined (about 41 rad per m of noise at rest);
        // distal segments much less (see docs/cables.md)
        assert!((fit.theta[0][0] - theta[0][0]).abs() < 5e-4);
        assert!((fit.theta[0][1] - theta[0][1]).abs() < 5e-4);
    }
}

/// Noise amplification of the estimate, `sqrt(diag((J^T J)^-1))` (rad per m of
/// independent length noise), at the straight pose of the paper arm: the
/// figures quoted in docs/cables.md.
#[test]
fn estimate_noise_amplification_grows_five_fold_per_segment() {
    let model = CableModel::default_for(&Arm::paper()).unwrap();
    let j = model.cable_jacobian(&[[0.0; 2]; 5]).unwrap();
    let jm = nalgebra::DMatrix::from_row_slice(15, 10, &j);
    let cov = (jm.transpose() * &jm).try_inverse().unwrap();
    let sd: Vec<f64> = (0..10).map(|q| cov[(q, q)].sqrt()).collect();
    let expect = [40.82, 248.3, 1250.0, 6250.0, 31250.0];
    for i in 0..5 {
        for q in 0..2 {
            assert!(
                (sd[2 * i + q] / expect[i] - 1.0).abs() < 1e-3,
                "segment {i}: {}",
                sd[2 * i + q]
            );
        }
    }
}

#[test]
fn inconsistent_lengths_name_segment_and_residual() {
    let model = CableModel::default_for(&Arm::paper()).unwrap();
    let theta = vec![
        [0.1, -0.05],
        [0.0, 0.2],
        [-0.1, 0.1],
        [0.05, 0.05],
        [0.2, -0.2],
    ];
    let good = model.cable_lengths(&theta).unwrap();
    for seg in 0..5 {
        let mut l = good.clone();
        l[3 * seg + 1] += 1e-3;
        let err = model.joint_angles_from_cables(&l).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, Error::InvalidParameter { .. }), "{msg}");
        assert!(msg.contains(&format!("lengths[{seg}]")), "{msg}");
        assert!(msg.contains(&format!("segment {seg}")), "{msg}");
        assert!(msg.contains("residual") && msg.contains("e-4 m"), "{msg}");
    }
    // far from any configuration
    let err = model.joint_angles_from_cables(&[0.5; 15]).unwrap_err();
    assert!(err.to_string().contains("residual"), "{err}");
    // shape and finiteness
    let err = model.joint_angles_from_cables(&good[..14]).unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { .. }), "{err}");
    assert!(err.to_string().contains("(5, 3)"), "{err}");
    let mut l = good.clone();
    l[4] = f64::NAN;
    let err = model.joint_angles_from_cables(&l).unwrap_err();
    assert!(matches!(err, Error::NonFinite { index: 4, .. }), "{err}");
    // options
    let bad = CableSolveOptions {
        tolerance: 0.0,
        ..Default::default()
    };
    let err = model
        .joint_angles_from_cables_with(&good, &bad)
        .unwrap_err();
    assert!(err.to_string().contains("options.tolerance"), "{err}");
    assert_eq!(
        CableSolveOptions::default().tolerance,
        DEFAULT_CABLE_TOLERANCE
    );
}

#[test]
fn velocities_and_motor_commands() {
    let arm = Arm::paper();
    let mut r = CableRouting::default_for(&arm);
    r.segments[3].drum_radius = 0.025;
    let model = CableModel::new(&arm, r).unwrap();
    let mut rng = Rng(17);
    for _ in 0..20 {
        let theta = random_theta(&mut rng, 5, DEG15);
        let td = random_theta(&mut rng, 5, 0.5);
        let st = model.cable_state(&theta, &td).unwrap();
        assert_eq!(st.lengths, model.cable_lengths(&theta).unwrap());
        assert_eq!(st.velocities, model.cable_velocities(&theta, &td).unwrap());
        assert_eq!(st.motor_speeds, model.motor_speeds(&theta, &td).unwrap());
        let ma = model.motor_angles(&theta).unwrap();
        // velocity against a central difference along theta_dot
        let dt = 1e-6;
        let tp: Vec<[f64; 2]> = theta
            .iter()
            .zip(&td)
            .map(|(t, d)| [t[0] + dt * d[0], t[1] + dt * d[1]])
            .collect();
        let tm: Vec<[f64; 2]> = theta
            .iter()
            .zip(&td)
            .map(|(t, d)| [t[0] - dt * d[0], t[1] - dt * d[1]])
            .collect();
        let lp = model.cable_lengths(&tp).unwrap();
        let lm = model.cable_lengths(&tm).unwrap();
        for c in 0..15 {
            let drum = if c / 3 == 3 { 0.025 } else { 0.01 };
            assert!((st.velocities[c] - (lp[c] - lm[c]) / (2.0 * dt)).abs() < 1e-8);
            assert!(
                (st.displacements[c] - (st.lengths[c] - model.rest_lengths()[c])).abs() < 1e-15
            );
            assert!((st.motor_angles[c] - st.displacements[c] / drum).abs() < 1e-13);
            assert!((ma[c] - st.motor_angles[c]).abs() < 1e-13);
            assert!((st.motor_speeds[c] - st.velocities[c] / drum).abs() < 1e-13);
        }
    }
    let theta = vec![[0.0; 2]; 5];
    let err = model.cable_state(&theta, &theta[..4]).unwrap_err();
    assert!(err.to_string().contains("theta_dot"), "{err}");
    let err = model.cable_lengths(&theta[..4]).unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { .. }), "{err}");
}

fn invalid_message(arm: &Arm, r: CableRouting) -> String {
    let err = CableModel::new(arm, r).unwrap_err();
    assert!(matches!(err, Error::InvalidParameter { .. }), "{err}");
    err.to_string()
}

#[test]
fn validation_names_field_value_and_rule() {
    let arm = Arm::paper();
    let d = CableRouting::default_for(&arm);
    let with = |f: &dyn Fn(&mut CableRouting)| {
        let mut r = d.clone();
        f(&mut r);
        invalid_message(&arm, r)
    };
    let m = with(&|r| r.cables = 2);
    assert!(
        m.contains("routing.cables must be >= 3") && m.contains("got 2"),
        "{m}"
    );
    let m = invalid_message(&arm, CableRouting::with_cables(&arm, 1000));
    assert!(m.contains("routing.cables") && m.contains("<= 256"), "{m}");
    let m = with(&|r| {
        r.segments.pop();
    });
    assert!(
        m.contains("routing.segments") && m.contains("4 entries") && m.contains("(5)"),
        "{m}"
    );
    for bad in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let m = with(&|r| r.segments[2].hole_radius = bad);
        assert!(
            m.contains("routing.segments[2].hole_radius must be finite and > 0 m"),
            "{m}"
        );
        let m = with(&|r| r.segments[1].drum_radius = bad);
        assert!(
            m.contains("routing.segments[1].drum_radius must be finite and > 0 m"),
            "{m}"
        );
    }
    let m = with(&|r| r.segments[3].h1 = -0.001);
    assert!(
        m.contains("routing.segments[3].h1 must be finite and >= 0 m, got -0.001"),
        "{m}"
    );
    let m = with(&|r| r.segments[0].h2 = f64::NAN);
    assert!(m.contains("routing.segments[0].h2"), "{m}");
    let m = with(&|r| {
        r.segments[4].h1 = 0.0;
        r.segments[4].h2 = 0.0;
    });
    assert!(m.contains("routing.segments[4].h1 + h2 must be > 0"), "{m}");
    let m = with(&|r| {
        r.segments[1].h1 = 0.05;
        r.segments[1].h2 = 0.05;
    });
    assert!(
        m.contains("routing.segments[1].h1 + h2") && m.contains("< the link length 0.1 m"),
        "{m}"
    );
    let m = with(&|r| {
        r.segments[1].h2 = 0.06;
        r.segments[2].h1 = 0.04;
    });
    assert!(
        m.contains("routing.segments[1].h2 + routing.segments[2].h1") && m.contains("segment 1"),
        "{m}"
    );
    let m = with(&|r| r.segments[2].offset = f64::NAN);
    assert!(
        m.contains("routing.segments[2].offset must be finite"),
        "{m}"
    );
    // a shared hole: segment 3 rotated onto segment 0
    let m = with(&|r| r.segments[3].offset = 2.0 * PI / 3.0);
    assert!(
        m.contains("routing.segments[3].offset")
            && m.contains("segment 0")
            && m.contains("share a hole"),
        "{m}"
    );
    // ... but a different radius is a different hole
    let mut r = d.clone();
    r.segments[3].offset = 2.0 * PI / 3.0;
    r.segments[3].hole_radius = 0.025;
    assert!(CableModel::new(&arm, r).is_ok());
    // defaults are valid for arms of short and unequal links
    let short = Arm::new(
        vec![seg(3, 0.01), seg(2, 0.2), seg(5, 0.003)],
        Frame::identity(),
    )
    .unwrap();
    for k in [3, 4, 7, 256] {
        assert!(CableModel::new(&short, CableRouting::with_cables(&short, k)).is_ok());
    }
}

#[test]
fn inverse_recovers_bends_far_beyond_the_limits() {
    // +-0.8 rad (46 deg) per axis, more than 3 times the paper's limit
    let model = CableModel::default_for(&Arm::paper()).unwrap();
    let mut rng = Rng(8);
    for _ in 0..100 {
        let theta = random_theta(&mut rng, 5, 0.8);
        let l = model.cable_lengths(&theta).unwrap();
        let fit = model.joint_angles_from_cables(&l).unwrap();
        for (a, b) in fit.theta.iter().zip(&theta) {
            assert!((a[0] - b[0]).abs() < 1e-10 && (a[1] - b[1]).abs() < 1e-10);
        }
    }
}

#[test]
fn a_hole_radius_too_small_to_measure_angles_by_is_refused_in_short_form() {
    let arm = Arm::paper();
    for (r, shown) in [(1e-300, "1e-300"), (1e-5, "0.00001"), (9.9e-5, "0.000099")] {
        let mut routing = CableRouting::default_for(&arm);
        routing.segments[2].hole_radius = r;
        let e = CableModel::new(&arm, routing).unwrap_err().to_string();
        assert!(
            e.starts_with(
                "routing.segments[2].hole_radius must be >= 1e-4 m (1e-3 of the link length 0.1 m"
            ),
            "{e}"
        );
        assert!(e.ends_with(&format!("got {shown}")), "{e}");
    }
    let mut routing = CableRouting::default_for(&arm);
    routing.segments[2].hole_radius = 1e-4;
    assert!(CableModel::new(&arm, routing).is_ok());
}

#[test]
fn a_fit_beyond_the_joint_limits_says_so() {
    let arm = Arm::paper();
    let model = CableModel::default_for(&arm).unwrap();
    let inside = vec![[0.1, -0.2]; 5];
    let fit = model
        .joint_angles_from_cables(&model.cable_lengths(&inside).unwrap())
        .unwrap();
    assert!(fit.within_limits);
    let mut beyond = inside.clone();
    beyond[3] = [0.5, 0.1]; // 28.6 deg > 15 deg
    let fit = model
        .joint_angles_from_cables(&model.cable_lengths(&beyond).unwrap())
        .unwrap();
    assert!(max_diff(fit.theta.as_flattened(), beyond.as_flattened()) < 1e-9);
    assert!(!fit.within_limits);
}

#[test]
fn error_messages_show_tiny_and_huge_floats_in_exponent_form() {
    let e = Error::invalid("x", 1e-300, "> 0").to_string();
    assert_eq!(e, "x must be > 0, got 1e-300");
    let e = Error::invalid("x", 1.7e308, "finite").to_string();
    assert_eq!(e, "x must be finite, got 1.7e308");
    assert_eq!(
        Error::invalid("x", 0.25, "r").to_string(),
        "x must be r, got 0.25"
    );
}
