//! Pinned results: the node angles of six tracking scenarios, bit for bit as
//! recorded in `tests/data/golden_tracks.json`. A change that moves any
//! angle (a refactor that reorders an operation, a new default) fails here;
//! a change that means to move them re-records the file with
//! `HYPERARM_BLESS_GOLDEN=1 cargo test -p hyperarm --test golden` and says
//! why in its commit.
#![allow(clippy::unwrap_used, missing_docs)]

use hyperarm::nalgebra::Vector3;
use hyperarm::paths::{line, DirectionRule, Node};
use hyperarm::redundancy::objectives::Objectives;
use hyperarm::tracking::{Limits, RateSolver, SolverCoordinates};
use hyperarm::{
    paper_arc, track_with, Arm, Avoidance, Obstacle, Redundancy, TrackOptions, TrackResult,
};
use serde_json::{json, Value};

const FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden_tracks.json");

/// Every 5th node of the paper's arc (21 nodes, 5 deg apart).
fn arc21() -> Vec<Node> {
    paper_arc().into_iter().step_by(5).collect()
}

fn scenarios() -> Vec<(&'static str, Vec<Node>, TrackOptions, Redundancy)> {
    let line31 = line(
        Vector3::new(0.6, -0.3, 1.9),
        Vector3::new(0.6, 0.3, 1.9),
        31,
        &DirectionRule::Tangent,
    )
    .unwrap();
    let slot_line = line(
        Vector3::new(0.6, -0.25, 1.2),
        Vector3::new(0.6, 0.25, 1.2),
        21,
        &DirectionRule::Fixed(Vector3::x()),
    )
    .unwrap();
    let none = Redundancy::default();
    vec![
        ("paper", paper_arc(), TrackOptions::default(), none.clone()),
        (
            "equivalent_pinv_line",
            line31,
            TrackOptions {
                coordinates: SolverCoordinates::Equivalent,
                solver: RateSolver::PseudoInverse,
                ..TrackOptions::default()
            },
            none.clone(),
        ),
        (
            "equivalent_eq29",
            paper_arc(),
            TrackOptions {
                coordinates: SolverCoordinates::Equivalent,
                limits: Limits::PaperBox,
                ..TrackOptions::default()
            },
            none.clone(),
        ),
        (
            "joint_eq29",
            arc21(),
            TrackOptions {
                limits: Limits::PaperBox,
                ..TrackOptions::default()
            },
            none,
        ),
        (
            "objectives",
            arc21(),
            TrackOptions::default(),
            Redundancy {
                objectives: Objectives {
                    joint_limits: 1.0,
                    manipulability: 1.0,
                    motion: 0.5,
                    ..Default::default()
                },
                ..Default::default()
            },
        ),
        (
            "slot_obstacles",
            slot_line,
            TrackOptions::default(),
            Redundancy {
                obstacles: vec![
                    Obstacle::aabb([0.28, -0.45, 0.7], [0.32, 0.45, 1.12]),
                    Obstacle::aabb([0.28, -0.45, 1.26], [0.32, 0.45, 1.6]),
                    Obstacle::sphere([0.45, 0.3, 1.0], 0.05),
                ],
                avoidance: Avoidance {
                    link_radius: 0.03,
                    clearance: 0.02,
                    ..Default::default()
                },
                ..Default::default()
            },
        ),
    ]
}

/// The angles as hex bit patterns, and the counters a change of the loop moves.
fn record(r: &TrackResult) -> Value {
    let bits: Vec<String> = r
        .nodes
        .iter()
        .flat_map(|n| n.theta.as_flattened().to_vec())
        .map(|v| format!("{:016x}", v.to_bits()))
        .collect();
    json!({
        "theta_bits": bits,
        "approach_iterations": r.approach_iterations,
        "approach_restarts": r.approach_restarts,
        "total_iterations": r.total_iterations,
        "failures": r.failures.len(),
        "ok": r.ok,
    })
}

#[test]
fn the_pinned_scenarios_give_their_recorded_angles_bit_for_bit() {
    let arm = Arm::paper();
    let mut got = serde_json::Map::new();
    for (name, nodes, options, red) in scenarios() {
        let r = track_with(&arm, &nodes, &options, &red).unwrap();
        got.insert(name.to_string(), record(&r));
    }
    let got = Value::Object(got);
    if std::env::var_os("HYPERARM_BLESS_GOLDEN").is_some() {
        let text = serde_json::to_string_pretty(&got).unwrap() + "\n";
        std::fs::write(FILE, text).unwrap();
        return;
    }
    let want: Value = serde_json::from_str(&std::fs::read_to_string(FILE).unwrap()).unwrap();
    for (name, w) in want.as_object().unwrap() {
        let g = &got[name];
        for key in [
            "approach_iterations",
            "approach_restarts",
            "total_iterations",
            "failures",
            "ok",
        ] {
            assert_eq!(g[key], w[key], "{name}: {key}");
        }
        let (gb, wb) = (
            g["theta_bits"].as_array().unwrap(),
            w["theta_bits"].as_array().unwrap(),
        );
        assert_eq!(gb.len(), wb.len(), "{name}: node count");
        let value =
            |v: &Value| f64::from_bits(u64::from_str_radix(v.as_str().unwrap(), 16).unwrap());
        let worst = gb
            .iter()
            .zip(wb)
            .map(|(a, b)| (value(a) - value(b)).abs())
            .fold(0.0, f64::max);
        let moved = gb.iter().zip(wb).filter(|(a, b)| a != b).count();
        assert_eq!(
            moved, 0,
            "{name}: {moved} angles moved, by up to {worst:e} rad"
        );
    }
    assert_eq!(
        want.as_object().unwrap().len(),
        got.as_object().unwrap().len(),
        "scenario count"
    );
}
