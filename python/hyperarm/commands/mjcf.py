"""``hyperarm mjcf``: write the real arm as a MuJoCo MJCF model."""

from __future__ import annotations

import argparse
import sys

from ._arm_args import add_arm_options, arm_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "mjcf",
        help="write the real arm as a MuJoCo MJCF model",
        description="Write the real arm as a MuJoCo MJCF model: one hinge per universal-joint "
        "axis (s{i}_j{j}_pitch / s{i}_j{j}_yaw) with its range, the coupling of eq. 1 as joint "
        "equality constraints, simple geoms and the site 'end_effector'. Masses and inertias "
        "are placeholders. See docs/export.md.",
    )
    add_arm_options(p)
    p.add_argument("--name", default="hyperarm", help="model name (default: hyperarm)")
    p.add_argument(
        "--out", default=None, metavar="FILE", help="output file (default: standard output)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    text = arm.to_mjcf(args.out, name=args.name)
    if args.out is None:
        sys.stdout.write(text)
    else:
        print(f"wrote {args.out}: {arm!r}, {arm.axis_count} hinge joints", file=sys.stderr)
    return 0
