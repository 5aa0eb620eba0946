"""The motion rows of ``hyperarm bench`` (docs/performance.md#planning-a-motion):
the paper scenario's time-optimal motion from Python, and toppra on the same
path phase."""

from __future__ import annotations

from typing import Any, Callable, Optional

import numpy as np

#: The limits of the time-optimal rows (rad/s, rad/s^2), docs/motion.md.
MOTION_LIMITS = (0.05, 0.05)


def _toppra_path(paper) -> Optional[Callable[[], Any]]:
    """toppra (seidel) on the paper scenario's path phase: the not-a-knot
    spline through the node angles, 4 grid points per node interval, the
    limits of :data:`MOTION_LIMITS` (None without toppra)."""
    try:
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError:
        return None
    v, a = MOTION_LIMITS
    nodes = np.asarray(paper.theta).reshape(len(paper.theta), -1)
    ss = np.arange(len(nodes), dtype=float) * 0.01
    dof = nodes.shape[1]

    def plan() -> Any:
        path = toppra.SplineInterpolator(ss, nodes)
        cons = [
            toppra.constraint.JointVelocityConstraint(np.tile([-v, v], (dof, 1))),
            toppra.constraint.JointAccelerationConstraint(np.tile([-a, a], (dof, 1))),
        ]
        grid = np.linspace(0, ss[-1], 4 * (len(ss) - 1) + 1)
        algo = toppra.algorithm.TOPPRA(cons, path, gridpoints=grid, solver_wrapper="seidel")
        return algo.compute_trajectory(0, 0)

    return plan


def motion_rows(paper) -> list[tuple[str, str, Callable[[], Any], int, None]]:
    """The paper scenario's motion at 1 kHz (planned; and with every array of
    its samples), the time-optimal motion, and toppra's path phase."""
    v, a = MOTION_LIMITS
    rows: list[tuple[str, str, Callable[[], Any], int, None]] = [
        (
            "py_motion",
            "paper scenario's motion planned at 1 kHz, every sample checked:"
            " result.motion(rate=1000)",
            lambda: paper.motion(rate=1000.0),
            10,
            None,
        ),
        (
            "py_motion_arrays",
            "the same, and every array of its samples: .samples",
            lambda: paper.motion(rate=1000.0).samples,
            10,
            None,
        ),
        (
            "py_motion_optimal",
            f"time-optimal motion at 1 kHz, v = a = {v}: result.motion(timing='optimal')",
            lambda: paper.motion(
                rate=1000.0, timing="optimal", max_joint_speed=v, max_joint_accel=a
            ),
            5,
            None,
        ),
    ]
    toppra_plan = _toppra_path(paper)
    if toppra_plan is not None:
        rows.append(("toppra_path", "toppra, path phase only (no samples)", toppra_plan, 5, None))
    return rows
