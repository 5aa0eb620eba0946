/*
 * A planned motion from C: the paper's arm and arc, tracked and planned as
 * one C2 trajectory from the straight arm through the 101 nodes (0.1 s per
 * node), then sampled as a 1 kHz control loop would: the active angles and
 * their speeds and accelerations at every t = k / 1000 s into the loop's
 * own buffers, no allocation per sample. Prints the plan's report and what
 * the samples measured, with 17 significant digits.
 *
 * Build (docs/c-api.md): as examples/c/paper_loop.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hyperarm.h"

static void check(HyperarmStatus status, const char *what) {
    if (status != HYPERARM_STATUS_OK) {
        char message[512];
        hyperarm_last_error_message(message, sizeof message);
        fprintf(stderr, "%s: %s: %s\n", what, hyperarm_status_name((int32_t)status), message);
        exit(1);
    }
}

int main(void) {
    const double pi = 3.14159265358979323846;
    HyperarmArm *arm = NULL;
    check(hyperarm_arm_new(5, 6, 0.1, 15.0 * (pi / 180.0), &arm), "hyperarm_arm_new");

    HyperarmMotionOptions options;
    check(hyperarm_motion_options_default(&options), "hyperarm_motion_options_default");
    options.rate = 1000.0;
    HyperarmMotion *motion = NULL;
    check(hyperarm_motion_plan_paper(arm, NULL, NULL, 0, &options, &motion),
          "hyperarm_motion_plan_paper");
    HyperarmMotionReport report;
    check(hyperarm_motion_report(motion, &report), "hyperarm_motion_report");

    double theta[10], theta_dot[10], theta_ddot[10];
    double max_dev = 0.0, max_speed = 0.0;
    size_t samples = 0, on_path = 0;
    HyperarmMotionPoint point;
    for (size_t k = 0;; k++) {
        double t = (double)k / options.rate;
        if (t > report.duration) {
            break;
        }
        check(hyperarm_motion_sample(motion, t, &point, theta, theta_dot, theta_ddot, 10),
              "hyperarm_motion_sample");
        samples++;
        if (point.phase == 1) {
            on_path++;
            max_dev = fmax(max_dev, point.pos_deviation);
        }
        for (int i = 0; i < 10; i++) {
            max_speed = fmax(max_speed, fabs(theta_dot[i]));
        }
    }
    printf("duration %.17g\n", report.duration);
    printf("approach_duration %.17g\n", report.approach_duration);
    printf("report_max_pos_deviation %.17g\n", report.max_pos_deviation);
    printf("report_within_tolerance %d\n", report.within_tolerance ? 1 : 0);
    printf("samples %zu\n", samples);
    printf("path_samples %zu\n", on_path);
    printf("sampled_max_pos_deviation %.17g\n", max_dev);
    printf("max_joint_speed %.17g\n", max_speed);
    printf("end_position %.17g %.17g %.17g\n", point.position[0], point.position[1],
           point.position[2]);

    hyperarm_motion_free(motion);
    hyperarm_arm_free(arm);
    return 0;
}
