//! Time scaling of the node angles.

use super::*;
use hyperarm::timing::{resample, Profile};
use hyperarm::tracking::{track, TrackOptions};
use hyperarm::{paper_arc, Arm};

#[test]
fn time_scaling_passes_through_the_nodes() {
    let rows = vec![vec![0.0, 1.0], vec![0.2, 0.5], vec![-0.1, 0.5]];
    for profile in [
        Profile::Linear,
        Profile::Trapezoidal {
            accel_fraction: 0.25,
        },
        Profile::Quintic,
    ] {
        let s = resample(&rows, 0.1, 1000.0, profile).unwrap();
        assert_eq!(s.t.len(), 201, "{profile:?}");
        assert_eq!(s.values[0], rows[0]);
        assert_eq!(s.values[100], rows[1]);
        assert_eq!(s.values[200], rows[2]);
        assert!((s.t[200] - 0.2).abs() < 1e-15);
        // within the box of the nodes
        for v in &s.values {
            assert!(
                v[0] >= -0.1 - 1e-15
                    && v[0] <= 0.2 + 1e-15
                    && v[1] >= 0.5 - 1e-15
                    && v[1] <= 1.0 + 1e-15
            );
        }
        // rates integrate to the displacement
        let integral: f64 = s.rates[..100].iter().map(|r| r[0] * 1e-3).sum();
        assert!((integral - 0.2).abs() < 1e-2, "{profile:?}: {integral}");
        if profile != Profile::Linear {
            assert!(
                s.rates[0][0].abs() < 1e-12 && s.rates[100][0].abs() < 1e-12,
                "{profile:?}"
            );
        }
    }
    // quintic: zero acceleration at the nodes
    let (_, d0) = Profile::Quintic.eval(1e-4);
    assert!(d0 < 1e-6);
    let (s, ds) = Profile::Trapezoidal {
        accel_fraction: 0.5,
    }
    .eval(0.5);
    assert!((s - 0.5).abs() < 1e-15 && (ds - 2.0).abs() < 1e-15);
    // a tracked trajectory: every sample within the joint limits
    let arm = Arm::paper();
    let r = track(&arm, &paper_arc()[..5], &TrackOptions::default()).unwrap();
    let s = resample(&r.theta_rows(), r.node_time, 500.0, Profile::Quintic).unwrap();
    assert_eq!(s.values.len(), 201);
    assert!(s
        .values
        .iter()
        .flatten()
        .all(|t| t.abs() <= 15f64.to_radians()));
    // validation
    let e = err_text(resample(&rows, 0.1, 0.0, Profile::Linear));
    assert_eq!(e, "rate must be finite and > 0 Hz, got 0");
    let e = err_text(resample(&rows, -0.1, 10.0, Profile::Linear));
    assert_eq!(e, "node_time must be finite and > 0 s, got -0.1");
    let e = err_text(resample(
        &rows,
        0.1,
        10.0,
        Profile::Trapezoidal {
            accel_fraction: 0.7,
        },
    ));
    assert!(
        e.contains("profile.accel_fraction must be finite, in (0, 0.5], got 0.7"),
        "{e}"
    );
    let e = err_text(resample(
        &[vec![0.0], vec![0.0, 1.0]],
        0.1,
        10.0,
        Profile::Linear,
    ));
    assert!(e.contains("nodes[1]: expected 1 values"), "{e}");
    let e = err_text(resample(&rows, 1e6, 1e6, Profile::Linear));
    assert!(e.contains("samples"), "{e}");
    let e = err_text(resample(&[], 0.1, 10.0, Profile::Linear));
    assert!(e.contains(">= 1"), "{e}");
}
