"""A study's reach metrics from inverse kinematics and the workspace map.

See docs/studies.md#the-metrics.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..reach import ik_many
from ..workspace import workspace

__all__ = ["IkReach", "region_cells"]


def region_cells(region: dict) -> tuple[np.ndarray, float]:
    """The centres (k, 3) of the region's grid cells and a cell's volume (m^3)."""
    lo, hi, res = region["min"], region["max"], region["resolution"]
    shape = np.maximum(np.ceil((hi - lo) / res), 1).astype(np.int64)
    size = (hi - lo) / shape
    axes = [lo[k] + (np.arange(shape[k]) + 0.5) * size[k] for k in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return grid, float(np.prod(size))


class IkReach:
    """Targets by global inverse kinematics (:func:`hyperarm.ik_many`, within
    the study's tracking tolerances), the region by the workspace map
    (:func:`hyperarm.workspace` at the region's resolution, with the design's
    seed)."""

    name = "ik+workspace"

    def targets(self, arm, targets: list, options: dict[str, Any]) -> np.ndarray:
        tols = {k: options[k] for k in ("tol_pos", "tol_dir") if k in options}
        out = np.zeros(len(targets), dtype=bool)
        pointing = [i for i, (_, d) in enumerate(targets) if d is not None]
        free = [i for i, (_, d) in enumerate(targets) if d is None]
        if pointing:
            p = np.array([targets[i][0] for i in pointing])
            d = np.array([targets[i][1] for i in pointing])
            out[pointing] = np.asarray(ik_many(arm, p, d, **tols).ok, dtype=bool)
        if free:
            p = np.array([targets[i][0] for i in free])
            out[free] = np.asarray(ik_many(arm, p, None, **tols).ok, dtype=bool)
        return out

    def region(self, arm, region: dict, samples: int, seed: int) -> dict[str, float]:
        ws = workspace(arm, resolution=region["resolution"], samples=samples, seed=seed)
        cells, volume = region_cells(region)
        inside = np.asarray(ws.contains(cells), dtype=bool)
        dex = np.asarray(ws.dexterity(cells[inside]), dtype=float) if inside.any() else []
        return {
            "region_coverage": float(np.mean(inside)),
            "workspace_volume": float(np.count_nonzero(inside) * volume),
            "dexterity": float(np.mean(dex)) if len(dex) else 0.0,
        }
