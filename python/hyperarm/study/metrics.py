"""What a study measures on one design (docs/studies.md#the-metrics).

:func:`evaluate` builds the design's arm and runs its task: the path is
tracked with :func:`~hyperarm.track` (full-chain errors, obstacle clearance)
and its motion planned as a controller runs it (``TrackResult.motion`` at
``study.motion_rate``, the run's node time per node, the core's defaults
otherwise): the largest joint and cable speeds of its path phase; the
targets go to the inverse kinematics and the region to the workspace map
(:func:`reach_method`). Any error of one design becomes its row's
``reason``; the study goes on.
"""

from __future__ import annotations

import time
import traceback
from typing import Any, Optional

import numpy as np

from ..arm import Arm
from ..errors import HyperarmError
from ..tracking import track
from .reach_api import IkReach

__all__ = ["evaluate", "evaluate_many", "failed_row", "reach_method", "param_text"]


def param_text(value: Any) -> Any:
    """A parameter value as the table holds it (a per-segment list as ``a;b;c``)."""
    if isinstance(value, (tuple, list)):
        return ";".join(repr(float(v)) for v in value)
    return value


def reach_method() -> IkReach:
    """How the targets' and the region's metrics are measured: ``targets(arm,
    targets, options)`` -> a bool (k,) array (reached on the full chain within
    the tolerances), ``region(arm, region, samples, seed)`` ->
    ``{"region_coverage", "workspace_volume", "dexterity"}``."""
    return IkReach()


def _path_metrics(arm: Arm, spec) -> dict[str, Any]:
    r = track(arm, spec.path, **spec.redundancy, **spec.track)
    out: dict[str, Any] = {
        "path_reached": float(np.mean(r.reached)),
        "max_error": r.max_pos_err,
        "max_dir_error": r.max_dir_err,
    }
    if spec.redundancy.get("obstacles"):
        out["min_clearance"] = float(np.min(r.min_clearance))
    out.update(motion_speeds(r, spec.settings["motion_rate"]))
    return out


def motion_speeds(result, rate: float) -> dict[str, float]:
    """The largest active-angle speed (rad/s; every joint of a segment moves
    at its active joint's, eq. 1) and drive-cable speed (m/s) over the path
    phase of ``result.motion(rate)``: the motion a controller runs, sampled
    at ``rate`` Hz (docs/studies.md#the-metrics). The approach from the
    start pose is left out: it is timed alike for every design."""
    m = result.motion(rate=rate)
    path = m.phase == 1
    return {
        "max_joint_speed": float(np.max(np.abs(m.theta_dot[path]))),
        "max_cable_speed": float(np.max(np.abs(m.cable_speeds[path]))),
    }


def evaluate(spec, design, reach: Optional[IkReach] = None) -> dict[str, Any]:
    """The table row of one design: its parameters, its metrics, ``status``
    ``"ok"`` or ``"failed"`` and the ``reason`` of a failure."""
    start = time.perf_counter()
    row = _blank(spec, design)
    try:
        arm = Arm(**design.arm_kwargs(spec.arm))
        if spec.path is not None:
            row.update(_path_metrics(arm, spec))
        if spec.targets or spec.region is not None:
            reach = reach or reach_method()
        if spec.targets:
            row["targets_reached"] = float(np.mean(reach.targets(arm, spec.targets, spec.track)))
        if spec.region is not None:
            samples = spec.settings["workspace_samples"]
            row.update(reach.region(arm, spec.region, samples, design.seed))
    except Exception as e:  # noqa: BLE001 - one design's failure is its row, never a lost study
        row = failed_row(spec, design, _reason(e))
    row["time"] = time.perf_counter() - start
    return row


def _blank(spec, design) -> dict[str, Any]:
    row: dict[str, Any] = dict.fromkeys(spec.columns)
    row.update(design=design.index, seed=design.seed, status="ok", reason="")
    row.update({k: param_text(v) for k, v in design.params.items()})
    return row


def failed_row(spec, design, reason: str) -> dict[str, Any]:
    """The row of a design that failed: its parameters, no metric, the reason."""
    row = _blank(spec, design)
    row.update(status="failed", reason=reason)
    return row


def _reason(e: BaseException) -> str:
    msg = str(e).splitlines()[0] if str(e) else ""
    if isinstance(e, HyperarmError):
        return f"{type(e).__name__}: {msg}"
    where = traceback.extract_tb(e.__traceback__)[-1] if e.__traceback__ else None
    at = f" at {where.name}" if where else ""
    return f"internal error ({type(e).__name__}{at}: {msg})"


def evaluate_many(spec, designs) -> list[dict[str, Any]]:
    """The rows of several designs, in order (one task of a backend)."""
    reach = reach_method() if (spec.targets or spec.region is not None) else None
    return [evaluate(spec, d, reach) for d in designs]
