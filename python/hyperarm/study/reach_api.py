"""A study's reach metrics from inverse kinematics and the workspace map.

Used when this installation has ``ik_many`` and ``workspace``
(docs/studies.md#the-metrics).
"""

from __future__ import annotations

import importlib
from typing import Any, Optional

import numpy as np

__all__ = ["method", "IkReach", "region_cells"]


def region_cells(region: dict) -> tuple[np.ndarray, float]:
    """The centres (k, 3) of the region's grid cells and a cell's volume (m^3)."""
    lo, hi, res = region["min"], region["max"], region["resolution"]
    shape = np.maximum(np.ceil((hi - lo) / res), 1).astype(np.int64)
    size = (hi - lo) / shape
    axes = [lo[k] + (np.arange(shape[k]) + 0.5) * size[k] for k in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return grid, float(np.prod(size))


class IkReach:
    """Targets by global inverse kinematics, the region by the workspace map."""

    name = "ik+workspace"

    def __init__(self, ha: Any) -> None:
        self._ha = ha

    def targets(self, arm, targets: list, options: dict[str, Any]) -> np.ndarray:
        out = np.zeros(len(targets), dtype=bool)
        pointing = [i for i, (_, d) in enumerate(targets) if d is not None]
        free = [i for i, (_, d) in enumerate(targets) if d is None]
        if pointing:
            p = np.array([targets[i][0] for i in pointing])
            d = np.array([targets[i][1] for i in pointing])
            out[pointing] = np.asarray(self._ha.ik_many(arm, p, d).ok, dtype=bool)
        if free:
            p = np.array([targets[i][0] for i in free])
            out[free] = np.asarray(self._ha.ik_many(arm, p, None).ok, dtype=bool)
        return out

    def region(self, arm, region: dict, samples: int, seed: int) -> dict[str, float]:
        ws = self._ha.workspace(arm, resolution=region["resolution"])
        cells, volume = region_cells(region)
        inside = np.asarray(ws.contains(cells), dtype=bool)
        dex = np.asarray(ws.dexterity(cells[inside]), dtype=float) if inside.any() else []
        return {
            "region_coverage": float(np.mean(inside)),
            "workspace_volume": float(np.count_nonzero(inside) * volume),
            "dexterity": float(np.mean(dex)) if len(dex) else 0.0,
        }


#: The module that holds ``ik_many`` and ``workspace`` in builds that have them.
REACH_MODULE = "hyperarm.reach"


def method() -> Optional[IkReach]:
    """:class:`IkReach` when hyperarm has ``ik_many`` and ``workspace``, else None."""
    try:
        mod = importlib.import_module(REACH_MODULE)
    except ModuleNotFoundError as e:
        if e.name != REACH_MODULE:
            raise
        return None
    if hasattr(mod, "ik_many") and hasattr(mod, "workspace"):
        return IkReach(mod)
    return None
