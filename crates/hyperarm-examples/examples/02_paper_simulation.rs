//! The paper's simulation (section V): the 5 x 6 arm tracks the spatial arc
//! of eq. 27 (101 nodes, 0.1 s per node) by resolved rates (eqs. 13-19), and
//! every node is measured on the real 60-axis chain.
//!
//! Then the same arc with the paper's own joint bounds, the (beta, alpha) box
//! of eq. 29: as accurate, but real joints leave +-15 deg. Units: m and rad
//! (printed in mm and deg). Exits non-zero if the paper's claim (< 0.01 mm,
//! < 0.001 deg, every joint within +-15 deg) fails with the default settings.
//!
//! `cargo run --release -p hyperarm-examples --example 02_paper_simulation`

use hyperarm::{
    paper_arc, track, Arm, Limits, RateSolver, SolverCoordinates, TaskRows, TrackOptions,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arm = Arm::paper();
    // eq. 27, 101 nodes; a_t = +x is hyperarm's choice (the paper does not say)
    let nodes = paper_arc();

    // the defaults are the paper scenario: active-joint coordinates, damped
    // least squares, exact limits (eq. 28), K_p = 100 1/s, dt = 1 ms
    let exact = track(&arm, &nodes, &TrackOptions::default())?;
    let largest = |r: &hyperarm::TrackResult| {
        r.nodes
            .iter()
            .flat_map(|n| n.theta.iter().flatten())
            .fold(0.0f64, |m, t| m.max(t.abs()))
    };
    println!(
        "exact limits (eq. 28): {}/{} nodes reached, max error {:.2e} mm, {:.2e} deg, \
         largest joint {:.2} deg, nodes with a joint beyond its limit: {}",
        exact.nodes.iter().filter(|n| n.reached).count(),
        nodes.len(),
        exact.max_pos_err() * 1e3,
        exact.max_dir_err().to_degrees(),
        largest(&exact).to_degrees(),
        exact.limit_violations
    );

    // the paper's loop: (beta, alpha) coordinates, pseudo-inverse (eq. 18),
    // 6 task rows (eq. 17), the eq. 29 box
    let paper_loop = TrackOptions {
        coordinates: SolverCoordinates::Equivalent,
        solver: RateSolver::PseudoInverse,
        task: TaskRows::Full,
        limits: Limits::PaperBox,
        ..TrackOptions::default()
    };
    let eq29 = track(&arm, &nodes, &paper_loop)?;
    println!(
        "eq. 29 box:            max error {:.2e} mm, {:.2e} deg, largest joint {:.2} deg, \
         nodes with a joint beyond +-15 deg: {}/{}",
        eq29.max_pos_err() * 1e3,
        eq29.max_dir_err().to_degrees(),
        largest(&eq29).to_degrees(),
        eq29.limit_violations,
        nodes.len()
    );

    // the paper claims < 0.01 mm and < 0.001 deg within +-15 deg
    let claim = exact.ok
        && exact.all_within_limits
        && exact.max_pos_err() < 1e-5
        && exact.max_dir_err().to_degrees() < 1e-3;
    if !claim {
        return Err("the paper's accuracy was not reached within the limits".into());
    }
    println!("ok: the paper's claim holds on the full chain with every joint within +-15 deg");
    Ok(())
}
