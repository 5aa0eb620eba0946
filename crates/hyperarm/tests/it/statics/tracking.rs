//! Tension limits kept in tracking: the tension objective moves the
//! redundant angles away from poses whose tensions would pass the maximum,
//! on the paper's arc with a payload, and what it cannot keep is reported
//! by the tensions along the nodes.

use hyperarm::nalgebra::Vector3;
use hyperarm::redundancy::objectives::Objectives;
use hyperarm::redundancy::tensions::TensionObjective;
use hyperarm::{
    paper_arc, track, track_with, Arm, CableModel, Payload, Redundancy, TensionLimits,
    TrackOptions, TrackResult, DEFAULT_MIN_TENSION,
};

/// The node angles of a run, one after the other.
fn angles(r: &TrackResult) -> Vec<[f64; 2]> {
    r.nodes.iter().flat_map(|n| n.theta.clone()).collect()
}

/// The largest tension of each node (no maximum).
fn node_maxima(model: &CableModel, r: &TrackResult, payload: &Payload) -> Vec<f64> {
    let path = model
        .cable_tensions_along(&angles(r), payload, DEFAULT_MIN_TENSION, f64::INFINITY)
        .unwrap();
    let nc = model.cable_count();
    path.tensions
        .chunks_exact(nc)
        .map(|t| t.iter().fold(0.0, |a: f64, &b| a.max(b)))
        .collect()
}

/// The largest position and direction errors of a run's nodes.
fn worst(r: &TrackResult) -> (f64, f64) {
    r.nodes.iter().fold((0.0f64, 0.0f64), |(p, d), n| {
        (p.max(n.pos_err), d.max(n.dir_err))
    })
}

/// The run with the tension objective at `max_tension`: the node maxima and
/// whether every node met the run's tolerances, after checking that the
/// errors are within the paper's and that every node still over the maximum
/// is reported with its binding cable.
fn kept(max_tension: f64, payload: &Payload) -> (Vec<f64>, bool) {
    let arm = Arm::paper();
    let model = CableModel::default_for(&arm).unwrap();
    let objective = TensionObjective {
        weight: 1.0,
        model: model.clone(),
        payload: *payload,
        limits: TensionLimits::new(DEFAULT_MIN_TENSION, max_tension).unwrap(),
    };
    let red = Redundancy {
        objectives: Objectives {
            tensions: Some(Box::new(objective)),
            ..Default::default()
        },
        ..Default::default()
    };
    let run = track_with(&arm, &paper_arc(), &TrackOptions::default(), &red).unwrap();
    // the paper's tolerances: 0.01 mm and 0.001 deg
    let (p, d) = worst(&run);
    assert!(p < 1e-5 && d < 1e-3f64.to_radians(), "{p} {d}");
    let after = node_maxima(&model, &run, payload);
    let path = model
        .cable_tensions_along(&angles(&run), payload, DEFAULT_MIN_TENSION, max_tension)
        .unwrap();
    for (m, s) in after.iter().zip(&path.shortfalls) {
        assert_eq!(*m > max_tension, s.is_some(), "{m} {s:?}");
        if let Some(s) = s {
            assert!(
                s.required > max_tension && s.segment < 5 && s.cable < 3,
                "{s:?}"
            );
            assert!(s.to_error().to_string().contains("max_tension"));
        }
    }
    (after, run.ok)
}

#[test]
fn the_tension_objective_keeps_the_nodes_within_the_maximum_or_reports_them() {
    let arm = Arm::paper();
    let payload = Payload::point(0.2, Vector3::new(0.0, 0.0, 0.02));
    let model = CableModel::default_for(&arm).unwrap();
    let plain = track(&arm, &paper_arc(), &TrackOptions::default()).unwrap();
    assert!(plain.ok);
    let before = node_maxima(&model, &plain, &payload);
    let mut sorted = before.clone();
    sorted.sort_by(f64::total_cmp);
    let over = |m: &[f64], max: f64| m.iter().filter(|&&t| t > max).count();
    // a maximum that a third of the nodes of the plain run pass: all kept
    let max_tension = sorted[sorted.len() * 2 / 3];
    let (after, ok) = kept(max_tension, &payload);
    assert!(ok);
    eprintln!(
        "max_tension {max_tension:.0} N: nodes over {} -> {}; largest {:.0} -> {:.0} N; errors {:?}",
        over(&before, max_tension),
        over(&after, max_tension),
        sorted[sorted.len() - 1],
        after.iter().fold(0.0f64, |a, &b| a.max(b)),
        worst(&plain),
    );
    assert!(over(&before, max_tension) > 30);
    assert_eq!(over(&after, max_tension), 0);
    // half the smallest node maximum of the plain run: every node of it is
    // over; the objective keeps what it can, the rest is reported (its
    // steep penalty can leave a node beyond the run's tolerance of 1e-6 m,
    // still within the paper's)
    let hard = 0.5 * sorted[0];
    let (after, _) = kept(hard, &payload);
    eprintln!(
        "max_tension {hard:.0} N: nodes over {} -> {}",
        over(&before, hard),
        over(&after, hard)
    );
    assert_eq!(over(&before, hard), before.len());
    assert!(over(&after, hard) < before.len() / 10);
}
