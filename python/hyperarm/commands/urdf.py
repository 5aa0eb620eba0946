"""``hyperarm urdf``: write the real arm as a URDF (ROS, Pinocchio, RViz)."""

from __future__ import annotations

import argparse
import sys

from ._arm_args import add_arm_options, arm_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "urdf",
        help="write the real arm as a URDF",
        description="Write the real arm as a URDF: one revolute joint per universal-joint axis "
        "(s{i}_j{j}_pitch / s{i}_j{j}_yaw), the passive joints as <mimic> of their segment's "
        "active joint (eq. 1), the joint limits, simple visuals, and the frame 'end_effector'. "
        "Masses and inertias are placeholders. Load it in Pinocchio with "
        "buildModelFromUrdf(path, mimic=True). See docs/export.md.",
    )
    add_arm_options(p)
    p.add_argument("--name", default="hyperarm", help="robot name (default: hyperarm)")
    p.add_argument(
        "--out", default=None, metavar="FILE", help="output file (default: standard output)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    text = arm.to_urdf(args.out, name=args.name)
    if args.out is None:
        sys.stdout.write(text)
    else:
        print(f"wrote {args.out}: {arm!r}, {arm.axis_count} revolute joints", file=sys.stderr)
    return 0
