//! Regression tests for the bugs the property tests and the fuzzers found:
//! one test per bug, each with the input that exposed it.
#![allow(clippy::unwrap_used)]

use crate::common::pose_diff;
use hyperarm::math::trig::wrap_angle;
use std::f64::consts::PI;

/// `wrap_angle` returned values far outside (-pi, pi] for huge angles
/// (`wrap_angle(2.4e82) = -3.4e66`): `angle - TAU * floor(...)` cancels
/// catastrophically. Found by `properties::wrap_angle_range`.
#[test]
fn wrap_angle_stays_in_range_for_huge_angles() {
    for x in [
        2.399090149661984e82,
        -2.399090149661984e82,
        1e17,
        -1e17,
        1e300,
        f64::MAX,
        f64::MIN,
        3.0 * PI,
        -3.0 * PI,
        PI,
        -PI,
    ] {
        let w = wrap_angle(x);
        assert!(w > -PI && w <= PI, "wrap_angle({x:e}) = {w:e}");
    }
    assert_eq!(wrap_angle(-PI), PI);
    assert_eq!(wrap_angle(PI), PI);
    assert!((wrap_angle(7.0) - (7.0 - 2.0 * PI)).abs() < 1e-15);
    assert!(wrap_angle(f64::NAN).is_nan());
}

/// `fk` and `jacobian` returned NaN for a huge but finite bend (`alpha =
/// f64::MAX`: `n alpha / 2` overflowed to inf) although `q` passed the
/// finiteness check. Found by `properties::finite_inputs_give_finite_outputs`.
/// The sums of eq. 5 are 2 pi periodic in alpha; so must be fk and the Jacobian.
#[test]
fn equivalent_arm_is_periodic_in_alpha() {
    let arm = hyperarm::Arm::paper();
    let mut q = [0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2];
    let base = arm.fk(&q).unwrap();
    let jbase = arm.jacobian(&q).unwrap();
    for turns in [1.0, -1.0, 3.0, 1000.0] {
        let mut q2 = q;
        q2[3] += turns * 2.0 * PI;
        let d = pose_diff(&arm.fk(&q2).unwrap(), &base);
        assert!(d.iter().all(|v| v.abs() < 1e-9), "{turns} turns: {d:?}");
        for (a, b) in arm.jacobian(&q2).unwrap().iter().zip(&jbase) {
            for r in 0..6 {
                assert!((a[r] - b[r]).abs() < 1e-8, "{turns} turns: {a:?} vs {b:?}");
            }
        }
    }
    // alpha = 2 pi exactly (as a double): the Jacobian is the straight one's
    q[1] = 2.0 * PI;
    let mut q0 = q;
    q0[1] = 0.0;
    for (a, b) in arm
        .jacobian(&q)
        .unwrap()
        .iter()
        .zip(&arm.jacobian(&q0).unwrap())
    {
        for r in 0..6 {
            assert!((a[r] - b[r]).abs() < 1e-9, "{a:?} vs {b:?}");
        }
    }
    for alpha in [f64::MAX, -f64::MAX, 1e300, 1e17] {
        q[1] = alpha;
        let f = arm.fk(&q).unwrap();
        assert!(
            f.rotation
                .iter()
                .chain(f.translation.iter())
                .all(|v| v.is_finite()),
            "alpha = {alpha:e}: {f:?}"
        );
        for col in arm.jacobian(&q).unwrap() {
            assert!(
                col.iter().all(|v| v.is_finite() && v.abs() < 100.0),
                "{col:?}"
            );
        }
    }
}

/// A routing with a hole radius of 1.8e198 m (or a drum radius of 2e-308 m)
/// passed validation and gave infinite cable lengths (motor angles): the
/// squared piece length overflowed. Found by
/// `properties::cables_arbitrary_routing_never_panics`. Such radii are now
/// refused with the bound.
#[test]
fn cable_routing_refuses_absurd_radii() {
    use hyperarm::cables::{CableModel, CableRouting};
    let arm = hyperarm::Arm::paper();
    let mut r = CableRouting::default_for(&arm);
    r.segments[0].hole_radius = 1.8283354839856254e198;
    let e = CableModel::new(&arm, r).unwrap_err().to_string();
    assert!(
        e.contains("routing.segments[0].hole_radius must be <= 1000 m"),
        "{e}"
    );
    let mut r = CableRouting::default_for(&arm);
    r.segments[3].drum_radius = 2.170958624074834e-308;
    let e = CableModel::new(&arm, r).unwrap_err().to_string();
    assert!(
        e.contains("routing.segments[3].drum_radius must be in [1e-6, 1000] m"),
        "{e}"
    );
    // the largest accepted radii give finite lengths and motor angles
    let mut r = CableRouting::default_for(&arm);
    for s in r.segments.iter_mut() {
        s.drum_radius = 1e-6;
    }
    r.segments[0].hole_radius = 1e3;
    let m = CableModel::new(&arm, r).unwrap();
    let theta = vec![[0.2, -0.2]; 5];
    assert!(m
        .cable_lengths(&theta)
        .unwrap()
        .iter()
        .all(|v| v.is_finite()));
    assert!(m
        .motor_angles(&theta)
        .unwrap()
        .iter()
        .all(|v| v.is_finite()));
}

/// Found by the `tracking` fuzz target: a direction gain of 1.8e308 passed
/// validation, the Euler step overflowed, and the state was reset to the
/// start, here the straight arm (no `start` given), which the limits of this
/// arm exclude, so node 0 ended outside the limits. Fixed by the gain bound
/// `K dt < 2` (the Euler step of eq. 19 diverges beyond): the fuzz input's
/// options are now refused, naming the gain, its value and the bound. With
/// gains within the bound the run still starts outside this arm's limits;
/// what must hold: such a node is never reported as fine.
#[test]
fn tracking_breakdown_is_reported_not_silent() {
    use hyperarm::paths::Node;
    use hyperarm::tracking::{track, ApproachOptions, Gains, Limits, RateSolver, TrackOptions};
    use hyperarm::{Arm, Error, Frame, JointLimits, Segment};
    use nalgebra::Vector3;
    let arm = Arm::new(
        vec![Segment {
            subsegments: 1,
            link_length: 0.9864705882352942,
            limits: JointLimits {
                lower: [-0.9962316182200406, 1.4647058781619897],
                upper: [1.4647058823529413, 1.4647058823529413],
            },
        }],
        Frame::identity(),
    )
    .unwrap();
    let fuzzed = TrackOptions {
        solver: RateSolver::PseudoInverse,
        limits: Limits::Exact,
        gains: Gains {
            position: 1.0000000696163625,
            direction: f64::MAX,
        },
        dt: PI,
        node_time: 12.0 * PI,
        tol_pos: PI,
        tol_dir: 5e-324,
        approach: ApproachOptions {
            gains: Gains::uniform(19.757843138360847),
            dt: PI,
            max_iterations: 103,
            solver: RateSolver::PseudoInverse,
            restarts: 0,
        },
        ..TrackOptions::default()
    };
    let nodes = [Node {
        position: Vector3::new(1.252237370242215, 1.2725882957556205, 1.2439866869430274),
        direction: Vector3::new(-1.0, -1.0, -1.0).normalize(),
    }];
    // refused: first the position gain (K dt = 3.14), then the direction gain
    let e = track(&arm, &nodes, &fuzzed).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { field, .. } if field == "gains.position"),
        "{e:?}"
    );
    assert!(e.to_string().contains("< 2 / dt = 0.6366"), "{e}");
    let direction_only = TrackOptions {
        gains: Gains {
            position: 0.5,
            direction: f64::MAX,
        },
        ..fuzzed.clone()
    };
    let e = track(&arm, &nodes, &direction_only)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("gains.direction must be finite, > 0 and < 2 / dt = 0.6366")
            && e.ends_with("got 1.7976931348623157e308"),
        "{e}"
    );
    // within the bound: tracked, and node 0 outside the limits is a failure
    let opts = TrackOptions {
        gains: Gains::uniform(0.5),
        approach: ApproachOptions {
            gains: Gains::uniform(0.5),
            ..fuzzed.approach
        },
        ..fuzzed
    };
    let r = track(&arm, &nodes, &opts).unwrap();
    assert!(!r.ok);
    for (i, n) in r.nodes.iter().enumerate() {
        assert!(n.pos_err.is_finite() && !n.dir_err.is_nan());
        assert!(n.theta.as_flattened().iter().all(|v| v.is_finite()));
        if !n.within_limits {
            let f = r.failures.iter().find(|f| f.node == i).unwrap();
            assert!(f.reason.contains("outside its limit"), "{}", f.reason);
            assert!(!r.all_within_limits && r.limit_violations > 0);
        }
    }
}

/// Found by the `arm_kinematics` fuzz target: for q with `alpha_3 = -pi/2,
/// beta_3 = pi` the mapped segment has `theta_32 = pi/2` exactly (a universal
/// joint folded to 90 deg, outside every valid limit), where `theta_31`, and
/// with it the roll of the real frame, cannot be recovered from the pose, so
/// `equivalent(joint_angles(q))` moved the end by 0.37 m. Not a bug of the
/// mapping but its singularity (docs/errors.md); the same q with the bend
/// just short of it round-trips.
#[test]
fn round_trip_near_the_gimbal_of_a_universal_joint() {
    use hyperarm::{Arm, Frame, JointLimits, Segment};
    let seg = |n: usize, l: f64| Segment {
        subsegments: n,
        link_length: l,
        limits: JointLimits::symmetric(0.2),
    };
    let arm = Arm::new(
        vec![
            seg(9, 0.1),
            seg(8, 0.1),
            seg(9, 0.68),
            seg(7, 0.68),
            seg(2, 0.91),
        ],
        Frame::identity(),
    )
    .unwrap();
    let mut q = [
        2.605e-319,
        -2.2745153434282437,
        PI,
        2.0 * PI,
        PI,
        -std::f64::consts::FRAC_PI_2,
        -0.36078431372549025,
        -2.2750909547961995,
        -0.36078431372549025,
        -0.36078431372549025,
    ];
    let theta = arm.joint_angles(&q).unwrap();
    assert_eq!(theta[2][1], std::f64::consts::FRAC_PI_2); // the gimbal
                                                          // the mapping itself is exact there
    let f = arm.fk(&q).unwrap();
    let real = arm.fk_joints(&theta).unwrap();
    assert!((f.translation - real.translation).norm() < 1e-12);
    // just short of it the round trip holds
    q[5] = -1.5;
    let theta = arm.joint_angles(&q).unwrap();
    assert!(theta.iter().all(|t| t[1].abs() < 1.52), "{theta:?}");
    let q2 = arm.equivalent(&theta).unwrap();
    let f2 = arm.fk(&q2).unwrap();
    let f = arm.fk(&q).unwrap();
    assert!((f.translation - f2.translation).norm() < 1e-11);
    assert!((f.z_axis() - f2.z_axis()).norm() < 1e-11);
}
