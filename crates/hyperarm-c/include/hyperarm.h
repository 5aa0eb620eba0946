/*
 * hyperarm: kinematics, planning and control of hybrid active/passive
 * cable-driven segmented hyper-redundant manipulators, from C and C++.
 *
 * Units: SI everywhere (m, rad, s). Arrays are passed as a pointer and a
 * length in values; every length is checked against the arm. A state or
 * an angle vector of an arm of N segments has 2N values; a frame is a 4x4
 * homogeneous matrix row by row (16 values).
 *
 * Errors: every function returns a HyperarmStatus; on anything but
 * HYPERARM_STATUS_OK, hyperarm_last_error_message() gives a one-line
 * message naming the argument or option, its value and the bound. No
 * function unwinds or aborts on bad input; a NULL required pointer is
 * HYPERARM_STATUS_NULL_POINTER.
 *
 * Thread safety:
 * - an arm (HyperarmArm) is immutable: any number of threads may use one
 *   arm at once (the const HyperarmArm * functions);
 * - a tracker (HyperarmTracker) is not: one thread at a time per tracker
 *   (use one tracker per thread, or a lock); different trackers run on
 *   different threads at once;
 * - a stop flag (HyperarmStopFlag) may be raised from any thread while its
 *   tracker runs an approach on another;
 * - the last error message is per thread;
 * - freeing a handle while another thread uses it is undefined.
 *
 * Memory: handles are made by the *_new / *_from_* functions and freed by
 * the matching *_free; the library keeps no pointer to a caller's buffer
 * after a call returns. hyperarm_tracker_step does not allocate.
 */

#ifndef HYPERARM_H
#define HYPERARM_H

/* Generated from crates/hyperarm-c by cbindgen: do not edit by hand (docs/c-api.md). */

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/**
 * What a call did. Every function of the library returns one; on anything
 * but `HYPERARM_STATUS_OK` the outputs are unspecified (a state updated in
 * place is left as it was unless the function says otherwise) and
 * `hyperarm_last_error_message` tells what went wrong.
 */
typedef enum HyperarmStatus {
  /**
   * Success.
   */
  HYPERARM_STATUS_OK = 0,
  /**
   * A required pointer was NULL.
   */
  HYPERARM_STATUS_NULL_POINTER = 1,
  /**
   * A buffer's length is not the one the arm needs (the message says
   * which buffer, the length expected and the length given).
   */
  HYPERARM_STATUS_BUFFER_LENGTH = 2,
  /**
   * A parameter or option breaks a rule (the message names it, gives
   * its value and the rule).
   */
  HYPERARM_STATUS_INVALID_PARAMETER = 3,
  /**
   * An input holds NaN or an infinity.
   */
  HYPERARM_STATUS_NON_FINITE = 4,
  /**
   * A joint angle lies outside its limit.
   */
  HYPERARM_STATUS_JOINT_LIMIT = 5,
  /**
   * A URDF document is not well-formed XML or not a hyperarm chain.
   */
  HYPERARM_STATUS_URDF = 6,
  /**
   * A file could not be read.
   */
  HYPERARM_STATUS_IO = 7,
  /**
   * A long call was stopped before its work was done.
   */
  HYPERARM_STATUS_INTERRUPTED = 8,
  /**
   * A wall-clock budget ran out.
   */
  HYPERARM_STATUS_TIME_LIMIT = 9,
  /**
   * A bug: the library panicked. The handle the call used may be in any
   * state: free it.
   */
  HYPERARM_STATUS_PANIC = 10,
} HyperarmStatus;

/**
 * Values of `HyperarmTrackOptions.coordinates`: the variables the loop
 * integrates, and so the layout of a state `x` (2N values).
 */
enum HyperarmCoordinates
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  /**
   * The real active angles, `x = [theta_1_1, theta_1_2, ..., theta_N_2]`
   * (rad; the default).
   */
  HYPERARM_COORDINATES_JOINT = 0,
  /**
   * The equivalent coordinates, `x = [beta_1, alpha_1, ..., beta_N,
   * alpha_N]` (rad).
   */
  HYPERARM_COORDINATES_EQUIVALENT = 1,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum HyperarmCoordinates HyperarmCoordinates;
#else
typedef uint32_t HyperarmCoordinates;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * Values of `HyperarmTrackOptions.task`: the rows of the task (eq. 17).
 */
enum HyperarmTask
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  /**
   * 5 rows: position and pointing, the roll about the end axis free (the
   * default).
   */
  HYPERARM_TASK_POINTING = 0,
  /**
   * 6 rows: the roll rate commanded to zero.
   */
  HYPERARM_TASK_FULL = 1,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum HyperarmTask HyperarmTask;
#else
typedef uint32_t HyperarmTask;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * Values of `HyperarmTrackOptions.limits`: the joint limits enforced.
 */
enum HyperarmLimits
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  /**
   * The exact limits of eq. 28 on the real active angles (the default).
   */
  HYPERARM_LIMITS_EXACT = 0,
  /**
   * The paper's box of eq. 29 on the equivalent coordinates.
   */
  HYPERARM_LIMITS_PAPER_BOX = 1,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum HyperarmLimits HyperarmLimits;
#else
typedef uint32_t HyperarmLimits;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * Values of `HyperarmSolver.kind`: how the rates are resolved (eq. 18).
 */
enum HyperarmSolverKind
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  /**
   * Damped least squares with the constant `damping` (m or rad).
   */
  HYPERARM_SOLVER_KIND_DAMPED_LEAST_SQUARES = 0,
  /**
   * The Moore-Penrose pseudo-inverse of eq. 18.
   */
  HYPERARM_SOLVER_KIND_PSEUDO_INVERSE = 1,
  /**
   * Damping of Maciejewski and Chiaverini: `max_damping` below the
   * singular value `threshold`.
   */
  HYPERARM_SOLVER_KIND_ADAPTIVE_DAMPING = 2,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum HyperarmSolverKind HyperarmSolverKind;
#else
typedef uint32_t HyperarmSolverKind;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * Values of `HyperarmMotionOptions.timing`.
 */
enum HyperarmTiming
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  /**
   * A fixed time per node (`node_time`; the paper's 0.1 s), every limit
   * checked and reported (the default).
   */
  HYPERARM_TIMING_NODE_TIME = 0,
  /**
   * As fast as the limits allow (time-optimal path parameterisation);
   * needs an acceleration limit.
   */
  HYPERARM_TIMING_TIME_OPTIMAL = 1,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum HyperarmTiming HyperarmTiming;
#else
typedef uint32_t HyperarmTiming;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * Values of the `interpolation` of `hyperarm_motion_plan_waypoints`.
 */
enum HyperarmInterpolation
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  /**
   * Straight segments between the waypoints.
   */
  HYPERARM_INTERPOLATION_POLYLINE = 0,
  /**
   * A C2 cubic spline through the waypoints.
   */
  HYPERARM_INTERPOLATION_SPLINE = 1,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum HyperarmInterpolation HyperarmInterpolation;
#else
typedef uint32_t HyperarmInterpolation;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * Values of `HyperarmObstacle.kind`.
 */
enum HyperarmObstacleKind
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  /**
   * A ball: centre `a`, `radius`.
   */
  HYPERARM_OBSTACLE_KIND_SPHERE = 0,
  /**
   * The points within `radius` of the segment `a`-`b`.
   */
  HYPERARM_OBSTACLE_KIND_CAPSULE = 1,
  /**
   * The axis-aligned box `a <= x <= b` (`a`: lower corner, `b`: upper).
   */
  HYPERARM_OBSTACLE_KIND_BOX = 2,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum HyperarmObstacleKind HyperarmObstacleKind;
#else
typedef uint32_t HyperarmObstacleKind;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

/**
 * An arm: N segments of n_i subsegments (universal joints and links) and
 * its base pose. Immutable once built: every function taking a
 * `const HyperarmArm *` may be called from several threads at once.
 */
typedef struct HyperarmArm HyperarmArm;

/**
 * A planned motion and the buffer it is sampled into. Immutable but for
 * that buffer: one thread at a time per motion.
 */
typedef struct HyperarmMotion HyperarmMotion;

/**
 * A flag that stops a tracker's long calls (`hyperarm_tracker_approach`,
 * `hyperarm_tracker_approach_restarts`) from another thread. Thread-safe:
 * raise it from any thread while the tracker runs.
 */
typedef struct HyperarmStopFlag HyperarmStopFlag;

/**
 * The resolved-rate loop with its buffers, for one arm (a copy of it) and
 * one set of options. Not thread-safe: one thread at a time may use a
 * tracker (several trackers may run on several threads at once).
 */
typedef struct HyperarmTracker HyperarmTracker;

/**
 * One segment's parameters.
 */
typedef struct HyperarmSegment {
  /**
   * n_i, the number of universal joints (1..=256).
   */
  size_t subsegments;
  /**
   * L_i, the length of each link (m, > 0).
   */
  double link_length;
  /**
   * Lower limits of the active angles `[theta_i1, theta_i2]` (rad), on
   * every joint of the segment (eq. 28); inside (-pi/2, pi/2).
   */
  double lower[2];
  /**
   * Upper limits (rad), `>= lower`, inside (-pi/2, pi/2).
   */
  double upper[2];
} HyperarmSegment;

/**
 * A target of the path: the end point's position `p_t` (m, world frame)
 * and the direction `a_t` the end z-axis must point along (normalised by
 * the functions that take it; finite, not zero).
 */
typedef struct HyperarmNode {
  /**
   * `p_t` (m).
   */
  double position[3];
  /**
   * `a_t`.
   */
  double direction[3];
} HyperarmNode;

/**
 * Errors of a state measured on the full chain against a target node.
 */
typedef struct HyperarmErrors {
  /**
   * `|p - p_t|` (m).
   */
  double position;
  /**
   * The angle between the end z-axis and `a_t` (rad).
   */
  double direction;
} HyperarmErrors;

/**
 * One limit kind: `value` for all alike, or `len` values at `values`, one
 * each (`value` then 0). `value` 0 and `len` 0: not limited; any limit
 * given must be finite and > 0.
 */
typedef struct HyperarmLimit {
  /**
   * The limit of all alike, in the kind's unit (0: none, or `values`).
   */
  double value;
  /**
   * NULL, or `len` limits: one per active angle (2N, in the order
   * `theta_1_1, theta_1_2, ..., theta_N_2`) or one per drive cable (N k,
   * segment by segment, cable by cable). Read while planning only.
   */
  const double *values;
  /**
   * The number of `values` (0: `value` applies).
   */
  size_t len;
} HyperarmLimit;

/**
 * Speed and acceleration limits of a motion, each a `HyperarmLimit` (one
 * value, or one per active angle or per cable). The core checks them:
 * `limits.velocity[3] must be finite and > 0 rad/s, got 0`,
 * `limits.cable_speed: expected 1 value or 15 (one per cable, N k), got 4`.
 */
typedef struct HyperarmMotionLimits {
  /**
   * Largest active-angle speed (rad/s): one value or 2N.
   */
  struct HyperarmLimit velocity;
  /**
   * Largest active-angle acceleration (rad/s^2): one value or 2N.
   */
  struct HyperarmLimit acceleration;
  /**
   * Largest drive-cable speed (m/s): one value or N k.
   */
  struct HyperarmLimit cable_speed;
  /**
   * Largest motor speed, cable speed / drum radius (rad/s): one value or
   * N k.
   */
  struct HyperarmLimit motor_speed;
  /**
   * Largest motor acceleration (rad/s^2): one value or N k.
   */
  struct HyperarmLimit motor_acceleration;
} HyperarmMotionLimits;

/**
 * An obstacle in world coordinates (m): a `HyperarmObstacleKind` and the
 * fields it uses (the others are ignored).
 */
typedef struct HyperarmObstacle {
  /**
   * A `HyperarmObstacleKind` value.
   */
  uint32_t kind;
  /**
   * Sphere: the centre; capsule: the first end of the axis; box: the
   * lower corner (m).
   */
  double a[3];
  /**
   * Capsule: the second end of the axis; box: the upper corner, above
   * `a` in every coordinate (m).
   */
  double b[3];
  /**
   * Sphere and capsule: the radius (m, > 0).
   */
  double radius;
} HyperarmObstacle;

/**
 * How the links keep clear of the obstacles (the core's defaults by
 * `hyperarm_avoidance_default`: the links' axes, no clearance, a 1 mm
 * margin, constraints within 5 cm, a damper gain of 20 1/s).
 */
typedef struct HyperarmAvoidance {
  /**
   * Radius of the links' capsules (m, >= 0).
   */
  double link_radius;
  /**
   * Smallest distance allowed between a link's capsule and an obstacle
   * (m, >= 0).
   */
  double clearance;
  /**
   * What the constraints add to `clearance` (m, >= 0).
   */
  double margin;
  /**
   * Pairs closer than `clearance + margin + activation` are constrained
   * (m, > 0).
   */
  double activation;
  /**
   * Gain of the velocity damper (1/s, > 0).
   */
  double gain;
} HyperarmAvoidance;

/**
 * The settings of a motion plan. Fill them with
 * `hyperarm_motion_options_default` (the paper scenario at 1 kHz: 0.1 s
 * per node through the nodes, no limits, tolerances 0.01 mm and 0.001 deg).
 */
typedef struct HyperarmMotionOptions {
  /**
   * Control rate the motion is checked at (Hz, > 0).
   */
  double rate;
  /**
   * A `HyperarmTiming` value.
   */
  uint32_t timing;
  /**
   * Time per node of the fixed timing (s, > 0).
   */
  double node_time;
  /**
   * Stop at every node (default false).
   */
  bool stops;
  /**
   * The speed and acceleration limits, one value or one per active
   * angle or cable each (default none).
   */
  struct HyperarmMotionLimits limits;
  /**
   * With the fixed timing, fail instead of reporting a limit exceeded.
   */
  bool fail_on_limit;
  /**
   * The approach's duration (s, > 0), or 0 to let the planner choose.
   */
  double approach_time;
  /**
   * Largest deviation of the end point from the path at any sample (m).
   */
  double tol_pos;
  /**
   * Largest deviation of the end direction from the path's (rad).
   */
  double tol_dir;
  /**
   * NULL, or `obstacles_len` obstacles the links keep clear of, in the
   * tracking run and at every sample of the motion (default none). Read
   * while planning only.
   */
  const struct HyperarmObstacle *obstacles;
  /**
   * The number of `obstacles`.
   */
  size_t obstacles_len;
  /**
   * How the links keep clear of the obstacles (default the core's).
   */
  struct HyperarmAvoidance avoidance;
} HyperarmMotionOptions;

/**
 * A rate solver: `kind` (a `HyperarmSolverKind`) and its parameters; the
 * parameters another kind uses are ignored.
 */
typedef struct HyperarmSolver {
  /**
   * A `HyperarmSolverKind` value.
   */
  uint32_t kind;
  /**
   * `lambda` of damped least squares (>= 0).
   */
  double damping;
  /**
   * Largest damping of the adaptive solver (>= 0).
   */
  double max_damping;
  /**
   * Singular value below which the adaptive solver damps (> 0).
   */
  double threshold;
} HyperarmSolver;

/**
 * The proportional gains of eq. 13 (1/s, > 0, `gain * dt < 2`).
 */
typedef struct HyperarmGains {
  /**
   * On the position deviation (1/s).
   */
  double position;
  /**
   * On the direction deviation (1/s).
   */
  double direction;
} HyperarmGains;

/**
 * The approach from the start pose to the first node.
 */
typedef struct HyperarmApproachOptions {
  /**
   * Gains (1/s).
   */
  struct HyperarmGains gains;
  /**
   * Euler step (s, > 0).
   */
  double dt;
  /**
   * Step cap, 1..=10 000 000.
   */
  size_t max_iterations;
  /**
   * Rate solver.
   */
  struct HyperarmSolver solver;
  /**
   * Restarts of `hyperarm_tracker_approach_restarts`, 0..=1000.
   */
  size_t restarts;
} HyperarmApproachOptions;

/**
 * The tracking options. Fill them with `hyperarm_track_options_default`
 * (the paper scenario), then change what you need: the tracker checks
 * them all when it is built and names the field of a bad one
 * (`gains.position must be ...`).
 */
typedef struct HyperarmTrackOptions {
  /**
   * A `HyperarmCoordinates` value (default joint).
   */
  uint32_t coordinates;
  /**
   * A `HyperarmTask` value (default pointing).
   */
  uint32_t task;
  /**
   * The rate solver of the node-to-node tracking (default damped least
   * squares, `lambda = 1e-4`).
   */
  struct HyperarmSolver solver;
  /**
   * A `HyperarmLimits` value (default exact).
   */
  uint32_t limits;
  /**
   * Gains of the tracking (1/s, default 100).
   */
  struct HyperarmGains gains;
  /**
   * Euler step of `hyperarm_tracker_step` (s, > 0, default 1e-3).
   */
  double dt;
  /**
   * Time per node of a tracking run (s, >= dt, default 0.1).
   */
  double node_time;
  /**
   * Stop a node's steps at half the tolerances (default false).
   */
  bool stop_at_tolerance;
  /**
   * Position tolerance (m, > 0, default 1e-6).
   */
  double tol_pos;
  /**
   * Direction tolerance (rad, > 0, default 1e-4 deg).
   */
  double tol_dir;
  /**
   * The approach.
   */
  struct HyperarmApproachOptions approach;
  /**
   * Take a coordinate at its limit out of the solve (default true).
   */
  bool release_saturated;
  /**
   * Wall-clock budget of a run (s, > 0), or 0 for none (the default).
   */
  double time_limit;
} HyperarmTrackOptions;

/**
 * What a plan measured.
 */
typedef struct HyperarmMotionReport {
  /**
   * Duration of the whole motion (s); samples are taken in [0, duration].
   */
  double duration;
  /**
   * Duration of the approach (s); the path phase starts then.
   */
  double approach_duration;
  /**
   * Samples at the plan's rate.
   */
  size_t samples;
  /**
   * Largest distance of the end point from the path over the samples (m).
   */
  double max_pos_deviation;
  /**
   * Largest angle of the end direction from the path's (rad).
   */
  double max_dir_deviation;
  /**
   * Largest full-chain errors at the nodes (m, rad).
   */
  double node_pos_err;
  /**
   * See `node_pos_err`.
   */
  double node_dir_err;
  /**
   * Whether every sample of the path phase is within the tolerances.
   */
  bool within_tolerance;
  /**
   * The largest |value| / limit over the samples and limits (0 without).
   */
  double max_limit_ratio;
  /**
   * How many quantities exceed a limit somewhere.
   */
  size_t limit_excesses;
  /**
   * Whether the motion keeps the tolerances, the joint limits and every
   * speed and acceleration limit at every sample.
   */
  bool ok;
} HyperarmMotionReport;

/**
 * The motion at one time (its angle arrays are separate buffers).
 */
typedef struct HyperarmMotionPoint {
  /**
   * Time (s).
   */
  double t;
  /**
   * 0 on the approach, 1 on the path.
   */
  uint32_t phase;
  /**
   * End position by the full chain (m).
   */
  double position[3];
  /**
   * End z-axis by the full chain.
   */
  double direction[3];
  /**
   * Distance from the path's position at the same path parameter (m);
   * NaN on the approach.
   */
  double pos_deviation;
  /**
   * Angle from the path's direction (rad); NaN on the approach.
   */
  double dir_deviation;
} HyperarmMotionPoint;

/**
 * What `hyperarm_tracker_approach_restarts` did.
 */
typedef struct HyperarmApproach {
  /**
   * Euler steps, restarts included.
   */
  size_t iterations;
  /**
   * Whether the model errors met half the tolerances.
   */
  bool converged;
  /**
   * Restarts used (0: the approach from the given state converged).
   */
  size_t restarts;
} HyperarmApproach;

#ifdef __cplusplus
extern "C" {
#endif // __cplusplus

/**
 * Builds an arm of `segments` equal segments of `subsegments` universal
 * joints, links of `link_length` m and the active angles within
 * `+-joint_limit` rad (eq. 28), base at the world origin: the paper's
 * prototype is (5, 6, 0.1, 15 deg in rad). Stores a new handle in `*out`
 * (free it with `hyperarm_arm_free`).
 *
 * # Errors
 * `HYPERARM_STATUS_INVALID_PARAMETER` naming the parameter, its value and
 * the bound (segments in 1..=256, subsegments in 1..=256, link_length
 * finite in (0, 1000] m, joint_limit finite in [0, pi/2) rad);
 * `HYPERARM_STATUS_NULL_POINTER` for a NULL `out`.
 *
 * # Safety
 * `out` points to a writable `HyperarmArm *`.
 */
enum HyperarmStatus hyperarm_arm_new(size_t segments,
                                     size_t subsegments,
                                     double link_length,
                                     double joint_limit,
                                     struct HyperarmArm **out);

/**
 * Builds an arm from `count` segments (base to tip) and a base pose:
 * `base` is a 4x4 homogeneous matrix row by row (16 values, a proper
 * rotation and a translation in m), or NULL for the world origin. Stores
 * a new handle in `*out`.
 *
 * # Errors
 * `HYPERARM_STATUS_INVALID_PARAMETER` naming the field
 * (`segments[2].link_length`, `base rotation`, ...), its value and the
 * bound; `HYPERARM_STATUS_NULL_POINTER`.
 *
 * # Safety
 * `segments` points to `count` segments; `base` is NULL or points to 16
 * doubles; `out` to a writable `HyperarmArm *`.
 */
enum HyperarmStatus hyperarm_arm_new_segments(const struct HyperarmSegment *segments,
                                              size_t count,
                                              const double *base,
                                              struct HyperarmArm **out);

/**
 * Frees an arm; NULL is a no-op. Trackers built from it keep their own
 * copy and stay valid.
 *
 * # Safety
 * `arm` is NULL or a handle not freed yet, used by no other thread.
 */
void hyperarm_arm_free(struct HyperarmArm *arm);

/**
 * The arm's sizes: N segments, 2N equivalent coordinates (and active
 * angles), 2 sum(n_i) revolute axes of the full chain. Each output may be
 * NULL.
 *
 * # Safety
 * `arm` is a live handle; each output is NULL or writable.
 */
enum HyperarmStatus hyperarm_arm_sizes(const struct HyperarmArm *arm,
                                       size_t *segments,
                                       size_t *dof,
                                       size_t *axes);

/**
 * The arm's segments into `out` (`len` = N) and, when `base` is not NULL,
 * its base pose as a 4x4 matrix row by row (`base_len` = 16): the
 * parameters of an arm read from a URDF.
 *
 * # Errors
 * `HYPERARM_STATUS_BUFFER_LENGTH` for `len != N` or `base_len != 16`.
 *
 * # Safety
 * `arm` is a live handle; `out` points to `len` writable segments; `base`
 * is NULL or points to `base_len` writable doubles.
 */
enum HyperarmStatus hyperarm_arm_parameters(const struct HyperarmArm *arm,
                                            struct HyperarmSegment *out,
                                            size_t len,
                                            double *base,
                                            size_t base_len);

/**
 * Forward kinematics of the equivalent arm (eq. 6): the end frame of
 * `q = [beta_1, alpha_1, ..., beta_N, alpha_N]` (rad, `q_len` = 2N) as a
 * 4x4 matrix row by row into `frame` (`frame_len` = 16; m). No allocation.
 *
 * # Errors
 * `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NON_FINITE`,
 * `HYPERARM_STATUS_NULL_POINTER`.
 *
 * # Safety
 * `arm` is a live handle; `q` points to `q_len` doubles, `frame` to
 * `frame_len` writable doubles.
 */
enum HyperarmStatus hyperarm_arm_fk(const struct HyperarmArm *arm,
                                    const double *q,
                                    size_t q_len,
                                    double *frame,
                                    size_t frame_len);

/**
 * Forward kinematics of the real arm's full chain (eqs. 1-3, 2 sum(n_i)
 * axes) from its active angles `theta = [theta_1_1, theta_1_2, ...,
 * theta_N_2]` (rad, `theta_len` = 2N): the end frame as a 4x4 matrix row
 * by row (`frame_len` = 16; m). No allocation.
 *
 * # Errors
 * As `hyperarm_arm_fk`.
 *
 * # Safety
 * As `hyperarm_arm_fk`.
 */
enum HyperarmStatus hyperarm_arm_fk_joints(const struct HyperarmArm *arm,
                                           const double *theta,
                                           size_t theta_len,
                                           double *frame,
                                           size_t frame_len);

/**
 * The errors of the full chain at `theta` (2N, rad) against `target`, as
 * the tracking run reports a node: `|p - p_t|` (m) and the angle between
 * the end z-axis and `a_t` (rad).
 *
 * # Errors
 * As `hyperarm_arm_fk`.
 *
 * # Safety
 * `arm` is a live handle; `theta` points to `theta_len` doubles; `target`
 * to a node; `out` to writable errors.
 */
enum HyperarmStatus hyperarm_arm_node_errors(const struct HyperarmArm *arm,
                                             const double *theta,
                                             size_t theta_len,
                                             const struct HyperarmNode *target,
                                             struct HyperarmErrors *out);

/**
 * The mapping from the equivalent coordinates `q` (2N, rad) to the real
 * active angles `theta` (2N, rad; eq. 24 per segment with the roll
 * correction). No allocation.
 *
 * # Errors
 * `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NON_FINITE`,
 * `HYPERARM_STATUS_NULL_POINTER`.
 *
 * # Safety
 * `arm` is a live handle; `q` points to `q_len` doubles, `theta` to
 * `theta_len` writable doubles (not overlapping `q`).
 */
enum HyperarmStatus hyperarm_arm_joint_angles(const struct HyperarmArm *arm,
                                              const double *q,
                                              size_t q_len,
                                              double *theta,
                                              size_t theta_len);

/**
 * The inverse mapping: the equivalent coordinates `q` (2N, rad; `alpha_i`
 * in [0, pi), `beta_i` in (-pi, pi]) of the active angles `theta` (2N,
 * rad). No allocation.
 *
 * # Errors
 * As `hyperarm_arm_joint_angles`.
 *
 * # Safety
 * `arm` is a live handle; `theta` points to `theta_len` doubles, `q` to
 * `q_len` writable doubles (not overlapping `theta`).
 */
enum HyperarmStatus hyperarm_arm_equivalent(const struct HyperarmArm *arm,
                                            const double *theta,
                                            size_t theta_len,
                                            double *q,
                                            size_t q_len);

/**
 * Fills `*out` with the default motion options (the paper scenario at
 * 1 kHz).
 *
 * # Safety
 * `out` points to writable options.
 */
enum HyperarmStatus hyperarm_motion_options_default(struct HyperarmMotionOptions *out);

/**
 * Plans the motion of the paper's path (the arc of eq. 27, 101 nodes,
 * `a_t` = +x) with `arm`: the tracking run with `track` (NULL: defaults)
 * from `start` (NULL: the straight arm; else 2N active angles), then one
 * C2 trajectory from the start pose through every node with `options`
 * (NULL: defaults), checked at every sample of `options.rate` against the
 * continuous path. Stores a new handle in `*out` (free it with
 * `hyperarm_motion_free`). Allocates; takes milliseconds.
 *
 * # Errors
 * `HYPERARM_STATUS_INVALID_PARAMETER` naming the option, its value and the
 * bound (`rate`, `node_time`, `limits.velocity`, ..., or a fixed timing
 * that breaks a limit with `fail_on_limit`); the errors of
 * `hyperarm_tracker_new`.
 *
 * # Safety
 * `arm` is a live handle; `track`, `options` NULL or valid; `start` NULL
 * or `start_len` doubles; `out` a writable pointer.
 */
enum HyperarmStatus hyperarm_motion_plan_paper(const struct HyperarmArm *arm,
                                               const struct HyperarmTrackOptions *track,
                                               const double *start,
                                               size_t start_len,
                                               const struct HyperarmMotionOptions *options,
                                               struct HyperarmMotion **out);

/**
 * `hyperarm_motion_plan_paper` along waypoints: `count` positions (m,
 * `positions_len` = 3 count, x y z each) joined by a polyline or a spline
 * (`interpolation`, a `HyperarmInterpolation`), the end z-axis along the
 * fixed `direction` (3 values) or, when `direction` is NULL, the path's
 * tangent.
 *
 * # Errors
 * As `hyperarm_motion_plan_paper`; `HYPERARM_STATUS_INVALID_PARAMETER` for
 * fewer than 2 waypoints or two equal neighbours.
 *
 * # Safety
 * As `hyperarm_motion_plan_paper`; `positions` points to `positions_len`
 * doubles, `direction` is NULL or points to 3.
 */
enum HyperarmStatus hyperarm_motion_plan_waypoints(const struct HyperarmArm *arm,
                                                   const struct HyperarmTrackOptions *track,
                                                   const double *start,
                                                   size_t start_len,
                                                   const double *positions,
                                                   size_t positions_len,
                                                   const double *direction,
                                                   uint32_t interpolation,
                                                   const struct HyperarmMotionOptions *options,
                                                   struct HyperarmMotion **out);

/**
 * Frees a motion; NULL is a no-op.
 *
 * # Safety
 * `motion` is NULL or a handle not freed yet, used by no other thread.
 */
void hyperarm_motion_free(struct HyperarmMotion *motion);

/**
 * What the plan measured: durations, the largest deviation from the path
 * over every sample beside the node errors, the limits.
 *
 * # Safety
 * `motion` is a live handle; `out` points to a writable report.
 */
enum HyperarmStatus hyperarm_motion_report(const struct HyperarmMotion *motion,
                                           struct HyperarmMotionReport *out);

/**
 * The motion at time `t` (s, in [0, duration]): `point` (may be NULL),
 * and the active angles, their speeds and accelerations into `theta`,
 * `theta_dot`, `theta_ddot` (each NULL or 2N values, rad, rad/s,
 * rad/s^2; `len` = 2N). No allocation.
 *
 * # Errors
 * `HYPERARM_STATUS_INVALID_PARAMETER` naming `t` for a time outside the
 * motion or not finite; `HYPERARM_STATUS_BUFFER_LENGTH`.
 *
 * # Safety
 * `motion` is a live handle used by no other thread; each buffer NULL or
 * `len` writable doubles; `point` NULL or writable.
 */
enum HyperarmStatus hyperarm_motion_sample(struct HyperarmMotion *motion,
                                           double t,
                                           struct HyperarmMotionPoint *point,
                                           double *theta,
                                           double *theta_dot,
                                           double *theta_ddot,
                                           size_t len);

/**
 * Fills `*out` with the default avoidance settings (the core's).
 *
 * # Safety
 * `out` points to writable settings.
 */
enum HyperarmStatus hyperarm_avoidance_default(struct HyperarmAvoidance *out);

/**
 * The paper's path (eqs. 25-27): the arc of eq. 27 (centre (0.35, -0.05,
 * 1.45) m, radius 0.3 m, 0 to 100 deg) in 101 nodes with `a_t` = world +x
 * at every node, the targets of the paper scenario. Stores the number of nodes (101) in
 * `*count` and, when `capacity` >= it, the nodes in `nodes`; call with
 * `nodes` NULL and `capacity` 0 to ask for the count.
 *
 * # Errors
 * `HYPERARM_STATUS_BUFFER_LENGTH` for a capacity below the count (the
 * count is stored all the same); `HYPERARM_STATUS_NULL_POINTER`.
 *
 * # Safety
 * `nodes` is NULL or points to `capacity` writable nodes; `count` to a
 * writable `size_t`.
 */
enum HyperarmStatus hyperarm_paper_arc(struct HyperarmNode *nodes, size_t capacity, size_t *count);

/**
 * Copies the message of the last error of the calling thread into `buffer`
 * (`capacity` bytes, NUL-terminated, cut to fit) and returns its full
 * length in bytes without the NUL: a caller whose buffer was too small can
 * call again with a larger one. `buffer` may be NULL when `capacity` is 0
 * (to ask for the length). The message is UTF-8, one line, and stays until
 * the next failing call of the same thread; it is empty before any failure.
 * Thread-safe: every thread has its own message.
 *
 * # Safety
 * `buffer` is NULL or points to `capacity` writable bytes.
 */
size_t hyperarm_last_error_message(char *buffer, size_t capacity);

/**
 * The name of a status as a static NUL-terminated string, e.g.
 * `"HYPERARM_STATUS_BUFFER_LENGTH"` (`"unknown status"` for a value that
 * is none of them). Never NULL; do not free it.
 */
const char *hyperarm_status_name(int32_t status);

/**
 * Fills `*out` with the default options: the paper scenario (active-angle
 * coordinates, the pointing task, damped least squares with `lambda =
 * 1e-4`, the exact joint limits, `K_p = 100 1/s`, `dt = 1 ms`, 0.1 s per
 * node, tolerances 1e-6 m and 1e-4 deg; the approach with `K_p = 5 1/s`,
 * `dt = 10 ms`, `lambda = 0.01`, at most 20 000 steps and 4 restarts).
 *
 * # Safety
 * `out` points to writable options.
 */
enum HyperarmStatus hyperarm_track_options_default(struct HyperarmTrackOptions *out);

/**
 * Builds a tracker for `arm` (copied: the arm may be freed after) with
 * `options` (NULL: the defaults) and the start pose `start` (NULL: the
 * straight arm; else `start_len` = 2N active angles within eq. 28, rad)
 * and stores the handle in `*out`. Allocates every buffer of the loop.
 *
 * # Errors
 * `HYPERARM_STATUS_INVALID_PARAMETER` naming the option (`dt`,
 * `gains.position`, `approach.solver.damping`, ...), its value and the
 * rule; `HYPERARM_STATUS_JOINT_LIMIT` for a start outside eq. 28;
 * `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NULL_POINTER`.
 *
 * # Safety
 * `arm` is a live handle; `options` is NULL or valid options; `start` is
 * NULL or points to `start_len` doubles; `out` to a writable pointer.
 */
enum HyperarmStatus hyperarm_tracker_new(const struct HyperarmArm *arm,
                                         const struct HyperarmTrackOptions *options,
                                         const double *start,
                                         size_t start_len,
                                         struct HyperarmTracker **out);

/**
 * `hyperarm_tracker_new` with obstacles: the steps and the approach keep
 * every link clear of the `obstacles_len` obstacles at `obstacles`
 * (spheres, capsules, boxes; read during the call only) with `avoidance`
 * (NULL: `hyperarm_avoidance_default`), as a Python or Rust tracker with
 * the same obstacles does, bit for bit. Needs the active-angle
 * coordinates (the default). `hyperarm_tracker_step` still does not
 * allocate.
 *
 * # Errors
 * As `hyperarm_tracker_new`; `HYPERARM_STATUS_INVALID_PARAMETER` naming
 * the obstacle and its field (`obstacles[1].radius must be finite and > 0
 * m, got -1`, `obstacles[0].kind`) or the avoidance setting
 * (`avoidance.gain`), and `coordinates` when they are the equivalent ones.
 *
 * # Safety
 * As `hyperarm_tracker_new`; `obstacles` is NULL (with `obstacles_len`
 * 0) or points to `obstacles_len` obstacles; `avoidance` is NULL or
 * valid.
 */
enum HyperarmStatus hyperarm_tracker_new_avoiding(const struct HyperarmArm *arm,
                                                  const struct HyperarmTrackOptions *options,
                                                  const double *start,
                                                  size_t start_len,
                                                  const struct HyperarmObstacle *obstacles,
                                                  size_t obstacles_len,
                                                  const struct HyperarmAvoidance *avoidance,
                                                  struct HyperarmTracker **out);

/**
 * Frees a tracker; NULL is a no-op.
 *
 * # Safety
 * `tracker` is NULL or a handle not freed yet, used by no other thread.
 */
void hyperarm_tracker_free(struct HyperarmTracker *tracker);

/**
 * The stop flag of `tracker` as a new handle (free it with
 * `hyperarm_stop_flag_free`; it stays valid after the tracker is freed). A
 * call raising it makes the running approach return
 * `HYPERARM_STATUS_INTERRUPTED` within a few hundred steps, and lowers
 * it. `hyperarm_tracker_set_options` gives the tracker a new flag: take
 * the handle again after it.
 *
 * # Safety
 * `tracker` is a live handle; `out` points to a writable pointer.
 */
enum HyperarmStatus hyperarm_tracker_stop_flag(struct HyperarmTracker *tracker,
                                               struct HyperarmStopFlag **out);

/**
 * Raises a stop flag (from any thread).
 *
 * # Safety
 * `flag` is a live stop-flag handle.
 */
enum HyperarmStatus hyperarm_stop_flag_raise(const struct HyperarmStopFlag *flag);

/**
 * Frees a stop-flag handle; NULL is a no-op.
 *
 * # Safety
 * `flag` is NULL or a handle not freed yet, used by no other thread.
 */
void hyperarm_stop_flag_free(struct HyperarmStopFlag *flag);

/**
 * The options of a tracker (its start pose is `hyperarm_tracker_initial_state`).
 *
 * # Safety
 * `tracker` is a live handle; `out` points to writable options.
 */
enum HyperarmStatus hyperarm_tracker_options(struct HyperarmTracker *tracker,
                                             struct HyperarmTrackOptions *out);

/**
 * Replaces the options (and the start pose, as `hyperarm_tracker_new`)
 * of a tracker: dt, gains, tolerances, solver, ...; its obstacles stay.
 * On an error the tracker keeps its options. Allocates the new buffers (not for a control loop's
 * hot path).
 *
 * # Errors
 * As `hyperarm_tracker_new`.
 *
 * # Safety
 * `tracker` is a live handle; `options` and `start` as
 * `hyperarm_tracker_new`.
 */
enum HyperarmStatus hyperarm_tracker_set_options(struct HyperarmTracker *tracker,
                                                 const struct HyperarmTrackOptions *options,
                                                 const double *start,
                                                 size_t start_len);

/**
 * The number of values of a state, 2N.
 *
 * # Safety
 * `tracker` is a live handle; `out` points to a writable `size_t`.
 */
enum HyperarmStatus hyperarm_tracker_dof(struct HyperarmTracker *tracker, size_t *out);

/**
 * The start state (2N values) into `x`: the start pose (or the straight
 * arm) in the tracker's coordinates.
 *
 * # Safety
 * `tracker` is a live handle; `x` points to `x_len` writable doubles.
 */
enum HyperarmStatus hyperarm_tracker_initial_state(struct HyperarmTracker *tracker,
                                                   double *x,
                                                   size_t x_len);

/**
 * One Euler step of eq. 19 from the state `x` (2N values, updated in
 * place) towards `target` with the tracking gains, dt and solver, the
 * joint limits enforced; `errors` (may be NULL) gets the equivalent
 * model's errors at `x` before the step (m, rad). No allocation; the same
 * numbers as a tracking run's steps, bit for bit.
 *
 * # Errors
 * `HYPERARM_STATUS_BUFFER_LENGTH`, `HYPERARM_STATUS_NON_FINITE` (a state
 * or target holding NaN or an infinity; `x` is then left as it was),
 * `HYPERARM_STATUS_INVALID_PARAMETER` (a zero target direction),
 * `HYPERARM_STATUS_NULL_POINTER`.
 *
 * # Safety
 * `tracker` is a live handle used by no other thread; `x` points to
 * `x_len` writable doubles; `target` to a node; `errors` is NULL or
 * writable.
 */
enum HyperarmStatus hyperarm_tracker_step(struct HyperarmTracker *tracker,
                                          double *x,
                                          size_t x_len,
                                          const struct HyperarmNode *target,
                                          struct HyperarmErrors *errors);

/**
 * The approach from `x` (updated in place) to `target`: steps with the
 * approach's gains, dt and solver until the errors are within half the
 * tolerances, the loop stalls, or `approach.max_iterations`. `steps` and
 * `converged` (each may be NULL) get the steps taken and whether it met
 * the tolerances. The approach of a tracking run without its restarts.
 *
 * # Errors
 * As `hyperarm_tracker_step`.
 *
 * # Safety
 * As `hyperarm_tracker_step`; `steps` and `converged` are NULL or
 * writable.
 */
enum HyperarmStatus hyperarm_tracker_approach(struct HyperarmTracker *tracker,
                                              double *x,
                                              size_t x_len,
                                              const struct HyperarmNode *target,
                                              size_t *steps,
                                              bool *converged);

/**
 * `hyperarm_tracker_approach`, then, while it fails and the target is
 * within reach, again from the straight arm and from seeded poses within
 * eq. 28 (`approach.restarts` in all), as a tracking run does; `x` gets
 * the first converged state, else the closest. `out` (may be NULL) gets
 * what it did.
 *
 * # Errors
 * As `hyperarm_tracker_step`.
 *
 * # Safety
 * As `hyperarm_tracker_step`; `out` is NULL or writable.
 */
enum HyperarmStatus hyperarm_tracker_approach_restarts(struct HyperarmTracker *tracker,
                                                       double *x,
                                                       size_t x_len,
                                                       const struct HyperarmNode *target,
                                                       struct HyperarmApproach *out);

/**
 * The equivalent model's errors of the state `x` (not changed) against
 * `target`, no step (m, rad).
 *
 * # Safety
 * As `hyperarm_tracker_step`; `errors` points to writable errors.
 */
enum HyperarmStatus hyperarm_tracker_measure(struct HyperarmTracker *tracker,
                                             const double *x,
                                             size_t x_len,
                                             const struct HyperarmNode *target,
                                             struct HyperarmErrors *errors);

/**
 * The real active angles `theta` (2N, rad) of the state `x` (2N): a copy
 * in joint coordinates, the mapping of eqs. 20-24 in equivalent ones.
 *
 * # Safety
 * `tracker` is a live handle; `x` points to `x_len` doubles, `theta` to
 * `theta_len` writable doubles.
 */
enum HyperarmStatus hyperarm_tracker_theta(struct HyperarmTracker *tracker,
                                           const double *x,
                                           size_t x_len,
                                           double *theta,
                                           size_t theta_len);

/**
 * Reads an arm from the URDF file at `path` (the file `hyperarm urdf`
 * writes, or one of the same kinematics, rules in docs/c-api.md): its
 * segments, link lengths, joint limits and base pose. Stores a new handle
 * in `*out`.
 *
 * # Errors
 * `HYPERARM_STATUS_IO` for a file that cannot be read;
 * `HYPERARM_STATUS_URDF` for a document that is not well-formed or not a
 * hyperarm chain, the message starting with `path` and naming the joint
 * and the rule; `HYPERARM_STATUS_NULL_POINTER`.
 *
 * # Safety
 * `path` is a NUL-terminated UTF-8 string; `out` points to a writable
 * pointer.
 */
enum HyperarmStatus hyperarm_arm_from_urdf_file(const char *path, struct HyperarmArm **out);

/**
 * `hyperarm_arm_from_urdf_file` from the document's text (NUL-terminated
 * UTF-8); the messages start with "URDF text".
 *
 * # Safety
 * `text` is a NUL-terminated string; `out` points to a writable pointer.
 */
enum HyperarmStatus hyperarm_arm_from_urdf_text(const char *text, struct HyperarmArm **out);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

#endif  /* HYPERARM_H */
