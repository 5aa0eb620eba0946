//! Cable speeds and accelerations along a motion equal the time
//! derivatives of the cable lengths (central differences).

use crate::common::Rng;
use hyperarm::{Arm, CableModel, CableRouting};

#[test]
fn cable_speeds_and_accelerations_are_the_derivatives_of_the_lengths() {
    let arm = Arm::paper();
    let model = CableModel::new(&arm, CableRouting::default_for(&arm)).unwrap();
    let mut rng = Rng(7);
    let n = arm.segment_count();
    let nc = model.cable_count();
    for _ in 0..20 {
        let q0: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)])
            .collect();
        let v: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)])
            .collect();
        let a: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)])
            .collect();
        // theta(t) = q0 + v t + a t^2 / 2
        let at = |t: f64| -> Vec<[f64; 2]> {
            (0..n)
                .map(|i| std::array::from_fn(|j| q0[i][j] + v[i][j] * t + 0.5 * a[i][j] * t * t))
                .collect()
        };
        let h = 1e-4;
        let (lm, l0, lp) = (
            model.cable_lengths(&at(-h)).unwrap(),
            model.cable_lengths(&at(0.0)).unwrap(),
            model.cable_lengths(&at(h)).unwrap(),
        );
        let (mut l, mut ld, mut ldd) = (vec![0.0; nc], vec![0.0; nc], vec![0.0; nc]);
        model.cable_motion_into((&q0, &v, &a), &mut l, &mut ld, &mut ldd);
        let jv = model.cable_velocities(&q0, &v).unwrap();
        for c in 0..nc {
            assert!((l[c] - l0[c]).abs() < 1e-14, "length {c}");
            assert!((ld[c] - jv[c]).abs() < 1e-13, "speed {c}");
            assert!(
                (ld[c] - (lp[c] - lm[c]) / (2.0 * h)).abs() < 1e-8,
                "speed {c}"
            );
            let fd = (lp[c] - 2.0 * l0[c] + lm[c]) / (h * h);
            assert!(
                (ldd[c] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                "acceleration {c}: {} vs {fd}",
                ldd[c]
            );
        }
    }
}
