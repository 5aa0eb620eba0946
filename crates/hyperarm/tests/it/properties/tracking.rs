//! Tracking on random arms, options and paths: bounded, honest, typed.

use super::*;
use hyperarm::paths::Node;
use hyperarm::tracking::{
    track, ApproachOptions, Gains, Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions,
    LIMIT_TOLERANCE,
};
use hyperarm::{Arm, Error};
use nalgebra::Vector3;
use proptest::prelude::*;

fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| {
        let v = Vector3::new(x, y, z);
        if v.norm() < 1e-3 {
            Vector3::z()
        } else {
            v.normalize()
        }
    })
}

fn rate_solver() -> impl Strategy<Value = RateSolver> {
    prop_oneof![
        Just(RateSolver::PseudoInverse),
        (0.0f64..0.1).prop_map(|damping| RateSolver::DampedLeastSquares { damping }),
        (0.0f64..0.1, 1e-4f64..0.5).prop_map(|(max_damping, threshold)| {
            RateSolver::AdaptiveDamping {
                max_damping,
                threshold,
            }
        }),
    ]
}

/// Small, cheap, valid tracking options covering every switch.
fn track_options() -> impl Strategy<Value = TrackOptions> {
    (
        (
            prop_oneof![
                Just(SolverCoordinates::Joint),
                Just(SolverCoordinates::Equivalent)
            ],
            prop_oneof![Just(TaskRows::Pointing), Just(TaskRows::Full)],
            rate_solver(),
            prop_oneof![Just(Limits::Exact), Just(Limits::PaperBox)],
            (1.0f64..300.0, 1.0f64..300.0),
            1e-4f64..2e-2,
            1usize..15,
        ),
        (
            any::<bool>(),
            1e-9f64..1e-2,
            1e-9f64..1e-2,
            (
                1.0f64..20.0,
                1e-3f64..5e-2,
                1usize..200,
                rate_solver(),
                0usize..3,
            ),
            any::<bool>(),
        ),
    )
        .prop_map(
            |(
                (coordinates, task, solver, limits, (gp, gd), dt, steps),
                (stop_at_tolerance, tol_pos, tol_dir, (ag, adt, ait, asolver, restarts), release),
            )| TrackOptions {
                coordinates,
                task,
                solver,
                limits,
                // within the gain bound K dt < 2 (MAX_GAIN_STEP)
                gains: Gains {
                    position: gp.min(1.9 / dt),
                    direction: gd.min(1.9 / dt),
                },
                dt,
                node_time: dt * steps as f64,
                stop_at_tolerance,
                tol_pos,
                tol_dir,
                start: None,
                approach: ApproachOptions {
                    gains: Gains::uniform(ag),
                    dt: adt,
                    max_iterations: ait,
                    solver: asolver,
                    restarts,
                },
                release_saturated: release,
                time_limit: None,
            },
        )
}

/// An arm of up to 3 small segments, options, a start pose within the
/// limits (or none) and 1..5 nodes, some of them out of reach.
pub(crate) fn tracking_case() -> impl Strategy<Value = (Arm, TrackOptions, Vec<Node>)> {
    (arm(3), track_options()).prop_flat_map(|(arm, opts)| {
        let n = arm.segment_count();
        let reach = arm.reach();
        let origin = arm.base().translation;
        let start = prop::option::of(prop::collection::vec((0.0f64..=1.0, 0.0f64..=1.0), n..=n));
        let nodes = prop::collection::vec(
            (unit_vector(), 0.0f64..1.3, unit_vector()).prop_map(move |(d, r, a)| Node {
                position: origin + d * (r * reach),
                direction: a,
            }),
            1..5,
        );
        (Just(arm), Just(opts), start, nodes).prop_map(|(arm, mut opts, start, nodes)| {
            opts.start = start.map(|s| {
                s.iter()
                    .zip(arm.segments())
                    .map(|((u, v), seg)| {
                        let l = &seg.limits;
                        [
                            l.lower[0] + u * (l.upper[0] - l.lower[0]),
                            l.lower[1] + v * (l.upper[1] - l.lower[1]),
                        ]
                    })
                    .collect()
            });
            (arm, opts, nodes)
        })
    })
}

proptest! {
    #![proptest_config(config(48))]

    /// Tracking with valid input always returns a result; no node's error is
    /// NaN; with the exact limits no real joint ever leaves them; the flags
    /// and failures agree with the figures; the iterations stay bounded.
    #[test]
    fn tracking_stays_within_limits_and_finite((arm, opts, nodes) in tracking_case()) {
        let r = track(&arm, &nodes, &opts).unwrap();
        prop_assert_eq!(r.nodes.len(), nodes.len());
        for (i, n) in r.nodes.iter().enumerate() {
            prop_assert!(n.pos_err.is_finite() && n.pos_err >= 0.0, "node {i}: pos_err {}", n.pos_err);
            prop_assert!(n.dir_err.is_finite() && n.dir_err >= 0.0, "node {i}: dir_err {}", n.dir_err);
            prop_assert!(n.theta.as_flattened().iter().all(|v| v.is_finite()), "node {i}: theta");
            prop_assert!(n.q.iter().all(|v| v.is_finite()), "node {i}: q");
            let within = n.theta.iter().zip(arm.segments()).all(|(t, s)| {
                (0..2).all(|k| {
                    t[k] >= s.limits.lower[k] - LIMIT_TOLERANCE
                        && t[k] <= s.limits.upper[k] + LIMIT_TOLERANCE
                })
            });
            prop_assert_eq!(n.within_limits, within, "node {}", i);
            if opts.limits == Limits::Exact {
                prop_assert!(within, "node {i}: theta {:?} outside the limits", n.theta);
            }
            let f = arm.fk_joints(&n.theta).unwrap();
            prop_assert!((f.translation - n.target.position).norm() - n.pos_err <= 1e-12);
            let reached = n.pos_err <= opts.tol_pos && n.dir_err <= opts.tol_dir;
            prop_assert_eq!(n.reached, reached);
            if !(reached && within) {
                prop_assert!(r.failures.iter().any(|f| f.node == i), "node {i} not listed");
            }
        }
        prop_assert_eq!(r.ok, r.failures.is_empty());
        if opts.limits == Limits::Exact {
            prop_assert!(r.all_within_limits);
            prop_assert_eq!(r.limit_violations, 0);
        }
        let bound = (opts.approach.restarts + 1) * opts.approach.max_iterations
            + nodes.len() * opts.steps_per_node();
        prop_assert!(r.total_iterations <= bound, "{} > {bound}", r.total_iterations);
    }

    /// Tracking with arbitrary floats in the options and nodes: a result or a
    /// typed error naming the field, never a panic.
    #[test]
    fn tracking_with_arbitrary_floats_never_panics(
        arm in arm(2),
        f in prop::collection::vec(any_float(), 12),
        nodes_raw in prop::collection::vec(any_float(), 6..18),
        coordinates in prop_oneof![Just(SolverCoordinates::Joint), Just(SolverCoordinates::Equivalent)],
        limits in prop_oneof![Just(Limits::Exact), Just(Limits::PaperBox)],
        start in prop::option::of(prop::collection::vec(any_float(), 0..6)),
    ) {
        let opts = TrackOptions {
            coordinates,
            limits,
            solver: RateSolver::AdaptiveDamping { max_damping: f[0], threshold: f[1] },
            gains: Gains { position: f[2], direction: f[3] },
            dt: f[4],
            // keep a valid run cheap: at most 20 steps per node
            node_time: if f[5] / f[4] > 20.0 { 20.0 * f[4] } else { f[5] },
            tol_pos: f[6],
            tol_dir: f[7],
            start: start.map(|s| pairs(&s)),
            approach: ApproachOptions {
                gains: Gains::uniform(f[8]),
                dt: f[9],
                max_iterations: 50,
                solver: RateSolver::DampedLeastSquares { damping: f[10] },
                restarts: 1,
            },
            ..TrackOptions::default()
        };
        let nodes: Vec<Node> = nodes_raw
            .chunks_exact(6)
            .map(|c| Node {
                position: Vector3::new(c[0], c[1], c[2]),
                direction: Vector3::new(c[3], c[4], c[5]),
            })
            .collect();
        match track(&arm, &nodes, &opts) {
            Ok(r) => {
                for n in &r.nodes {
                    prop_assert!(n.pos_err.is_finite() || n.target.position.iter().any(|v| v.abs() > 1e150),
                        "pos_err {} for target {:?}", n.pos_err, n.target.position);
                    prop_assert!(!n.dir_err.is_nan());
                    prop_assert!(n.theta.as_flattened().iter().all(|v| v.is_finite()));
                }
            }
            Err(e) => {
                prop_assert!(
                    matches!(e, Error::InvalidParameter { .. } | Error::NonFinite { .. }
                        | Error::ShapeMismatch { .. } | Error::JointLimit { .. }),
                    "{e:?}"
                );
                prop_assert!(!e.to_string().is_empty());
            }
        }
    }
}
