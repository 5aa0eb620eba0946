"""``hyperarm mjcf``: write the real arm as a MuJoCo MJCF model.

The arm comes from the ``[arm]`` table of a task file (``--config``) if one
is given, else the paper's prototype; the arm options on the command line
override both (as for ``hyperarm urdf``).
"""

from __future__ import annotations

import argparse
import sys

from .urdf import add_export_options, export_arm


def register(sub) -> None:
    p = sub.add_parser(
        "mjcf",
        help="write the real arm as a MuJoCo MJCF model",
        description="Write the real arm as a MuJoCo MJCF model: one hinge per universal-joint "
        "axis (s{i}_j{j}_pitch / s{i}_j{j}_yaw) with its range, the coupling of eq. 1 as joint "
        "equality constraints, simple geoms and the site 'end_effector'. Masses and inertias "
        "are placeholders. The arm is the paper's prototype, or the [arm] table of --config; "
        "arm options override both. See docs/export.md.",
    )
    add_export_options(p, "model")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = export_arm(args)
    text = arm.to_mjcf(args.out, name=args.name)
    if args.out is None:
        sys.stdout.write(text)
    else:
        print(f"wrote {args.out}: {arm!r}, {arm.axis_count} hinge joints", file=sys.stderr)
    return 0
