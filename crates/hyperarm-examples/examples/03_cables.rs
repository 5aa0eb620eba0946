//! Cable space (beyond the paper, `docs/cables.md`): the drive-cable lengths
//! of a configuration, their Jacobian, the motor commands, and the active
//! angles back from measured lengths.
//!
//! The default routing: 3 cables per segment in holes of radius 20 mm, disks
//! 10 mm either side of every joint centre, drums of radius 10 mm. Units: m,
//! rad, s. Exits non-zero if the analytic Jacobian disagrees with central
//! differences or the inverse does not give the angles back.
//!
//! `cargo run -p hyperarm-examples --example 03_cables`

use hyperarm::{Arm, CableModel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arm = Arm::paper();
    let cables = CableModel::default_for(&arm)?;
    let (n, k) = (arm.segment_count(), cables.cables_per_segment());

    // a configuration within +-15 deg (rad) and a velocity (rad/s)
    let theta: Vec<[f64; 2]> = (0..n)
        .map(|i| [0.2 - 0.08 * i as f64, -0.1 + 0.05 * i as f64])
        .collect();
    let theta_dot = vec![[0.05, -0.02]; n];
    arm.check_limits(&theta)?;

    // lengths (m), flat (N, k): entry i*k + m is cable m of segment i
    let lengths = cables.cable_lengths(&theta)?;
    let rest = cables.rest_lengths();
    for i in 0..n {
        let row: Vec<String> = (0..k)
            .map(|m| {
                let c = i * k + m;
                format!(
                    "{:.6} ({:+.3} mm)",
                    lengths[c],
                    (lengths[c] - rest[c]) * 1e3
                )
            })
            .collect();
        println!(
            "segment {} cables (m, change from rest): {}",
            i + 1,
            row.join(", ")
        );
    }

    // motor commands: angle = displacement / drum radius, speed = J theta_dot / drum radius
    let state = cables.cable_state(&theta, &theta_dot)?;
    println!(
        "segment 1 motors: angles {:?} rad, speeds {:?} rad/s",
        rounded(&state.motor_angles[..k]),
        rounded(&state.motor_speeds[..k])
    );

    // the Jacobian d(length)/d(theta), (N k, 2N) row-major, against central differences
    let jac = cables.cable_jacobian(&theta)?;
    let dof = arm.dof();
    let h = 1e-6;
    let mut worst = 0.0f64;
    for col in 0..dof {
        let (mut plus, mut minus) = (theta.clone(), theta.clone());
        plus[col / 2][col % 2] += h;
        minus[col / 2][col % 2] -= h;
        let (lp, lm) = (cables.cable_lengths(&plus)?, cables.cable_lengths(&minus)?);
        for row in 0..n * k {
            let fd = (lp[row] - lm[row]) / (2.0 * h);
            worst = worst.max((fd - jac[row * dof + col]).abs());
        }
    }
    println!(
        "cable Jacobian ({} x {}): largest difference to central differences {worst:.1e} m/rad",
        n * k,
        dof
    );

    // the inverse: the active angles from the measured lengths
    let fit = cables.joint_angles_from_cables(&lengths)?;
    let back = fit
        .theta
        .iter()
        .flatten()
        .zip(theta.iter().flatten())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!(
        "angles from lengths: residual {:.1e} m, largest angle error {back:.1e} rad, {} iterations",
        fit.residual, fit.iterations
    );

    if worst > 1e-7 || back > 1e-10 {
        return Err(format!("check failed: Jacobian {worst:e}, inverse {back:e}").into());
    }
    println!("ok");
    Ok(())
}

/// Values rounded to 6 digits, for printing.
fn rounded(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| (x * 1e6).round() / 1e6).collect()
}
