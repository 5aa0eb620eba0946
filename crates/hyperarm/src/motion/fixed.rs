//! Fixed timing: the paper's fixed time per node, through the nodes
//! without stopping (or with stops), and the rest-to-rest approach.
//!
//! Through the nodes, the path parameter runs at the constant speed
//! `1 / node_time` between the inner nodes, so the active angles are the
//! C2 spline in time with knots every `node_time`. The first interval
//! starts from rest and the last ends at rest, two node times each: the
//! quintic `s = 2 tau^3 - tau^4` (`tau` over the interval) rises from rest,
//! zero acceleration, to the cruise speed with zero acceleration, its speed
//! never beyond the cruise speed (in one node time the ramp would have to
//! overshoot it by half to cover the interval); the last is its mirror
//! image. A path of two nodes is one rest-to-rest quintic
//! `10 tau^3 - 15 tau^4 + 6 tau^5` over two node times. With stops, every
//! interval is that rest-to-rest quintic over one node time (the old
//! per-node profile of [`crate::timing::Profile::Quintic`]).

use super::timelaw::TimeLaw;

/// The path phase's time law for `nodes` nodes (>= 2), `node_time` (s).
pub(crate) fn node_time_law(nodes: usize, node_time: f64, stops: bool) -> TimeLaw {
    let t = node_time;
    let knots: Vec<[f64; 4]> = if stops {
        (0..nodes)
            .map(|i| [i as f64 * t, i as f64, 0.0, 0.0])
            .collect()
    } else if nodes == 2 {
        vec![[0.0; 4], [2.0 * t, 1.0, 0.0, 0.0]]
    } else {
        let mut k = vec![[0.0; 4]];
        k.extend((1..nodes - 1).map(|i| [(i + 1) as f64 * t, i as f64, 1.0 / t, 0.0]));
        k.push([nodes as f64 * t, (nodes - 1) as f64, 0.0, 0.0]);
        k
    };
    TimeLaw::new(&knots)
}

/// The rest-to-rest quintic over `length` in `duration` (s); an empty
/// law at 0 for a zero duration.
pub(crate) fn rest_to_rest(length: f64, duration: f64) -> TimeLaw {
    if duration <= 0.0 {
        return TimeLaw::new(&[[0.0; 4]]);
    }
    TimeLaw::new(&[[0.0; 4], [duration, length, 0.0, 0.0]])
}

/// Peak speed of the rest-to-rest quintic over its average speed.
pub const QUINTIC_PEAK: f64 = 1.875;
/// Peak acceleration of the rest-to-rest quintic over `travel / duration^2`
/// (`10 / sqrt(3)`).
pub const QUINTIC_PEAK_ACCEL: f64 = 5.773_502_691_896_258;
/// Peak active-angle speed of the approach with fixed timing when no
/// duration is given (rad/s); a joint speed limit below it takes its place.
pub const DEFAULT_APPROACH_SPEED: f64 = 0.5;

/// The default approach duration with fixed timing (s): the shortest whole
/// number of node times, at least two, in which the rest-to-rest quintic
/// over the largest active-angle change `travel` (rad) peaks at no more
/// than `speed` (rad/s) and `accel` (rad/s^2, may be infinite).
pub(crate) fn approach_duration(travel: f64, speed: f64, accel: f64, node_time: f64) -> f64 {
    if travel <= 0.0 {
        return 0.0;
    }
    let mut d = QUINTIC_PEAK * travel / speed;
    if accel.is_finite() {
        d = d.max((QUINTIC_PEAK_ACCEL * travel / accel).sqrt());
    }
    (d / node_time).ceil().clamp(2.0, 1e9) * node_time
}
