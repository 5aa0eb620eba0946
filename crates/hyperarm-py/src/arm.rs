//! The class `hyperarm._core.Arm`: the model (N segments of n_i
//! subsegments with their links, joint limits, base and cable routing) and
//! its kinematics (both models, the mapping, the Jacobians), one
//! configuration or a batch.

use crate::args;
use crate::batch::{map_configs, map_configs_by_lanes, Configs, LANE_BLOCK};
use crate::errors::{guard, invalid, raise, Class, IntoPyResult};
use crate::numpy_io::{
    as_pairs, batch_shape, frame_out, frames_out, output, pairs, read, read_frame, read_single,
    write_frame, write_jacobian,
};
use crate::routing::routing_from_py;
use hyperarm::cables::CableModel;
use hyperarm::{Arm, Frame, JointLimits, Segment, MAX_SEGMENTS, MAX_SUBSEGMENTS};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

/// The arm model: N segments of n_i subsegments (universal joint + link),
/// with its drive-cable routing.
///
/// All angles in rad, lengths in m. See the Python class `hyperarm.Arm`.
#[pyclass(name = "Arm", module = "hyperarm._core", subclass, frozen)]
pub struct PyArm {
    pub(crate) arm: Arm,
    pub(crate) cables: CableModel,
}

/// The Python name of a core field of the arm's segments: `link_length` or
/// `link_length[i]` (given once or per segment), `joint_limits[i][k][0|1]`.
fn arm_field(field: String, scalar: [bool; 2], from_degrees: bool) -> String {
    let Some(rest) = field.strip_prefix("segments[") else {
        return field;
    };
    let Some((i, rest)) = rest.split_once("].") else {
        return field;
    };
    let per = |name: &str, once: bool| {
        if once {
            name.to_string()
        } else {
            format!("{name}[{i}]")
        }
    };
    match rest {
        "subsegments" => per("subsegments", scalar[0]),
        "link_length" => per("link_length", scalar[1]),
        _ if from_degrees => "joint_limit_deg".into(),
        _ => match rest.strip_prefix("limits.") {
            Some(l) => {
                let (which, k) = l.split_once('[').unwrap_or((l, "0]"));
                let k = k.trim_end_matches(']');
                let end = if which == "lower" { 0 } else { 1 };
                format!("joint_limits[{i}][{k}][{end}]")
            }
            None => field,
        },
    }
}

/// The joint limits of every segment: `joint_limits` (rad, (N, 2, 2)) or
/// the symmetric `joint_limit_deg` (deg, in [0, 90)).
fn read_limits(
    py: Python<'_>,
    n: usize,
    joint_limit_deg: &Bound<'_, PyAny>,
    joint_limits: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<JointLimits>> {
    let Some(o) = joint_limits.filter(|o| !o.is_none()) else {
        let deg = args::number(py, "joint_limit_deg", joint_limit_deg)?;
        if !(deg.is_finite() && (0.0..90.0).contains(&deg)) {
            return Err(invalid(
                py,
                format!(
                    "joint_limit_deg must be in [0, 90) deg, got {}",
                    hyperarm::error::short(deg)
                ),
            ));
        }
        return Ok(vec![JointLimits::symmetric(deg.to_radians()); n]);
    };
    let input = read(py, o, "joint_limits")?;
    if input.shape != [n, 2, 2] {
        return Err(raise(
            py,
            Class::Shape,
            format!(
                "joint_limits: expected shape ({n}, 2, 2) rad, got {}",
                input.describe()
            ),
        ));
    }
    batch_shape(py, &input, "joint_limits", &[n, 2, 2], "rad")?;
    Ok(input
        .data
        .chunks_exact(4)
        .map(|c| JointLimits {
            lower: [c[0], c[2]],
            upper: [c[1], c[3]],
        })
        .collect())
}

/// The segments of `Arm(...)`'s arguments, and whether each of
/// `subsegments` and `link_length` was given once.
fn read_segments(
    py: Python<'_>,
    segments: &Bound<'_, PyAny>,
    subsegments: Option<&Bound<'_, PyAny>>,
    link_length: Option<&Bound<'_, PyAny>>,
    limits: impl FnOnce(usize) -> PyResult<Vec<JointLimits>>,
) -> PyResult<(Vec<Segment>, [bool; 2])> {
    let n = args::integer_in(py, "segments", segments, (1, MAX_SEGMENTS as i64))? as usize;
    let (subs, subs_once) = match subsegments.filter(|o| !o.is_none()) {
        None => (vec![6; n], true),
        Some(o) => args::per_segment(py, o, n, "subsegments", |py, name, v| {
            args::integer_in(py, name, v, (1, MAX_SUBSEGMENTS as i64))
        })?,
    };
    let (lens, lens_once) = match link_length.filter(|o| !o.is_none()) {
        None => (vec![0.1; n], true),
        Some(o) => args::per_segment(py, o, n, "link_length", args::number)?,
    };
    let limits = limits(n)?;
    let segs = (0..n)
        .map(|i| Segment {
            subsegments: subs[i] as usize,
            link_length: lens[i],
            limits: limits[i],
        })
        .collect();
    Ok((segs, [subs_once, lens_once]))
}

impl PyArm {
    /// N.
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

    /// Reads one configuration of active angles `theta` (N, 2) in rad.
    pub(crate) fn read_theta(
        &self,
        py: Python<'_>,
        obj: &Bound<'_, PyAny>,
    ) -> PyResult<Vec<[f64; 2]>> {
        self.read_pairs(py, obj, "theta", "active angles, rad")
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

    /// The frames `f` gives for one configuration of active angles `theta`.
    fn theta_frames<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        f: impl FnOnce(&Arm, &[[f64; 2]]) -> hyperarm::Result<Vec<Frame>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let t = self.read_theta(py, theta)?;
            frames_out(py, &f(&self.arm, &t).py_err(py)?)
        })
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
    #[pyo3(signature = (segments=None, subsegments=None, link_length=None, joint_limit_deg=None, joint_limits=None, base=None, cables=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        segments: Option<&Bound<'_, PyAny>>,
        subsegments: Option<&Bound<'_, PyAny>>,
        link_length: Option<&Bound<'_, PyAny>>,
        joint_limit_deg: Option<&Bound<'_, PyAny>>,
        joint_limits: Option<&Bound<'_, PyAny>>,
        base: Option<&Bound<'_, PyAny>>,
        cables: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(py, || {
            let five = 5i64.into_pyobject(py)?.into_any();
            let fifteen = 15.0f64.into_pyobject(py)?.into_any();
            let deg = joint_limit_deg.filter(|o| !o.is_none()).unwrap_or(&fifteen);
            let from_degrees = joint_limits.is_none_or(|o| o.is_none());
            let (segs, scalar) = read_segments(
                py,
                segments.filter(|o| !o.is_none()).unwrap_or(&five),
                subsegments,
                link_length,
                |n| read_limits(py, n, deg, joint_limits),
            )?;
            let base = match base.filter(|o| !o.is_none()) {
                None => Frame::identity(),
                Some(b) => read_frame(py, b, "base")?,
            };
            let arm = Arm::new(segs, base)
                .map_err(|e| e.map_field(|f| arm_field(f, scalar, from_degrees)))
                .py_err(py)?;
            let cables = routing_from_py(py, &arm, cables)?;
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
            let data: Vec<f64> = self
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
            output(py, &data, &[self.n(), 2, 2])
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
                return Err(raise(
                    py,
                    Class::Shape,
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
        self.theta_frames(py, theta, Arm::joint_frames)
    }

    /// Base and every segment-end frame of the real arm: theta (N, 2) in rad
    /// -> (N+1, 4, 4) poses (translation in m).
    fn real_segment_frames<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.theta_frames(py, theta, Arm::real_segment_frames)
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
            output(py, &a, &[len])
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
