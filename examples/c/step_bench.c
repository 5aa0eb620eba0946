/*
 * The time of one tracking step from C (hyperarm bench): the paper's arm
 * and arc, the approach to node 0, then STEPS steps, 100 towards each node
 * in turn (the loop the Rust row "tracking_step" times), each step timed
 * on its own with CLOCK_MONOTONIC after a warm-up. Prints the median, the
 * 99th percentile and the mean in ns (the clock reads are included: tens
 * of ns; the mean, like the Rust row's time per step, includes the rare
 * long steps a busy machine causes).
 *
 * Usage: step_bench [STEPS]   (default 50000)
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "hyperarm.h"

static void check(HyperarmStatus status, const char *what) {
    if (status != HYPERARM_STATUS_OK) {
        char message[512];
        hyperarm_last_error_message(message, sizeof message);
        fprintf(stderr, "%s: %s\n", what, message);
        exit(1);
    }
}

static int by_value(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    const long steps = argc > 1 ? atol(argv[1]) : 50000;
    if (steps < 1) {
        fprintf(stderr, "STEPS must be >= 1, got %s\n", argv[1]);
        return 2;
    }
    const double pi = 3.14159265358979323846;
    HyperarmArm *arm = NULL;
    check(hyperarm_arm_new(5, 6, 0.1, 15.0 * (pi / 180.0), &arm), "arm");
    size_t count = 0;
    check(hyperarm_paper_arc(NULL, 0, &count), "paper arc");
    HyperarmNode *nodes = malloc(count * sizeof *nodes);
    double *ns = malloc((size_t)steps * sizeof *ns);
    if (nodes == NULL || ns == NULL) {
        return 1;
    }
    check(hyperarm_paper_arc(nodes, count, &count), "paper arc");
    HyperarmTracker *tracker = NULL;
    check(hyperarm_tracker_new(arm, NULL, NULL, 0, &tracker), "tracker");
    double x[10];
    check(hyperarm_tracker_initial_state(tracker, x, 10), "initial state");
    check(hyperarm_tracker_approach(tracker, x, 10, &nodes[0], NULL, NULL), "approach");
    for (long i = 0; i < 1000; i++) { /* warm-up */
        check(hyperarm_tracker_step(tracker, x, 10, &nodes[(i / 100) % count], NULL), "step");
    }
    for (long i = 0; i < steps; i++) {
        const HyperarmNode *node = &nodes[(i / 100) % (long)count];
        const double t0 = now_ns();
        const HyperarmStatus s = hyperarm_tracker_step(tracker, x, 10, node, NULL);
        ns[i] = now_ns() - t0;
        check(s, "step");
    }
    double total = 0.0;
    for (long i = 0; i < steps; i++) {
        total += ns[i];
    }
    qsort(ns, (size_t)steps, sizeof *ns, by_value);
    printf("median_ns %.1f\n", ns[steps / 2]);
    printf("p99_ns %.1f\n", ns[(long)(0.99 * (double)(steps - 1))]);
    printf("mean_ns %.1f\n", total / (double)steps);
    free(ns);
    free(nodes);
    hyperarm_tracker_free(tracker);
    hyperarm_arm_free(arm);
    return 0;
}
