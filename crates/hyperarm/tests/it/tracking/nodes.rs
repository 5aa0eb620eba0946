//! Paths (section V, eqs. 25-27): the arc, lines, waypoints and their
//! checks.

use super::*;
use hyperarm::paths::{self, arc, line, rodrigues, waypoints, Arc, DirectionRule, Node, MAX_NODES};
use hyperarm::tracking::{track, TrackOptions};
use hyperarm::{paper_arc, Arm};
use nalgebra::Vector3;
use std::f64::consts::PI;

#[test]
fn paper_arc_matches_eqs_25_to_27() {
    let a = Arc::paper();
    let oc = Vector3::new(0.35, -0.05, 1.45);
    let r0 = Vector3::new(0.0, 0.3, 0.0);
    let nc = Vector3::z();
    let nodes = paper_arc();
    assert_eq!(nodes.len(), 101);
    assert_eq!(nodes, a.nodes(&paths::paper_direction_rule()).unwrap());
    assert!((nodes[0].position - (oc + r0)).norm() < 1e-15);
    // eta = 90 deg at node 90
    assert!((a.eta(90) - PI / 2.0).abs() < 1e-15);
    assert!((nodes[90].position - (oc + nc.cross(&r0))).norm() < 1e-15);
    assert!((nodes[90].position - Vector3::new(0.05, -0.05, 1.45)).norm() < 1e-15);
    // eta = 100 deg at the last node
    let e = 100f64.to_radians();
    let last = oc + Vector3::new(-0.3 * e.sin(), 0.3 * e.cos(), 0.0);
    assert!((nodes[100].position - last).norm() < 1e-15);
    for n in &nodes {
        assert!((n.position - oc).norm() - 0.3 < 1e-15 && (n.position.z - 1.45).abs() < 1e-15);
        assert_eq!(n.direction, Vector3::x());
    }
    // equal spacing: chord 2 R sin(0.5 deg)
    let chord = 2.0 * 0.3 * (0.5f64.to_radians()).sin();
    for w in nodes.windows(2) {
        assert!(((w[1].position - w[0].position).norm() - chord).abs() < 1e-15);
    }
}

#[test]
fn arc_tangent_is_unit_perpendicular_and_along_travel() {
    let a = Arc {
        centre: Vector3::new(0.1, 0.2, 0.3),
        normal: Vector3::new(1.0, 1.0, 1.0) * 3.0, // normalised by the arc
        radius: Vector3::new(0.2, -0.2, 0.0),
        eta_start: 0.3,
        eta_end: -1.2, // backwards
        nodes: 40,
    };
    let nodes = a.nodes(&DirectionRule::Tangent).unwrap();
    let n = Vector3::new(1.0, 1.0, 1.0).normalize();
    for (i, node) in nodes.iter().enumerate() {
        let radial = node.position - a.centre;
        assert!((radial.norm() - a.radius.norm()).abs() < 1e-15);
        assert!(radial.dot(&n).abs() < 1e-15);
        assert!((node.direction.norm() - 1.0).abs() < 1e-15);
        assert!(node.direction.dot(&radial).abs() < 1e-15);
        assert!(node.direction.dot(&n).abs() < 1e-15);
        assert!((a.tangent(a.eta(i)) - node.direction).norm() < 1e-15);
        if i + 1 < nodes.len() {
            let step = nodes[i + 1].position - node.position;
            assert!(
                step.dot(&node.direction) > 0.0,
                "tangent against the travel at node {i}"
            );
        }
    }
    // R is a rotation
    let r = rodrigues(&n, 0.7);
    assert!(
        (r.transpose() * r - nalgebra::Matrix3::identity())
            .abs()
            .max()
            < 1e-15
    );
    assert!((r.determinant() - 1.0).abs() < 1e-15);
    assert!((r * n - n).norm() < 1e-15);
}

#[test]
fn line_and_waypoints() {
    let p0 = Vector3::new(0.5, 0.1, 2.0);
    let p1 = Vector3::new(0.7, -0.3, 1.6);
    let nodes = line(p0, p1, 5, &DirectionRule::Tangent).unwrap();
    assert_eq!(nodes.len(), 5);
    assert_eq!(nodes[0].position, p0);
    assert_eq!(nodes[4].position, p1);
    assert!((nodes[2].position - (p0 + p1) / 2.0).norm() < 1e-15);
    let t = (p1 - p0).normalize();
    assert!(nodes.iter().all(|n| (n.direction - t).norm() < 1e-15));
    let fixed = line(
        p0,
        p1,
        2,
        &DirectionRule::Fixed(Vector3::new(0.0, 0.0, -2.0)),
    )
    .unwrap();
    assert!(fixed.iter().all(|n| n.direction == -Vector3::z()));

    let pts = [
        Vector3::zeros(),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.0),
    ];
    let w = waypoints(&pts, &DirectionRule::Tangent).unwrap();
    assert_eq!(w[0].direction, Vector3::x());
    assert!((w[1].direction - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() < 1e-15);
    assert_eq!(w[2].direction, Vector3::y());
    let dirs = vec![
        Vector3::new(0.0, 0.0, 5.0),
        Vector3::x(),
        Vector3::new(0.0, -1.0, 1.0),
    ];
    let w = waypoints(&pts, &DirectionRule::PerNode(dirs)).unwrap();
    assert_eq!(w[0].direction, Vector3::z());
    assert!((w[2].direction.norm() - 1.0).abs() < 1e-15);
    // a waypoint path tracked end to end
    let arm = Arm::paper();
    let pts = [
        Vector3::new(0.4, 0.2, 2.0),
        Vector3::new(0.45, 0.2, 2.0),
        Vector3::new(0.5, 0.22, 1.98),
    ];
    let path = waypoints(&pts, &DirectionRule::Tangent).unwrap();
    // 5 cm and 20 deg between nodes: 0.1 s at K_p = 100 leaves 1.4e-6 m;
    // twice the time per node reaches the default tolerance
    let r = track(&arm, &path, &TrackOptions::default()).unwrap();
    let why = &r.failures[0].reason;
    assert!(!r.ok && why.contains("not reached in 100 steps"), "{why}");
    // nothing held the node back, so the reason says what would reach it
    assert!(why.contains("a node_time longer than 0.1 s"), "{why}");
    let slower = TrackOptions {
        node_time: 0.2,
        ..Default::default()
    };
    let r = track(&arm, &path, &slower).unwrap();
    assert!(r.ok, "{:?}", r.failures);
}

#[test]
fn path_validation_names_field_value_and_rule() {
    let ok = Arc::paper();
    let rule = DirectionRule::Tangent;
    let e = err_text(
        Arc {
            normal: Vector3::zeros(),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(
        e.contains("arc.normal must be a non-zero vector, got [0, 0, 0]"),
        "{e}"
    );
    let e = err_text(
        Arc {
            normal: Vector3::new(0.0, 1.0, 1.0),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(
        e.contains("arc.normal must be perpendicular to arc.radius"),
        "{e}"
    );
    let e = err_text(
        Arc {
            radius: Vector3::zeros(),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(e.contains("arc.radius must be a non-zero vector"), "{e}");
    let e = err_text(Arc { nodes: 1, ..ok }.nodes(&rule));
    assert_eq!(e, "arc.nodes must be >= 2, got 1");
    let e = err_text(
        Arc {
            nodes: MAX_NODES + 1,
            ..ok
        }
        .nodes(&rule),
    );
    assert_eq!(
        e,
        format!("arc.nodes must be <= {MAX_NODES}, got {}", MAX_NODES + 1)
    );
    let e = err_text(Arc { eta_end: 0.0, ..ok }.nodes(&rule));
    assert!(
        e.contains("arc.eta_end must be different from arc.eta_start"),
        "{e}"
    );
    let e = err_text(
        Arc {
            eta_end: f64::NAN,
            ..ok
        }
        .nodes(&rule),
    );
    assert!(
        e.contains("arc.eta_end must be finite (rad), got NaN"),
        "{e}"
    );
    let e = err_text(
        Arc {
            centre: Vector3::new(0.0, f64::INFINITY, 0.0),
            ..ok
        }
        .nodes(&rule),
    );
    assert!(e.contains("arc.centre[1] must be finite, got inf"), "{e}");
    let e = err_text(ok.nodes(&DirectionRule::Fixed(Vector3::zeros())));
    assert!(e.contains("direction must be a non-zero vector"), "{e}");
    let e = err_text(ok.nodes(&DirectionRule::PerNode(vec![Vector3::x(); 3])));
    assert!(e.contains("directions: expected 101 directions"), "{e}");
    let mut ds = vec![Vector3::x(); 101];
    ds[7] = Vector3::new(f64::NAN, 0.0, 0.0);
    let e = err_text(ok.nodes(&DirectionRule::PerNode(ds)));
    assert!(e.contains("directions[7]"), "{e}");
    let p = Vector3::new(0.1, 0.2, 0.3);
    let e = err_text(line(p, p, 3, &rule));
    assert!(
        e.contains("line.end must be a finite point different from line.start"),
        "{e}"
    );
    let e = err_text(line(p, -p, 0, &rule));
    assert_eq!(e, "line.nodes must be >= 2, got 0");
    let e = err_text(waypoints(&[p, p, -p], &rule));
    assert!(
        e.contains("waypoints.positions[1] must be different from waypoints.positions[0]"),
        "{e}"
    );
    let e = err_text(waypoints(&[p], &rule));
    assert!(e.contains("must be >= 2, got 1"), "{e}");
    let e = err_text(Node::new(p, Vector3::zeros()));
    assert!(
        e.contains("node.direction must be a non-zero vector"),
        "{e}"
    );
    // the normal need not be unit
    let n = arc(ok.centre, Vector3::z() * 7.0, ok.radius, 0.0, 1.0, 3, &rule).unwrap();
    assert!((n[0].position - (ok.centre + ok.radius)).norm() < 1e-15);
}

#[test]
fn any_non_zero_finite_direction_is_normalised_however_short_or_long() {
    // the squares of 1e-300 underflow and those of 1e300 overflow: the
    // direction is still well defined
    let p = Vector3::new(0.1, 0.2, 1.0);
    for (d, want) in [
        (Vector3::new(0.0, 0.0, 1e-300), Vector3::z()),
        (Vector3::new(0.0, -5e-324, 0.0), -Vector3::y()),
        (
            Vector3::new(1e300, 1e300, 0.0),
            Vector3::new(1.0, 1.0, 0.0).normalize(),
        ),
        (
            Vector3::new(3e-200, 4e-200, 0.0),
            Vector3::new(0.6, 0.8, 0.0),
        ),
    ] {
        let n = Node::new(p, d).unwrap();
        assert!(
            (n.direction - want).norm() < 1e-15,
            "{d:?} -> {:?}",
            n.direction
        );
    }
    let e = Node::new(p, Vector3::zeros()).unwrap_err().to_string();
    assert!(
        e.contains("node.direction must be a non-zero vector, got [0, 0, 0]"),
        "{e}"
    );
    // a tiny arc radius is a radius
    let ok = Arc::paper();
    let tiny = Arc {
        radius: Vector3::new(0.0, 1e-300, 0.0),
        ..ok
    };
    assert!(tiny.nodes(&DirectionRule::Fixed(Vector3::x())).is_ok());
}
