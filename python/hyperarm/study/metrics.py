"""What a study measures on one design (docs/studies.md#the-metrics).

:func:`evaluate` builds the design's arm and runs its task: the path is
tracked with :func:`~hyperarm.track` (full-chain errors, obstacle clearance,
the joint and cable speeds of the tracked motion: finite differences of the
node angles over the node time, as ``TrackResult.cables`` computes them);
the targets and the region go to a :class:`ReachMethod` (:func:`reach_method`
picks it). Any error of one design becomes its row's ``reason``; the study
goes on.
"""

from __future__ import annotations

import time
import traceback
from typing import Any, Optional

import numpy as np

from ..arm import Arm
from ..errors import HyperarmError
from ..tracking import DEFAULTS, Tracker, track

__all__ = ["evaluate", "evaluate_many", "failed_row", "ReachMethod", "reach_method", "param_text"]

#: End directions tried for a target given without one, when the reach
#: method can only reach a position with a direction: the six axes and the
#: direction from the base to the target.
_AXES = np.vstack([np.eye(3), -np.eye(3)])
#: Direction bins of the sampled dexterity (points of a Fibonacci sphere).
DIRECTION_BINS = 64


def param_text(value: Any) -> Any:
    """A parameter value as the table holds it (a per-segment list as ``a;b;c``)."""
    if isinstance(value, (tuple, list)):
        return ";".join(repr(float(v)) for v in value)
    return value


class ReachMethod:
    """How the targets' and the region's metrics are measured.

    ``targets(arm, targets, options)`` -> a bool (k,) array: target reached
    on the full chain within the tolerances; ``region(arm, region, samples,
    seed)`` -> ``{"region_coverage", "workspace_volume", "dexterity"}``.
    This class measures both from what the tracker has: each target by the
    tracker's approach from the straight arm (a local method: it can miss a
    reachable target), the region from ``samples`` configurations drawn
    uniformly in the joint box (an estimate that grows towards the true
    workspace with the number of samples).
    """

    name = "approach+sampling"

    def targets(self, arm: Arm, targets: list, options: dict[str, Any]) -> np.ndarray:
        merged = {**DEFAULTS, **options}
        tracker = Tracker(arm, **options)
        x0 = tracker.initial_state()
        base = np.asarray(arm.base)[:3, 3]
        out = np.zeros(len(targets), dtype=bool)
        for i, (p, d) in enumerate(targets):
            if d is None:
                radial = p - base
                dirs = [*_AXES, radial / max(float(np.linalg.norm(radial)), 1e-300)]
            else:
                dirs = [d]
            for a in dirs:
                x, _, _ = tracker.approach(x0, p, a)
                pe, de = tracker.measure(x, p, a)
                if pe <= merged["tol_pos"] and de <= merged["tol_dir"]:
                    if arm.within_limits(tracker.theta(x)):
                        out[i] = True
                        break
        return out

    def region(self, arm: Arm, region: dict, samples: int, seed: int) -> dict[str, float]:
        lim = np.asarray(arm.joint_limits)
        rng = np.random.default_rng(seed)
        theta = rng.uniform(lim[:, :, 0], lim[:, :, 1], size=(samples, *lim.shape[:2]))
        frames = np.asarray(arm.fk_joints(theta))
        return sampled_region(frames[:, :3, 3], frames[:, :3, 2], region)


def _fibonacci(n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    r = np.sqrt(1 - z * z)
    phi = np.pi * (1 + 5**0.5) * i
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def sampled_region(points: np.ndarray, directions: np.ndarray, region: dict) -> dict[str, float]:
    """The region's metrics from sampled end positions (k, 3) and end
    directions (k, 3): the share of the region's cells holding a sample, the
    volume of those cells (m^3), and the mean over them of the share of
    :data:`DIRECTION_BINS` direction bins their samples point into."""
    lo, hi, res = region["min"], region["max"], region["resolution"]
    shape = np.maximum(np.ceil((hi - lo) / res), 1).astype(np.int64)
    size = (hi - lo) / shape
    idx = np.floor((points - lo) / size).astype(np.int64)
    inside = np.all((idx >= 0) & (idx < shape), axis=1)
    cell = np.ravel_multi_index(idx[inside].T, shape) if inside.any() else np.zeros(0, np.int64)
    bins = np.argmax(directions[inside] @ _fibonacci(DIRECTION_BINS).T, axis=1)
    cells = np.unique(cell)
    pairs = np.unique(cell * DIRECTION_BINS + bins)
    total = int(np.prod(shape))
    dex = len(pairs) / (len(cells) * DIRECTION_BINS) if len(cells) else 0.0
    return {
        "region_coverage": len(cells) / total,
        "workspace_volume": float(len(cells) * np.prod(size)),
        "dexterity": float(dex),
    }


def reach_method() -> ReachMethod:
    """The reach method of this installation: the inverse kinematics and the
    workspace map when hyperarm has them, else the tracker-based estimate."""
    from . import reach_api

    return reach_api.method() or ReachMethod()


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


def evaluate(spec, design, reach: Optional[ReachMethod] = None) -> dict[str, Any]:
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
