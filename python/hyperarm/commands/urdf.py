"""``hyperarm urdf``: write the real arm as a URDF (ROS, Pinocchio, RViz).

The arm comes from the ``[arm]`` table of a task file (``--config``, see
``examples/*.toml``) if one is given, else the paper's prototype; the arm
options on the command line override both.
"""

from __future__ import annotations

from ._export import register_export


def register(sub) -> None:
    register_export(
        sub,
        "urdf",
        help="write the real arm as a URDF",
        description="Write the real arm as a URDF: one revolute joint per universal-joint axis "
        "(s{i}_j{j}_pitch / s{i}_j{j}_yaw), the passive joints as <mimic> of their segment's "
        "active joint (eq. 1), the joint limits, simple visuals, and the frame 'end_effector'. "
        "Masses and inertias are placeholders. The arm is the paper's prototype, or the [arm] "
        "table of --config; arm options override both. Load it in Pinocchio with "
        "buildModelFromUrdf(path, mimic=True). See docs/export.md.",
        what="robot",
        method="to_urdf",
        joints="revolute joints",
    )
