//! Limits: the time-optimal timing keeps every limit at every sample and
//! reaches one of them; the fixed timing reports the limit it breaks, and
//! the node time it reports keeps it.

use super::{column_max, plan};
use hyperarm::motion::{Bound, LimitKind, MotionLimits, MotionOptions, Timing, ToppProblem};

fn limited(v: f64, a: f64) -> MotionLimits {
    MotionLimits {
        velocity: Some(Bound::All(v)),
        acceleration: Some(Bound::All(a)),
        ..Default::default()
    }
}

#[test]
fn time_optimal_keeps_the_joint_limits_and_reaches_one() {
    let options = MotionOptions {
        timing: Timing::TimeOptimal,
        limits: limited(0.5, 2.0),
        ..Default::default()
    };
    let (_, m) = plan(&options);
    let r = m.report();
    assert!(
        r.limits.ok() && r.within_tolerance,
        "{:?}",
        r.limits.excesses.first()
    );
    let s = m.samples(1000.0).unwrap();
    let (mut v, mut a) = (0.0f64, 0.0f64);
    for j in 0..10 {
        v = v.max(column_max(&s.theta_dot, 10, j));
        a = a.max(column_max(&s.theta_ddot, 10, j));
    }
    assert!(
        v <= 0.5 * (1.0 + 1e-9) && a <= 2.0 * (1.0 + 1e-9),
        "{v} {a}"
    );
    // time-optimal: some limit is reached (within the smoothing of the law)
    assert!(v > 0.45 || a > 1.8, "{v} {a}");
    assert!(r.limits.max_ratio > 0.9 && r.limits.max_ratio <= 1.0 + 1e-9);
}

#[test]
fn time_optimal_keeps_the_motor_limits() {
    let options = MotionOptions {
        timing: Timing::TimeOptimal,
        limits: MotionLimits {
            motor_speed: Some(Bound::All(2.0)),
            motor_acceleration: Some(Bound::All(20.0)),
            ..Default::default()
        },
        ..Default::default()
    };
    let (_, m) = plan(&options);
    let r = m.report();
    assert!(r.limits.ok(), "{:?}", r.limits.excesses.first());
    let s = m.samples(1000.0).unwrap();
    let nc = m.cables().cable_count();
    let peak = (0..nc)
        .map(|c| column_max(&s.motor_speeds, nc, c))
        .fold(0.0, f64::max);
    let acc = (0..nc)
        .map(|c| column_max(&s.motor_accelerations, nc, c))
        .fold(0.0, f64::max);
    assert!(
        peak <= 2.0 * (1.0 + 1e-9) && acc <= 20.0 * (1.0 + 1e-9),
        "{peak} {acc}"
    );
    assert!(peak > 1.8 || acc > 18.0, "{peak} {acc}");
}

#[test]
fn fixed_time_reports_the_broken_limit_and_the_time_that_keeps_it() {
    let tight = MotionLimits {
        velocity: Some(Bound::All(0.002)),
        ..Default::default()
    };
    let (_, m) = plan(&MotionOptions {
        limits: tight.clone(),
        ..Default::default()
    });
    let r = m.report();
    let worst = r.limits.excesses.first().expect("a limit breaks");
    assert_eq!(worst.kind, LimitKind::Velocity);
    assert!(worst.ratio > 1.0 && worst.value.abs() > 0.002);
    let slower = r.limits.required_node_time.unwrap();
    assert!(slower > 0.1);
    let (_, m2) = plan(&MotionOptions {
        limits: tight.clone(),
        timing: Timing::NodeTime(slower * 1.001),
        approach_time: r.limits.required_approach_time.map(|t| t * 1.001),
        ..Default::default()
    });
    assert!(
        m2.report().limits.ok(),
        "{:?}",
        m2.report().limits.excesses.first()
    );
    // and failing on a limit names the option, the value and the bound
    let e = hyperarm::motion::plan_motion(
        &hyperarm::Arm::paper(),
        &hyperarm::motion::TaskPath::paper(),
        &hyperarm::TrackOptions::default(),
        &hyperarm::Redundancy::default(),
        &MotionOptions {
            limits: tight,
            fail_on_limit: true,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("time") && e.contains("limits.velocity") && e.contains("0.002"),
        "{e}"
    );
}

#[test]
fn stops_at_every_node_when_asked() {
    let (_, m) = plan(&MotionOptions {
        stops: true,
        ..Default::default()
    });
    let mut x = m.new_sample();
    for t in &m.report().node_times {
        m.sample(*t, &mut x).unwrap();
        assert!(x.theta_dot.as_flattened().iter().all(|v| v.abs() < 1e-12));
    }
}

/// One coordinate `q = s` on `[0, L]`: the fastest rest-to-rest motion under
/// `|qdot| <= v`, `|qddot| <= a` is the trapezoid of duration `L / v + v / a`.
#[test]
fn topp_matches_the_trapezoid_of_a_straight_line() {
    let (len, v, a, n) = (2.0, 0.8, 1.5, 2000);
    let grid: Vec<f64> = (0..=n).map(|k| len * k as f64 / n as f64).collect();
    let g = grid.len();
    let problem = ToppProblem {
        x_max: vec![v * v; g],
        rows: 1,
        a: vec![1.0; g],
        b: vec![0.0; g],
        limit: vec![a; g],
        grid: grid.clone(),
    };
    let p = problem.solve().unwrap();
    let mut t = 0.0;
    for k in 1..g {
        let (x0, x1) = (p.x[k - 1].sqrt(), p.x[k].sqrt());
        t += 2.0 * (grid[k] - grid[k - 1]) / (x0 + x1);
    }
    let exact = len / v + v / a;
    assert!((t - exact).abs() < 1e-3 * exact, "{t} vs {exact}");
    assert!(p.x.iter().all(|x| *x <= v * v * (1.0 + 1e-12)));
    assert!(p.u.iter().all(|u| u.abs() <= a * (1.0 + 1e-9)));
}
