//! The options: their checks, the time budget, the steps per node.

use super::*;
use hyperarm::tracking::{track, ApproachOptions, Gains, RateSolver, TrackOptions, Tracker};
use hyperarm::{paper_arc, Arm, Error};
use nalgebra::Vector3;

#[test]
fn option_validation_names_field_value_and_rule() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let d = TrackOptions::default();
    let cases: Vec<(TrackOptions, &str)> = vec![
        (
            TrackOptions {
                dt: 0.0,
                ..d.clone()
            },
            "dt must be finite and > 0 s, got 0",
        ),
        (
            TrackOptions {
                dt: f64::NAN,
                ..d.clone()
            },
            "dt must be finite and > 0 s, got NaN",
        ),
        (
            TrackOptions {
                node_time: 1e-4,
                ..d.clone()
            },
            "node_time must be finite and >= dt = 0.001 s, got 0.0001",
        ),
        (
            TrackOptions {
                node_time: 1e6,
                ..d.clone()
            },
            "node_time must be <= 10000000 * dt",
        ),
        (
            TrackOptions {
                gains: Gains::uniform(-1.0),
                ..d.clone()
            },
            "gains.position must be finite and > 0 1/s, got -1",
        ),
        (
            TrackOptions {
                gains: Gains {
                    position: 1.0,
                    direction: f64::INFINITY,
                },
                ..d.clone()
            },
            "gains.direction must be finite and > 0 1/s, got inf",
        ),
        (
            TrackOptions {
                gains: Gains::uniform(1.7e308),
                ..d.clone()
            },
            "gains.position must be finite, > 0 and < 2 / dt = 2000 1/s, got 1.7e308",
        ),
        (
            TrackOptions {
                gains: Gains {
                    position: 100.0,
                    direction: 2000.0,
                },
                ..d.clone()
            },
            "gains.direction must be finite, > 0 and < 2 / dt = 2000 1/s, got 2000",
        ),
        (
            TrackOptions {
                gains: Gains::uniform(50.0),
                dt: 0.05,
                node_time: 0.1,
                ..d.clone()
            },
            "gains.position must be finite, > 0 and < 2 / dt = 40 1/s, got 50",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    gains: Gains::uniform(200.0),
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.gains.position must be finite, > 0 and < 2 / approach.dt = 200 1/s, got 200",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    gains: Gains {
                        position: 5.0,
                        direction: f64::MAX,
                    },
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.gains.direction must be finite, > 0 and < 2 / approach.dt = 200 1/s, got 1.7976931348623157e308",
        ),
        (
            TrackOptions {
                time_limit: Some(0.0),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got 0",
        ),
        (
            TrackOptions {
                time_limit: Some(-1.0),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got -1",
        ),
        (
            TrackOptions {
                time_limit: Some(f64::NAN),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got NaN",
        ),
        (
            TrackOptions {
                time_limit: Some(f64::INFINITY),
                ..d.clone()
            },
            "time_limit must be finite and > 0 s, got inf",
        ),
        (
            TrackOptions {
                tol_pos: 0.0,
                ..d.clone()
            },
            "tol_pos must be finite and > 0 m, got 0",
        ),
        (
            TrackOptions {
                tol_dir: f64::NAN,
                ..d.clone()
            },
            "tol_dir must be finite and > 0 rad, got NaN",
        ),
        (
            TrackOptions {
                solver: RateSolver::DampedLeastSquares { damping: -0.1 },
                ..d.clone()
            },
            "solver.damping must be finite and >= 0, got -0.1",
        ),
        (
            TrackOptions {
                solver: RateSolver::AdaptiveDamping {
                    max_damping: 0.1,
                    threshold: 0.0,
                },
                ..d.clone()
            },
            "solver.threshold must be finite and > 0",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    max_iterations: 0,
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.max_iterations must be in 1..=10000000, got 0",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    restarts: 5000,
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.restarts must be <= 1000, got 5000",
        ),
        (
            TrackOptions {
                approach: ApproachOptions {
                    dt: -1.0,
                    ..d.approach
                },
                ..d.clone()
            },
            "approach.dt must be finite and > 0 s, got -1",
        ),
        (
            TrackOptions {
                start: Some(vec![[0.0, 0.0], [0.5, 0.0], [0.0; 2], [0.0; 2], [0.0; 2]]),
                ..d.clone()
            },
            "start[1][0] = 0.5 rad is outside the joint limit",
        ),
        (
            TrackOptions {
                start: Some(vec![[0.0; 2]; 4]),
                ..d.clone()
            },
            "start: expected (5, 2)",
        ),
        (
            TrackOptions {
                start: Some(vec![
                    [0.0, f64::NAN],
                    [0.0; 2],
                    [0.0; 2],
                    [0.0; 2],
                    [0.0; 2],
                ]),
                ..d.clone()
            },
            "start[1] must be finite, got NaN",
        ),
    ];
    for (opts, fragment) in cases {
        let e = err_text(track(&arm, &nodes, &opts));
        assert!(e.contains(fragment), "{e:?} lacks {fragment:?}");
        assert!(Tracker::new(&arm, opts).is_err());
    }
    // nodes
    let e = err_text(track(&arm, &[], &d));
    assert_eq!(e, "nodes (count) must be >= 1, got 0");
    let mut bad = nodes[..3].to_vec();
    bad[2].direction = Vector3::zeros();
    let e = err_text(track(&arm, &bad, &d));
    assert!(
        e.contains("nodes[2].direction must be a non-zero vector"),
        "{e}"
    );
    bad[2] = nodes[2];
    bad[1].position[0] = f64::NAN;
    assert!(matches!(
        track(&arm, &bad, &d),
        Err(Error::NonFinite { index: 0, .. })
    ));
    // a non-unit target direction is normalised, not rejected
    let mut scaled = nodes[..2].to_vec();
    scaled[1].direction *= 3.0;
    assert!(track(&arm, &scaled, &d).unwrap().ok);
    // the step API checks the state size
    let mut tr = Tracker::new(&arm, d).unwrap();
    let e = err_text(tr.step(&mut [0.0; 9], &nodes[0]));
    assert!(e.contains("state: expected 10 values"), "{e}");
}

#[test]
fn a_time_limit_stops_the_run_with_a_typed_error() {
    let arm = Arm::paper();
    let nodes = paper_arc();
    let tiny = TrackOptions {
        time_limit: Some(1e-9),
        ..Default::default()
    };
    // the clock is read after the first 64 steps of the approach (284 steps
    // from the straight arm), long after 1 ns
    match track(&arm, &nodes, &tiny) {
        Err(Error::TimeLimit {
            field,
            limit,
            elapsed,
            nodes_done,
            nodes: total,
        }) => {
            assert_eq!(field, "time_limit");
            assert_eq!(limit, 1e-9);
            assert!(elapsed > limit, "{elapsed}");
            assert_eq!((nodes_done, total), (0, 101));
        }
        other => panic!("expected Error::TimeLimit, got {other:?}"),
    }
    let e = err_text(track(&arm, &nodes, &tiny));
    assert!(
        e.starts_with("time_limit exceeded: ")
            && e.ends_with(" s elapsed > time_limit = 0.000000001 s, after 0 of 101 nodes"),
        "{e}"
    );
    // the same from a Tracker, which stays usable
    let mut tr = Tracker::new(&arm, tiny).unwrap();
    assert!(matches!(
        tr.track(&nodes[..2]),
        Err(Error::TimeLimit { nodes: 2, .. })
    ));
    let mut x = tr.initial_state();
    tr.approach(&mut x, &nodes[0]).unwrap();
    // no limit and a generous one give the result of the run without it
    let few = &nodes[..12];
    let plain = track(&arm, few, &TrackOptions::default()).unwrap();
    assert!(plain.ok);
    for limit in [None, Some(1e6), Some(f64::MAX)] {
        let opts = TrackOptions {
            time_limit: limit,
            ..Default::default()
        };
        assert_eq!(track(&arm, few, &opts).unwrap(), plain, "{limit:?}");
    }
}

/// A stop flag raised from another thread stops a long run within a few
/// steps with a typed error, lowers the flag, and leaves the tracker usable.
#[test]
fn a_raised_stop_flag_interrupts_a_run_and_an_approach() {
    use std::sync::atomic::Ordering;
    let arm = Arm::paper();
    // a run far longer than the test: 1000 nodes of 100,000 steps each
    let nodes: Vec<_> = paper_arc().into_iter().cycle().take(1000).collect();
    let slow = TrackOptions {
        node_time: 100.0,
        ..Default::default()
    };
    let mut tr = Tracker::new(&arm, slow).unwrap();
    let flag = tr.stop_flag();
    let raiser = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(50));
        flag.store(true, Ordering::Relaxed);
    });
    let r = tr.track(&nodes);
    raiser.join().unwrap();
    match r {
        Err(Error::Interrupted { nodes_done, nodes }) => {
            assert_eq!(nodes, 1000);
            assert!(nodes_done < 1000);
        }
        other => panic!("expected Error::Interrupted, got {other:?}"),
    }
    assert_eq!(
        err_text(Err::<(), _>(Error::Interrupted {
            nodes_done: 3,
            nodes: 10
        })),
        "interrupted after 3 of 10 nodes"
    );
    // the flag was lowered: the next call runs
    assert!(!tr.stop_flag().load(Ordering::Relaxed));
    let mut x = tr.initial_state();
    assert!(tr.approach(&mut x, &nodes[0]).unwrap().1);
    // raised before an approach: it stops at once
    tr.stop_flag().store(true, Ordering::Relaxed);
    let mut x = tr.initial_state();
    assert!(matches!(
        tr.approach(&mut x, &nodes[0]),
        Err(Error::Interrupted { .. })
    ));
    // a clone has a flag of its own
    let copy = tr.clone();
    copy.stop_flag().store(true, Ordering::Relaxed);
    assert!(!tr.stop_flag().load(Ordering::Relaxed));
}

#[test]
fn steps_per_node_rounds_the_paper_budget() {
    let d = TrackOptions::default();
    assert_eq!(d.steps_per_node(), 100); // 0.1 / 0.001 = 100.00000000000001
    assert_eq!(
        TrackOptions {
            node_time: 0.1,
            dt: 0.03,
            ..d.clone()
        }
        .steps_per_node(),
        4
    );
    assert_eq!(
        TrackOptions {
            node_time: 0.3,
            dt: 0.1,
            ..d
        }
        .steps_per_node(),
        3
    );
}
