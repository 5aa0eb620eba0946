"""Forward kinematics of the paper's arm, two ways, and the exact mapping
between them (the Python twin of crates/hyperarm-examples/examples/01_forward_kinematics.rs).

The equivalent arm (eqs. 5-6) gives the end pose from the 2N = 10 coordinates
q = [beta_1, alpha_1, ..., beta_5, alpha_5] in 10 closed-form products. The
mapping (eq. 24 with the roll correction) turns q into the real active angles
theta (N, 2), and the real 60-axis chain (eq. 1: every joint of a segment
copies its first joint) must land on the same pose. Units: m and rad.
Exits non-zero if the two poses differ.

    python examples/01_forward_kinematics.py
"""

import sys

import numpy as np

import hyperarm as ha

# the prototype of section V: 5 segments x 6 subsegments, L = 0.1 m, +-15 deg
arm = ha.Arm.paper()
print(f"arm: {arm.segments} segments, {arm.axis_count} revolute axes, {arm.dof} active angles,")
print(f"     reach {arm.reach:.3f} m")

# equivalent coordinates (rad): a roll beta_i and a bend alpha_i per segment
q = np.array([0.6, 0.15, -0.4, 0.1, 1.2, 0.2, 0.0, 0.05, -2.0, 0.18])
T_eq = arm.fk(q)  # (4, 4), eq. 6: 2N = 10 products

# the exact mapping to the real active angles theta_i1, theta_i2 (rad), (N, 2)
theta = arm.joint_angles(q)
for i, (t1, t2) in enumerate(theta, start=1):
    print(
        f"segment {i}: theta = [{t1:+.6f}, {t2:+.6f}] rad = "
        f"[{np.degrees(t1):+.3f}, {np.degrees(t2):+.3f}] deg"
    )
arm.check_limits(theta)  # every real joint within +-15 deg (eq. 28), else JointLimitError

# the real arm: eq. 1 gives all 60 axis angles, then the full chain
angles = arm.expand(theta)  # (60,), DH-table order
T_real = arm.fk_chain(angles)  # (4, 4), same as arm.fk_joints(theta)
print(f"end position  p_e = {np.round(T_real[:3, 3], 6)} m")
print(f"end direction a_e = {np.round(T_real[:3, 2], 6)}")

# the two models agree: position and end z-axis (the direction that is tracked)
dp = np.linalg.norm(T_eq[:3, 3] - T_real[:3, 3])
dz = np.arccos(np.clip(T_eq[:3, 2] @ T_real[:3, 2], -1.0, 1.0))
print(f"equivalent vs {len(angles)}-axis chain: {dp:.2e} m, {dz:.2e} rad")

# and back: the equivalent coordinates of the real angles give the same end
T_back = arm.fk(arm.equivalent(theta))
dback = np.linalg.norm(T_back[:3, 3] - T_eq[:3, 3])
print(f"q -> theta -> q: end moves by {dback:.2e} m")

# batches: (k, 2N) -> (k, 4, 4), and the same agreement for every row
rng = np.random.default_rng(1)
qs = np.zeros((1000, 10))
qs[:, 0::2] = rng.uniform(-np.pi, np.pi, (1000, 5))  # beta
qs[:, 1::2] = rng.uniform(0.0, 0.2, (1000, 5))  # alpha
worst = np.abs(arm.fk(qs)[:, :3, 3] - arm.fk_joints(arm.joint_angles(qs))[:, :3, 3]).max()
print(f"1000 random configurations: largest end difference {worst:.2e} m")

if dp > 1e-12 or dz > 1e-10 or dback > 1e-12 or worst > 1e-12:
    sys.exit("the models disagree")
print("ok")
