//! The arm handle: built from parameters or from a hyperarm URDF, its
//! parameters read back, the forward kinematics of both models (eq. 6 on
//! the equivalent arm, eqs. 1-3 on the full chain) and the mapping between
//! the equivalent coordinates and the real active angles (eqs. 20-24).

use crate::ffi::{self, input, output, place, value, write_frame};
use crate::paths::HyperarmNode;
use crate::status::{guard, CResult, Failure, HyperarmStatus};
use hyperarm::error::check_finite;
use hyperarm::tracking::angle_between;
use hyperarm::{Arm, Frame, JointLimits, Segment};
use std::f64::consts::FRAC_PI_2;

/// An arm: N segments of n_i subsegments (universal joints and links) and
/// its base pose. Immutable once built: every function taking a
/// `const HyperarmArm *` may be called from several threads at once.
pub struct HyperarmArm {
    pub(crate) arm: Arm,
}

/// One segment's parameters.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmSegment {
    /// n_i, the number of universal joints (1..=256).
    pub subsegments: usize,
    /// L_i, the length of each link (m, > 0).
    pub link_length: f64,
    /// Lower limits of the active angles `[theta_i1, theta_i2]` (rad), on
    /// every joint of the segment (eq. 28); inside (-pi/2, pi/2).
    pub lower: [f64; 2],
    /// Upper limits (rad), `>= lower`, inside (-pi/2, pi/2).
    pub upper: [f64; 2],
}

/// Errors of a state measured on the full chain against a target node.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HyperarmErrors {
    /// `|p - p_t|` (m).
    pub position: f64,
    /// The angle between the end z-axis and `a_t` (rad).
    pub direction: f64,
}

impl From<&Segment> for HyperarmSegment {
    fn from(s: &Segment) -> Self {
        HyperarmSegment {
            subsegments: s.subsegments,
            link_length: s.link_length,
            lower: s.limits.lower,
            upper: s.limits.upper,
        }
    }
}

impl From<&HyperarmSegment> for Segment {
    fn from(s: &HyperarmSegment) -> Self {
        Segment {
            subsegments: s.subsegments,
            link_length: s.link_length,
            limits: JointLimits {
                lower: s.lower,
                upper: s.upper,
            },
        }
    }
}

/// The arm behind a handle.
///
/// # Safety
/// `arm` is NULL or a live handle.
pub(crate) unsafe fn arm_of<'a>(arm: *const HyperarmArm) -> CResult<&'a Arm> {
    // SAFETY: as the function's contract.
    Ok(&unsafe { value(arm, "arm") }?.arm)
}

/// `theta` (2N values) as N pairs.
pub(crate) fn pairs(theta: &[f64]) -> &[[f64; 2]] {
    theta.as_chunks::<2>().0
}

/// What a vector of 2N values is (static: the checks allocate nothing).
const DOF: &str = "2N for an arm of N segments";

/// Builds an arm of `segments` equal segments of `subsegments` universal
/// joints, links of `link_length` m and the active angles within
/// `+-joint_limit` rad (eq. 28), base at the world origin: the paper's
/// prototype is (5, 6, 0.1, 15 deg in rad). Stores a new handle in `*out`
/// (free it with `hyperarm_arm_free`).
///
/// # Errors
/// `HYPERARM_STATUS_INVALID_PARAMETER` naming the parameter, its value and
/// the bound (segments in 1..=256, subsegments in 1..=256, link_length
/// finite in (0, 1000] m, joint_limit finite in [0, pi/2) rad);
/// `HYPERARM_STATUS_NULL_POINTER` for a NULL `out`.
///
/// # Safety
/// `out` points to a writable `HyperarmArm *`.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_new(
    segments: usize,
    subsegments: usize,
    link_length: f64,
    joint_limit: f64,
    out: *mut *mut HyperarmArm,
) -> HyperarmStatus {
    guard(|| {
        if !(0.0..FRAC_PI_2).contains(&joint_limit) {
            return Err(Failure::invalid(
                "joint_limit",
                joint_limit,
                "finite, >= 0 and < pi/2 rad",
            ));
        }
        let segment = Segment {
            subsegments,
            link_length,
            limits: JointLimits::symmetric(joint_limit),
        };
        let arm = Arm::uniform(segments, segment).map_err(|e| {
            e.map_field(|f| match f.rfind('.') {
                Some(dot) if f.starts_with("segments[") => match &f[dot + 1..] {
                    "subsegments" | "link_length" => f[dot + 1..].to_string(),
                    _ => "joint_limit".to_string(),
                },
                _ => f,
            })
        })?;
        // SAFETY: `out` is writable (the caller's contract), checked for NULL.
        unsafe { ffi::give(out, HyperarmArm { arm }, "out") }
    })
}

/// Builds an arm from `count` segments (base to tip) and a base pose:
/// `base` is a 4x4 homogeneous matrix row by row (16 values, a proper
/// rotation and a translation in m), or NULL for the world origin. Stores
/// a new handle in `*out`.
///
/// # Errors
/// `HYPERARM_STATUS_INVALID_PARAMETER` naming the field
/// (`segments[2].link_length`, `base rotation`, ...), its value and the
/// bound; `HYPERARM_STATUS_NULL_POINTER`.
///
/// # Safety
/// `segments` points to `count` segments; `base` is NULL or points to 16
/// doubles; `out` to a writable `HyperarmArm *`.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_new_segments(
    segments: *const HyperarmSegment,
    count: usize,
    base: *const f64,
    out: *mut *mut HyperarmArm,
) -> HyperarmStatus {
    guard(|| {
        if count == 0 {
            return Err(Failure::invalid("count", 0, ">= 1"));
        }
        // SAFETY: `count` segments (the caller's contract).
        let segs = unsafe { input(segments, count, "segments", count, "segments") }?;
        let base = if base.is_null() {
            Frame::identity()
        } else {
            // SAFETY: 16 doubles (the caller's contract).
            let m = unsafe { input(base, 16, "base", 16, "a 4x4 matrix") }?;
            let rows: [[f64; 4]; 4] =
                std::array::from_fn(|r| std::array::from_fn(|c| m[4 * r + c]));
            Frame::from_rows(&rows)
        };
        let arm = Arm::new(segs.iter().map(Segment::from).collect(), base)?;
        // SAFETY: `out` is writable (the caller's contract).
        unsafe { ffi::give(out, HyperarmArm { arm }, "out") }
    })
}

/// Frees an arm; NULL is a no-op. Trackers built from it keep their own
/// copy and stay valid.
///
/// # Safety
/// `arm` is NULL or a handle not freed yet, used by no other thread.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_free(arm: *mut HyperarmArm) {
    // a panic while dropping must not unwind into C either
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: as the function's contract.
        unsafe { ffi::take(arm) }
    });
}

/// The arm's sizes: N segments, 2N equivalent coordinates (and active
/// angles), 2 sum(n_i) revolute axes of the full chain. Each output may be
/// NULL.
///
/// # Safety
/// `arm` is a live handle; each output is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_sizes(
    arm: *const HyperarmArm,
    segments: *mut usize,
    dof: *mut usize,
    axes: *mut usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        unsafe {
            let a = arm_of(arm)?;
            ffi::write_optional(segments, a.segment_count(), "segments")?;
            ffi::write_optional(dof, a.dof(), "dof")?;
            ffi::write_optional(axes, a.axis_count(), "axes")
        }
    })
}

/// The arm's segments into `out` (`len` = N) and, when `base` is not NULL,
/// its base pose as a 4x4 matrix row by row (`base_len` = 16): the
/// parameters of an arm read from a URDF.
///
/// # Errors
/// `HYPERARM_STATUS_BUFFER_LENGTH` for `len != N` or `base_len != 16`.
///
/// # Safety
/// `arm` is a live handle; `out` points to `len` writable segments; `base`
/// is NULL or points to `base_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_parameters(
    arm: *const HyperarmArm,
    out: *mut HyperarmSegment,
    len: usize,
    base: *mut f64,
    base_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        let n = a.segment_count();
        // SAFETY: as above.
        let segs = unsafe { output(out, len, "out", n, "N segments") }?;
        for (o, s) in segs.iter_mut().zip(a.segments()) {
            *o = s.into();
        }
        if !base.is_null() {
            // SAFETY: as above.
            let b = unsafe { output(base, base_len, "base", 16, "a 4x4 matrix") }?;
            write_frame(a.base(), b);
        }
        Ok(())
    })
}

/// Forward kinematics of the equivalent arm (eq. 6): the end frame of
/// `q = [beta_1, alpha_1, ..., beta_N, alpha_N]` (rad, `q_len` = 2N) as a
/// 4x4 matrix row by row into `frame` (`frame_len` = 16; m). No allocation.
///
/// # Errors
/// `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NON_FINITE`,
/// `HYPERARM_STATUS_NULL_POINTER`.
///
/// # Safety
/// `arm` is a live handle; `q` points to `q_len` doubles, `frame` to
/// `frame_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_fk(
    arm: *const HyperarmArm,
    q: *const f64,
    q_len: usize,
    frame: *mut f64,
    frame_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        // SAFETY: as above.
        let q = unsafe { input(q, q_len, "q", a.dof(), DOF) }?;
        // SAFETY: as above.
        let out = unsafe { output(frame, frame_len, "frame", 16, "a 4x4 matrix") }?;
        write_frame(&a.fk(q)?, out);
        Ok(())
    })
}

/// Forward kinematics of the real arm's full chain (eqs. 1-3, 2 sum(n_i)
/// axes) from its active angles `theta = [theta_1_1, theta_1_2, ...,
/// theta_N_2]` (rad, `theta_len` = 2N): the end frame as a 4x4 matrix row
/// by row (`frame_len` = 16; m). No allocation.
///
/// # Errors
/// As `hyperarm_arm_fk`.
///
/// # Safety
/// As `hyperarm_arm_fk`.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_fk_joints(
    arm: *const HyperarmArm,
    theta: *const f64,
    theta_len: usize,
    frame: *mut f64,
    frame_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        // SAFETY: as above.
        let th = unsafe { input(theta, theta_len, "theta", a.dof(), DOF) }?;
        // SAFETY: as above.
        let out = unsafe { output(frame, frame_len, "frame", 16, "a 4x4 matrix") }?;
        write_frame(&a.fk_joints(pairs(th))?, out);
        Ok(())
    })
}

/// The errors of the full chain at `theta` (2N, rad) against `target`, as
/// the tracking run reports a node: `|p - p_t|` (m) and the angle between
/// the end z-axis and `a_t` (rad).
///
/// # Errors
/// As `hyperarm_arm_fk`.
///
/// # Safety
/// `arm` is a live handle; `theta` points to `theta_len` doubles; `target`
/// to a node; `out` to writable errors.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_node_errors(
    arm: *const HyperarmArm,
    theta: *const f64,
    theta_len: usize,
    target: *const HyperarmNode,
    out: *mut HyperarmErrors,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        // SAFETY: as above.
        let th = unsafe { input(theta, theta_len, "theta", a.dof(), DOF) }?;
        // SAFETY: as above.
        let node = unsafe { value(target, "target") }?.node()?;
        // SAFETY: as above.
        let out = unsafe { place(out, "out") }?;
        let f = a.fk_joints(pairs(th))?;
        *out = HyperarmErrors {
            position: (f.translation - node.position).norm(),
            direction: angle_between(&f.z_axis(), &node.direction),
        };
        Ok(())
    })
}

/// The mapping from the equivalent coordinates `q` (2N, rad) to the real
/// active angles `theta` (2N, rad; eq. 24 per segment with the roll
/// correction). No allocation.
///
/// # Errors
/// `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NON_FINITE`,
/// `HYPERARM_STATUS_NULL_POINTER`.
///
/// # Safety
/// `arm` is a live handle; `q` points to `q_len` doubles, `theta` to
/// `theta_len` writable doubles (not overlapping `q`).
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_joint_angles(
    arm: *const HyperarmArm,
    q: *const f64,
    q_len: usize,
    theta: *mut f64,
    theta_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        // SAFETY: as above.
        let q = unsafe { input(q, q_len, "q", a.dof(), DOF) }?;
        // SAFETY: as above.
        let th = unsafe { output(theta, theta_len, "theta", a.dof(), DOF) }?;
        // the length is checked; Arm::check_q would format its message first
        check_finite("q", q)?;
        a.joint_angles_into(q, th.as_chunks_mut::<2>().0);
        Ok(())
    })
}

/// The inverse mapping: the equivalent coordinates `q` (2N, rad; `alpha_i`
/// in [0, pi), `beta_i` in (-pi, pi]) of the active angles `theta` (2N,
/// rad). No allocation.
///
/// # Errors
/// As `hyperarm_arm_joint_angles`.
///
/// # Safety
/// `arm` is a live handle; `theta` points to `theta_len` doubles, `q` to
/// `q_len` writable doubles (not overlapping `theta`).
#[no_mangle]
pub unsafe extern "C" fn hyperarm_arm_equivalent(
    arm: *const HyperarmArm,
    theta: *const f64,
    theta_len: usize,
    q: *mut f64,
    q_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        // SAFETY: as above.
        let th = unsafe { input(theta, theta_len, "theta", a.dof(), DOF) }?;
        // SAFETY: as above.
        let q = unsafe { output(q, q_len, "q", a.dof(), DOF) }?;
        a.check_theta(pairs(th))?;
        a.equivalent_into(pairs(th), q);
        Ok(())
    })
}
