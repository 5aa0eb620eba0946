#![allow(clippy::unwrap_used, missing_docs)]
//! Kinematics against the paper's equations, an independent implementation's
//! reference vectors, and each other.

use crate::common::*;
use hyperarm::{bend_sums, Arm, Error, Frame, JointLimits, Segment};
use nalgebra::{Matrix3, Vector3};

fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

fn reference() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/fk_vectors.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn rows(v: &serde_json::Value) -> [[f64; 4]; 4] {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in v.as_array().unwrap().iter().enumerate() {
        for (j, x) in row.as_array().unwrap().iter().enumerate() {
            m[i][j] = x.as_f64().unwrap();
        }
    }
    m
}

fn arm_of(case: &serde_json::Value) -> Arm {
    uniform_arm(
        case["segments"].as_u64().unwrap() as usize,
        case["subsegments"].as_u64().unwrap() as usize,
        case["link_length"].as_f64().unwrap(),
    )
}

fn max_abs_diff(a: &Frame, b: &[[f64; 4]; 4]) -> f64 {
    let ra = a.to_rows();
    let mut m: f64 = 0.0;
    for i in 0..4 {
        for j in 0..4 {
            m = m.max((ra[i][j] - b[i][j]).abs());
        }
    }
    m
}

#[test]
fn reference_vectors_real_chain() {
    let r = reference();
    let cases = r["real_chain"].as_array().unwrap();
    assert!(cases.len() >= 5);
    for case in cases {
        let arm = arm_of(case);
        let theta: Vec<[f64; 2]> = case["theta"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| [t[0].as_f64().unwrap(), t[1].as_f64().unwrap()])
            .collect();
        let end = arm.fk_joints(&theta).unwrap();
        assert!(max_abs_diff(&end, &rows(&case["end_pose"])) < 1e-12);
        // the traditional DH product gives the same pose
        let dh = arm.fk_chain_dh(&arm.expand(&theta).unwrap()).unwrap();
        assert!(max_abs_diff(&dh, &rows(&case["end_pose"])) < 1e-12);
        let frames = arm.real_segment_frames(&theta).unwrap();
        for (i, (p, z)) in case["segment_end_positions"]
            .as_array()
            .unwrap()
            .iter()
            .zip(case["segment_end_z_axes"].as_array().unwrap())
            .enumerate()
        {
            let f = &frames[i + 1];
            for k in 0..3 {
                assert!((f.translation[k] - p[k].as_f64().unwrap()).abs() < 1e-12);
                assert!((f.z_axis()[k] - z[k].as_f64().unwrap()).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn reference_vectors_equivalent() {
    let r = reference();
    let cases = r["equivalent"].as_array().unwrap();
    assert!(cases.len() >= 5);
    for case in cases {
        let arm = arm_of(case);
        let q: Vec<f64> = case["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let end = arm.fk(&q).unwrap();
        assert!(
            max_abs_diff(&end, &rows(&case["end_pose"])) < 1e-12,
            "{case}"
        );
    }
}

/// Eq. 5 evaluated the long way: n products of Rot(x, alpha) Trans(z, L).
fn segment_by_products(n: usize, l: f64, beta: f64, alpha: f64) -> Frame {
    let mut f = Frame::new(hyperarm::frame::rot_z(beta), Vector3::zeros());
    for _ in 0..n {
        f.rotation *= hyperarm::frame::rot_x(alpha);
        f.translation += f.rotation.column(2) * l;
    }
    f
}

#[test]
fn closed_form_sums_match_loops_down_to_zero() {
    let mut alphas = vec![
        0.0, 1e-300, 1e-12, 1e-8, 1e-6, 1e-4, 1e-3, 0.01, 0.0249, 0.05, 0.3, 1.0, 2.0, 3.1,
    ];
    alphas.extend(alphas.clone().iter().map(|a| -a));
    for n in [1usize, 2, 3, 5, 6, 7, 10, 31, 64, 256] {
        for &a in &alphas {
            let s = bend_sums(n, a);
            let (mut ss, mut sc, mut jc, mut js) = (0.0, 0.0, 0.0, 0.0);
            for j in 1..=n {
                let jf = j as f64;
                ss += (jf * a).sin();
                sc += (jf * a).cos();
                jc += jf * (jf * a).cos();
                js += jf * (jf * a).sin();
            }
            let scale = (n * n) as f64;
            assert!(
                (s.sin_sum - ss).abs() < 1e-13 * scale,
                "n={n} a={a} sin {} vs {ss}",
                s.sin_sum
            );
            assert!((s.cos_sum - sc).abs() < 1e-13 * scale, "n={n} a={a} cos");
            let scale3 = scale * n as f64;
            assert!(
                (s.j_cos_sum - jc).abs() < 1e-13 * scale3,
                "n={n} a={a} jcos {} vs {jc}",
                s.j_cos_sum
            );
            assert!(
                (s.j_sin_sum - js).abs() < 1e-13 * scale3,
                "n={n} a={a} jsin {} vs {js}",
                s.j_sin_sum
            );
            assert!((s.sin_n - (n as f64 * a).sin()).abs() < 1e-13 * n as f64);
        }
    }
}

#[test]
fn closed_form_segment_matches_product_of_eq5() {
    let mut rng = Rng(5);
    for n in 1..=10 {
        for _ in 0..200 {
            let b = rng.uniform(-3.2, 3.2);
            let a = rng.uniform(-0.5, 0.5);
            let f = hyperarm::segment_transform(n, 0.1, b, a);
            let g = segment_by_products(n, 0.1, b, a);
            assert!((f.translation - g.translation).norm() < 1e-14);
            assert!((f.rotation - g.rotation).abs().max() < 1e-14);
        }
    }
}

/// The requirement of the core issue: full-chain FK of joint_angles(q) equals
/// fk(q), at every segment end, over >= 10,000 seeded configurations, N in
/// 1..8, n in 1..10.
#[test]
fn mapped_real_arm_equals_equivalent_arm_everywhere() {
    let mut rng = Rng(2024);
    let mut count = 0;
    let mut worst_p: f64 = 0.0;
    let mut worst_z: f64 = 0.0;
    for big_n in 1..=8 {
        for n in 1..=10 {
            let arm = uniform_arm(big_n, n, 0.1);
            let amax = arm.segments()[0].limits.paper_alpha_max();
            for _ in 0..130 {
                let q = random_q(&mut rng, big_n, amax);
                let theta = arm.joint_angles(&q).unwrap();
                let eq = arm.segment_frames(&q).unwrap();
                let real = arm.real_segment_frames(&theta).unwrap();
                for (e, r) in eq.iter().zip(&real) {
                    worst_p = worst_p.max((e.translation - r.translation).norm());
                    worst_z = worst_z.max(angle_between(&e.z_axis(), &r.z_axis()));
                }
                count += 1;
            }
        }
    }
    assert!(count >= 10_000);
    assert!(worst_p < 1e-12, "worst position {worst_p:e} m");
    assert!(worst_z < 1e-10, "worst direction {worst_z:e} rad");
}

/// docs/kinematics.md (the mapping), measured: eq. 24 applied with the raw beta_i misses by metres.
#[test]
fn naive_mapping_is_wrong_from_segment_two_on() {
    let arm = Arm::paper();
    let mut rng = Rng(9);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let q = random_q(&mut rng, 5, 0.3);
        let naive: Vec<[f64; 2]> = q
            .chunks(2)
            .map(|c| hyperarm::arm::mapping::active_angles(c[0], c[1]))
            .collect();
        let e = arm.fk(&q).unwrap();
        let r = arm.fk_joints(&naive).unwrap();
        worst = worst.max((e.translation - r.translation).norm());
        // segment 1 alone is right
        let e1 = arm.segment_frames(&q).unwrap()[1];
        let r1 = arm.real_segment_frames(&naive).unwrap()[1];
        assert!((e1.translation - r1.translation).norm() < 1e-12);
    }
    assert!(worst > 1.0, "naive mapping error only {worst} m");
}

#[test]
fn roll_of_real_segment_frame() {
    let mut rng = Rng(11);
    for n in 1..=9 {
        let arm = uniform_arm(1, n, 0.1);
        for _ in 0..100 {
            let q = random_q(&mut rng, 1, 0.35);
            let theta = arm.joint_angles(&q).unwrap();
            let e = arm.fk(&q).unwrap();
            let r = arm.fk_joints(&theta).unwrap();
            let rel = e.rotation.transpose() * r.rotation;
            let tau = rel[(1, 0)].atan2(rel[(0, 0)]);
            let want = hyperarm::arm::mapping::segment_roll(n, q[0], q[1]);
            assert!(
                hyperarm::math::trig::wrap_angle(tau - want).abs() < 1e-12,
                "n={n}"
            );
            assert!((rel[(2, 2)] - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn round_trips() {
    let mut rng = Rng(77);
    for big_n in [1, 2, 5, 8] {
        for n in 1..=10 {
            let arm = uniform_arm(big_n, n, 0.1);
            let lim = 15f64.to_radians();
            for _ in 0..100 {
                let theta = random_theta(&mut rng, big_n, lim);
                let q = arm.equivalent(&theta).unwrap();
                let back = arm.joint_angles(&q).unwrap();
                for (a, b) in theta.iter().zip(&back) {
                    assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
                }
                let q = random_q(&mut rng, big_n, 0.36);
                let q2 = arm.equivalent(&arm.joint_angles(&q).unwrap()).unwrap();
                for (a, b) in q.iter().zip(&q2) {
                    assert!(
                        hyperarm::math::trig::wrap_angle(a - b).abs() < 1e-11,
                        "{q:?} {q2:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn straight_pose_maps_to_zero_deterministically() {
    let arm = Arm::paper();
    let q = arm.equivalent(&[[0.0, 0.0]; 5]).unwrap();
    assert!(q.iter().all(|&x| x == 0.0));
    let theta = arm
        .joint_angles(&[1.0, 0.0, -2.0, 0.0, 0.5, 0.0, 0.0, 0.0, 3.0, 0.0])
        .unwrap();
    assert!(theta.iter().flatten().all(|x| x.abs() < 1e-300));
}

fn pose_error(a: &Frame, b: &Frame) -> [f64; 6] {
    let dp = a.translation - b.translation;
    let dr = a.rotation * b.rotation.transpose();
    // small rotation vector of dR
    let w = Vector3::new(
        dr[(2, 1)] - dr[(1, 2)],
        dr[(0, 2)] - dr[(2, 0)],
        dr[(1, 0)] - dr[(0, 1)],
    ) * 0.5;
    [dp[0], dp[1], dp[2], w[0], w[1], w[2]]
}

#[test]
fn equivalent_jacobian_matches_central_differences() {
    let mut rng = Rng(3);
    let h = 1e-6;
    for (big_n, n) in [(1, 1), (2, 3), (5, 6), (4, 7), (3, 10)] {
        let arm = uniform_arm(big_n, n, 0.1);
        for trial in 0..40 {
            let mut q = random_q(&mut rng, big_n, 0.36);
            if trial == 0 {
                q.iter_mut().for_each(|x| *x = 0.0);
            }
            if trial == 1 {
                q.iter_mut().skip(1).step_by(2).for_each(|x| *x = 1e-9);
            }
            let j = arm.jacobian(&q).unwrap();
            for c in 0..q.len() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[c] += h;
                qm[c] -= h;
                let d = pose_error(&arm.fk(&qp).unwrap(), &arm.fk(&qm).unwrap());
                for r in 0..6 {
                    let fd = d[r] / (2.0 * h);
                    assert!(
                        (fd - j[c][r]).abs() < 1e-7,
                        "N={big_n} n={n} col {c} row {r}: {fd} vs {}",
                        j[c][r]
                    );
                }
            }
        }
    }
}

#[test]
fn joint_jacobian_matches_central_differences_and_chain_rule() {
    let mut rng = Rng(4);
    let h = 1e-6;
    for (big_n, n) in [(1, 1), (2, 3), (5, 6), (4, 7), (3, 10)] {
        let arm = uniform_arm(big_n, n, 0.1);
        for trial in 0..30 {
            let mut theta = random_theta(&mut rng, big_n, 0.26);
            if trial == 0 {
                theta.iter_mut().for_each(|t| *t = [0.0, 0.0]);
            }
            let j = arm.joint_jacobian(&theta).unwrap();
            assert!(j.iter().flatten().all(|x| x.is_finite()));
            for c in 0..2 * big_n {
                let mut tp = theta.clone();
                let mut tm = theta.clone();
                tp[c / 2][c % 2] += h;
                tm[c / 2][c % 2] -= h;
                let d = pose_error(&arm.fk_joints(&tp).unwrap(), &arm.fk_joints(&tm).unwrap());
                for r in 0..6 {
                    let fd = d[r] / (2.0 * h);
                    assert!(
                        (fd - j[c][r]).abs() < 1e-7,
                        "N={big_n} n={n} col {c} row {r}"
                    );
                }
            }
            // chain rule: position rows of J_theta equal those of J_q dq/dtheta
            // (where q is differentiable, i.e. away from the straight pose)
            if trial > 0 {
                let q = arm.equivalent(&theta).unwrap();
                let jq = arm.jacobian(&q).unwrap();
                for c in 0..2 * big_n {
                    let mut tp = theta.clone();
                    let mut tm = theta.clone();
                    tp[c / 2][c % 2] += h;
                    tm[c / 2][c % 2] -= h;
                    let qp = arm.equivalent(&tp).unwrap();
                    let qm = arm.equivalent(&tm).unwrap();
                    for r in 0..3 {
                        let v: f64 = (0..q.len())
                            .map(|k| {
                                jq[k][r] * hyperarm::math::trig::wrap_angle(qp[k] - qm[k])
                                    / (2.0 * h)
                            })
                            .sum();
                        assert!(
                            (v - j[c][r]).abs() < 1e-6,
                            "chain rule col {c} row {r}: {v} vs {}",
                            j[c][r]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn dh_table_shape_and_fk() {
    let arm = uniform_arm(2, 3, 0.2);
    let t = arm.dh_table();
    assert_eq!(t.len(), 12);
    assert!(t.iter().all(|r| r.d == 0.0 && r.theta_offset == 0.0));
    assert_eq!(t.iter().filter(|r| r.a != 0.0).count(), 6);
    let mut rng = Rng(8);
    for _ in 0..50 {
        let angles: Vec<f64> = (0..12).map(|_| rng.uniform(-0.5, 0.5)).collect();
        let a = arm.fk_chain(&angles).unwrap();
        let b = arm.fk_chain_dh(&angles).unwrap();
        assert!((a.translation - b.translation).norm() < 1e-14);
        assert!((a.rotation - b.rotation).abs().max() < 1e-14);
    }
}

#[test]
fn base_transform_moves_both_models() {
    let base = Frame::new(
        hyperarm::frame::rot_z(0.7) * hyperarm::frame::rot_x(0.2),
        Vector3::new(1.0, -2.0, 0.5),
    );
    let arm = Arm::paper().with_base(base).unwrap();
    let q = [0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2];
    let e = arm.fk(&q).unwrap();
    let r = arm.fk_joints(&arm.joint_angles(&q).unwrap()).unwrap();
    assert!((e.translation - r.translation).norm() < 1e-12);
    let plain = Arm::paper().fk(&q).unwrap();
    assert!((base.compose(&plain).translation - e.translation).norm() < 1e-14);
}

fn expect_err(r: hyperarm::Result<Arm>, fragment: &str) {
    match r {
        Ok(_) => panic!("expected an error containing {fragment:?}"),
        Err(e) => assert!(e.to_string().contains(fragment), "{e} lacks {fragment:?}"),
    }
}

#[test]
fn model_validation_names_field_value_and_rule() {
    let seg = Segment::paper();
    expect_err(Arm::uniform(0, seg), "segments must be >= 1, got 0");
    expect_err(
        Arm::uniform(10_000, seg),
        "segments must be <= 256, got 10000",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                subsegments: 0,
                ..seg
            },
        ),
        "segments[0].subsegments must be >= 1, got 0",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                subsegments: 1000,
                ..seg
            },
        ),
        "subsegments must be <= 256, got 1000",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                link_length: 0.0,
                ..seg
            },
        ),
        "link_length must be finite, > 0 and <= 1000 m, got 0",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                link_length: 4.4e291,
                ..seg
            },
        ),
        "segments[0].link_length must be finite, > 0 and <= 1000 m, got 4.4e291",
    );
    let far = Frame::new(Matrix3::identity(), Vector3::new(0.0, 2e6, 0.0));
    expect_err(
        Arm::new(vec![seg; 2], far),
        "base translation must be within +-1000000 m per axis, got 2000000",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                link_length: -0.1,
                ..seg
            },
        ),
        "got -0.1",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                link_length: f64::NAN,
                ..seg
            },
        ),
        "got NaN",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                link_length: f64::INFINITY,
                ..seg
            },
        ),
        "got inf",
    );
    let inverted = JointLimits {
        lower: [0.2, -0.2],
        upper: [0.1, 0.2],
    };
    expect_err(
        Arm::uniform(
            2,
            Segment {
                limits: inverted,
                ..seg
            },
        ),
        "limits.lower[0] must be <= the upper limit 0.1, got 0.2",
    );
    let nan = JointLimits {
        lower: [-0.2, f64::NAN],
        upper: [0.1, 0.2],
    };
    expect_err(
        Arm::uniform(2, Segment { limits: nan, ..seg }),
        "limits.lower[1] must be finite, got NaN",
    );
    expect_err(
        Arm::uniform(
            2,
            Segment {
                limits: JointLimits::symmetric(2.0),
                ..seg
            },
        ),
        "inside (-pi/2, pi/2)",
    );
    let mut bad = Frame::identity();
    bad.rotation[(0, 0)] = 2.0;
    expect_err(
        Arm::paper().with_base(bad),
        "base rotation must be a proper rotation",
    );
    bad = Frame::identity();
    bad.translation[1] = f64::NAN;
    expect_err(Arm::paper().with_base(bad), "base must be finite");
}

#[test]
fn input_validation() {
    let arm = Arm::paper();
    let e = arm.fk(&[0.0; 9]).unwrap_err();
    assert_eq!(e.to_string(), "q: expected 10 values (2N, N = 5), got 9");
    let mut q = [0.0; 10];
    q[3] = f64::NAN;
    assert!(matches!(arm.fk(&q), Err(Error::NonFinite { index: 3, .. })));
    assert!(arm
        .fk_joints(&[[0.0; 2]; 4])
        .unwrap_err()
        .to_string()
        .contains("expected (5, 2)"));
    assert!(arm
        .fk_chain(&[0.0; 59])
        .unwrap_err()
        .to_string()
        .contains("expected 60 values"));
    let e = arm
        .check_limits(&[[0.0, 0.0], [0.0, 0.3], [0.0; 2], [0.0; 2], [0.0; 2]])
        .unwrap_err();
    assert!(e
        .to_string()
        .starts_with("theta[1][1] = 0.3 rad is outside the joint limit"));
}

/// The fused passes the tracking loop uses: `fk_jacobian_into` returns the
/// frame of `fk` and the columns of `jacobian`; `fk_joint_jacobian_into` the
/// frame of `fk_joints` and the columns of `joint_jacobian`; and the end
/// position and end axis of that frame are those of the equivalent arm.
#[test]
fn fused_frame_and_jacobian_passes_equal_the_separate_ones() {
    let mut rng = Rng(77);
    for big_n in 1..=6 {
        for n in 1..=9 {
            let arm = uniform_arm(big_n, n, 0.07);
            let amax = arm.segments()[0].limits.paper_alpha_max();
            for _ in 0..40 {
                let q = random_q(&mut rng, big_n, amax);
                let mut cols = vec![[0.0; 6]; 2 * big_n];
                let f = arm.fk_jacobian_into(&q, &mut cols);
                assert_eq!(f, arm.fk(&q).unwrap());
                assert_eq!(cols, arm.jacobian(&q).unwrap());

                let theta = random_theta(&mut rng, big_n, 15f64.to_radians());
                let f = arm.fk_joint_jacobian_into(&theta, &mut cols);
                let real = arm.fk_joints(&theta).unwrap();
                assert!((f.rotation - real.rotation).abs().max() < 1e-12);
                assert!((f.translation - real.translation).norm() < 1e-12);
                assert_eq!(cols, arm.joint_jacobian(&theta).unwrap());
                let eq = arm.fk(&arm.equivalent(&theta).unwrap()).unwrap();
                assert!((f.translation - eq.translation).norm() < 1e-12);
                assert!(angle_between(&f.z_axis(), &eq.z_axis()) < 1e-10);
            }
        }
    }
}
