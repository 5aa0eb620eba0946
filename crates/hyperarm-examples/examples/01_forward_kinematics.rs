//! Forward kinematics of the paper's arm, two ways, and the exact mapping
//! between them.
//!
//! The equivalent arm (eqs. 5-6) gives the end pose from the 2N = 10
//! coordinates `q = [beta_1, alpha_1, ..., beta_5, alpha_5]` in 10 closed-form
//! products. The mapping (eq. 24 with the roll correction) turns `q` into the
//! real active angles `theta` (N pairs), and the real 60-axis chain (eq. 1:
//! every joint of a segment copies its first joint) must land on the same
//! pose. Units: m and rad. Exits non-zero if the two poses differ.
//!
//! `cargo run -p hyperarm-examples --example 01_forward_kinematics`

use hyperarm::Arm;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // the prototype of section V: 5 segments x 6 subsegments, L = 0.1 m, +-15 deg
    let arm = Arm::paper();
    println!(
        "arm: {} segments, {} revolute axes, {} active angles, reach {:.3} m",
        arm.segment_count(),
        arm.axis_count(),
        arm.dof(),
        arm.reach()
    );

    // equivalent coordinates (rad): a roll beta_i and a bend alpha_i per segment
    let q = [0.6, 0.15, -0.4, 0.1, 1.2, 0.2, 0.0, 0.05, -2.0, 0.18];
    let eq = arm.fk(&q)?; // eq. 6: 2N = 10 products

    // the exact mapping to the real active angles theta_i1, theta_i2 (rad)
    let theta = arm.joint_angles(&q)?;
    for (i, t) in theta.iter().enumerate() {
        println!(
            "segment {}: theta = [{:+.6}, {:+.6}] rad = [{:+.3}, {:+.3}] deg",
            i + 1,
            t[0],
            t[1],
            t[0].to_degrees(),
            t[1].to_degrees()
        );
    }
    arm.check_limits(&theta)?; // every real joint within +-15 deg (eq. 28)

    // the real arm: eq. 1 gives all 60 axis angles, then the full chain
    let angles = arm.expand(&theta)?;
    let real = arm.fk_chain(&angles)?; // same as arm.fk_joints(&theta)
    let p = real.translation;
    let a = real.z_axis();
    println!(
        "end position  p_e = [{:.6}, {:.6}, {:.6}] m",
        p[0], p[1], p[2]
    );
    println!(
        "end direction a_e = [{:.6}, {:.6}, {:.6}]",
        a[0], a[1], a[2]
    );

    // the two models agree: position and the end z-axis (the direction tracked)
    let dp = (eq.translation - real.translation).norm();
    let dz = eq.z_axis().angle(&real.z_axis());
    println!(
        "equivalent vs {}-axis chain: {dp:.2e} m, {dz:.2e} rad",
        angles.len()
    );
    if dp > 1e-12 || dz > 1e-10 {
        return Err(format!("the models disagree: {dp:e} m, {dz:e} rad").into());
    }

    // and back: the equivalent coordinates of the real angles
    let q_back = arm.equivalent(&theta)?;
    let round_trip = arm.fk(&q_back)?;
    let dback = (round_trip.translation - eq.translation).norm();
    println!("q -> theta -> q: end moves by {dback:.2e} m");
    if dback > 1e-12 {
        return Err(format!("round trip moved the end by {dback:e} m").into());
    }
    println!("ok");
    Ok(())
}
