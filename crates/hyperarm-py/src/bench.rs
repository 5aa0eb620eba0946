//! Timing of the core's hot loops from inside Rust, for `hyperarm bench`:
//! `_core._bench(name, iterations, repeats=5)` returns the nanoseconds per
//! call of each repeat, measured with the GIL released and no Python in the
//! loop. The inputs are fixed: the paper's 5 x 6 arm at one configuration
//! inside the eq. 29 cone of every segment.

use crate::convert::{self, guard};
use hyperarm::{paper_arc, track, Arm, TrackOptions, Tracker};
use pyo3::prelude::*;
use std::hint::black_box;
use std::time::Instant;

/// The configuration every timing uses (rad).
const Q: [f64; 10] = [0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2];

/// The names `_bench` accepts.
const NAMES: [&str; 16] = [
    "sin_cos_std",
    "sin_cos",
    "equivalent_fk",
    "equivalent_fk_many",
    "jacobian_many",
    "chain_fk_dh",
    "chain_fk",
    "fk_joints",
    "jacobian",
    "joint_jacobian",
    "joint_jacobian_many",
    "joint_angles",
    "equivalent",
    "tracking_step",
    "paper_scenario",
    "noop",
];

/// Nanoseconds per call of `f`, `iterations` calls per repeat.
fn time(iterations: usize, repeats: usize, mut f: impl FnMut(usize)) -> Vec<f64> {
    // warm-up: caches, branch predictors, the first call's lazy work
    for i in 0..iterations.min(1000) {
        f(i);
    }
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            for i in 0..iterations {
                f(i);
            }
            t.elapsed().as_nanos() as f64 / iterations.max(1) as f64
        })
        .collect()
}

/// Configurations per call of the batch timings.
const BATCH: usize = 1024;

/// `BATCH` configurations around `Q`, one after the other.
fn batch() -> Vec<f64> {
    (0..BATCH * Q.len())
        .map(|k| Q[k % Q.len()] + 1e-4 * (k / Q.len()) as f64)
        .collect()
}

/// Times per call of a batch as times per configuration.
fn per_config(per_call: Vec<f64>) -> Vec<f64> {
    per_call.into_iter().map(|t| t / BATCH as f64).collect()
}

fn run(name: &str, iterations: usize, repeats: usize) -> Option<Vec<f64>> {
    let arm = Arm::paper();
    let theta = arm.joint_angles(&Q).ok()?;
    let angles = arm.expand(&theta).ok()?;
    let mut cols = vec![[0.0; 6]; arm.dof()];
    let mut th = vec![[0.0; 2]; arm.segment_count()];
    let mut q = vec![0.0; arm.dof()];
    let x = 0.734_f64;
    let t = match name {
        "noop" => time(iterations, repeats, |i| {
            black_box(i);
        }),
        "sin_cos_std" => time(iterations, repeats, |_| {
            black_box(black_box(x).sin_cos());
        }),
        "sin_cos" => time(iterations, repeats, |_| {
            black_box(hyperarm::math::trig::sin_cos(black_box(x)));
        }),
        "equivalent_fk" => time(iterations, repeats, |_| {
            black_box(arm.fk_unchecked(black_box(&Q)));
        }),
        "equivalent_fk_many" => {
            let qs = batch();
            let mut out = vec![hyperarm::Frame::identity(); BATCH];
            per_config(time(iterations.div_ceil(BATCH), repeats, |_| {
                arm.fk_many_unchecked(black_box(&qs), black_box(&mut out));
            }))
        }
        "jacobian_many" => {
            let qs = batch();
            let mut out = vec![[0.0; 6]; qs.len()];
            per_config(time(iterations.div_ceil(BATCH), repeats, |_| {
                arm.jacobian_many_unchecked(black_box(&qs), black_box(&mut out));
            }))
        }
        "chain_fk_dh" => time(iterations, repeats, |_| {
            black_box(arm.fk_chain_dh(black_box(&angles)).ok());
        }),
        "chain_fk" => time(iterations, repeats, |_| {
            black_box(arm.fk_chain(black_box(&angles)).ok());
        }),
        "fk_joints" => time(iterations, repeats, |_| {
            black_box(arm.fk_joints_unchecked(black_box(&theta)));
        }),
        "jacobian" => time(iterations, repeats, |_| {
            arm.jacobian_into(black_box(&Q), black_box(&mut cols));
        }),
        "joint_jacobian" => time(iterations, repeats, |_| {
            arm.joint_jacobian_into(black_box(&theta), black_box(&mut cols));
        }),
        "joint_jacobian_many" => {
            let thetas = batch()
                .chunks_exact(Q.len())
                .map(|q| arm.joint_angles(q).ok())
                .collect::<Option<Vec<_>>>()?
                .concat();
            let mut out = vec![[0.0; 6]; BATCH * arm.dof()];
            per_config(time(iterations.div_ceil(BATCH), repeats, |_| {
                arm.joint_jacobian_many_unchecked(black_box(&thetas), black_box(&mut out));
            }))
        }
        "joint_angles" => time(iterations, repeats, |_| {
            arm.joint_angles_into(black_box(&Q), black_box(&mut th));
        }),
        "equivalent" => time(iterations, repeats, |_| {
            arm.equivalent_into(black_box(&theta), black_box(&mut q));
        }),
        "tracking_step" => {
            // the paper's loop: 100 steps towards each node of the arc in
            // turn, after the approach to the first one
            let nodes = paper_arc();
            let mut tracker = Tracker::new(&arm, TrackOptions::default()).ok()?;
            let mut x = tracker.initial_state();
            tracker.approach(&mut x, &nodes[0]).ok()?;
            time(iterations, repeats, |i| {
                let node = &nodes[(i / 100) % nodes.len()];
                black_box(tracker.step(black_box(&mut x), node).ok());
            })
        }
        "paper_scenario" => {
            let nodes = paper_arc();
            let options = TrackOptions::default();
            time(iterations, repeats, |_| {
                black_box(track(&arm, &nodes, &options).ok());
            })
        }
        _ => return None,
    };
    Some(t)
}

/// `_bench(name, iterations, repeats=5)`: nanoseconds per call of the core
/// loop `name` (see `_BENCH_NAMES`), one value per repeat, timed in Rust with
/// the GIL released. For `hyperarm bench`; not a public API.
#[pyfunction]
#[pyo3(signature = (name, iterations, repeats=5))]
fn _bench(py: Python<'_>, name: &str, iterations: usize, repeats: usize) -> PyResult<Vec<f64>> {
    guard(py, || {
        let r = py.detach(|| run(name, iterations, repeats));
        r.ok_or_else(|| {
            convert::raise(
                py,
                "InvalidParameterError",
                format!("_bench: unknown name {name:?}; expected one of {NAMES:?}"),
            )
        })
    })
}

/// Registers `_bench` and `_BENCH_NAMES`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_bench, m)?)?;
    m.add("_BENCH_NAMES", NAMES.to_vec())?;
    Ok(())
}
