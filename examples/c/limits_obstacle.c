/*
 * Limits per joint and per cable and an obstacle, from C: the paper's arm
 * and arc with a ball beside the path.
 *
 * 1. A tracker that keeps the links clear of the ball runs the paper's
 *    1 kHz loop (the approach, then 100 steps per node) and prints the
 *    active angles it ends at.
 * 2. A motion through the nodes with one speed limit per active angle (2N
 *    values), one speed limit per drive cable (N k values) and the same
 *    ball, planned at 0.1 s per node and sampled at 1 kHz: prints the
 *    plan's report, the largest speed ratios the samples measure and a few
 *    samples, with 17 significant digits.
 *
 * Build (docs/c-api.md): as examples/c/paper_loop.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hyperarm.h"

#define DOF 10    /* 2N active angles, N = 5 */
#define CABLES 15 /* N k drive cables, k = 3 */

static void check(HyperarmStatus status, const char *what) {
    if (status != HYPERARM_STATUS_OK) {
        char message[512];
        hyperarm_last_error_message(message, sizeof message);
        fprintf(stderr, "%s: %s: %s\n", what, hyperarm_status_name((int32_t)status), message);
        exit(1);
    }
}

static void print_vector(const char *name, const double *v, size_t n) {
    printf("%s", name);
    for (size_t k = 0; k < n; k++) {
        printf(" %.17g", v[k]);
    }
    printf("\n");
}

/* The tracker's loop with the obstacle; prints the angles it ends at. */
static void track(const HyperarmArm *arm, const HyperarmObstacle *ball) {
    HyperarmNode nodes[101];
    size_t count = 0;
    check(hyperarm_paper_arc(nodes, 101, &count), "hyperarm_paper_arc");
    HyperarmTracker *tracker = NULL;
    check(hyperarm_tracker_new_avoiding(arm, NULL, NULL, 0, ball, 1, NULL, &tracker),
          "hyperarm_tracker_new_avoiding");
    double x[DOF], theta[DOF];
    check(hyperarm_tracker_initial_state(tracker, x, DOF), "hyperarm_tracker_initial_state");
    size_t approach_steps = 0;
    bool converged = false;
    check(hyperarm_tracker_approach(tracker, x, DOF, &nodes[0], &approach_steps, &converged),
          "hyperarm_tracker_approach");
    for (size_t i = 0; i < count; i++) {
        for (int k = 0; k < 100; k++) {
            check(hyperarm_tracker_step(tracker, x, DOF, &nodes[i], NULL), "hyperarm_tracker_step");
        }
    }
    check(hyperarm_tracker_theta(tracker, x, DOF, theta, DOF), "hyperarm_tracker_theta");
    printf("approach_steps %zu\n", approach_steps);
    print_vector("tracker_theta", theta, DOF);
    hyperarm_tracker_free(tracker);
}

int main(void) {
    const double pi = 3.14159265358979323846;
    HyperarmArm *arm = NULL;
    check(hyperarm_arm_new(5, 6, 0.1, 15.0 * (pi / 180.0), &arm), "hyperarm_arm_new");
    const HyperarmObstacle ball = {
        .kind = HYPERARM_OBSTACLE_KIND_SPHERE, .a = {0.0, 0.9, 1.0}, .radius = 0.05};
    track(arm, &ball);

    /* a speed limit for each active angle, and one for each drive cable */
    double joint_speed[DOF], cable_speed[CABLES];
    for (int i = 0; i < DOF; i++) {
        joint_speed[i] = 0.02 + 0.002 * i; /* rad/s */
    }
    for (int c = 0; c < CABLES; c++) {
        cable_speed[c] = 0.004; /* m/s */
    }
    HyperarmMotionOptions options;
    check(hyperarm_motion_options_default(&options), "hyperarm_motion_options_default");
    options.limits.velocity.values = joint_speed;
    options.limits.velocity.len = DOF;
    options.limits.cable_speed.values = cable_speed;
    options.limits.cable_speed.len = CABLES;
    options.obstacles = &ball;
    options.obstacles_len = 1;
    HyperarmMotion *motion = NULL;
    check(hyperarm_motion_plan_paper(arm, NULL, NULL, 0, &options, &motion),
          "hyperarm_motion_plan_paper");
    HyperarmMotionReport report;
    check(hyperarm_motion_report(motion, &report), "hyperarm_motion_report");
    printf("duration %.17g\n", report.duration);
    printf("approach_duration %.17g\n", report.approach_duration);
    printf("samples %zu\n", report.samples);
    printf("max_pos_deviation %.17g\n", report.max_pos_deviation);
    printf("max_limit_ratio %.17g\n", report.max_limit_ratio);
    printf("limit_excesses %zu\n", report.limit_excesses);

    /* the samples of a 1 kHz loop: the largest ratio of a joint speed to
       its own limit, and a few samples in full */
    double theta[DOF], theta_dot[DOF], theta_ddot[DOF], worst = 0.0;
    HyperarmMotionPoint point;
    for (size_t k = 0; k < report.samples; k++) {
        double t = (double)k / options.rate;
        check(hyperarm_motion_sample(motion, t, &point, theta, theta_dot, theta_ddot, DOF),
              "hyperarm_motion_sample");
        for (int i = 0; i < DOF; i++) {
            worst = fmax(worst, fabs(theta_dot[i]) / joint_speed[i]);
        }
        if (k == 1234 || k == 5678) {
            char name[32];
            snprintf(name, sizeof name, "theta_%zu", k);
            print_vector(name, theta, DOF);
            snprintf(name, sizeof name, "theta_dot_%zu", k);
            print_vector(name, theta_dot, DOF);
            snprintf(name, sizeof name, "theta_ddot_%zu", k);
            print_vector(name, theta_ddot, DOF);
        }
    }
    printf("max_joint_speed_ratio %.17g\n", worst);

    hyperarm_motion_free(motion);
    hyperarm_arm_free(arm);
    return 0;
}
