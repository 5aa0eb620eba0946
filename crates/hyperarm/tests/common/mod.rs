//! Shared helpers of the integration tests: a seeded generator and arm builders.
#![allow(dead_code, missing_docs)]

use hyperarm::{Arm, JointLimits, Segment};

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
