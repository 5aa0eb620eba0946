"""``hyperarm ik``: the joint angles that reach a position (and a pointing
direction), or why none does."""

from __future__ import annotations

import argparse
import json

import numpy as np

from ..errors import InvalidParameterError, ShapeError
from ._arm_args import add_arm_options, arm_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "ik",
        help="inverse kinematics of one target: joint angles, or why it is out of reach",
        description="Global inverse kinematics of one target (docs/reach.md): the active "
        "angles that put the end at --position (m, world frame) and, with --direction, its "
        "z-axis along that direction; checked on the real arm's full chain. A target out of "
        "reach exits with status 1 and says why (beyond the reach, outside the joint-limited "
        "workspace, or the direction not reachable there) with the figures to act on.",
    )
    add_arm_options(p)
    p.add_argument("--position", required=True, metavar="X,Y,Z", help="end position (m)")
    p.add_argument("--direction", default=None, metavar="X,Y,Z", help="end z-axis direction")
    p.add_argument("--seed", default=None, metavar="T11,T12,...", help="warm start (rad, 2N)")
    p.add_argument("--tol-pos", type=float, default=None, metavar="M", help="position tolerance")
    p.add_argument(
        "--max-restarts", type=int, default=None, metavar="K", help="restarts from other seeds"
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=run)


def _numbers(flag: str, text: str, count: int | None) -> np.ndarray:
    try:
        v = np.array([float(x) for x in text.split(",")])
    except ValueError:
        raise ShapeError(f"{flag}: expected comma-separated numbers, got {text!r}") from None
    if count is not None and v.size != count:
        raise ShapeError(f"{flag}: expected {count} numbers, got {v.size} ({text!r})")
    if not np.all(np.isfinite(v)):
        raise InvalidParameterError(f"{flag}: every number must be finite, got {text!r}")
    return v


def _renamed(e: Exception, flags: dict[str, str]) -> Exception:
    msg = str(e)
    for name, flag in flags.items():
        if msg.startswith(name):
            return type(e)(flag + msg[len(name) :])
    return e


def run(args: argparse.Namespace) -> int:
    from ..reach import ik

    arm = arm_from_args(args)
    position = _numbers("--position", args.position, 3)
    direction = None if args.direction is None else _numbers("--direction", args.direction, 3)
    if direction is not None and not np.any(direction):
        raise InvalidParameterError(f"--direction: must not be zero, got {args.direction!r}")
    seed = None
    if args.seed is not None:
        seed = _numbers("--seed", args.seed, 2 * arm.segments).reshape(arm.segments, 2)
    options = {}
    if args.tol_pos is not None:
        options["tol_pos"] = args.tol_pos
    if args.max_restarts is not None:
        options["max_restarts"] = args.max_restarts
    flags = {"tol_pos": "--tol-pos", "max_restarts": "--max-restarts", "seed": "--seed"}
    try:
        r = ik(arm, position, direction, seed=seed, **options)
    except Exception as e:  # noqa: BLE001 - renamed to the flag, then raised
        raise _renamed(e, flags) from None
    if args.json:
        out = {
            "ok": r.ok,
            "theta": r.theta.tolist(),
            "q": r.q.tolist(),
            "pos_err": r.pos_err,
            "dir_err": r.dir_err,
            "iterations": r.iterations,
            "restarts": r.restarts,
            "time": r.time,
            "reason": r.reason,
        }
        print(json.dumps(out, indent=2))
        return 0 if r.ok else 1
    np.set_printoptions(precision=6, suppress=True)
    print(f"{arm!r}")
    task = "position" if direction is None else "position and direction"
    print(f"target ({task}): p = {position}" + ("" if direction is None else f", a = {direction}"))
    if r.ok:
        print(f"solved in {r.iterations} iterations, {r.restarts} restarts, {r.time * 1e3:.3f} ms")
    else:
        print(f"not reached: {r.message}")
    print(f"theta (rad, N x 2) =\n{r.theta}")
    print(f"position error {r.pos_err:.3e} m, direction error {r.dir_err:.3e} rad (full chain)")
    return 0 if r.ok else 1
