"""Cable space (beyond the paper, docs/cables.md), the Python twin of
crates/hyperarm-examples/examples/03_cables.rs: the drive-cable lengths of a
configuration, their Jacobian, the motor commands, and the active angles back
from measured lengths.

The default routing: 3 cables per segment in holes of radius 20 mm, disks
10 mm either side of every joint centre, drums of radius 10 mm
(``arm.cable_routing``). Units: m, rad, s. Exits non-zero if the analytic
Jacobian disagrees with central differences or the inverse does not give the
angles back.

    python examples/03_cables.py
"""

import sys

import numpy as np

import hyperarm as ha

arm = ha.Arm.paper()
n, k = arm.segments, arm.cables_per_segment

# a configuration within +-15 deg (rad, (N, 2)) and a velocity (rad/s, (N, 2))
i = np.arange(n)
theta = np.column_stack([0.2 - 0.08 * i, -0.1 + 0.05 * i])
theta_dot = np.tile([0.05, -0.02], (n, 1))
arm.check_limits(theta)

# lengths (m), (N, k): row i holds the k cables of segment i
lengths = arm.cable_lengths(theta)
change = lengths - arm.cable_rest_lengths()
for s in range(n):
    cells = ", ".join(f"{lengths[s, m]:.6f} ({change[s, m] * 1e3:+.3f} mm)" for m in range(k))
    print(f"segment {s + 1} cables (m, change from rest): {cells}")

# motor commands: angle = displacement / drum radius, speed = J theta_dot / drum radius
print(
    f"segment 1 motors: angles {np.round(arm.motor_angles(theta)[0], 6)} rad, "
    f"speeds {np.round(arm.motor_speeds(theta, theta_dot)[0], 6)} rad/s"
)

# the Jacobian d(length)/d(theta), (N k, 2N), against central differences
J = arm.cable_jacobian(theta)
h = 1e-6
fd = np.empty_like(J)
for c in range(arm.dof):
    d = np.zeros(arm.dof)
    d[c] = h
    d = d.reshape(n, 2)
    fd[:, c] = (arm.cable_lengths(theta + d) - arm.cable_lengths(theta - d)).ravel() / (2 * h)
worst = np.abs(fd - J).max()
print(f"cable Jacobian {J.shape}: largest difference to central differences {worst:.1e} m/rad")
vel = arm.cable_velocities(theta, theta_dot)  # (N, k) m/s, = J @ theta_dot
assert np.allclose(vel.ravel(), J @ theta_dot.ravel(), atol=1e-15)

# the inverse: the active angles from the measured lengths
back, residual = arm.joint_angles_from_cables(lengths, return_residual=True)
err = np.abs(back - theta).max()
print(f"angles from lengths: residual {residual:.1e} m, largest angle error {err:.1e} rad")

# measured lengths are noisy: accept a larger residual (m). The error grows
# towards the tip: a distal cable runs through every proximal joint, so the
# proximal angles' errors add to its length (about x5 per segment here).
noisy = lengths + np.random.default_rng(0).normal(0.0, 1e-6, lengths.shape)
fit = arm.joint_angles_from_cables(noisy, tolerance=1e-5)
per_segment = np.abs(fit - theta).max(axis=1)
cells = ", ".join(f"{e:.1e}" for e in per_segment)
print(f"with 1 um noise, angle error per segment (rad): {cells}")

if worst > 1e-7 or err > 1e-10:
    sys.exit(f"check failed: Jacobian {worst:e}, inverse {err:e}")
print("ok")
