// The paper scenario from C++: the 5 x 6 arm (L = 0.1 m, +-15 deg) tracks
// the paper's arc of 101 nodes as a 1 kHz control loop of tracker steps, and
// prints what it reached (full chain, 17 significant digits) in the same
// lines as examples/c/paper_loop.c. The handles are held by std::unique_ptr,
// a failing call throws.
//
// Build (docs/c-api.md):
//   cargo build --release -p hyperarm-c
//   g++ -std=c++17 -O2 -Icrates/hyperarm-c/include examples/cpp/paper_loop.cpp
//       -Ltarget/release -lhyperarm -Wl,-rpath,target/release -o paper_loop_cpp
// (one command line)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hyperarm.h"

namespace {

// Throws the library's message when a call fails.
void check(HyperarmStatus status, const char *what) {
    if (status == HYPERARM_STATUS_OK) {
        return;
    }
    std::string message(hyperarm_last_error_message(nullptr, 0) + 1, '\0');
    hyperarm_last_error_message(&message[0], message.size());
    message.resize(message.size() - 1);
    throw std::runtime_error(std::string(what) + ": " +
                             hyperarm_status_name(static_cast<int32_t>(status)) + ": " + message);
}

struct ArmDeleter {
    void operator()(HyperarmArm *a) const { hyperarm_arm_free(a); }
};
struct TrackerDeleter {
    void operator()(HyperarmTracker *t) const { hyperarm_tracker_free(t); }
};
using Arm = std::unique_ptr<HyperarmArm, ArmDeleter>;
using Tracker = std::unique_ptr<HyperarmTracker, TrackerDeleter>;

Arm make_arm(size_t segments, size_t subsegments, double link_length, double joint_limit) {
    HyperarmArm *raw = nullptr;
    check(hyperarm_arm_new(segments, subsegments, link_length, joint_limit, &raw),
          "hyperarm_arm_new");
    return Arm(raw);
}

std::vector<HyperarmNode> paper_arc() {
    size_t count = 0;
    check(hyperarm_paper_arc(nullptr, 0, &count), "hyperarm_paper_arc (count)");
    std::vector<HyperarmNode> nodes(count);
    check(hyperarm_paper_arc(nodes.data(), nodes.size(), &count), "hyperarm_paper_arc");
    return nodes;
}

void print_vector(const char *name, const double *v, size_t n) {
    std::printf("%s", name);
    for (size_t k = 0; k < n; k++) {
        std::printf(" %.17g", v[k]);
    }
    std::printf("\n");
}

}  // namespace

int main() {
    try {
        // 15 deg in rad, rounded as the library rounds degrees: 15 * (pi / 180)
        const double pi = 3.14159265358979323846;
        Arm arm = make_arm(5, 6, 0.1, 15.0 * (pi / 180.0));
        const std::vector<HyperarmNode> nodes = paper_arc();

        HyperarmTrackOptions options;
        check(hyperarm_track_options_default(&options), "hyperarm_track_options_default");
        options.dt = 1e-3;  // the 1 kHz loop
        HyperarmTracker *raw = nullptr;
        check(hyperarm_tracker_new(arm.get(), &options, nullptr, 0, &raw), "hyperarm_tracker_new");
        Tracker tracker(raw);

        size_t dof = 0;
        check(hyperarm_tracker_dof(tracker.get(), &dof), "hyperarm_tracker_dof");
        std::vector<double> x(dof), theta(dof);
        check(hyperarm_tracker_initial_state(tracker.get(), x.data(), x.size()),
              "hyperarm_tracker_initial_state");
        size_t approach_steps = 0;
        bool converged = false;
        check(hyperarm_tracker_approach(tracker.get(), x.data(), x.size(), &nodes[0],
                                        &approach_steps, &converged),
              "hyperarm_tracker_approach");

        const long steps_per_node = std::lround(options.node_time / options.dt);
        HyperarmErrors errors{0.0, 0.0};
        double max_pos_err = 0.0, max_dir_err = 0.0;
        size_t steps = 0;
        for (const HyperarmNode &node : nodes) {
            for (long k = 0; k < steps_per_node; k++) {
                check(hyperarm_tracker_step(tracker.get(), x.data(), x.size(), &node, nullptr),
                      "hyperarm_tracker_step");
                steps++;
            }
            check(hyperarm_tracker_theta(tracker.get(), x.data(), x.size(), theta.data(),
                                         theta.size()),
                  "hyperarm_tracker_theta");
            check(hyperarm_arm_node_errors(arm.get(), theta.data(), theta.size(), &node, &errors),
                  "hyperarm_arm_node_errors");
            max_pos_err = std::max(max_pos_err, errors.position);
            max_dir_err = std::max(max_dir_err, errors.direction);
        }

        double frame[16];
        check(hyperarm_arm_fk_joints(arm.get(), theta.data(), theta.size(), frame, 16),
              "hyperarm_arm_fk_joints");
        const double position[3] = {frame[3], frame[7], frame[11]};
        const double direction[3] = {frame[2], frame[6], frame[10]};
        std::printf("nodes %zu\n", nodes.size());
        std::printf("approach_steps %zu\n", approach_steps);
        std::printf("approach_converged %d\n", converged ? 1 : 0);
        std::printf("steps %zu\n", steps);
        print_vector("theta", theta.data(), theta.size());
        print_vector("position", position, 3);
        print_vector("direction", direction, 3);
        std::printf("pos_err %.17g\n", errors.position);
        std::printf("dir_err %.17g\n", errors.direction);
        std::printf("max_pos_err %.17g\n", max_pos_err);
        std::printf("max_dir_err %.17g\n", max_dir_err);
        return 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
