//! Arm model construction, forward kinematics of both models, the mapping
//! and both Jacobians with arbitrary sizes and floats.
//!
//! Checks: no panic; construction errors are `InvalidParameter`; bad inputs
//! give `ShapeMismatch` / `NonFinite`; the batch FK gives each single FK bit
//! for bit; finite inputs on a moderate arm give
//! finite outputs; for moderate angles the mapped real arm equals the
//! equivalent arm at the end, and the round trip keeps the pose.
use crate::common::*;
use arbitrary::Unstructured;
use hyperarm::Error;

/// One input of the `arm_kinematics` fuzz target (and of the replay test): decodes
/// `data`, runs the calls and checks the results; panics on a finding.
pub fn run(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let Some(arm) = arm(&mut u, 8, 12) else {
        return;
    };
    let m = arm.dof();
    // the input vector: usually the right length, sometimes not
    let len = match u.int_in_range(0u8..=7).unwrap_or(0) {
        0 => size(&mut u, 2 * m + 2).min(4096),
        _ => m,
    };
    let mode = u.int_in_range(0u8..=2).unwrap_or(0);
    let x: Vec<f64> = (0..len)
        .map(|_| match mode {
            0 => float(&mut u),
            _ => moderate(&mut u, 3.0),
        })
        .collect();
    let finite = x.iter().all(|v| v.is_finite());
    let typed = |r: &Result<(), Error>| match r {
        Ok(()) => true,
        Err(Error::ShapeMismatch { .. } | Error::NonFinite { .. }) => true,
        Err(e) => panic!("unexpected error {e:?}"),
    };

    let fk = arm.fk(&x);
    typed(&fk.as_ref().map(|_| ()).map_err(|e| e.clone()));
    assert_eq!(fk.is_ok(), len == m && finite, "fk: {fk:?}");
    // the batch FK (SIMD lanes): every configuration bit for bit the single call
    let k = u.int_in_range(0usize..=11).unwrap_or(0);
    let batch: Vec<f64> = (0..k)
        .flat_map(|c| x.iter().map(move |v| v * (1.0 + 0.25 * c as f64)))
        .collect();
    let mut frames_many = vec![hyperarm::Frame::identity(); k];
    let many = arm.fk_many(&batch, &mut frames_many);
    typed(&many);
    if many.is_ok() {
        for (f, q) in frames_many.iter().zip(batch.chunks_exact(m)) {
            let one = arm.fk_unchecked(q);
            let bits = |f: &hyperarm::Frame| {
                let v: Vec<u64> = f
                    .rotation
                    .iter()
                    .chain(f.translation.iter())
                    .map(|v| v.to_bits())
                    .collect();
                v
            };
            assert_eq!(bits(f), bits(&one), "fk_many differs from fk at q = {q:?}");
        }
    }
    // the batch joint Jacobian likewise, from the same values read as pairs
    let pairs_batch = pairs(&batch);
    let mut jcols_many = vec![[0.0; 6]; k * m];
    let jj = arm.joint_jacobian_many(&pairs_batch, &mut jcols_many);
    typed(&jj);
    // (valid whenever the batch FK was: then the values are finite pairs)
    assert!(many.is_err() || jj.is_ok(), "joint_jacobian_many: {jj:?}");
    if jj.is_ok() {
        let t = pairs_batch.chunks_exact(m / 2).collect::<Vec<_>>();
        columns_match(&jcols_many, m, "joint_jacobian_many", |c, one| {
            arm.joint_jacobian_into(t[c], one)
        });
    }
    // the batch Jacobian likewise
    let mut cols_many = vec![[0.0; 6]; k * m];
    let jmany = arm.jacobian_many(&batch, &mut cols_many);
    typed(&jmany);
    assert_eq!(jmany.is_ok(), many.is_ok(), "jacobian_many: {jmany:?}");
    if jmany.is_ok() {
        let q = batch.chunks_exact(m).collect::<Vec<_>>();
        columns_match(&cols_many, m, "jacobian_many", |c, one| {
            arm.jacobian_into(q[c], one)
        });
    }
    let jac = arm.jacobian(&x);
    let theta_r = arm.joint_angles(&x);
    let frames = arm.segment_frames(&x);
    assert_eq!(jac.is_ok(), fk.is_ok());
    assert_eq!(theta_r.is_ok(), fk.is_ok());
    assert_eq!(frames.is_ok(), fk.is_ok());

    let theta_in = pairs(&x);
    let tj = arm.joint_jacobian(&theta_in);
    let eqv = arm.equivalent(&theta_in);
    let fj = arm.fk_joints(&theta_in);
    let rf = arm.real_segment_frames(&theta_in);
    for r in [
        tj.as_ref().map(|_| ()).map_err(|e| e.clone()),
        eqv.as_ref().map(|_| ()).map_err(|e| e.clone()),
        fj.as_ref().map(|_| ()).map_err(|e| e.clone()),
        rf.as_ref().map(|_| ()).map_err(|e| e.clone()),
        arm.fk_chain(&x).map(|_| ()),
        arm.expand(&theta_in).map(|_| ()),
    ] {
        typed(&r);
    }
    if let Ok(t) = arm.check_theta(&theta_in) {
        let _ = t;
        match arm.check_limits(&theta_in) {
            Ok(()) | Err(Error::JointLimit { .. }) => {}
            Err(e) => panic!("check_limits: {e:?}"),
        }
    }

    let (Ok(f), Ok(jac), Ok(theta)) = (fk, jac, theta_r) else {
        return;
    };
    if !moderate_arm(&arm) {
        return;
    }
    assert!(frame_finite(&f), "fk not finite at {x:?}: {f:?}");
    assert!(
        jac.iter().flatten().all(|v| v.is_finite()),
        "jacobian not finite at {x:?}"
    );
    assert!(theta.as_flattened().iter().all(|v| v.is_finite()));
    let tj = tj.unwrap();
    assert!(
        tj.iter().flatten().all(|v| v.is_finite()),
        "joint jacobian not finite"
    );
    let q2 = eqv.unwrap();
    assert!(q2
        .iter()
        .all(|v| v.is_finite() && v.abs() <= std::f64::consts::PI));
    let real = arm.fk_joints(&theta).unwrap();
    assert!(frame_finite(&real));
    // beyond ~1e6 rad an angle carries no precision: wrapping it by the double
    // 2 pi (the mapping) and reducing it exactly (sin, cos in fk) disagree
    if x.iter().any(|v| v.abs() > 1e6) {
        return;
    }
    // the exact equivalence: mapped real arm = equivalent arm, at the end
    let scale = 1.0 + arm.reach() + arm.base().translation.norm();
    let dp = (real.translation - f.translation).norm();
    assert!(
        dp <= 1e-9 * scale,
        "equivalence broken by {dp:e} m at {x:?}"
    );
    let dz = (real.z_axis() - f.z_axis()).norm();
    assert!(dz <= 1e-9, "end axis differs by {dz:e} at {x:?}");
    // round trip q -> theta -> q keeps the equivalent pose, away from the
    // gimbal theta_i2 = +-pi/2 (outside every valid limit), where theta_i1
    // and with it the roll of the real frame cannot be recovered
    if theta.iter().any(|t| t[1].abs() > 1.5) {
        return;
    }
    let q3 = arm.equivalent(&theta).unwrap();
    let f3 = arm.fk(&q3).unwrap();
    let d3 = (f3.translation - f.translation).norm();
    assert!(
        d3 <= 1e-9 * scale,
        "round trip moved the end by {d3:e} m at {x:?}"
    );
}

/// Every configuration's `m` columns in `many` are bit for bit those of the
/// single call `single(configuration, columns)`.
fn columns_match(many: &[[f64; 6]], m: usize, what: &str, single: impl Fn(usize, &mut [[f64; 6]])) {
    let mut one = vec![[0.0; 6]; m];
    let bits =
        |c: &[[f64; 6]]| -> Vec<u64> { c.as_flattened().iter().map(|v| v.to_bits()).collect() };
    for (c, cols) in many.chunks_exact(m).enumerate() {
        single(c, &mut one);
        assert_eq!(
            bits(cols),
            bits(&one),
            "{what} differs from the single call, configuration {c}"
        );
    }
}
