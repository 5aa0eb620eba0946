/*
 * The paper scenario from C: the 5 x 6 arm (L = 0.1 m, +-15 deg) tracks the
 * paper's arc of 101 nodes as a 1 kHz control loop of tracker steps (the
 * approach to node 0, then node_time / dt = 100 steps per node), and prints
 * what it reached, measured on the full chain, with 17 significant digits.
 *
 * Build (docs/c-api.md):
 *   cargo build --release -p hyperarm-c
 *   gcc -std=c11 -O2 -Icrates/hyperarm-c/include examples/c/paper_loop.c \
 *       target/release/libhyperarm.a -lpthread -ldl -lm -o paper_loop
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

static void print_vector(const char *name, const double *v, size_t n) {
    printf("%s", name);
    for (size_t k = 0; k < n; k++) {
        printf(" %.17g", v[k]);
    }
    printf("\n");
}

int main(void) {
    /* 15 deg in rad, rounded as the library rounds degrees: 15 * (pi / 180) */
    const double pi = 3.14159265358979323846;
    const double joint_limit = 15.0 * (pi / 180.0);
    HyperarmArm *arm = NULL;
    check(hyperarm_arm_new(5, 6, 0.1, joint_limit, &arm), "hyperarm_arm_new");

    size_t count = 0;
    check(hyperarm_paper_arc(NULL, 0, &count), "hyperarm_paper_arc (count)");
    HyperarmNode *nodes = malloc(count * sizeof *nodes);
    if (nodes == NULL) {
        return 1;
    }
    check(hyperarm_paper_arc(nodes, count, &count), "hyperarm_paper_arc");

    HyperarmTrackOptions options;
    check(hyperarm_track_options_default(&options), "hyperarm_track_options_default");
    options.dt = 1e-3; /* the 1 kHz loop */
    HyperarmTracker *tracker = NULL;
    check(hyperarm_tracker_new(arm, &options, NULL, 0, &tracker), "hyperarm_tracker_new");

    size_t dof = 0;
    check(hyperarm_tracker_dof(tracker, &dof), "hyperarm_tracker_dof");
    double *x = malloc(dof * sizeof *x);
    double *theta = malloc(dof * sizeof *theta);
    if (x == NULL || theta == NULL) {
        return 1;
    }
    check(hyperarm_tracker_initial_state(tracker, x, dof), "hyperarm_tracker_initial_state");
    size_t approach_steps = 0;
    bool converged = false;
    check(hyperarm_tracker_approach(tracker, x, dof, &nodes[0], &approach_steps, &converged),
          "hyperarm_tracker_approach");

    const long steps_per_node = lround(options.node_time / options.dt);
    HyperarmErrors node_errors = {0.0, 0.0};
    double max_pos_err = 0.0, max_dir_err = 0.0;
    size_t steps = 0;
    for (size_t i = 0; i < count; i++) {
        for (long k = 0; k < steps_per_node; k++) {
            check(hyperarm_tracker_step(tracker, x, dof, &nodes[i], NULL), "hyperarm_tracker_step");
            steps++;
        }
        check(hyperarm_tracker_theta(tracker, x, dof, theta, dof), "hyperarm_tracker_theta");
        check(hyperarm_arm_node_errors(arm, theta, dof, &nodes[i], &node_errors),
              "hyperarm_arm_node_errors");
        max_pos_err = fmax(max_pos_err, node_errors.position);
        max_dir_err = fmax(max_dir_err, node_errors.direction);
    }

    double frame[16];
    check(hyperarm_arm_fk_joints(arm, theta, dof, frame, 16), "hyperarm_arm_fk_joints");
    const double position[3] = {frame[3], frame[7], frame[11]};
    const double direction[3] = {frame[2], frame[6], frame[10]};
    printf("nodes %zu\n", count);
    printf("approach_steps %zu\n", approach_steps);
    printf("approach_converged %d\n", converged ? 1 : 0);
    printf("steps %zu\n", steps);
    print_vector("theta", theta, dof);
    print_vector("position", position, 3);
    print_vector("direction", direction, 3);
    printf("pos_err %.17g\n", node_errors.position);
    printf("dir_err %.17g\n", node_errors.direction);
    printf("max_pos_err %.17g\n", max_pos_err);
    printf("max_dir_err %.17g\n", max_dir_err);

    free(theta);
    free(x);
    free(nodes);
    hyperarm_tracker_free(tracker);
    hyperarm_arm_free(arm);
    return 0;
}
