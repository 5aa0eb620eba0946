//! Bad input names the option, the value and the bound.

use super::paper_motion;
use hyperarm::motion::{Bound, MotionLimits, MotionOptions, Planner, Timing};
use hyperarm::{Arm, Redundancy, TrackOptions};

fn message(options: MotionOptions) -> String {
    Planner::new(
        &Arm::paper(),
        TrackOptions::default(),
        Redundancy::default(),
        options,
    )
    .unwrap_err()
    .to_string()
}

#[test]
fn bad_rates_and_times_are_named() {
    let e = message(MotionOptions {
        rate: 0.0,
        ..Default::default()
    });
    assert!(
        e.contains("rate") && e.contains("> 0") && e.contains("got 0"),
        "{e}"
    );
    let e = message(MotionOptions {
        rate: f64::NAN,
        ..Default::default()
    });
    assert!(e.contains("rate") && e.contains("NaN"), "{e}");
    let e = message(MotionOptions {
        timing: Timing::NodeTime(-0.1),
        ..Default::default()
    });
    assert!(e.contains("node_time") && e.contains("-0.1"), "{e}");
}

#[test]
fn bad_limits_are_named() {
    let with = |l: MotionLimits| {
        message(MotionOptions {
            limits: l,
            ..Default::default()
        })
    };
    let e = with(MotionLimits {
        velocity: Some(Bound::All(0.0)),
        ..Default::default()
    });
    assert!(
        e.contains("limits.velocity") && e.contains("rad/s") && e.contains("got 0"),
        "{e}"
    );
    let e = with(MotionLimits {
        cable_speed: Some(Bound::All(f64::INFINITY)),
        ..Default::default()
    });
    assert!(e.contains("limits.cable_speed") && e.contains("m/s"), "{e}");
    let mut each = vec![1.0; 10];
    each[3] = -2.0;
    let e = with(MotionLimits {
        acceleration: Some(Bound::Each(each)),
        ..Default::default()
    });
    assert!(
        e.contains("limits.acceleration[3]") && e.contains("-2"),
        "{e}"
    );
    let e = with(MotionLimits {
        velocity: Some(Bound::Each(vec![1.0; 3])),
        ..Default::default()
    });
    assert!(e.contains("limits.velocity") && e.contains("10"), "{e}");
    let e = message(MotionOptions {
        timing: Timing::TimeOptimal,
        limits: MotionLimits {
            velocity: Some(Bound::All(1.0)),
            ..Default::default()
        },
        ..Default::default()
    });
    assert!(e.contains("limits.acceleration"), "{e}");
}

#[test]
fn a_sample_time_outside_the_motion_is_named() {
    let (_, m) = paper_motion();
    let mut x = m.new_sample();
    for t in [-1e-3, m.duration() + 1e-3, f64::NAN] {
        let e = m.sample(t, &mut x).unwrap_err().to_string();
        assert!(e.starts_with("t must be in [0, "), "{e}");
    }
    let e = m.samples(-5.0).unwrap_err().to_string();
    assert!(e.contains("rate") && e.contains("-5"), "{e}");
}

#[test]
fn a_rate_too_high_for_the_path_is_named_before_tracking() {
    let arm = Arm::paper();
    // 101 nodes of 1 s at 1 MHz: more than MAX_MOTION_SAMPLES samples
    let o = MotionOptions {
        rate: 1e6,
        timing: Timing::NodeTime(1.0),
        ..Default::default()
    };
    assert!(o.validate(&arm).is_ok());
    let e = o.validate_for_nodes(&arm, 101).unwrap_err().to_string();
    assert!(
        e.starts_with("rate must be") && e.contains("50000000 samples"),
        "{e}"
    );
    assert!(o.validate_for_nodes(&arm, 10).is_ok());
    // 0.1 s per node at 1 MHz fits
    let fine = MotionOptions {
        rate: 1e6,
        timing: Timing::NodeTime(0.1),
        ..Default::default()
    };
    assert!(fine.validate_for_nodes(&arm, 101).is_ok());
    let bad = MotionOptions {
        limits: MotionLimits {
            velocity: Some(Bound::All(-1.0)),
            ..Default::default()
        },
        ..Default::default()
    };
    let e = bad.validate_for_nodes(&arm, 101).unwrap_err().to_string();
    assert!(e.starts_with("limits.velocity must be"), "{e}");
}
