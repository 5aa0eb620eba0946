//! Timing of the core's hot loops from inside Rust, for `hyperarm bench`:
//! `_core._bench(name, iterations, repeats=5)` returns the nanoseconds per
//! call of each repeat, measured with the GIL released and no Python in the
//! loop. The inputs are fixed: the paper's 5 x 6 arm at one configuration
//! inside the eq. 29 cone of every segment.

use crate::errors::{guard, invalid};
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
fn batch_configs() -> Vec<f64> {
    (0..BATCH * Q.len())
        .map(|k| Q[k % Q.len()] + 1e-4 * (k / Q.len()) as f64)
        .collect()
}

/// Times per call of a batch as times per configuration.
fn per_config(per_call: Vec<f64>) -> Vec<f64> {
    per_call.into_iter().map(|t| t / BATCH as f64).collect()
}

/// The timings of `name`: a batch kernel, the tracking loop, or a kernel
/// of one configuration; `None` for an unknown name.
fn run(name: &str, iterations: usize, repeats: usize) -> Option<Vec<f64>> {
    let arm = Arm::paper();
    match name {
        "equivalent_fk_many" | "jacobian_many" | "joint_jacobian_many" => {
            batch(&arm, name, iterations, repeats)
        }
        "tracking_step" | "paper_scenario" => tracking(&arm, name, iterations, repeats),
        _ => single(&arm, name, iterations, repeats),
    }
}

/// The batch kernels, per configuration.
fn batch(arm: &Arm, name: &str, iterations: usize, repeats: usize) -> Option<Vec<f64>> {
    let qs = batch_configs();
    let calls = iterations.div_ceil(BATCH);
    let t = match name {
        "equivalent_fk_many" => {
            let mut out = vec![hyperarm::Frame::identity(); BATCH];
            time(calls, repeats, |_| {
                arm.fk_many_unchecked(black_box(&qs), black_box(&mut out));
            })
        }
        "jacobian_many" => {
            let mut out = vec![[0.0; 6]; qs.len()];
            time(calls, repeats, |_| {
                arm.jacobian_many_unchecked(black_box(&qs), black_box(&mut out));
            })
        }
        _ => {
            let thetas = qs
                .chunks_exact(Q.len())
                .map(|q| arm.joint_angles(q).ok())
                .collect::<Option<Vec<_>>>()?
                .concat();
            let mut out = vec![[0.0; 6]; BATCH * arm.dof()];
            time(calls, repeats, |_| {
                arm.joint_jacobian_many_unchecked(black_box(&thetas), black_box(&mut out));
            })
        }
    };
    Some(per_config(t))
}

/// The tracking loop: one step (100 towards each node of the paper's arc
/// in turn, after the approach to the first one) or the whole scenario.
fn tracking(arm: &Arm, name: &str, iterations: usize, repeats: usize) -> Option<Vec<f64>> {
    let nodes = paper_arc();
    if name == "paper_scenario" {
        let options = TrackOptions::default();
        return Some(time(iterations, repeats, |_| {
            black_box(track(arm, &nodes, &options).ok());
        }));
    }
    let mut tracker = Tracker::new(arm, TrackOptions::default()).ok()?;
    let mut x = tracker.initial_state();
    tracker.approach(&mut x, &nodes[0]).ok()?;
    Some(time(iterations, repeats, |i| {
        let node = &nodes[(i / 100) % nodes.len()];
        black_box(tracker.step(black_box(&mut x), node).ok());
    }))
}

/// The kernels of one configuration.
fn single(arm: &Arm, name: &str, iterations: usize, repeats: usize) -> Option<Vec<f64>> {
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
        "joint_angles" => time(iterations, repeats, |_| {
            arm.joint_angles_into(black_box(&Q), black_box(&mut th));
        }),
        "equivalent" => time(iterations, repeats, |_| {
            arm.equivalent_into(black_box(&theta), black_box(&mut q));
        }),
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
            invalid(
                py,
                format!("_bench: unknown name {name:?}; expected one of {NAMES:?}"),
            )
        })
    })
}

/// Registers `_bench` and `_BENCH_NAMES`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_bench, m)?)?;
    m.add("_BENCH_NAMES", NAMES.to_vec())?;
    Ok(())
}
