"""What a study measures on one design (docs/studies.md#the-metrics).

:func:`evaluate` builds the design's arm and runs its task: the path is
tracked with :func:`~hyperarm.track` (full-chain errors, obstacle clearance,
the joint and cable speeds of the tracked motion: finite differences of the
node angles over the node time, as ``TrackResult.cables`` computes them);
the targets go to the inverse kinematics and the region to the workspace
map (:func:`reach_method`). Any error of one design becomes its row's ``reason``; the study
goes on.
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
    rates = np.gradient(r.theta, r.node_time, axis=0) if len(r.theta) > 1 else 0 * r.theta
    out["max_joint_speed"] = float(np.max(np.abs(rates)))
    out["max_cable_speed"] = float(np.max(np.abs(r.cables()["velocities"])))
    return out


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
