"""``hyperarm urdf``: write the real arm as a URDF (ROS, Pinocchio, RViz).

The arm comes from the ``[arm]`` table of a task file (``--config``, see
``examples/*.toml``) if one is given, else the paper's prototype; the arm
options on the command line override both.
"""

from __future__ import annotations

import argparse
import sys

from ..arm import Arm
from ._arm_args import add_arm_options, arm_from_args

#: The arm options, by their name in the task file's [arm] table.
ARM_KEYS = ("segments", "subsegments", "link_length", "joint_limit_deg")


def add_export_options(p: argparse.ArgumentParser, what: str) -> None:
    """Adds --config, the arm options, --name and --out."""
    p.add_argument(
        "--config",
        metavar="TOML",
        help="task file whose [arm] table describes the arm (see examples/); "
        "the other tables are not used, the arm options below override it",
    )
    add_arm_options(p)
    p.add_argument("--name", default="hyperarm", help=f"{what} name (default: hyperarm)")
    p.add_argument(
        "--out", default=None, metavar="FILE", help="output file (default: standard output)"
    )


def export_arm(args: argparse.Namespace) -> Arm:
    """The arm to export: the task file's [arm] table (if ``--config``) under the
    command-line arm options. Errors name the file and the key."""
    if not getattr(args, "config", None):
        return arm_from_args(args)
    from .. import config

    task = config.load_task(args.config)
    for key in ARM_KEYS:
        v = getattr(args, key, None)
        if v is not None:
            task.arm[key] = v
            if key == "joint_limit_deg":
                task.arm.pop("joint_limits", None)  # the option replaces per-axis limits
    return config.build_arm(task)


def register(sub) -> None:
    p = sub.add_parser(
        "urdf",
        help="write the real arm as a URDF",
        description="Write the real arm as a URDF: one revolute joint per universal-joint axis "
        "(s{i}_j{j}_pitch / s{i}_j{j}_yaw), the passive joints as <mimic> of their segment's "
        "active joint (eq. 1), the joint limits, simple visuals, and the frame 'end_effector'. "
        "Masses and inertias are placeholders. The arm is the paper's prototype, or the [arm] "
        "table of --config; arm options override both. Load it in Pinocchio with "
        "buildModelFromUrdf(path, mimic=True). See docs/export.md.",
    )
    add_export_options(p, "robot")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = export_arm(args)
    text = arm.to_urdf(args.out, name=args.name)
    if args.out is None:
        sys.stdout.write(text)
    else:
        print(f"wrote {args.out}: {arm!r}, {arm.axis_count} revolute joints", file=sys.stderr)
    return 0
