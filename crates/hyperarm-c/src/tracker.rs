//! The tracker handle: the resolved-rate loop (eqs. 13-19) one step at a
//! time for a control loop, its approach to the first node, and the
//! conversions of its state.

use crate::arm::{arm_of, pairs, HyperarmArm, HyperarmErrors};
use crate::ffi::{self, input, output, value, write_optional};
use crate::obstacles::{redundancy, HyperarmAvoidance, HyperarmObstacle};
use crate::options::HyperarmTrackOptions;
use crate::paths::HyperarmNode;
use crate::status::{guard, CResult, HyperarmStatus};
use hyperarm::tracking::{TrackOptions, Tracker};
use hyperarm::Arm;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The resolved-rate loop with its buffers, for one arm (a copy of it) and
/// one set of options. Not thread-safe: one thread at a time may use a
/// tracker (several trackers may run on several threads at once).
pub struct HyperarmTracker {
    tracker: Tracker,
}

/// What `hyperarm_tracker_approach_restarts` did.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HyperarmApproach {
    /// Euler steps, restarts included.
    pub iterations: usize,
    /// Whether the model errors met half the tolerances.
    pub converged: bool,
    /// Restarts used (0: the approach from the given state converged).
    pub restarts: usize,
}

/// Fills `*out` with the default options: the paper scenario (active-angle
/// coordinates, the pointing task, damped least squares with `lambda =
/// 1e-4`, the exact joint limits, `K_p = 100 1/s`, `dt = 1 ms`, 0.1 s per
/// node, tolerances 1e-6 m and 1e-4 deg; the approach with `K_p = 5 1/s`,
/// `dt = 10 ms`, `lambda = 0.01`, at most 20 000 steps and 4 restarts).
///
/// # Safety
/// `out` points to writable options.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_track_options_default(
    out: *mut HyperarmTrackOptions,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: as the function's contract, checked for NULL.
        *unsafe { ffi::place(out, "out") }? = (&TrackOptions::default()).into();
        Ok(())
    })
}

/// The core's options of `options` (NULL: the defaults) and `start` (NULL:
/// the straight arm; else 2N active angles, rad).
///
/// # Safety
/// `options` is NULL or valid; `start` is NULL or points to `start_len`
/// doubles.
pub(crate) unsafe fn core_options(
    arm: &Arm,
    options: *const HyperarmTrackOptions,
    start: *const f64,
    start_len: usize,
) -> CResult<TrackOptions> {
    let start = if start.is_null() {
        None
    } else {
        let what = format!("2N active angles, N = {}", arm.segment_count());
        // SAFETY: as the function's contract.
        let s = unsafe { input(start, start_len, "start", arm.dof(), &what) }?;
        Some(pairs(s).to_vec())
    };
    if options.is_null() {
        return Ok(TrackOptions {
            start,
            ..TrackOptions::default()
        });
    }
    // SAFETY: as the function's contract.
    unsafe { value(options, "options") }?.to_core(start)
}

/// Builds a tracker for `arm` (copied: the arm may be freed after) with
/// `options` (NULL: the defaults) and the start pose `start` (NULL: the
/// straight arm; else `start_len` = 2N active angles within eq. 28, rad)
/// and stores the handle in `*out`. Allocates every buffer of the loop.
///
/// # Errors
/// `HYPERARM_STATUS_INVALID_PARAMETER` naming the option (`dt`,
/// `gains.position`, `approach.solver.damping`, ...), its value and the
/// rule; `HYPERARM_STATUS_JOINT_LIMIT` for a start outside eq. 28;
/// `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NULL_POINTER`.
///
/// # Safety
/// `arm` is a live handle; `options` is NULL or valid options; `start` is
/// NULL or points to `start_len` doubles; `out` to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_new(
    arm: *const HyperarmArm,
    options: *const HyperarmTrackOptions,
    start: *const f64,
    start_len: usize,
    out: *mut *mut HyperarmTracker,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        // SAFETY: as above.
        let opts = unsafe { core_options(a, options, start, start_len) }?;
        let tracker = Tracker::new(a, opts)?;
        // SAFETY: as above.
        unsafe { ffi::give(out, HyperarmTracker { tracker }, "out") }
    })
}

/// `hyperarm_tracker_new` with obstacles: the steps and the approach keep
/// every link clear of the `obstacles_len` obstacles at `obstacles`
/// (spheres, capsules, boxes; read during the call only) with `avoidance`
/// (NULL: `hyperarm_avoidance_default`), as a Python or Rust tracker with
/// the same obstacles does, bit for bit. Needs the active-angle
/// coordinates (the default). `hyperarm_tracker_step` still does not
/// allocate.
///
/// # Errors
/// As `hyperarm_tracker_new`; `HYPERARM_STATUS_INVALID_PARAMETER` naming
/// the obstacle and its field (`obstacles[1].radius must be finite and > 0
/// m, got -1`, `obstacles[0].kind`) or the avoidance setting
/// (`avoidance.gain`), and `coordinates` when they are the equivalent ones.
///
/// # Safety
/// As `hyperarm_tracker_new`; `obstacles` is NULL (with `obstacles_len`
/// 0) or points to `obstacles_len` obstacles; `avoidance` is NULL or
/// valid.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn hyperarm_tracker_new_avoiding(
    arm: *const HyperarmArm,
    options: *const HyperarmTrackOptions,
    start: *const f64,
    start_len: usize,
    obstacles: *const HyperarmObstacle,
    obstacles_len: usize,
    avoidance: *const HyperarmAvoidance,
    out: *mut *mut HyperarmTracker,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let a = unsafe { arm_of(arm) }?;
        // SAFETY: as above.
        let opts = unsafe { core_options(a, options, start, start_len) }?;
        // SAFETY: as above.
        let red = unsafe { redundancy(obstacles, obstacles_len, avoidance) }?;
        let tracker = Tracker::with_redundancy(a, opts, red)?;
        // SAFETY: as above.
        unsafe { ffi::give(out, HyperarmTracker { tracker }, "out") }
    })
}

/// Frees a tracker; NULL is a no-op.
///
/// # Safety
/// `tracker` is NULL or a handle not freed yet, used by no other thread.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_free(tracker: *mut HyperarmTracker) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: as the function's contract.
        unsafe { ffi::take(tracker) }
    });
}

/// A flag that stops a tracker's long calls (`hyperarm_tracker_approach`,
/// `hyperarm_tracker_approach_restarts`) from another thread. Thread-safe:
/// raise it from any thread while the tracker runs.
pub struct HyperarmStopFlag {
    flag: Arc<AtomicBool>,
}

/// The stop flag of `tracker` as a new handle (free it with
/// `hyperarm_stop_flag_free`; it stays valid after the tracker is freed). A
/// call raising it makes the running approach return
/// `HYPERARM_STATUS_INTERRUPTED` within a few hundred steps, and lowers
/// it. `hyperarm_tracker_set_options` gives the tracker a new flag: take
/// the handle again after it.
///
/// # Safety
/// `tracker` is a live handle; `out` points to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_stop_flag(
    tracker: *mut HyperarmTracker,
    out: *mut *mut HyperarmStopFlag,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let t = unsafe { tracker_of(tracker) }?;
        let flag = t.stop_flag();
        // SAFETY: as above.
        unsafe { ffi::give(out, HyperarmStopFlag { flag }, "out") }
    })
}

/// Raises a stop flag (from any thread).
///
/// # Safety
/// `flag` is a live stop-flag handle.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_stop_flag_raise(flag: *const HyperarmStopFlag) -> HyperarmStatus {
    guard(|| {
        // SAFETY: as the function's contract, checked for NULL.
        unsafe { value(flag, "flag") }?
            .flag
            .store(true, Ordering::SeqCst);
        Ok(())
    })
}

/// Frees a stop-flag handle; NULL is a no-op.
///
/// # Safety
/// `flag` is NULL or a handle not freed yet, used by no other thread.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_stop_flag_free(flag: *mut HyperarmStopFlag) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: as the function's contract.
        unsafe { ffi::take(flag) }
    });
}

/// The tracker behind a handle.
///
/// # Safety
/// `t` is NULL or a live handle used by no other thread.
unsafe fn tracker_of<'a>(t: *mut HyperarmTracker) -> CResult<&'a mut Tracker> {
    // SAFETY: as the function's contract.
    Ok(&mut unsafe { ffi::place(t, "tracker") }?.tracker)
}

/// The options of a tracker (its start pose is `hyperarm_tracker_initial_state`).
///
/// # Safety
/// `tracker` is a live handle; `out` points to writable options.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_options(
    tracker: *mut HyperarmTracker,
    out: *mut HyperarmTrackOptions,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let t = unsafe { tracker_of(tracker) }?;
        // SAFETY: as above.
        *unsafe { ffi::place(out, "out") }? = t.options().into();
        Ok(())
    })
}

/// Replaces the options (and the start pose, as `hyperarm_tracker_new`)
/// of a tracker: dt, gains, tolerances, solver, ...; its obstacles stay.
/// On an error the tracker keeps its options. Allocates the new buffers (not for a control loop's
/// hot path).
///
/// # Errors
/// As `hyperarm_tracker_new`.
///
/// # Safety
/// `tracker` is a live handle; `options` and `start` as
/// `hyperarm_tracker_new`.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_set_options(
    tracker: *mut HyperarmTracker,
    options: *const HyperarmTrackOptions,
    start: *const f64,
    start_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let t = unsafe { tracker_of(tracker) }?;
        let arm = t.arm().clone();
        // SAFETY: as above.
        let opts = unsafe { core_options(&arm, options, start, start_len) }?;
        *t = match t.redundancy() {
            Some(red) => Tracker::with_redundancy(&arm, opts, red.clone())?,
            None => Tracker::new(&arm, opts)?,
        };
        Ok(())
    })
}

/// The number of values of a state, 2N.
///
/// # Safety
/// `tracker` is a live handle; `out` points to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_dof(
    tracker: *mut HyperarmTracker,
    out: *mut usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let t = unsafe { tracker_of(tracker) }?;
        // SAFETY: as above.
        *unsafe { ffi::place(out, "out") }? = t.arm().dof();
        Ok(())
    })
}

/// The start state (2N values) into `x`: the start pose (or the straight
/// arm) in the tracker's coordinates.
///
/// # Safety
/// `tracker` is a live handle; `x` points to `x_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_initial_state(
    tracker: *mut HyperarmTracker,
    x: *mut f64,
    x_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let t = unsafe { tracker_of(tracker) }?;
        let dof = t.arm().dof();
        // SAFETY: as above.
        let x = unsafe { output(x, x_len, "x", dof, "the state, 2N") }?;
        x.copy_from_slice(&t.initial_state());
        Ok(())
    })
}

/// The tracker, its state `x` (read and written) and the target node.
///
/// # Safety
/// As the entry points that take them.
unsafe fn loop_args<'a>(
    tracker: *mut HyperarmTracker,
    x: *mut f64,
    x_len: usize,
    target: *const HyperarmNode,
) -> CResult<(&'a mut Tracker, &'a mut [f64], hyperarm::paths::Node)> {
    // SAFETY: as the function's contract, each pointer checked.
    let t = unsafe { tracker_of(tracker) }?;
    let dof = t.arm().dof();
    // SAFETY: as above.
    let x = unsafe { output(x, x_len, "x", dof, "the state, 2N") }?;
    // SAFETY: as above.
    let node = unsafe { value(target, "target") }?.node()?;
    Ok((t, x, node))
}

/// Errors of the core about the state, named as the C argument.
fn state_error(e: hyperarm::Error) -> crate::status::Failure {
    e.renamed("state", "x").into()
}

/// One Euler step of eq. 19 from the state `x` (2N values, updated in
/// place) towards `target` with the tracking gains, dt and solver, the
/// joint limits enforced; `errors` (may be NULL) gets the equivalent
/// model's errors at `x` before the step (m, rad). No allocation; the same
/// numbers as a tracking run's steps, bit for bit.
///
/// # Errors
/// `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NON_FINITE` (a state
/// or target holding NaN or an infinity; `x` is then left as it was),
/// `HYPERARM_STATUS_INVALID_PARAMETER` (a zero target direction),
/// `HYPERARM_STATUS_NULL_POINTER`.
///
/// # Safety
/// `tracker` is a live handle used by no other thread; `x` points to
/// `x_len` writable doubles; `target` to a node; `errors` is NULL or
/// writable.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_step(
    tracker: *mut HyperarmTracker,
    x: *mut f64,
    x_len: usize,
    target: *const HyperarmNode,
    errors: *mut HyperarmErrors,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let (t, x, node) = unsafe { loop_args(tracker, x, x_len, target) }?;
        let e = t.step(x, &node).map_err(state_error)?;
        let e = HyperarmErrors {
            position: e.pos_err,
            direction: e.dir_err,
        };
        // SAFETY: as above.
        unsafe { write_optional(errors, e, "errors") }
    })
}

/// The approach from `x` (updated in place) to `target`: steps with the
/// approach's gains, dt and solver until the errors are within half the
/// tolerances, the loop stalls, or `approach.max_iterations`. `steps` and
/// `converged` (each may be NULL) get the steps taken and whether it met
/// the tolerances. The approach of a tracking run without its restarts.
///
/// # Errors
/// As `hyperarm_tracker_step`.
///
/// # Safety
/// As `hyperarm_tracker_step`; `steps` and `converged` are NULL or
/// writable.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_approach(
    tracker: *mut HyperarmTracker,
    x: *mut f64,
    x_len: usize,
    target: *const HyperarmNode,
    steps: *mut usize,
    converged: *mut bool,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let (t, x, node) = unsafe { loop_args(tracker, x, x_len, target) }?;
        let (n, ok) = t.approach(x, &node).map_err(state_error)?;
        // SAFETY: as above.
        unsafe {
            write_optional(steps, n, "steps")?;
            write_optional(converged, ok, "converged")
        }
    })
}

/// `hyperarm_tracker_approach`, then, while it fails and the target is
/// within reach, again from the straight arm and from seeded poses within
/// eq. 28 (`approach.restarts` in all), as a tracking run does; `x` gets
/// the first converged state, else the closest. `out` (may be NULL) gets
/// what it did.
///
/// # Errors
/// As `hyperarm_tracker_step`.
///
/// # Safety
/// As `hyperarm_tracker_step`; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_approach_restarts(
    tracker: *mut HyperarmTracker,
    x: *mut f64,
    x_len: usize,
    target: *const HyperarmNode,
    out: *mut HyperarmApproach,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let (t, x, node) = unsafe { loop_args(tracker, x, x_len, target) }?;
        let a = t.approach_with_restarts(x, &node).map_err(state_error)?;
        let a = HyperarmApproach {
            iterations: a.iterations,
            converged: a.converged,
            restarts: a.restarts,
        };
        // SAFETY: as above.
        unsafe { write_optional(out, a, "out") }
    })
}

/// The equivalent model's errors of the state `x` (not changed) against
/// `target`, no step (m, rad).
///
/// # Safety
/// As `hyperarm_tracker_step`; `errors` points to writable errors.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_measure(
    tracker: *mut HyperarmTracker,
    x: *const f64,
    x_len: usize,
    target: *const HyperarmNode,
    errors: *mut HyperarmErrors,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let t = unsafe { tracker_of(tracker) }?;
        let dof = t.arm().dof();
        // SAFETY: as above.
        let x = unsafe { input(x, x_len, "x", dof, "the state, 2N") }?;
        // SAFETY: as above.
        let node = unsafe { value(target, "target") }?.node()?;
        // SAFETY: as above.
        let out = unsafe { ffi::place(errors, "errors") }?;
        let e = t.measure(x, &node).map_err(state_error)?;
        *out = HyperarmErrors {
            position: e.pos_err,
            direction: e.dir_err,
        };
        Ok(())
    })
}

/// The real active angles `theta` (2N, rad) of the state `x` (2N): a copy
/// in joint coordinates, the mapping of eqs. 20-24 in equivalent ones.
///
/// # Safety
/// `tracker` is a live handle; `x` points to `x_len` doubles, `theta` to
/// `theta_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_tracker_theta(
    tracker: *mut HyperarmTracker,
    x: *const f64,
    x_len: usize,
    theta: *mut f64,
    theta_len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let t = unsafe { tracker_of(tracker) }?;
        let dof = t.arm().dof();
        // SAFETY: as above.
        let x = unsafe { input(x, x_len, "x", dof, "the state, 2N") }?;
        // SAFETY: as above.
        let out = unsafe { output(theta, theta_len, "theta", dof, "2N active angles") }?;
        let th = t.theta_of(x).map_err(state_error)?;
        out.copy_from_slice(th.as_flattened());
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::hyperarm_arm_new;
    use crate::status::hyperarm_last_error_message;
    use std::ptr::{null, null_mut};

    fn message() -> String {
        let mut buf = vec![0 as std::ffi::c_char; 512];
        // SAFETY: a buffer of its length.
        let n = unsafe { hyperarm_last_error_message(buf.as_mut_ptr(), 512) };
        buf[..n.min(511)].iter().map(|&c| c as u8 as char).collect()
    }

    #[test]
    fn bad_calls_are_statuses_with_messages_and_leave_the_state() {
        // SAFETY: every pointer is valid for its call or NULL on purpose.
        unsafe {
            let mut arm = null_mut();
            assert_eq!(
                hyperarm_arm_new(5, 6, 0.1, 0.26, &mut arm),
                HyperarmStatus::Ok
            );
            let mut opts: HyperarmTrackOptions = (&TrackOptions::default()).into();
            assert_eq!(
                hyperarm_track_options_default(&mut opts),
                HyperarmStatus::Ok
            );
            opts.gains.position = 5000.0;
            let mut t = null_mut();
            let s = hyperarm_tracker_new(arm, &opts, null(), 0, &mut t);
            assert_eq!(s, HyperarmStatus::InvalidParameter);
            assert_eq!(
                message(),
                "gains.position must be finite, > 0 and < 2 / dt = 2000 1/s, got 5000"
            );
            let start = [0.5; 10];
            let s = hyperarm_tracker_new(arm, null(), start.as_ptr(), 10, &mut t);
            assert_eq!(s, HyperarmStatus::JointLimit);
            assert!(
                message().starts_with("start[0][0] = 0.5 rad"),
                "{}",
                message()
            );
            assert_eq!(
                hyperarm_tracker_new(arm, null(), null(), 0, &mut t),
                HyperarmStatus::Ok
            );
            let mut x = [0.01; 10];
            let node = HyperarmNode {
                position: [f64::NAN, 0.0, 1.0],
                direction: [1.0, 0.0, 0.0],
            };
            let s = hyperarm_tracker_step(t, x.as_mut_ptr(), 10, &node, null_mut());
            assert_eq!(s, HyperarmStatus::NonFinite);
            assert!(
                message().starts_with("target.position[0] must be finite"),
                "{}",
                message()
            );
            assert_eq!(x, [0.01; 10]);
            let node = HyperarmNode {
                position: [0.0, 0.0, 1.0],
                direction: [0.0; 3],
            };
            let s = hyperarm_tracker_step(t, x.as_mut_ptr(), 10, &node, null_mut());
            assert_eq!(s, HyperarmStatus::InvalidParameter, "{}", message());
            let s = hyperarm_tracker_step(t, x.as_mut_ptr(), 9, &node, null_mut());
            assert_eq!(s, HyperarmStatus::BufferLength);
            assert!(
                message().starts_with("x: expected 10 values"),
                "{}",
                message()
            );
            let s = hyperarm_tracker_step(t, null_mut(), 10, &node, null_mut());
            assert_eq!(s, HyperarmStatus::NullPointer);
            assert_eq!(message(), "x must not be NULL");
            x[3] = f64::INFINITY;
            let good = HyperarmNode {
                position: [0.0, 0.0, 1.0],
                direction: [1.0, 0.0, 0.0],
            };
            let s = hyperarm_tracker_step(t, x.as_mut_ptr(), 10, &good, null_mut());
            assert_eq!(s, HyperarmStatus::NonFinite);
            assert!(
                message().starts_with("x[3] must be finite"),
                "{}",
                message()
            );
            assert_eq!(
                hyperarm_tracker_step(null_mut(), x.as_mut_ptr(), 10, &good, null_mut()),
                HyperarmStatus::NullPointer
            );
            // a raised stop flag interrupts the approach, then is lowered
            let mut flag = null_mut();
            assert_eq!(hyperarm_tracker_stop_flag(t, &mut flag), HyperarmStatus::Ok);
            assert_eq!(hyperarm_stop_flag_raise(flag), HyperarmStatus::Ok);
            let mut x = [0.0; 10];
            let s = hyperarm_tracker_approach(t, x.as_mut_ptr(), 10, &good, null_mut(), null_mut());
            assert_eq!(s, HyperarmStatus::Interrupted, "{}", message());
            let s = hyperarm_tracker_approach(t, x.as_mut_ptr(), 10, &good, null_mut(), null_mut());
            assert_eq!(s, HyperarmStatus::Ok, "{}", message());
            hyperarm_stop_flag_free(flag);
            hyperarm_tracker_free(t);
            crate::arm::hyperarm_arm_free(arm);
        }
    }
}
