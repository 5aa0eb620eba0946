"""``hyperarm mjcf``: write the real arm as a MuJoCo MJCF model.

The arm comes from the ``[arm]`` table of a task file (``--config``) if one
is given, else the paper's prototype; the arm options on the command line
override both (as for ``hyperarm urdf``).
"""

from __future__ import annotations

from ._export import register_export


def register(sub) -> None:
    register_export(
        sub,
        "mjcf",
        help="write the real arm as a MuJoCo MJCF model",
        description="Write the real arm as a MuJoCo MJCF model: one hinge per universal-joint "
        "axis (s{i}_j{j}_pitch / s{i}_j{j}_yaw) with its range, the coupling of eq. 1 as joint "
        "equality constraints, simple geoms and the site 'end_effector'. Masses and inertias "
        "are placeholders. The arm is the paper's prototype, or the [arm] table of --config; "
        "arm options override both. See docs/export.md.",
        what="model",
        method="to_mjcf",
        joints="hinge joints",
    )
