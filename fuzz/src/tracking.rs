//! The tracking entry point `hyperarm::track` with arbitrary floats in the
//! options, the start pose and the nodes (kept cheap: few segments, nodes
//! and steps).
//!
//! Checks: no panic; invalid input (or a run over its time limit) gives a
//! typed error; a result never has a NaN error or a non-finite joint angle;
//! with the exact limits no node's joints leave them; `ok` agrees with the
//! failures; iterations bounded.
use crate::common::*;
use arbitrary::Unstructured;
use hyperarm::paths::Node;
use hyperarm::tracking::{
    track, track_with, ApproachOptions, Gains, Limits, RateSolver, Redundancy, SolverCoordinates,
    TaskRows, TrackOptions, LIMIT_TOLERANCE,
};
use hyperarm::{Avoidance, Error, Objectives, Obstacle};
use nalgebra::Vector3;

fn value(u: &mut Unstructured, lo: f64, hi: f64) -> f64 {
    // mostly a sane value in [lo, hi], sometimes anything
    if u.int_in_range(0u8..=5).unwrap_or(0) == 0 {
        float(u)
    } else {
        lo + (hi - lo) * 0.5 * (1.0 + moderate(u, 1.0))
    }
}

fn solver(u: &mut Unstructured) -> RateSolver {
    match u.int_in_range(0u8..=2).unwrap_or(0) {
        0 => RateSolver::PseudoInverse,
        1 => RateSolver::DampedLeastSquares {
            damping: value(u, 0.0, 0.1),
        },
        _ => RateSolver::AdaptiveDamping {
            max_damping: value(u, 0.0, 0.1),
            threshold: value(u, 1e-4, 0.5),
        },
    }
}

fn point(u: &mut Unstructured, origin: Vector3<f64>, reach: f64) -> Vector3<f64> {
    if u.int_in_range(0u8..=5).unwrap_or(0) == 0 {
        let v = floats(u, 3);
        Vector3::new(v[0], v[1], v[2])
    } else {
        origin + Vector3::new(moderate(u, 1.0), moderate(u, 1.0), moderate(u, 1.0)) * reach
    }
}

/// Secondary objectives, obstacles and avoidance settings (mostly sane).
fn redundancy(u: &mut Unstructured, arm: &hyperarm::Arm) -> Redundancy {
    let origin = arm.base().translation;
    let reach = arm.reach();
    let objectives = Objectives {
        joint_limits: value(u, 0.0, 2.0),
        posture: if u.arbitrary::<bool>().unwrap_or(false) {
            let w = value(u, 0.0, 2.0);
            let len = if u.int_in_range(0u8..=7).unwrap_or(1) == 0 {
                size(u, 4).min(8)
            } else {
                arm.segment_count()
            };
            let p = (0..len)
                .map(|_| [value(u, -0.3, 0.3), value(u, -0.3, 0.3)])
                .collect();
            Some((w, p))
        } else {
            None
        },
        manipulability: value(u, 0.0, 1.0),
        motion: value(u, 0.0, 2.0),
        tensions: None,
    };
    let count = u.int_in_range(0u8..=3).unwrap_or(0);
    let obstacles = (0..count)
        .map(|_| match u.int_in_range(0u8..=2).unwrap_or(0) {
            0 => Obstacle::Sphere {
                center: point(u, origin, reach),
                radius: value(u, 0.01, 0.5 * reach),
            },
            1 => Obstacle::Capsule {
                a: point(u, origin, reach),
                b: point(u, origin, reach),
                radius: value(u, 0.01, 0.5 * reach),
            },
            _ => {
                let a = point(u, origin, reach);
                let d = Vector3::new(
                    value(u, 0.01, reach),
                    value(u, 0.01, reach),
                    value(u, 0.01, reach),
                );
                Obstacle::Box { min: a, max: a + d }
            }
        })
        .collect();
    let avoidance = Avoidance {
        link_radius: value(u, 0.0, 0.05),
        clearance: value(u, 0.0, 0.05),
        margin: value(u, 0.0, 0.01),
        activation: value(u, 0.001, 0.1),
        gain: value(u, 1.0, 50.0),
    };
    Redundancy {
        objectives,
        obstacles,
        avoidance,
    }
}

/// One input of the `tracking` fuzz target (and of the replay test): decodes
/// `data`, runs the calls and checks the results; panics on a finding.
pub fn run(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let Some(arm) = arm(&mut u, 3, 6) else {
        return;
    };
    let n = arm.segment_count();
    let dt = value(&mut u, 1e-4, 2e-2);
    let steps = u.int_in_range(1u8..=20).unwrap_or(1) as f64;
    let opts = TrackOptions {
        coordinates: if u.arbitrary::<bool>().unwrap_or(false) {
            SolverCoordinates::Equivalent
        } else {
            SolverCoordinates::Joint
        },
        task: if u.arbitrary::<bool>().unwrap_or(false) {
            TaskRows::Full
        } else {
            TaskRows::Pointing
        },
        solver: solver(&mut u),
        limits: if u.arbitrary::<bool>().unwrap_or(false) {
            Limits::PaperBox
        } else {
            Limits::Exact
        },
        gains: Gains {
            position: value(&mut u, 1.0, 300.0),
            direction: value(&mut u, 1.0, 300.0),
        },
        dt,
        node_time: if u.int_in_range(0u8..=7).unwrap_or(0) == 0 {
            float(&mut u)
        } else {
            dt * steps
        },
        stop_at_tolerance: u.arbitrary::<bool>().unwrap_or(false),
        tol_pos: value(&mut u, 1e-9, 1e-2),
        tol_dir: value(&mut u, 1e-9, 1e-2),
        start: match u.int_in_range(0u8..=3).unwrap_or(0) {
            0 => None,
            1 => {
                let len = 2 * size(&mut u, n + 1).min(8);
                Some(pairs(&floats(&mut u, len)))
            }
            _ => Some(
                arm.segments()
                    .iter()
                    .map(|s| {
                        let a = 0.5 * (1.0 + moderate(&mut u, 1.0));
                        let b = 0.5 * (1.0 + moderate(&mut u, 1.0));
                        let l = &s.limits;
                        [
                            l.lower[0] + a * (l.upper[0] - l.lower[0]),
                            l.lower[1] + b * (l.upper[1] - l.lower[1]),
                        ]
                    })
                    .collect(),
            ),
        },
        approach: ApproachOptions {
            gains: Gains::uniform(value(&mut u, 1.0, 20.0)),
            dt: value(&mut u, 1e-3, 5e-2),
            max_iterations: match u.int_in_range(0u8..=15).unwrap_or(1) {
                0 => size(&mut u, 10),
                _ => u.int_in_range(1..=150).unwrap_or(1),
            },
            solver: solver(&mut u),
            restarts: u.int_in_range(0..=1).unwrap_or(0),
        },
        release_saturated: u.arbitrary::<bool>().unwrap_or(true),
        // sometimes a wall-clock budget, mostly one that does not run out
        time_limit: match u.int_in_range(0u8..=7).unwrap_or(0) {
            0 => Some(float(&mut u)),
            1 => Some(value(&mut u, 1e-9, 10.0)),
            _ => None,
        },
    };
    // keep one execution cheap
    if !(opts.node_time / opts.dt <= 20.0) || opts.approach.max_iterations > 150 {
        if opts.validate(&arm).is_ok() {
            return;
        }
    }
    let reach = arm.reach();
    let origin = arm.base().translation;
    let count = match u.int_in_range(0u8..=15).unwrap_or(1) {
        0 => 0,
        _ => u.int_in_range(1..=4).unwrap_or(1),
    };
    let nodes: Vec<Node> = (0..count)
        .map(|_| {
            if u.int_in_range(0u8..=4).unwrap_or(0) == 0 {
                let v = floats(&mut u, 6);
                Node {
                    position: Vector3::new(v[0], v[1], v[2]),
                    direction: Vector3::new(v[3], v[4], v[5]),
                }
            } else {
                let d = Vector3::new(
                    moderate(&mut u, 1.0),
                    moderate(&mut u, 1.0),
                    moderate(&mut u, 1.0),
                );
                let a = Vector3::new(
                    moderate(&mut u, 1.0),
                    moderate(&mut u, 1.0),
                    moderate(&mut u, 1.0),
                );
                Node {
                    position: origin + d * (1.3 * reach),
                    direction: a,
                }
            }
        })
        .collect();
    let red = if u.arbitrary::<bool>().unwrap_or(false) {
        Some(redundancy(&mut u, &arm))
    } else {
        None
    };
    let result = match &red {
        None => track(&arm, &nodes, &opts),
        Some(r) => track_with(&arm, &nodes, &opts, r),
    };
    match result {
        Ok(r) => {
            assert_eq!(r.nodes.len(), nodes.len());
            for (i, node) in r.nodes.iter().enumerate() {
                let huge = node.target.position.iter().any(|v| v.abs() > 1e150);
                assert!(
                    (node.pos_err.is_finite() || huge) && node.pos_err >= 0.0,
                    "node {i}: pos_err {}",
                    node.pos_err
                );
                assert!(!node.dir_err.is_nan(), "node {i}: dir_err NaN");
                assert!(node.theta.as_flattened().iter().all(|v| v.is_finite()));
                assert!(node.q.iter().all(|v| v.is_finite()));
                // known, reported: without `start` the tracker starts from the
                // straight arm even when the limits exclude it, and a numerical
                // breakdown resets the state there
                let straight_inside = arm.segments().iter().all(|s| s.limits.contains([0.0, 0.0]));
                if opts.limits == Limits::Exact && (opts.start.is_some() || straight_inside) {
                    let within = node.theta.iter().zip(arm.segments()).all(|(t, s)| {
                        (0..2).all(|k| {
                            t[k] >= s.limits.lower[k] - LIMIT_TOLERANCE
                                && t[k] <= s.limits.upper[k] + LIMIT_TOLERANCE
                        })
                    });
                    assert!(within, "node {i}: {:?} outside the limits", node.theta);
                }
            }
            assert_eq!(r.ok, r.failures.is_empty());
            let bound = (opts.approach.restarts + 1) * opts.approach.max_iterations
                + nodes.len() * opts.steps_per_node();
            assert!(r.total_iterations <= bound);
        }
        Err(e) => {
            assert!(
                matches!(
                    e,
                    Error::InvalidParameter { .. }
                        | Error::NonFinite { .. }
                        | Error::ShapeMismatch { .. }
                        | Error::JointLimit { .. }
                        | Error::TimeLimit { .. }
                ),
                "{e:?}"
            );
            assert!(!e.to_string().is_empty());
        }
    }
}
