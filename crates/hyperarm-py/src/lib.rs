//! Python bindings of hyperarm: the module `hyperarm._core`.
//!
//! Conversions and error mapping only; every computation is the core's.

mod bench;
mod cables;
mod convert;
mod tracker;
mod tracking;

use convert::{
    batch_shape, guard, output, read, read_frame, write_frame, write_jacobian, IntoPyResult,
};
use hyperarm::{Arm, Frame, JointLimits, Segment};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use rayon::prelude::*;
use std::mem::MaybeUninit;
use std::sync::atomic::{AtomicBool, Ordering};

/// Batches at least this large run on all cores.
const PARALLEL_FROM: usize = 256;

/// Batches at least this large release the GIL (below, releasing and taking
/// it back costs more than the computation).
const DETACH_FROM: usize = 16;

/// Configurations per parallel task: large enough to amortise the scheduling,
/// small enough to balance two to many cores.
const CHUNK: usize = 128;

/// A flat slice of pairs as pairs, without copying.
pub(crate) fn as_pairs(flat: &[f64]) -> &[[f64; 2]] {
    flat.as_chunks::<2>().0
}

pub(crate) fn pairs(flat: &[f64]) -> Vec<[f64; 2]> {
    flat.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
}

pub(crate) fn with_shape(mut batch: Vec<usize>, core: &[usize]) -> Vec<usize> {
    batch.extend_from_slice(core);
    batch
}

/// An array argument that holds one configuration of shape `core` or a batch
/// of them, `(k, *core)`.
pub(crate) struct Configs<'a> {
    /// The argument's name, for the error messages.
    pub name: &'a str,
    /// The shape of one configuration.
    pub core: &'a [usize],
    /// What it holds, for the error messages (e.g. "active angles, rad").
    pub what: &'a str,
}

impl<'a> Configs<'a> {
    /// Equivalent coordinates `q`, one configuration of shape `core` = (2N,).
    pub fn q(core: &'a [usize]) -> Self {
        Configs {
            name: "q",
            core,
            what: "equivalent coordinates, rad",
        }
    }

    /// Active angles `theta`, one configuration of shape `core` = (N, 2).
    pub fn theta(core: &'a [usize]) -> Self {
        Configs {
            name: "theta",
            core,
            what: "active angles, rad",
        }
    }
}

/// Configurations per call of `run` in [`map_configs_by_lanes`]: the most
/// SIMD lanes of the core's batch kernels.
const LANE_BLOCK: usize = hyperarm::math::simd::MAX_LANES;

/// Writes the outputs of the configurations of `data` (`in_len` values
/// each, an output `out_len`) into `out`, every slot of it, in parallel:
/// `block` computes [`LANE_BLOCK`] configurations at a time (fewer in the
/// last block) into a buffer, with a scratch value made by `init` once per
/// parallel task.
fn fill_by_blocks<S>(
    out: &mut [MaybeUninit<f64>],
    data: &[f64],
    (in_len, out_len): (usize, usize),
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
                block(scratch, i, buf);
                for (o, b) in o.iter_mut().zip(buf) {
                    o.write(*b);
                }
            },
        );
}

/// A new array of `shape` (`data` holds its configurations) filled by
/// [`fill_by_blocks`] with the GIL released ([`convert::new_array_with`]).
fn par_fill_array<'py, S>(
    py: Python<'py>,
    shape: &[usize],
    data: &[f64],
    sizes: (usize, usize),
    init: impl Fn() -> S + Sync,
    block: impl Fn(&mut S, &[f64], &mut [f64]) + Sync,
) -> Bound<'py, PyAny> {
    #[allow(unsafe_code)]
    // SAFETY: fill_by_blocks writes every slot (it panics, before any is
    // read, if the sizes do not pair every slot with its configuration).
    unsafe {
        convert::new_array_with(py, shape, true, |out| {
            fill_by_blocks(out, data, sizes, &init, &block)
        })
    }
}

/// Reads `obj` as [`Configs`] (any layout and real dtype, checked shape and
/// finiteness) and returns the outputs of its configurations, of shape
/// `out_core` each, as one array (`out_core` or `(k, *out_core)`): `run`
/// takes a scratch value (made by `init` once per task), a block of at most
/// [`LANE_BLOCK`] configurations and their outputs, so the core's batch
/// kernels get their SIMD lanes. Batches of [`PARALLEL_FROM`] or more run
/// in parallel ([`par_fill_array`]), each block checking its own inputs for
/// finiteness (in cache; a bad entry is reported by its index after the
/// run); smaller ones serially, with the GIL released from [`DETACH_FROM`]
/// on; one configuration in a C-contiguous float64 array through
/// [`convert::read_one`], without allocating but for the result. The result
/// is written straight into numpy's array. A panic becomes `InternalError`.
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
        let mut buf = [0.0; convert::ONE_MAX];
        if let Some(one) = convert::read_one(obj, spec.core, &mut buf) {
            // a single configuration: no allocation but the result's
            return Ok(convert::new_array(py, out_core, false, |out| {
                run(&mut init(), one, out)
            }));
        }
        let input = read(py, obj, spec.name)?;
        let batch = convert::batch_shape_only(py, &input, spec.name, spec.core, spec.what)?;
        let k = input.data.len().checked_div(in_len).unwrap_or(0);
        let shape = with_shape(batch, out_core);
        if in_len == 0 || k < PARALLEL_FROM {
            convert::check_finite_input(py, &input, spec.name)?;
            let detach = k >= DETACH_FROM;
            return Ok(convert::new_array(py, &shape, detach, |out| {
                if in_len > 0 && out_len > 0 {
                    let mut scratch = init();
                    let blocks = input.data.chunks(LANE_BLOCK * in_len);
                    for (i, o) in blocks.zip(out.chunks_mut(LANE_BLOCK * out_len)) {
                        run(&mut scratch, i, o);
                    }
                }
            }));
        }
        let bad = AtomicBool::new(false);
        let sizes = (in_len, out_len);
        let out = par_fill_array(py, &shape, &input.data, sizes, &init, |s, i, o| {
            if convert::all_finite(i) {
                run(s, i, o);
            } else {
                bad.store(true, Ordering::Relaxed);
            }
        });
        if bad.load(Ordering::Relaxed) {
            convert::check_finite_input(py, &input, spec.name)?;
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

/// The arm model: N segments of n_i subsegments (universal joint + link),
/// with its drive-cable routing.
///
/// All angles in rad, lengths in m. See the Python class `hyperarm.Arm`.
#[pyclass(name = "Arm", module = "hyperarm._core", subclass, frozen)]
pub struct PyArm {
    arm: Arm,
    cables: hyperarm::CableModel,
}

/// Reads an int or float that may be given once or once per segment.
pub(crate) fn per_segment<'py, T: FromPyObjectOwned<'py> + Clone>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    n: usize,
    name: &str,
) -> PyResult<Vec<T>> {
    if let Ok(v) = obj.extract::<T>() {
        return Ok(vec![v; n]);
    }
    let list: Vec<T> = obj.extract().map_err(|_| {
        convert::raise(
            py,
            "InvalidParameterError",
            format!(
                "{name} must be a number or a sequence of {n} numbers (one per segment), got {obj}"
            ),
        )
    })?;
    if list.len() != n {
        return Err(convert::raise(
            py,
            "ShapeError",
            format!(
                "{name}: expected {n} values (one per segment), got {}",
                list.len()
            ),
        ));
    }
    Ok(list)
}

impl PyArm {
    pub(crate) fn n(&self) -> usize {
        self.arm.segment_count()
    }

    /// Reads one configuration of N pairs (shape (N, 2), finite) named `name`,
    /// holding `what` (for the error messages).
    pub(crate) fn read_pairs(
        &self,
        py: Python<'_>,
        obj: &Bound<'_, PyAny>,
        name: &str,
        what: &str,
    ) -> PyResult<Vec<[f64; 2]>> {
        Ok(pairs(&read_single(py, obj, name, &[self.n(), 2], what)?))
    }

    /// [`map_configs_by_lanes`] for Jacobians: `many` is a core batch kernel
    /// that fills the 2N columns of each configuration of a block (SIMD lanes
    /// over the configurations), written as (6, 2N) row-major.
    fn map_jacobians<'py>(
        &self,
        py: Python<'py>,
        obj: &Bound<'py, PyAny>,
        spec: Configs<'_>,
        many: impl Fn(&[f64], &mut [[f64; 6]]) + Sync,
    ) -> PyResult<Bound<'py, PyAny>> {
        let m = self.arm.dof();
        map_configs_by_lanes(
            py,
            obj,
            spec,
            &[6, m],
            || vec![[0.0; 6]; LANE_BLOCK * m],
            |cols, i, o| {
                // one column per input value (2N of each)
                let cols = &mut cols[..i.len()];
                many(i, cols);
                for (o, c) in o.chunks_exact_mut(6 * m).zip(cols.chunks_exact(m)) {
                    write_jacobian(o, c);
                }
            },
        )
    }

    /// Reads one configuration of active angles `theta` (N, 2) in rad.
    pub(crate) fn read_theta(
        &self,
        py: Python<'_>,
        obj: &Bound<'_, PyAny>,
    ) -> PyResult<Vec<[f64; 2]>> {
        self.read_pairs(py, obj, "theta", "active angles, rad")
    }
}

#[pymethods]
impl PyArm {
    /// Arm(segments=5, subsegments=6, link_length=0.1, joint_limit_deg=15.0,
    /// joint_limits=None, base=None)
    ///
    /// `subsegments` and `link_length` (m) are one value or one per segment.
    /// `joint_limit_deg` is the symmetric limit of every axis in degrees;
    /// `joint_limits` (rad, shape (N, 2, 2): per segment `[[lo1, hi1], [lo2,
    /// hi2]]` for theta_i1 and theta_i2) overrides it. `base` is a 4x4 pose.
    #[new]
    #[pyo3(signature = (segments=5, subsegments=None, link_length=None, joint_limit_deg=15.0, joint_limits=None, base=None, cables=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        segments: i64,
        subsegments: Option<&Bound<'_, PyAny>>,
        link_length: Option<&Bound<'_, PyAny>>,
        joint_limit_deg: f64,
        joint_limits: Option<&Bound<'_, PyAny>>,
        base: Option<&Bound<'_, PyAny>>,
        cables: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(py, || {
            if segments < 1 {
                return Err(convert::raise(
                    py,
                    "InvalidParameterError",
                    format!("segments must be >= 1, got {segments}"),
                ));
            }
            if segments as u64 > hyperarm::MAX_SEGMENTS as u64 {
                return Err(convert::raise(
                    py,
                    "InvalidParameterError",
                    format!(
                        "segments must be <= {}, got {segments}",
                        hyperarm::MAX_SEGMENTS
                    ),
                ));
            }
            let n = segments as usize;
            let subs: Vec<i64> = match subsegments {
                None => vec![6; n],
                Some(o) => per_segment(py, o, n, "subsegments")?,
            };
            let lens: Vec<f64> = match link_length {
                None => vec![0.1; n],
                Some(o) => per_segment(py, o, n, "link_length")?,
            };
            let limits: Vec<JointLimits> = match joint_limits {
                None => {
                    if !joint_limit_deg.is_finite() || joint_limit_deg < 0.0 {
                        return Err(convert::raise(
                            py,
                            "InvalidParameterError",
                            format!(
                                "joint_limit_deg must be finite and >= 0 deg, got {joint_limit_deg}"
                            ),
                        ));
                    }
                    vec![JointLimits::symmetric(joint_limit_deg.to_radians()); n]
                }
                Some(o) => {
                    let input = read(py, o, "joint_limits")?;
                    if input.shape != [n, 2, 2] {
                        return Err(convert::raise(
                            py,
                            "ShapeError",
                            format!(
                                "joint_limits: expected shape ({n}, 2, 2) rad, got {}",
                                input.describe()
                            ),
                        ));
                    }
                    input
                        .data
                        .chunks_exact(4)
                        .map(|c| JointLimits {
                            lower: [c[0], c[2]],
                            upper: [c[1], c[3]],
                        })
                        .collect()
                }
            };
            let mut segs = Vec::with_capacity(n);
            for i in 0..n {
                if subs[i] < 1 || subs[i] as u64 > hyperarm::MAX_SUBSEGMENTS as u64 {
                    let rule = if subs[i] < 1 {
                        ">= 1".to_string()
                    } else {
                        format!("<= {}", hyperarm::MAX_SUBSEGMENTS)
                    };
                    let field = if subsegments.is_some_and(|o| o.extract::<i64>().is_ok())
                        || subsegments.is_none()
                    {
                        "subsegments".to_string()
                    } else {
                        format!("subsegments[{i}]")
                    };
                    return Err(convert::raise(
                        py,
                        "InvalidParameterError",
                        format!("{field} must be {rule}, got {}", subs[i]),
                    ));
                }
                segs.push(Segment {
                    subsegments: subs[i] as usize,
                    link_length: lens[i],
                    limits: limits[i],
                });
            }
            let base = match base {
                None => Frame::identity(),
                Some(b) => read_frame(py, b, "base")?,
            };
            let arm = Arm::new(segs, base).py_err(py)?;
            let cables = cables::routing_from_py(py, &arm, cables)?;
            Ok(PyArm { arm, cables })
        })
    }

    /// N, the number of segments.
    #[getter]
    fn segments(&self, py: Python<'_>) -> PyResult<usize> {
        guard(py, || Ok(self.n()))
    }

    /// n_i per segment (list of N ints).
    #[getter]
    fn subsegments(&self, py: Python<'_>) -> PyResult<Vec<usize>> {
        guard(py, || {
            Ok(self.arm.segments().iter().map(|s| s.subsegments).collect())
        })
    }

    /// L_i per segment (m, list of N floats).
    #[getter]
    fn link_lengths(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        guard(py, || {
            Ok(self.arm.segments().iter().map(|s| s.link_length).collect())
        })
    }

    /// Joint limits (rad), shape (N, 2, 2): `[[lo1, hi1], [lo2, hi2]]` per segment.
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let data = self
                .arm
                .segments()
                .iter()
                .flat_map(|s| {
                    [
                        s.limits.lower[0],
                        s.limits.upper[0],
                        s.limits.lower[1],
                        s.limits.upper[1],
                    ]
                })
                .collect();
            output(py, data, vec![self.n(), 2, 2])
        })
    }

    /// The pose of the base in the world, a (4, 4) homogeneous transform
    /// (translation in m).
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || frame_out(py, self.arm.base()))
    }

    /// 2N, the number of equivalent coordinates and of active angles.
    #[getter]
    fn dof(&self, py: Python<'_>) -> PyResult<usize> {
        guard(py, || Ok(self.arm.dof()))
    }

    /// 2 * sum(n_i), the number of revolute axes of the real arm.
    #[getter]
    fn axis_count(&self, py: Python<'_>) -> PyResult<usize> {
        guard(py, || Ok(self.arm.axis_count()))
    }

    /// Length of the straight arm (m).
    #[getter]
    fn reach(&self, py: Python<'_>) -> PyResult<f64> {
        guard(py, || Ok(self.arm.reach()))
    }

    /// Equivalent-arm forward kinematics (eq. 6): q = [beta_1, alpha_1, ...]
    /// (2N,) in rad -> the end pose (4, 4), a homogeneous transform in the
    /// world (translation in m); (k, 2N) -> (k, 4, 4), in SIMD lanes on all
    /// cores with the GIL released, each pose bit for bit the single call's.
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let arm = &self.arm;
        let spec = Configs {
            name: "q",
            core: &[arm.dof()],
            what: "equivalent coordinates [beta_1, alpha_1, ...], rad",
        };
        // blocks of configurations through the core's batch FK (SIMD lanes)
        map_configs_by_lanes(
            py,
            q,
            spec,
            &[4, 4],
            || [Frame::identity(); LANE_BLOCK],
            |frames, i, o| {
                let frames = &mut frames[..o.len() / 16];
                arm.fk_many_unchecked(i, frames);
                for (f, o) in frames.iter().zip(o.chunks_exact_mut(16)) {
                    write_frame(o, f);
                }
            },
        )
    }

    /// Real-arm forward kinematics from the active angles (eq. 1 + full chain):
    /// theta (N, 2) in rad -> the end pose (4, 4) (translation in m);
    /// (k, N, 2) -> (k, 4, 4).
    fn fk_joints<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arm = &self.arm;
        let spec = Configs {
            name: "theta",
            core: &[self.n(), 2],
            what: "active angles theta_i1, theta_i2, rad",
        };
        map_configs(py, theta, spec, &[4, 4], |i, o| {
            if let Ok(f) = arm.fk_joints(as_pairs(i)) {
                write_frame(o, &f)
            }
        })
    }

    /// Full-chain forward kinematics from all 2*sum(n_i) axis angles (rad) in
    /// DH-table order: (2*sum(n_i),) -> the end pose (4, 4) (translation in m);
    /// (k, 2*sum(n_i)) -> (k, 4, 4).
    fn fk_chain<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arm = &self.arm;
        let spec = Configs {
            name: "angles",
            core: &[arm.axis_count()],
            what: "one angle per axis in DH-table order, rad",
        };
        map_configs(py, angles, spec, &[4, 4], |i, o| {
            if let Ok(f) = arm.fk_chain(i) {
                write_frame(o, &f)
            }
        })
    }

    /// The full chain the traditional way, one 4x4 DH product per axis
    /// (eqs. 2-3): angles (2*sum(n_i),) in rad -> (4, 4). A reference for
    /// checks and benchmarks.
    fn fk_chain_dh<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let m = self.arm.axis_count();
            let input = read(py, angles, "angles")?;
            batch_shape(
                py,
                &input,
                "angles",
                &[m],
                "one angle per axis in DH-table order, rad",
            )?;
            if input.shape.len() != 1 {
                return Err(convert::raise(
                    py,
                    "ShapeError",
                    format!("angles: expected shape ({m},), got {}", input.describe()),
                ));
            }
            frame_out(py, &self.arm.fk_chain_dh(&input.data).py_err(py)?)
        })
    }

    /// Base and every segment-end frame of the equivalent arm: q (2N,) in rad
    /// -> (N+1, 4, 4) poses (translation in m).
    fn segment_frames<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let q = read_single(py, q, "q", &[self.arm.dof()], "equivalent coordinates, rad")?;
            frames_out(py, &self.arm.segment_frames(&q).py_err(py)?)
        })
    }

    /// Base and every subsegment (link-end) frame of the real arm:
    /// theta (N, 2) in rad -> (1 + sum(n_i), 4, 4) poses (translation in m).
    fn joint_frames<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            frames_out(py, &self.arm.joint_frames(&t).py_err(py)?)
        })
    }

    /// Base and every segment-end frame of the real arm: theta (N, 2) in rad
    /// -> (N+1, 4, 4) poses (translation in m).
    fn real_segment_frames<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            frames_out(py, &self.arm.real_segment_frames(&t).py_err(py)?)
        })
    }

    /// Jacobian of the equivalent arm (eqs. 7-12): q (2N,) in rad -> (6, 2N);
    /// (k, 2N) -> (k, 6, 2N), in SIMD lanes on all cores with the GIL
    /// released, each bit for bit the single call's. Columns d/d beta_i,
    /// d/d alpha_i; rows the linear velocity of the end point (m/s per
    /// rad/s), then the angular velocity (rad/s per rad/s), in the world frame.
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let arm = &self.arm;
        self.map_jacobians(py, q, Configs::q(&[arm.dof()]), |i, cols| {
            arm.jacobian_many_unchecked(i, cols)
        })
    }

    /// Jacobian of the real arm's end frame with respect to the active angles:
    /// theta (N, 2) in rad -> (6, 2N); (k, N, 2) -> (k, 6, 2N), in SIMD lanes
    /// on all cores with the GIL released, each bit for bit the single
    /// call's. Columns
    /// d/d theta_i1, d/d theta_i2; rows linear (m/s per rad/s) then angular
    /// velocity, world frame. Regular at the straight pose.
    fn joint_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arm = &self.arm;
        self.map_jacobians(py, theta, Configs::theta(&[self.n(), 2]), |i, cols| {
            arm.joint_jacobian_many_unchecked(as_pairs(i), cols)
        })
    }

    /// The real active angles from equivalent coordinates (eq. 24 + roll
    /// correction): q (2N,) in rad -> theta (N, 2) in rad, row i
    /// `[theta_i1, theta_i2]`; (k, 2N) -> (k, N, 2).
    fn joint_angles<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arm = &self.arm;
        let m = arm.dof();
        map_configs(py, q, Configs::q(&[m]), &[m / 2, 2], |i, o| {
            arm.joint_angles_into(i, o.as_chunks_mut::<2>().0)
        })
    }

    /// Equivalent coordinates of the real active angles (inverse of
    /// `joint_angles`; beta_i = 0 locally at a straight segment):
    /// theta (N, 2) in rad -> q (2N,) in rad; (k, N, 2) -> (k, 2N).
    fn equivalent<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arm = &self.arm;
        let n = self.n();
        map_configs(py, theta, Configs::theta(&[n, 2]), &[2 * n], |i, o| {
            arm.equivalent_into(as_pairs(i), o)
        })
    }

    /// All axis angles in DH-table order from the active angles (eq. 1):
    /// theta (N, 2) in rad -> (2*sum(n_i),) in rad.
    fn expand<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            let a = self.arm.expand(&t).py_err(py)?;
            let len = a.len();
            output(py, a, vec![len])
        })
    }

    /// Raises `JointLimitError` (naming the joint, value and bounds) when
    /// theta (N, 2) is outside the limits of eq. 28.
    fn check_limits(&self, py: Python<'_>, theta: &Bound<'_, PyAny>) -> PyResult<()> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            self.arm.check_limits(&t).py_err(py)
        })
    }

    /// The DH table rows as tuples
    /// `(segment, joint, axis, kind, active, a, alpha, d, theta_offset)`.
    fn _dh_rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        guard(py, || {
            let rows: Vec<Bound<'py, PyTuple>> = self
                .arm
                .dh_table()
                .iter()
                .map(|r| {
                    let kind = match r.kind {
                        hyperarm::AxisKind::Pitch => "pitch",
                        hyperarm::AxisKind::Yaw => "yaw",
                    };
                    (
                        r.segment,
                        r.joint,
                        r.axis,
                        kind,
                        r.active,
                        r.a,
                        r.alpha,
                        r.d,
                        r.theta_offset,
                    )
                        .into_pyobject(py)
                })
                .collect::<PyResult<_>>()?;
            PyList::new(py, rows)
        })
    }

    /// The fixed transform from the world to DH frame 0, (4, 4) homogeneous.
    fn dh_base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || frame_out(py, &self.arm.dh_base()))
    }

    /// The fixed transform from the last DH frame to the end frame, (4, 4)
    /// homogeneous.
    fn dh_tool<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || frame_out(py, &self.arm.dh_tool()))
    }
}

/// [`read_single`] of one configuration of shape `core`, copied into `buf`
/// without allocating when it takes [`convert::read_one`]'s fast path, else
/// read into `owned`; the values, to update in place if need be.
pub(crate) fn read_single_into<'b>(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    (name, core, what): (&str, &[usize], &str),
    buf: &'b mut [f64; convert::ONE_MAX],
    owned: &'b mut Vec<f64>,
) -> PyResult<&'b mut [f64]> {
    if convert::read_one(obj, core, buf).is_some() {
        return Ok(&mut buf[..core.iter().product::<usize>()]);
    }
    *owned = read_single(py, obj, name, core, what)?;
    Ok(owned)
}

/// One configuration of shape `core` from `obj` (any array-like; checked
/// shape and finiteness; a batch is a `ShapeError`).
pub(crate) fn read_single(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    core: &[usize],
    what: &str,
) -> PyResult<Vec<f64>> {
    let input = read(py, obj, name)?;
    let batch = batch_shape(py, &input, name, core, what)?;
    if !batch.is_empty() {
        let want = format!("{core:?}")
            .replace('[', "(")
            .replace(']', if core.len() == 1 { ",)" } else { ")" });
        return Err(convert::raise(
            py,
            "ShapeError",
            format!(
                "{name}: expected shape {want} (one configuration), got {}",
                input.describe()
            ),
        ));
    }
    Ok(input.data)
}

fn frame_out<'py>(py: Python<'py>, f: &Frame) -> PyResult<Bound<'py, PyAny>> {
    let mut out = vec![0.0; 16];
    write_frame(&mut out, f);
    output(py, out, vec![4, 4])
}

fn frames_out<'py>(py: Python<'py>, frames: &[Frame]) -> PyResult<Bound<'py, PyAny>> {
    let mut out = vec![0.0; 16 * frames.len()];
    for (o, f) in out.chunks_exact_mut(16).zip(frames) {
        write_frame(o, f);
    }
    output(py, out, vec![frames.len(), 4, 4])
}

/// `_panic(message)`: a Rust panic with `message` inside `guard()`, as any
/// binding runs the core; raises `InternalError`. For the tests of the panic
/// guard (no binding panics on any input the suites found); not a public API.
#[pyfunction]
fn _panic(py: Python<'_>, message: &str) -> PyResult<()> {
    guard(py, || panic!("{message}"))
}

/// The compiled core of hyperarm.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyArm>()?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    tracking::register(m)?;
    tracker::register(m)?;
    bench::register(m)?;
    m.add("MAX_SEGMENTS", hyperarm::MAX_SEGMENTS)?;
    m.add("MAX_SUBSEGMENTS", hyperarm::MAX_SUBSEGMENTS)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
