//! Shared helpers of the integration tests and the allocation tests: a
//! seeded generator, arm builders, frame differences, and the slot scenario
//! with a clearance computed independently of the core.
#![allow(dead_code, missing_docs)]

use hyperarm::nalgebra::Vector3;
use hyperarm::paths::{line, DirectionRule, Node};
use hyperarm::{Arm, Avoidance, Frame, JointLimits, Obstacle, Redundancy, Segment};

/// SplitMix64: small, seeded, reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// A unit vector from a point of the cube [-1, 1)^3.
    pub fn unit_vector(&mut self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
        )
        .normalize()
    }
}

pub fn uniform_arm(segments: usize, subsegments: usize, link: f64) -> Arm {
    Arm::uniform(
        segments,
        Segment {
            subsegments,
            link_length: link,
            limits: JointLimits::symmetric(15f64.to_radians()),
        },
    )
    .unwrap()
}

/// Random active angles within +-limit.
pub fn random_theta(rng: &mut Rng, n: usize, limit: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|_| [rng.uniform(-limit, limit), rng.uniform(-limit, limit)])
        .collect()
}

/// Random equivalent coordinates: beta in (-pi, pi), alpha in [0, alpha_max].
pub fn random_q(rng: &mut Rng, n: usize, alpha_max: f64) -> Vec<f64> {
    (0..n)
        .flat_map(|_| {
            let b = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
            let a = rng.uniform(0.0, alpha_max);
            [b, a]
        })
        .collect()
}

/// Position and rotation difference of two frames (rotation as the
/// axis-angle vector of `a R_b^T`, small-angle form).
pub fn pose_diff(a: &Frame, b: &Frame) -> [f64; 6] {
    let dp = a.translation - b.translation;
    let dr = a.rotation * b.rotation.transpose();
    [
        dp[0],
        dp[1],
        dp[2],
        0.5 * (dr[(2, 1)] - dr[(1, 2)]),
        0.5 * (dr[(0, 2)] - dr[(2, 0)]),
        0.5 * (dr[(1, 0)] - dr[(0, 1)]),
    ]
}

/// The wall with a slot of `examples/slot.toml`, the path beyond it.
pub fn slot() -> (Vec<Node>, Redundancy) {
    let nodes = line(
        Vector3::new(0.6, -0.25, 1.2),
        Vector3::new(0.6, 0.25, 1.2),
        21,
        &DirectionRule::Fixed(Vector3::x()),
    )
    .unwrap();
    let red = Redundancy {
        obstacles: vec![
            Obstacle::aabb([0.28, -0.45, 0.7], [0.32, 0.45, 1.12]),
            Obstacle::aabb([0.28, -0.45, 1.26], [0.32, 0.45, 1.6]),
        ],
        avoidance: Avoidance {
            link_radius: 0.03,
            clearance: 0.02,
            ..Default::default()
        },
        ..Default::default()
    };
    (nodes, red)
}

/// Distance from a point to a box's surface, signed.
pub fn box_sdf(lo: &Vector3<f64>, hi: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    let q = Vector3::from_fn(|k, _| (p[k] - 0.5 * (lo[k] + hi[k])).abs() - 0.5 * (hi[k] - lo[k]));
    let out = q.map(|v| v.max(0.0)).norm();
    out + q.max().min(0.0)
}

/// The smallest link clearance of a configuration, computed here: the joint
/// centres from `Arm::joint_frames`, and the distance from each link's axis to
/// each box by a golden-section search of the (convex) signed distance along
/// the segment.
pub fn independent_clearance(arm: &Arm, theta: &[[f64; 2]], red: &Redundancy) -> f64 {
    let pts: Vec<Vector3<f64>> = arm
        .joint_frames(theta)
        .unwrap()
        .iter()
        .map(|f| f.translation)
        .collect();
    let mut best = f64::INFINITY;
    for w in pts.windows(2) {
        for o in &red.obstacles {
            let Obstacle::Box { min, max } = o else {
                unreachable!()
            };
            let f = |t: f64| box_sdf(min, max, &(w[0] + (w[1] - w[0]) * t));
            let (mut a, mut b) = (0.0f64, 1.0f64);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..80 {
                let (c, d) = (b - g * (b - a), a + g * (b - a));
                if f(c) < f(d) {
                    b = d;
                } else {
                    a = c;
                }
            }
            let d = f(0.0).min(f(1.0)).min(f(0.5 * (a + b)));
            best = best.min(d - red.avoidance.link_radius);
        }
    }
    best
}
