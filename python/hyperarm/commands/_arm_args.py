"""Options shared by the sub-commands that build an arm."""

from __future__ import annotations

import argparse

from ..arm import Arm


def add_arm_options(p: argparse.ArgumentParser) -> None:
    """Adds --segments, --subsegments, --link-length, --joint-limit-deg."""
    g = p.add_argument_group("arm (default: the paper's 5 x 6 prototype)")
    g.add_argument("--segments", type=int, default=None, metavar="N", help="number of segments")
    g.add_argument(
        "--subsegments", type=int, default=None, metavar="n", help="subsegments per segment"
    )
    g.add_argument("--link-length", type=float, default=None, metavar="L", help="link length (m)")
    g.add_argument(
        "--joint-limit-deg", type=float, default=None, metavar="DEG", help="axis limit (deg)"
    )


#: The arm options, by their name in a task file's [arm] table.
ARM_KEYS = ("segments", "subsegments", "link_length", "joint_limit_deg")


def apply_arm_options(args: argparse.Namespace, table: dict) -> None:
    """Writes the arm options given on the command line into ``table`` (a task
    file's [arm] table), over its values; ``--joint-limit-deg`` replaces the
    table's per-axis ``joint_limits``."""
    for key in ARM_KEYS:
        v = getattr(args, key, None)
        if v is not None:
            table[key] = v
            if key == "joint_limit_deg":
                table.pop("joint_limits", None)


def arm_from_args(args: argparse.Namespace, base: dict | None = None) -> Arm:
    """The arm the options describe, over the settings in ``base`` (if any)."""
    kw = dict(base or {})
    for key in ARM_KEYS:
        v = getattr(args, key, None)
        if v is not None:
            kw[key] = v
    return Arm(**kw)
