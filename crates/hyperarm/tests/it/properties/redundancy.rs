//! Tracking with random objectives and obstacles.

use super::tracking::tracking_case;
use super::*;
use hyperarm::tracking::{track_with, Limits, Redundancy, SolverCoordinates};
use hyperarm::Arm;
use hyperarm::{Avoidance, Objectives, Obstacle};
use nalgebra::Vector3;
use proptest::prelude::*;

fn redundancy_for(arm: &Arm) -> impl Strategy<Value = Redundancy> {
    let origin = arm.base().translation;
    let reach = arm.reach();
    let n = arm.segment_count();
    let p = move || {
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
            .prop_map(move |(x, y, z)| origin + Vector3::new(x, y, z) * reach)
    };
    let obstacle = prop_oneof![
        (p(), 0.01f64..0.3).prop_map(|(center, radius)| Obstacle::Sphere { center, radius }),
        (p(), p(), 0.01f64..0.3).prop_map(|(a, b, radius)| Obstacle::Capsule { a, b, radius }),
        (p(), (0.01f64..0.5, 0.01f64..0.5, 0.01f64..0.5)).prop_map(|(min, (x, y, z))| {
            Obstacle::Box {
                min,
                max: min + Vector3::new(x, y, z),
            }
        }),
    ];
    (
        (
            0.0f64..2.0,
            prop::option::of((
                0.0f64..2.0,
                prop::collection::vec((-0.2f64..0.2, -0.2f64..0.2), n..=n),
            )),
            0.0f64..1.0,
            0.0f64..2.0,
        ),
        prop::collection::vec(obstacle, 0..3),
        (
            0.0f64..0.02,
            0.0f64..0.02,
            0.0f64..0.01,
            0.001f64..0.1,
            1.0f64..50.0,
        ),
    )
        .prop_map(
            |((joint_limits, posture, manipulability, motion), obstacles, (lr, cl, mg, ac, g))| {
                Redundancy {
                    objectives: Objectives {
                        joint_limits,
                        posture: posture
                            .map(|(w, p)| (w, p.into_iter().map(|(a, b)| [a, b]).collect())),
                        manipulability,
                        motion,
                        tensions: None,
                    },
                    obstacles,
                    avoidance: Avoidance {
                        link_radius: lr,
                        clearance: cl,
                        margin: mg,
                        activation: ac,
                        gain: g,
                    },
                }
            },
        )
}

proptest! {
    #![proptest_config(config(32))]

    /// With secondary objectives and obstacles (joint coordinates, exact
    /// limits): a result, no NaN error, no joint beyond its limits when the
    /// start is inside them, `ok` agreeing with the failures.
    #[test]
    fn tracking_with_redundancy_stays_within_limits(
        (arm, mut opts, nodes, red) in tracking_case().prop_flat_map(|(arm, opts, nodes)| {
            let r = redundancy_for(&arm);
            (Just(arm), Just(opts), Just(nodes), r)
        })
    ) {
        opts.coordinates = SolverCoordinates::Joint;
        opts.limits = Limits::Exact;
        let r = track_with(&arm, &nodes, &opts, &red).unwrap();
        let inside = opts.start.is_some()
            || arm.segments().iter().all(|s| s.limits.contains([0.0, 0.0]));
        for (i, n) in r.nodes.iter().enumerate() {
            prop_assert!(n.pos_err.is_finite() && n.dir_err.is_finite(), "node {i}");
            prop_assert!(n.theta.as_flattened().iter().all(|v| v.is_finite()));
            if inside {
                prop_assert!(n.within_limits, "node {i}: {:?}", n.theta);
            }
            if !(n.reached && n.within_limits) {
                prop_assert!(r.failures.iter().any(|f| f.node == i));
            }
        }
        prop_assert_eq!(r.ok, r.failures.is_empty());
    }
}
