//! The batch engine of the kinematics bindings: an array of one
//! configuration or of k of them, mapped through a core kernel into one new
//! array, in SIMD lanes, on all cores for large batches, with the GIL
//! released, stoppable by Ctrl-C for very large ones.

use crate::errors::guard;
use crate::numpy_io::{
    self, all_finite, batch_shape_only, check_finite_input, read, read_one, Run,
};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::mem::MaybeUninit;
use std::sync::atomic::{AtomicBool, Ordering};

/// Batches at least this large run on all cores.
const PARALLEL_FROM: usize = 256;

/// Batches at least this large release the GIL (below, releasing and taking
/// it back costs more than the computation).
const DETACH_FROM: usize = 16;

/// Batches at least this large can be stopped by Ctrl-C (smaller ones end
/// within a few tens of milliseconds).
const INTERRUPTIBLE_FROM: usize = 1 << 16;

/// Configurations per parallel task: large enough to amortise the
/// scheduling, small enough to balance two to many cores.
const CHUNK: usize = 128;

/// Configurations per call of the kernel: the most SIMD lanes of the core's
/// batch kernels.
pub(crate) const LANE_BLOCK: usize = hyperarm::math::simd::MAX_LANES;

/// An array argument that holds one configuration of shape `core` or a batch
/// of them, `(k, *core)`.
pub(crate) struct Configs<'a> {
    /// The argument's name, for the error messages.
    pub(crate) name: &'a str,
    /// The shape of one configuration.
    pub(crate) core: &'a [usize],
    /// What it holds, for the error messages (e.g. "active angles, rad").
    pub(crate) what: &'a str,
}

impl<'a> Configs<'a> {
    /// Equivalent coordinates `q`, one configuration of shape `core` = (2N,).
    pub(crate) fn q(core: &'a [usize]) -> Self {
        Configs {
            name: "q",
            core,
            what: "equivalent coordinates [beta_1, alpha_1, ...], rad",
        }
    }

    /// Active angles `theta`, one configuration of shape `core` = (N, 2).
    pub(crate) fn theta(core: &'a [usize]) -> Self {
        Configs {
            name: "theta",
            core,
            what: "active angles theta_i1, theta_i2, rad",
        }
    }
}

/// Writes the outputs of the configurations of `data` (`in_len` values
/// each, an output `out_len`) into `out`, every slot of it, in parallel:
/// `block` computes [`LANE_BLOCK`] configurations at a time into a buffer,
/// with a scratch value made by `init` once per parallel task. Once `stop`
/// is raised the remaining slots are written with zeros.
fn fill_by_blocks<S>(
    out: &mut [MaybeUninit<f64>],
    data: &[f64],
    (in_len, out_len): (usize, usize),
    stop: &AtomicBool,
    init: impl Fn() -> S + Sync,
    block: impl Fn(&mut S, &[f64], &mut [f64]) + Sync,
) {
    if out.is_empty() {
        return;
    }
    // every chunk of slots is paired with its configurations
    assert!(
        in_len > 0
            && out_len > 0
            && out.len().is_multiple_of(out_len)
            && data.len() == out.len() / out_len * in_len,
        "fill_by_blocks: sizes"
    );
    out.par_chunks_mut(LANE_BLOCK * out_len)
        .zip(data.par_chunks(LANE_BLOCK * in_len))
        .with_min_len(CHUNK / LANE_BLOCK)
        .for_each_init(
            || (vec![0.0; LANE_BLOCK * out_len], init()),
            |(buf, scratch), (o, i)| {
                let buf = &mut buf[..o.len()];
                if stop.load(Ordering::Relaxed) {
                    buf.fill(0.0);
                } else {
                    block(scratch, i, buf);
                }
                for (o, b) in o.iter_mut().zip(buf) {
                    o.write(*b);
                }
            },
        );
}

/// Reads `obj` as [`Configs`] (any layout and real dtype, checked shape and
/// finiteness) and returns the outputs of its configurations, of shape
/// `out_core` each, as one array (`out_core` or `(k, *out_core)`): `run`
/// takes a scratch value (made by `init` once per task), a block of at most
/// [`LANE_BLOCK`] configurations and their outputs. One configuration in a
/// C-contiguous float64 array allocates nothing but the result; batches of
/// [`PARALLEL_FROM`] or more run in parallel, each block checking its own
/// inputs for finiteness (a bad entry is reported by its index after the
/// run). A panic becomes `InternalError`.
pub(crate) fn map_configs_by_lanes<'py, S>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    spec: Configs<'_>,
    out_core: &[usize],
    init: impl Fn() -> S + Sync,
    run: impl Fn(&mut S, &[f64], &mut [f64]) + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    guard(py, || {
        let in_len: usize = spec.core.iter().product();
        let out_len: usize = out_core.iter().product();
        let mut buf = [0.0; numpy_io::ONE_MAX];
        if let Some(one) = read_one(obj, spec.core, &mut buf) {
            return numpy_io::new_array(py, out_core, false, |out| run(&mut init(), one, out));
        }
        let input = read(py, obj, spec.name)?;
        let mut shape = batch_shape_only(py, &input, spec.name, spec.core, spec.what)?;
        let k = input.data.len().checked_div(in_len).unwrap_or(0);
        shape.extend_from_slice(out_core);
        numpy_io::check_memory(spec.name, k.saturating_mul(out_len))?;
        if in_len == 0 || k < PARALLEL_FROM {
            check_finite_input(py, &input, spec.name)?;
            return numpy_io::new_array(py, &shape, k >= DETACH_FROM, |out| {
                if in_len > 0 && out_len > 0 {
                    let mut scratch = init();
                    let blocks = input.data.chunks(LANE_BLOCK * in_len);
                    for (i, o) in blocks.zip(out.chunks_mut(LANE_BLOCK * out_len)) {
                        run(&mut scratch, i, o);
                    }
                }
            });
        }
        let (bad, stop) = (AtomicBool::new(false), AtomicBool::new(false));
        let run_on = if k >= INTERRUPTIBLE_FROM {
            Run::Interruptible(&stop)
        } else {
            Run::Detached
        };
        #[allow(unsafe_code)]
        // SAFETY: fill_by_blocks writes every slot (it panics, before any is
        // read, if the sizes do not pair every slot with its configuration).
        let out = unsafe {
            numpy_io::new_array_with(py, &shape, run_on, |out| {
                fill_by_blocks(
                    out,
                    &input.data,
                    (in_len, out_len),
                    &stop,
                    &init,
                    |s, i, o| {
                        if all_finite(i) {
                            run(s, i, o);
                        } else {
                            o.fill(0.0);
                            bad.store(true, Ordering::Relaxed);
                        }
                    },
                )
            })?
        };
        if bad.load(Ordering::Relaxed) {
            check_finite_input(py, &input, spec.name)?;
        }
        Ok(out)
    })
}

/// [`map_configs_by_lanes`] one configuration at a time: `f` maps one
/// configuration's inputs to its outputs.
pub(crate) fn map_configs<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    spec: Configs<'_>,
    out_core: &[usize],
    f: impl Fn(&[f64], &mut [f64]) + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let in_len: usize = spec.core.iter().product();
    let out_len: usize = out_core.iter().product();
    map_configs_by_lanes(
        py,
        obj,
        spec,
        out_core,
        || (),
        |_, i, o| {
            if out_len > 0 {
                for (i, o) in i.chunks_exact(in_len).zip(o.chunks_exact_mut(out_len)) {
                    f(i, o);
                }
            }
        },
    )
}
