//! The motion handle: a timed trajectory from the start pose through every
//! node of a task path (the core's motion planner), sampled at any time
//! into the caller's buffers without allocating.

use crate::arm::{arm_of, HyperarmArm};
use crate::ffi::{self, input, output, place, value};
use crate::limits::HyperarmMotionLimits;
use crate::obstacles::{redundancy, HyperarmAvoidance, HyperarmObstacle};
use crate::options::HyperarmTrackOptions;
use crate::status::{guard, CResult, Failure, HyperarmStatus};
use hyperarm::motion::{
    Interpolation, Motion, MotionOptions, MotionSample, Planner, TaskPath, Timing,
};
use hyperarm::nalgebra::Vector3;
use hyperarm::paths::DirectionRule;
use hyperarm::{Avoidance, Redundancy};

/// Values of `HyperarmMotionOptions.timing`.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmTiming {
    /// A fixed time per node (`node_time`; the paper's 0.1 s), every limit
    /// checked and reported (the default).
    NodeTime = 0,
    /// As fast as the limits allow (time-optimal path parameterisation);
    /// needs an acceleration limit.
    TimeOptimal = 1,
}

/// Values of the `interpolation` of `hyperarm_motion_plan_waypoints`.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HyperarmInterpolation {
    /// Straight segments between the waypoints.
    Polyline = 0,
    /// A C2 cubic spline through the waypoints.
    Spline = 1,
}

/// The settings of a motion plan. Fill them with
/// `hyperarm_motion_options_default` (the paper scenario at 1 kHz: 0.1 s
/// per node through the nodes, no limits, tolerances 0.01 mm and 0.001 deg).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperarmMotionOptions {
    /// Control rate the motion is checked at (Hz, > 0).
    pub rate: f64,
    /// A `HyperarmTiming` value.
    pub timing: u32,
    /// Time per node of the fixed timing (s, > 0).
    pub node_time: f64,
    /// Stop at every node (default false).
    pub stops: bool,
    /// The speed and acceleration limits, one value or one per active
    /// angle or cable each (default none).
    pub limits: HyperarmMotionLimits,
    /// With the fixed timing, fail instead of reporting a limit exceeded.
    pub fail_on_limit: bool,
    /// The approach's duration (s, > 0), or 0 to let the planner choose.
    pub approach_time: f64,
    /// Largest deviation of the end point from the path at any sample (m).
    pub tol_pos: f64,
    /// Largest deviation of the end direction from the path's (rad).
    pub tol_dir: f64,
    /// NULL, or `obstacles_len` obstacles the links keep clear of, in the
    /// tracking run and at every sample of the motion (default none). Read
    /// while planning only.
    pub obstacles: *const HyperarmObstacle,
    /// The number of `obstacles`.
    pub obstacles_len: usize,
    /// How the links keep clear of the obstacles (default the core's).
    pub avoidance: HyperarmAvoidance,
}

/// What a plan measured.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HyperarmMotionReport {
    /// Duration of the whole motion (s); samples are taken in [0, duration].
    pub duration: f64,
    /// Duration of the approach (s); the path phase starts then.
    pub approach_duration: f64,
    /// Samples at the plan's rate.
    pub samples: usize,
    /// Largest distance of the end point from the path over the samples (m).
    pub max_pos_deviation: f64,
    /// Largest angle of the end direction from the path's (rad).
    pub max_dir_deviation: f64,
    /// Largest full-chain errors at the nodes (m, rad).
    pub node_pos_err: f64,
    /// See `node_pos_err`.
    pub node_dir_err: f64,
    /// Whether every sample of the path phase is within the tolerances.
    pub within_tolerance: bool,
    /// The largest |value| / limit over the samples and limits (0 without).
    pub max_limit_ratio: f64,
    /// How many quantities exceed a limit somewhere.
    pub limit_excesses: usize,
    /// Whether the motion keeps the tolerances, the joint limits and every
    /// speed and acceleration limit at every sample.
    pub ok: bool,
}

/// The motion at one time (its angle arrays are separate buffers).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HyperarmMotionPoint {
    /// Time (s).
    pub t: f64,
    /// 0 on the approach, 1 on the path.
    pub phase: u32,
    /// End position by the full chain (m).
    pub position: [f64; 3],
    /// End z-axis by the full chain.
    pub direction: [f64; 3],
    /// Distance from the path's position at the same path parameter (m);
    /// NaN on the approach.
    pub pos_deviation: f64,
    /// Angle from the path's direction (rad); NaN on the approach.
    pub dir_deviation: f64,
}

/// A planned motion and the buffer it is sampled into. Immutable but for
/// that buffer: one thread at a time per motion.
pub struct HyperarmMotion {
    motion: Motion,
    sample: MotionSample,
}

impl From<&MotionOptions> for HyperarmMotionOptions {
    fn from(o: &MotionOptions) -> Self {
        let (timing, node_time) = match o.timing {
            Timing::NodeTime(t) => (HyperarmTiming::NodeTime as u32, t),
            // the node time the fixed timing would use
            Timing::TimeOptimal => match Timing::default() {
                Timing::NodeTime(t) => (HyperarmTiming::TimeOptimal as u32, t),
                Timing::TimeOptimal => (HyperarmTiming::TimeOptimal as u32, f64::NAN),
            },
        };
        HyperarmMotionOptions {
            rate: o.rate,
            timing,
            node_time,
            stops: o.stops,
            limits: HyperarmMotionLimits::from_core(&o.limits),
            fail_on_limit: o.fail_on_limit,
            approach_time: o.approach_time.unwrap_or(0.0),
            tol_pos: o.tol_pos,
            tol_dir: o.tol_dir,
            obstacles: std::ptr::null(),
            obstacles_len: 0,
            avoidance: (&Avoidance::default()).into(),
        }
    }
}

impl HyperarmMotionOptions {
    /// The core's motion options and the obstacles (as a redundancy).
    ///
    /// # Safety
    /// The pointers of the limits and the obstacles are NULL or point to
    /// their lengths' values.
    unsafe fn to_core(self) -> CResult<(MotionOptions, Redundancy)> {
        let timing = match self.timing {
            0 => Timing::NodeTime(self.node_time),
            1 => Timing::TimeOptimal,
            k => {
                return Err(Failure::invalid(
                    "timing",
                    k,
                    "a HyperarmTiming: 0 (node time) or 1 (time-optimal)",
                ))
            }
        };
        // SAFETY: as the function's contract.
        let limits = unsafe { self.limits.to_core() }?;
        // SAFETY: as above.
        let red = unsafe { redundancy(self.obstacles, self.obstacles_len, &self.avoidance) }?;
        let motion = MotionOptions {
            rate: self.rate,
            timing,
            stops: self.stops,
            limits,
            fail_on_limit: self.fail_on_limit,
            approach_time: (self.approach_time != 0.0).then_some(self.approach_time),
            tol_pos: self.tol_pos,
            tol_dir: self.tol_dir,
            ..MotionOptions::default()
        };
        Ok((motion, red))
    }
}

/// Fills `*out` with the default motion options (the paper scenario at
/// 1 kHz).
///
/// # Safety
/// `out` points to writable options.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_motion_options_default(
    out: *mut HyperarmMotionOptions,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: as the function's contract, checked for NULL.
        *unsafe { place(out, "out") }? = (&MotionOptions::default()).into();
        Ok(())
    })
}

/// What every plan entry point does with its arguments: reads the arm, the
/// tracking options, the start pose and the motion options (with the
/// obstacles), tracks `path`'s nodes, plans the motion and stores the
/// handle in `*out`.
///
/// # Safety
/// As the plan entry points.
unsafe fn plan(
    arm: *const HyperarmArm,
    track: *const HyperarmTrackOptions,
    start: (*const f64, usize),
    options: *const HyperarmMotionOptions,
    path: &TaskPath,
    out: *mut *mut HyperarmMotion,
) -> CResult<()> {
    // SAFETY: as the function's contract, each pointer checked.
    let a = unsafe { arm_of(arm) }?;
    // SAFETY: as above.
    let track = unsafe { crate::tracker::core_options(a, track, start.0, start.1) }?;
    let (motion, red) = if options.is_null() {
        (MotionOptions::default(), Redundancy::default())
    } else {
        // SAFETY: as above.
        unsafe { value(options, "options")?.to_core() }?
    };
    // SAFETY: as above.
    let slot = unsafe { place(out, "out") }?;
    let mut planner = Planner::new(a, track, red, motion)?;
    let (_, motion) = planner.track_and_plan(path)?;
    let sample = motion.new_sample();
    *slot = Box::into_raw(Box::new(HyperarmMotion { motion, sample }));
    Ok(())
}

/// Plans the motion of the paper's path (the arc of eq. 27, 101 nodes,
/// `a_t` = +x) with `arm`: the tracking run with `track` (NULL: defaults)
/// from `start` (NULL: the straight arm; else 2N active angles), then one
/// C2 trajectory from the start pose through every node with `options`
/// (NULL: defaults), checked at every sample of `options.rate` against the
/// continuous path. Stores a new handle in `*out` (free it with
/// `hyperarm_motion_free`). Allocates; takes milliseconds.
///
/// # Errors
/// `HYPERARM_STATUS_INVALID_PARAMETER` naming the option, its value and the
/// bound (`rate`, `node_time`, `limits.velocity`, ..., or a fixed timing
/// that breaks a limit with `fail_on_limit`); the errors of
/// `hyperarm_tracker_new`.
///
/// # Safety
/// `arm` is a live handle; `track`, `options` NULL or valid; `start` NULL
/// or `start_len` doubles; `out` a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_motion_plan_paper(
    arm: *const HyperarmArm,
    track: *const HyperarmTrackOptions,
    start: *const f64,
    start_len: usize,
    options: *const HyperarmMotionOptions,
    out: *mut *mut HyperarmMotion,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        unsafe {
            plan(
                arm,
                track,
                (start, start_len),
                options,
                &TaskPath::paper(),
                out,
            )
        }
    })
}

/// `hyperarm_motion_plan_paper` along waypoints: `count` positions (m,
/// `positions_len` = 3 count, x y z each) joined by a polyline or a spline
/// (`interpolation`, a `HyperarmInterpolation`), the end z-axis along the
/// fixed `direction` (3 values) or, when `direction` is NULL, the path's
/// tangent.
///
/// # Errors
/// As `hyperarm_motion_plan_paper`; `HYPERARM_STATUS_INVALID_PARAMETER` for
/// fewer than 2 waypoints or two equal neighbours.
///
/// # Safety
/// As `hyperarm_motion_plan_paper`; `positions` points to `positions_len`
/// doubles, `direction` is NULL or points to 3.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_motion_plan_waypoints(
    arm: *const HyperarmArm,
    track: *const HyperarmTrackOptions,
    start: *const f64,
    start_len: usize,
    positions: *const f64,
    positions_len: usize,
    direction: *const f64,
    interpolation: u32,
    options: *const HyperarmMotionOptions,
    out: *mut *mut HyperarmMotion,
) -> HyperarmStatus {
    guard(|| {
        let count = positions_len / 3;
        // SAFETY: the caller's contract, each pointer checked.
        let p = unsafe {
            input(
                positions,
                positions_len,
                "positions",
                3 * count,
                "x y z per waypoint: a multiple of 3",
            )
        }?;
        let points: Vec<Vector3<f64>> = p.chunks_exact(3).map(Vector3::from_column_slice).collect();
        let rule = if direction.is_null() {
            DirectionRule::Tangent
        } else {
            // SAFETY: as above.
            let d = unsafe { input(direction, 3, "direction", 3, "a direction") }?;
            DirectionRule::Fixed(Vector3::from_column_slice(d))
        };
        let interpolation = match interpolation {
            0 => Interpolation::Polyline,
            1 => Interpolation::Spline,
            k => {
                return Err(Failure::invalid(
                    "interpolation",
                    k,
                    "a HyperarmInterpolation: 0 (polyline) or 1 (spline)",
                ))
            }
        };
        let path = TaskPath::waypoints(&points, &rule, interpolation)
            .map_err(|e| e.renamed("waypoints.positions", "positions"))?;
        // SAFETY: as above.
        unsafe { plan(arm, track, (start, start_len), options, &path, out) }
    })
}

/// Frees a motion; NULL is a no-op.
///
/// # Safety
/// `motion` is NULL or a handle not freed yet, used by no other thread.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_motion_free(motion: *mut HyperarmMotion) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: as the function's contract.
        unsafe { ffi::take(motion) }
    });
}

/// What the plan measured: durations, the largest deviation from the path
/// over every sample beside the node errors, the limits.
///
/// # Safety
/// `motion` is a live handle; `out` points to a writable report.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_motion_report(
    motion: *const HyperarmMotion,
    out: *mut HyperarmMotionReport,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let m = &unsafe { value(motion, "motion") }?.motion;
        // SAFETY: as above.
        let out = unsafe { place(out, "out") }?;
        let r = m.report();
        *out = HyperarmMotionReport {
            duration: r.duration,
            approach_duration: r.approach_duration,
            samples: r.samples,
            max_pos_deviation: r.deviation.position,
            max_dir_deviation: r.deviation.direction,
            node_pos_err: r.node_pos_err,
            node_dir_err: r.node_dir_err,
            within_tolerance: r.within_tolerance,
            max_limit_ratio: r.limits.max_ratio,
            limit_excesses: r.limits.excesses.len(),
            ok: r.ok(),
        };
        Ok(())
    })
}

/// The motion at time `t` (s, in [0, duration]): `point` (may be NULL),
/// and the active angles, their speeds and accelerations into `theta`,
/// `theta_dot`, `theta_ddot` (each NULL or 2N values, rad, rad/s,
/// rad/s^2; `len` = 2N). No allocation.
///
/// # Errors
/// `HYPERARM_STATUS_INVALID_PARAMETER` naming `t` for a time outside the
/// motion or not finite; `HYPERARM_STATUS_BUFFER_LENGTH`.
///
/// # Safety
/// `motion` is a live handle used by no other thread; each buffer NULL or
/// `len` writable doubles; `point` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn hyperarm_motion_sample(
    motion: *mut HyperarmMotion,
    t: f64,
    point: *mut HyperarmMotionPoint,
    theta: *mut f64,
    theta_dot: *mut f64,
    theta_ddot: *mut f64,
    len: usize,
) -> HyperarmStatus {
    guard(|| {
        // SAFETY: the caller's contract, each pointer checked.
        let h = unsafe { place(motion, "motion") }?;
        h.motion.sample(t, &mut h.sample)?;
        let s = &h.sample;
        let dof = 2 * s.theta.len();
        for (name, buf, values) in [
            ("theta", theta, &s.theta),
            ("theta_dot", theta_dot, &s.theta_dot),
            ("theta_ddot", theta_ddot, &s.theta_ddot),
        ] {
            if !buf.is_null() {
                // SAFETY: as above.
                let out = unsafe { output(buf, len, name, dof, "2N values") }?;
                out.copy_from_slice(values.as_flattened());
            }
        }
        // SAFETY: as above.
        unsafe {
            ffi::write_optional(
                point,
                HyperarmMotionPoint {
                    t: s.t,
                    phase: u32::from(s.phase.code()),
                    position: s.position.into(),
                    direction: s.direction.into(),
                    pos_deviation: s.pos_deviation,
                    dir_deviation: s.dir_deviation,
                },
                "point",
            )
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::hyperarm_arm_new;
    use crate::limits::HyperarmLimit;
    use crate::obstacles::HyperarmObstacleKind;
    use hyperarm::motion::{Bound, MotionLimits};
    use hyperarm::{Arm, Obstacle, TrackOptions};
    use std::ptr::{null, null_mut};

    fn message() -> String {
        let mut buf = vec![0 as std::ffi::c_char; 512];
        // SAFETY: a buffer of its length.
        let n = unsafe { crate::status::hyperarm_last_error_message(buf.as_mut_ptr(), 512) };
        buf[..n.min(511)].iter().map(|&c| c as u8 as char).collect()
    }

    #[test]
    fn the_paper_motion_sampled_from_c_is_the_cores() {
        // SAFETY: every pointer is valid for its call, every length right.
        unsafe {
            let mut arm = null_mut();
            let limit = 15f64.to_radians();
            assert_eq!(
                hyperarm_arm_new(5, 6, 0.1, limit, &mut arm),
                HyperarmStatus::Ok
            );
            let mut m = null_mut();
            let s = hyperarm_motion_plan_paper(arm, null(), null(), 0, null(), &mut m);
            assert_eq!(s, HyperarmStatus::Ok, "{}", message());
            let mut r = HyperarmMotionReport::default();
            assert_eq!(hyperarm_motion_report(m, &mut r), HyperarmStatus::Ok);
            assert!(r.within_tolerance && r.max_pos_deviation <= 1e-5, "{r:?}");
            let (_, core) = hyperarm::motion::plan_motion(
                &Arm::paper(),
                &TaskPath::paper(),
                &TrackOptions::default(),
                &Redundancy::default(),
                &MotionOptions::default(),
            )
            .unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(r.duration.to_bits(), core.duration().to_bits());
            let mut want = core.new_sample();
            let (mut p, mut th, mut thd, mut thdd) = (
                HyperarmMotionPoint::default(),
                [0.0; 10],
                [0.0; 10],
                [0.0; 10],
            );
            for t in [0.0, 0.0123, 0.5 * r.duration, r.duration] {
                let s = hyperarm_motion_sample(
                    m,
                    t,
                    &mut p,
                    th.as_mut_ptr(),
                    thd.as_mut_ptr(),
                    thdd.as_mut_ptr(),
                    10,
                );
                assert_eq!(s, HyperarmStatus::Ok, "{}", message());
                core.sample(t, &mut want).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(th, want.theta.as_flattened());
                assert_eq!(thd, want.theta_dot.as_flattened());
                assert_eq!(thdd, want.theta_ddot.as_flattened());
                assert_eq!(p.position, <[f64; 3]>::from(want.position));
                assert_eq!(p.phase, u32::from(want.phase.code()));
            }
            // a time outside the motion names t; a short buffer names itself
            let end = r.duration + 1.0;
            let s =
                hyperarm_motion_sample(m, end, null_mut(), null_mut(), null_mut(), null_mut(), 0);
            assert_eq!(s, HyperarmStatus::InvalidParameter);
            assert!(message().starts_with("t must be"), "{}", message());
            let s = hyperarm_motion_sample(
                m,
                0.0,
                null_mut(),
                th.as_mut_ptr(),
                null_mut(),
                null_mut(),
                9,
            );
            assert_eq!(s, HyperarmStatus::BufferLength);
            assert!(
                message().starts_with("theta: expected 10 values"),
                "{}",
                message()
            );
            hyperarm_motion_free(m);
            crate::arm::hyperarm_arm_free(arm);
        }
    }

    #[test]
    fn a_motion_along_waypoints_plans_and_bad_waypoints_are_named() {
        let nodes = hyperarm::paper_arc();
        let pts: Vec<f64> = [0, 5, 10]
            .iter()
            .flat_map(|&i| nodes[i].position.iter().copied())
            .collect();
        let dir = [1.0, 0.0, 0.0];
        // SAFETY: every pointer is valid for its call, every length right.
        unsafe {
            let mut arm = null_mut();
            let limit = 15f64.to_radians();
            assert_eq!(
                hyperarm_arm_new(5, 6, 0.1, limit, &mut arm),
                HyperarmStatus::Ok
            );
            let mut m = null_mut();
            let s = hyperarm_motion_plan_waypoints(
                arm,
                null(),
                null(),
                0,
                pts.as_ptr(),
                9,
                dir.as_ptr(),
                0,
                null(),
                &mut m,
            );
            assert_eq!(s, HyperarmStatus::Ok, "{}", message());
            let mut r = HyperarmMotionReport::default();
            assert_eq!(hyperarm_motion_report(m, &mut r), HyperarmStatus::Ok);
            assert!(
                r.within_tolerance && r.duration > r.approach_duration,
                "{r:?}"
            );
            hyperarm_motion_free(m);
            let s = hyperarm_motion_plan_waypoints(
                arm,
                null(),
                null(),
                0,
                pts.as_ptr(),
                8,
                dir.as_ptr(),
                0,
                null(),
                &mut m,
            );
            assert_eq!(s, HyperarmStatus::BufferLength, "{}", message());
            let s = hyperarm_motion_plan_waypoints(
                arm,
                null(),
                null(),
                0,
                pts.as_ptr(),
                9,
                dir.as_ptr(),
                5,
                null(),
                &mut m,
            );
            assert_eq!(s, HyperarmStatus::InvalidParameter);
            assert!(
                message().starts_with("interpolation must be"),
                "{}",
                message()
            );
            crate::arm::hyperarm_arm_free(arm);
        }
    }

    #[test]
    fn bad_limits_and_choices_name_the_option() {
        let mut o = HyperarmMotionOptions::from(&MotionOptions::default());
        // SAFETY: no pointer is set in the defaults.
        let (core, red) = unsafe { o.to_core() }.unwrap_or_else(|e| panic!("{}", e.message));
        assert_eq!(
            (core, red),
            (MotionOptions::default(), Redundancy::default())
        );
        o.timing = 7;
        // SAFETY: as above.
        let e = unsafe { o.to_core() }.expect_err("timing 7");
        assert!(
            e.message.starts_with("timing must be a HyperarmTiming"),
            "{}",
            e.message
        );
        o.timing = HyperarmTiming::NodeTime as u32;
        o.limits.velocity.value = -1.0;
        // SAFETY: as above.
        let (opts, _) = unsafe { o.to_core() }.unwrap_or_else(|e| panic!("{}", e.message));
        let e = opts.validate(&Arm::paper()).expect_err("negative velocity");
        assert!(e.to_string().starts_with("limits.velocity must be"), "{e}");
        // an array and a value at once, an array without its pointer
        let each = [0.5; 10];
        o.limits.velocity.values = each.as_ptr();
        o.limits.velocity.len = 10;
        // SAFETY: `values` points to `len` doubles.
        let e = unsafe { o.to_core() }.expect_err("value and values");
        assert!(
            e.message
                .starts_with("limits.velocity.value must be 0 when"),
            "{}",
            e.message
        );
        o.limits.velocity.value = 0.0;
        o.limits.velocity.values = null();
        // SAFETY: a NULL pointer is checked.
        let e = unsafe { o.to_core() }.expect_err("NULL values");
        assert_eq!(e.status, HyperarmStatus::NullPointer);
        assert!(
            e.message.starts_with("limits.velocity.values"),
            "{}",
            e.message
        );
        // a bad obstacle kind names its index
        let obstacle = HyperarmObstacle {
            kind: 9,
            ..HyperarmObstacle::default()
        };
        o.limits.velocity = HyperarmLimit::NONE;
        o.obstacles = &obstacle;
        o.obstacles_len = 1;
        // SAFETY: `obstacles` points to one obstacle.
        let e = unsafe { o.to_core() }.expect_err("kind 9");
        assert!(
            e.message.starts_with("obstacles[0].kind must be"),
            "{}",
            e.message
        );
    }

    #[test]
    fn per_joint_limits_and_an_obstacle_from_c_plan_the_cores_motion() {
        let speeds: Vec<f64> = (0..10).map(|i| 0.4 + 0.01 * i as f64).collect();
        let cables = [0.05; 15];
        let ball = HyperarmObstacle {
            kind: HyperarmObstacleKind::Sphere as u32,
            a: [0.0, 0.9, 1.0],
            radius: 0.05,
            ..HyperarmObstacle::default()
        };
        let mut o = HyperarmMotionOptions::from(&MotionOptions::default());
        o.limits.velocity = HyperarmLimit {
            value: 0.0,
            values: speeds.as_ptr(),
            len: 10,
        };
        o.limits.cable_speed = HyperarmLimit {
            value: 0.0,
            values: cables.as_ptr(),
            len: 15,
        };
        o.obstacles = &ball;
        o.obstacles_len = 1;
        let core_options = MotionOptions {
            limits: MotionLimits {
                velocity: Some(Bound::Each(speeds.clone())),
                cable_speed: Some(Bound::Each(cables.to_vec())),
                ..MotionLimits::default()
            },
            ..MotionOptions::default()
        };
        let red = Redundancy {
            obstacles: vec![Obstacle::sphere([0.0, 0.9, 1.0], 0.05)],
            ..Redundancy::default()
        };
        // SAFETY: every pointer is valid for its call, every length right.
        unsafe {
            let mut arm = null_mut();
            let limit = 15f64.to_radians();
            assert_eq!(
                hyperarm_arm_new(5, 6, 0.1, limit, &mut arm),
                HyperarmStatus::Ok
            );
            let mut m = null_mut();
            let s = hyperarm_motion_plan_paper(arm, null(), null(), 0, &o, &mut m);
            assert_eq!(s, HyperarmStatus::Ok, "{}", message());
            let mut r = HyperarmMotionReport::default();
            assert_eq!(hyperarm_motion_report(m, &mut r), HyperarmStatus::Ok);
            let (_, core) = hyperarm::motion::plan_motion(
                &Arm::paper(),
                &TaskPath::paper(),
                &TrackOptions::default(),
                &red,
                &core_options,
            )
            .unwrap_or_else(|e| panic!("{e}"));
            let want = core.report();
            assert_eq!(r.duration.to_bits(), want.duration.to_bits());
            assert_eq!(r.max_limit_ratio.to_bits(), want.limits.max_ratio.to_bits());
            assert!(want.min_clearance.is_some());
            // a list of the wrong length is the core's error, naming the field
            o.limits.velocity.len = 9;
            let s = hyperarm_motion_plan_paper(arm, null(), null(), 0, &o, &mut m);
            assert_ne!(s, HyperarmStatus::Ok);
            assert!(message().starts_with("limits.velocity"), "{}", message());
            hyperarm_motion_free(m);
            crate::arm::hyperarm_arm_free(arm);
        }
    }
}
