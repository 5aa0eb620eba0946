"""Inverse kinematics for any end position, pointing direction or pose, and
why a target is out of reach (docs/reach.md).

:func:`ik` solves one target, :func:`ik_many` a batch on all cores (the GIL
released, Ctrl-C stops it). The solve is global: local solves with the exact
joint limits (eq. 28) from seeds spread over the joint box (the poses of a
precomputed table nearest the target first, then further points of a
low-discrepancy sequence) until one is within the tolerances on the real
arm's full chain; the same inputs give the same answer. A failure says why:

* ``beyond_reach``: farther from the base than the straight arm is long
  (``distance``, ``reach``);
* ``outside_workspace``: within the reach, not within the joint limits
  (``distance`` to the ``nearest`` reachable point found);
* ``direction_unreachable``: the position is reachable, the direction (or
  rotation) is not: ``angle`` is the closest found there;
* ``not_converged`` / ``time_limit``: the budget ran out first.

>>> import hyperarm as ha
>>> r = ha.ik(ha.Arm.paper(), [0.35, 0.25, 1.45], [1.0, 0.0, 0.0])
>>> bool(r.ok), r.theta.shape, r.reason is None
(True, (5, 2), True)
>>> ha.ik(ha.Arm.paper(), [0.0, 0.0, 4.0]).kind
'beyond_reach'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core

__all__ = ["ik", "ik_many", "IKResult", "IK_DEFAULTS"]

#: Defaults of the options of :func:`ik`, as the Rust core defines them
#: (``IkOptions::default()``): ``tol_pos`` (m), ``tol_dir`` (rad),
#: ``max_iterations`` per attempt, ``max_restarts``, ``time_limit`` (s or
#: None), ``seed_poses`` (the size of the seed table), ``diagnose``.
IK_DEFAULTS: dict[str, Any] = dict(_core.IK_DEFAULTS)


@dataclass(frozen=True)
class IKResult:
    """The answer of :func:`ik` (scalars and arrays of one target) or of
    :func:`ik_many` (every field with a leading axis of k targets).

    ``theta`` (N, 2) real active angles (rad) within the joint limits, ``q``
    (2N,) the same in equivalent coordinates; ``ok``; ``pos_err`` (m) and
    ``dir_err`` (rad: the direction angle, or the rotation angle of a pose)
    measured on the full chain; ``iterations``; ``restarts``; ``time`` (s);
    ``reason``: None when ok, else a dict with ``kind``, ``message`` and the
    figures of the failure (see the module doc). For :func:`ik_many`
    ``reason`` is a list with one entry per target.
    """

    theta: np.ndarray
    q: np.ndarray
    ok: Any
    pos_err: Any
    dir_err: Any
    iterations: Any
    restarts: Any
    time: Any
    reason: Any

    @property
    def kind(self) -> Any:
        """The failure's kind (None when ok); a list for a batch."""
        if isinstance(self.reason, list):
            return [None if r is None else r["kind"] for r in self.reason]
        return None if self.reason is None else self.reason["kind"]

    @property
    def message(self) -> Any:
        """Why the target was not reached, as a sentence (None when ok); a list
        for a batch."""
        if isinstance(self.reason, list):
            return [None if r is None else r["message"] for r in self.reason]
        return None if self.reason is None else self.reason["message"]

    def __len__(self) -> int:
        return 1 if np.ndim(self.ok) == 0 else len(self.ok)


def _result(d: dict, one: bool) -> IKResult:
    if not one:
        return IKResult(**d)
    return IKResult(
        theta=d["theta"][0],
        q=d["q"][0],
        ok=bool(d["ok"][0]),
        pos_err=float(d["pos_err"][0]),
        dir_err=float(d["dir_err"][0]),
        iterations=int(d["iterations"][0]),
        restarts=int(d["restarts"][0]),
        time=float(d["time"][0]),
        reason=d["reason"][0],
    )


def ik(
    arm: _core.Arm,
    position: Any,
    direction: Any = None,
    *,
    orientation: Any = None,
    seed: Any = None,
    workspace: Any = None,
    **options: Any,
) -> IKResult:
    """Inverse kinematics of one target of ``arm``.

    ``position`` (3,) m in the world frame; ``direction`` (3,) the end z-axis
    (normalised here; the roll about it is free: 5 task rows, the paper's
    task) or ``orientation`` (3, 3) the whole end rotation (6 rows); neither:
    the position alone (3 rows). ``seed`` (N, 2) active angles to start from
    (a warm start from a nearby target's solution). ``workspace``: a
    :class:`~hyperarm.workspace.Workspace` of ``arm`` that sharpens the
    diagnosis of a failure. ``options``: the keys of :data:`IK_DEFAULTS`.

    Bad input raises before any work: ``ShapeError`` / ``NonFiniteError`` /
    ``InvalidParameterError`` naming ``position``, ``direction``,
    ``orientation``, ``seed`` or the option.
    """
    return _solve(arm, position, direction, orientation, seed, workspace, options, batch=False)


def ik_many(
    arm: _core.Arm,
    positions: Any,
    directions: Any = None,
    *,
    orientations: Any = None,
    seed: Any = None,
    workspace: Any = None,
    **options: Any,
) -> IKResult:
    """:func:`ik` of k targets, on all cores: ``positions`` (k, 3),
    ``directions`` (k, 3) or None, ``orientations`` (k, 3, 3) or None;
    ``seed`` (N, 2) the warm start of every target. Each row of the result
    is what :func:`ik` gives for that target (but for its ``time``)."""
    p = np.asarray(positions) if not isinstance(positions, np.ndarray) else positions
    if np.ndim(p) != 2:
        from .errors import ShapeError

        raise ShapeError(f"positions: expected shape (k, 3), got {np.shape(p)}")
    return _solve(arm, p, directions, orientations, seed, workspace, options, batch=True)


def _solve(arm, position, direction, orientation, seed, workspace, options, batch):
    ws = None if workspace is None else workspace._map
    d, one = _core.ik(arm, position, direction, orientation, seed, ws, options)
    if batch:
        return _result(d, False)
    if not one:
        from .errors import ShapeError

        raise ShapeError(
            f"position: expected shape (3,) (one target; ik_many solves many), "
            f"got {np.shape(position)}"
        )
    return _result(d, True)
