"""``hyperarm fk``: forward kinematics of both models for one configuration."""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..errors import ShapeError
from ._arm_args import add_arm_options, arm_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "fk",
        help="forward kinematics of the equivalent and the real arm",
        description="Forward kinematics of the equivalent arm (eqs. 5-6) for q = "
        "[beta_1, alpha_1, ...] (rad), the real active angles it maps to (eq. 24 with the "
        "roll correction) and the full-chain pose of the real arm. The two end poses share "
        "the position and the z axis; their x and y axes differ by a roll about z, by design.",
    )
    add_arm_options(p)
    p.add_argument(
        "--q",
        type=str,
        default=None,
        metavar="B1,A1,...",
        help="equivalent coordinates in rad (default: an example)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    if args.q is None:
        q = np.tile([0.6, 0.15], arm.segments)
    else:
        try:
            q = np.array([float(x) for x in args.q.split(",")])
        except ValueError as e:
            raise ShapeError(f"--q: expected comma-separated numbers, got {args.q!r}") from e
    te = arm.fk(q)
    theta = arm.joint_angles(q)
    tr = arm.fk_joints(theta)
    np.set_printoptions(precision=6, suppress=True)
    print(f"{arm!r}")
    print(f"q (rad)             = {q}")
    print(f"theta (rad, N x 2)  =\n{theta}")
    print(f"equivalent end pose (eq. 6, {2 * arm.segments} products) =\n{te}")
    print(f"real end pose (full chain, {arm.axis_count} axes) =\n{tr}")
    dp = np.linalg.norm(te[:3, 3] - tr[:3, 3])
    dz = np.arccos(np.clip(te[:3, 2] @ tr[:3, 2], -1.0, 1.0))
    print(f"end position difference {dp:.3e} m, end direction difference {dz:.3e} rad")
    r = te[:3, :3].T @ tr[:3, :3]
    roll = math.atan2(r[1, 0], r[0, 0])
    print(
        f"end roll about z from the equivalent to the real frame {roll:.6f} rad "
        f"({math.degrees(roll):.4f} deg): by design, the two models share the end position "
        "and z axis, not x and y (docs/kinematics.md, the roll correction)"
    )
    return 0
