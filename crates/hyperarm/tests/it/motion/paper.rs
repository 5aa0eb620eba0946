//! The paper scenario's motion: from the straight arm through every node,
//! on the arc between the nodes at 1 kHz, continuous speed and
//! acceleration through the nodes.

use super::paper_motion;
use hyperarm::motion::Phase;
use hyperarm::Arm;

#[test]
fn starts_at_rest_at_the_start_pose_and_ends_at_rest_on_the_last_node() {
    let (result, m) = paper_motion();
    let mut x = m.new_sample();
    m.sample(0.0, &mut x).unwrap();
    assert_eq!(x.phase, Phase::Approach);
    for (t, (v, a)) in x.theta.iter().zip(x.theta_dot.iter().zip(&x.theta_ddot)) {
        for j in 0..2 {
            assert!(t[j].abs() < 1e-15 && v[j].abs() < 1e-12 && a[j].abs() < 1e-9);
        }
    }
    m.sample(m.duration(), &mut x).unwrap();
    assert_eq!(x.phase, Phase::Path);
    let last = &result.nodes[result.nodes.len() - 1].theta;
    for (t, (l, v)) in x.theta.iter().zip(last.iter().zip(&x.theta_dot)) {
        for j in 0..2 {
            assert!((t[j] - l[j]).abs() < 1e-12, "{t:?} {l:?}");
            assert!(v[j].abs() < 1e-12);
        }
    }
}

#[test]
fn passes_every_node_at_its_time_with_the_tracked_angles() {
    let (result, m) = paper_motion();
    let r = m.report();
    assert_eq!(r.node_times.len(), result.nodes.len());
    let mut x = m.new_sample();
    for (t, node) in r.node_times.iter().zip(&result.nodes) {
        m.sample(*t, &mut x).unwrap();
        for (a, b) in x.theta.iter().zip(&node.theta) {
            assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
        }
    }
    // through the inner nodes without stopping: 0.1 s apart, moving
    let inner = &r.node_times[1..r.node_times.len() - 1];
    for w in inner.windows(2) {
        assert!((w[1] - w[0] - 0.1).abs() < 1e-12);
    }
    for t in inner {
        m.sample(*t, &mut x).unwrap();
        let speed = x
            .theta_dot
            .as_flattened()
            .iter()
            .fold(0.0f64, |s, v| s.max(v.abs()));
        assert!(speed > 1e-3, "stopped at t = {t}");
    }
}

/// The change of the speeds and of the accelerations across the node
/// times and the start of the path, summed, over `[t - eps, t + eps]`.
fn jumps(m: &hyperarm::motion::Motion, eps: f64) -> [f64; 2] {
    let (mut a, mut b) = (m.new_sample(), m.new_sample());
    let mut times = m.report().node_times.clone();
    times.push(m.report().approach_duration);
    let mut sum = [0.0; 2];
    for t in times {
        if t - eps < 0.0 || t + eps > m.duration() {
            continue;
        }
        m.sample(t - eps, &mut a).unwrap();
        m.sample(t + eps, &mut b).unwrap();
        let pairs = [
            (a.theta_dot.as_flattened(), b.theta_dot.as_flattened()),
            (a.theta_ddot.as_flattened(), b.theta_ddot.as_flattened()),
        ];
        for (k, (x, y)) in pairs.into_iter().enumerate() {
            sum[k] += x.iter().zip(y).map(|(p, q)| (p - q).abs()).sum::<f64>();
        }
    }
    sum
}

#[test]
fn speed_and_acceleration_are_continuous_through_the_nodes() {
    // continuous: the change across a node shrinks with the window (by
    // 100 from 1e-5 s to 1e-7 s); a jump would stay
    let (_, m) = paper_motion();
    let (wide, narrow) = (jumps(m, 1e-5), jumps(m, 1e-7));
    for k in 0..2 {
        assert!(wide[k] > 0.0, "{wide:?}");
        assert!(narrow[k] < 0.05 * wide[k], "{k}: {narrow:?} vs {wide:?}");
    }
}

#[test]
fn every_sample_at_1khz_stays_on_the_arc_within_the_paper_tolerance() {
    let (result, m) = paper_motion();
    let r = m.report();
    let s = m.samples(1000.0).unwrap();
    assert_eq!(s.len(), r.samples);
    let arm = Arm::paper();
    let path = m.path();
    let (mut pos, mut dir) = (0.0f64, 0.0f64);
    for k in 0..s.len() {
        if s.phase[k] != Phase::Path {
            continue;
        }
        let theta: Vec<[f64; 2]> = s.theta[k * 10..(k + 1) * 10]
            .chunks(2)
            .map(|c| [c[0], c[1]])
            .collect();
        let f = arm.fk_joints(&theta).unwrap();
        let (p, a) = path.pose(s.s[k]);
        pos = pos.max((f.translation - p).norm());
        dir = dir.max(f.z_axis().angle(&a));
    }
    assert!(pos <= 1e-5, "{pos}");
    assert!(dir <= 1e-3f64.to_radians(), "{dir}");
    assert!(r.within_tolerance && r.ok(), "{r:?}");
    assert!((r.deviation.position - pos).abs() < 1e-12);
    assert!(r.deviation.position >= r.node_pos_err * 0.999);
    assert!(result.ok);
}

#[test]
fn one_sample_equals_the_row_of_the_sampled_stream() {
    let (_, m) = paper_motion();
    let s = m.samples(1000.0).unwrap();
    let mut x = m.new_sample();
    let nc = m.cables().cable_count();
    // the stream's poses come from the plan's check at its own rate (1
    // kHz); a sample evaluates the full chain again
    let approach = s.phase.iter().filter(|p| **p == Phase::Approach).count();
    let last = s.len() - 1;
    for k in [0, 137, approach - 1, approach, s.len() / 2, last - 1, last] {
        m.sample(s.t[k].min(m.duration()), &mut x).unwrap();
        assert_eq!(x.theta.as_flattened(), &s.theta[k * 10..(k + 1) * 10]);
        assert_eq!(&x.cable_speeds[..], &s.cable_speeds[k * nc..(k + 1) * nc]);
        assert_eq!(x.phase, s.phase[k]);
        assert_eq!(<[f64; 3]>::from(x.position), s.position[k], "sample {k}");
        assert_eq!(<[f64; 3]>::from(x.direction), s.direction[k], "sample {k}");
        let dev = [x.pos_deviation, x.dir_deviation];
        let row = [s.pos_deviation[k], s.dir_deviation[k]];
        assert!(
            dev.iter().zip(row).all(|(a, b)| a.to_bits() == b.to_bits()),
            "sample {k}"
        );
    }
}

#[test]
fn the_axis_trajectory_expands_eq_1() {
    let (_, m) = paper_motion();
    let ax = m.axis_trajectory(100.0).unwrap();
    let s = m.samples(100.0).unwrap();
    let arm = m.arm();
    assert_eq!(ax.axes, arm.axis_count());
    let k = s.len() / 3;
    let theta: Vec<[f64; 2]> = s.theta[k * 10..(k + 1) * 10]
        .chunks(2)
        .map(|c| [c[0], c[1]])
        .collect();
    assert_eq!(
        &ax.positions[k * ax.axes..(k + 1) * ax.axes],
        &arm.expand(&theta).unwrap()[..]
    );
}

#[test]
fn the_plan_and_its_samples_are_the_same_on_one_thread() {
    let (_, m) = paper_motion();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (_, serial) = one.install(|| super::plan(&Default::default()));
    // as text: the approach's deviations are NaN, which no NaN equals
    assert_eq!(format!("{serial:?}"), format!("{m:?}"));
    let s = m.samples(1000.0).unwrap();
    let s1 = one.install(|| serial.samples(1000.0).unwrap());
    assert_eq!(format!("{s1:?}"), format!("{s:?}"));
}
