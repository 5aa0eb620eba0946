"""A study's pictures: metrics against parameters, and a Pareto front.

Each metric against each design parameter that varies, and the Pareto front
of two metrics (docs/studies.md#outputs).
"""

from __future__ import annotations

import math
import pathlib

import numpy as np

from ..viz.figure import new_figure, save, style
from .columns import METRICS, PARAMETERS
from .table import StudyResult

__all__ = ["metric_figures", "pareto_figure"]


def _label(name: str, units: dict) -> str:
    unit = units.get(name, "")
    return f"{name} ({unit})" if unit and unit != "share" else name


def _log_if_wide(ax, which: str, v: np.ndarray) -> None:
    """A log scale for values over more than three decades (errors that range
    from a reached 1e-7 m to a missed 1e-2 m)."""
    v = v[np.isfinite(v)]
    if len(v) and np.all(v > 0) and v.max() / v.min() > 1e3:
        (ax.set_yscale if which == "y" else ax.set_xscale)("log")


def _numeric(result: StudyResult, name: str):
    v = result.column(name)
    return v if v.dtype.kind == "f" else None


def metric_figures(result: StudyResult, folder: pathlib.Path) -> list[str]:
    """One picture per design parameter that varies, ``metrics_vs_<param>.png``:
    a panel per metric, a dot per design that ran (failed designs are left out
    and counted in the title)."""
    units = {**PARAMETERS, **{k: m.unit for k, m in METRICS.items()}}
    ok = np.array([r["status"] == "ok" for r in result.rows], dtype=bool)
    names = []
    for param in result.parameters:
        x = _numeric(result, param)
        if x is None or len(np.unique(x[np.isfinite(x)])) < 2:
            continue
        metrics = [m for m in result.metrics if np.isfinite(result.column(m)[ok]).any()]
        if not metrics:
            continue
        cols = min(3, len(metrics))
        rows = math.ceil(len(metrics) / cols)
        with style():
            fig = new_figure((4.2 * cols, 3.2 * rows))
            for k, m in enumerate(metrics):
                ax = fig.add_subplot(rows, cols, k + 1)
                y = result.column(m)
                ax.plot(x[ok], y[ok], "o", ms=3, alpha=0.5, color="C0")
                _log_if_wide(ax, "y", y[ok])
                ax.set_xlabel(_label(param, units))
                ax.set_ylabel(_label(m, units))
                ax.grid(alpha=0.3)
            lost = int(np.count_nonzero(~ok))
            title = f"metrics against {param} ({int(ok.sum())} designs"
            fig.suptitle(title + (f", {lost} failed left out)" if lost else ")"))
            fig.tight_layout()
            name = f"metrics_vs_{param}.png"
            save(fig, folder / name)
        names.append(name)
    return names


def pareto_figure(result: StudyResult, a: str, b: str, folder: pathlib.Path) -> str:
    """``pareto_<a>_<b>.png``: every design that ran, the front of the two
    metrics drawn through its designs and labelled with their indices."""
    units = {k: m.unit for k, m in METRICS.items()}
    ok = np.array([r["status"] == "ok" for r in result.rows], dtype=bool)
    xa, xb = result.column(a), result.column(b)
    front = result.pareto(a, b)
    fa = np.array([r[a] for r in front], dtype=float)
    fb = np.array([r[b] for r in front], dtype=float)
    with style():
        fig = new_figure((6.4, 4.8))
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(xa[ok], xb[ok], "o", ms=3, color="0.6", label="designs")
        ax.plot(fa, fb, "o-", ms=5, color="C3", label=f"Pareto front ({len(front)})")
        _log_if_wide(ax, "x", xa[ok])
        _log_if_wide(ax, "y", xb[ok])
        for r, pa, pb in list(zip(front, fa, fb))[:20]:
            ax.annotate(
                str(r["design"]), (pa, pb), fontsize=7, xytext=(3, 3), textcoords="offset points"
            )
        ax.set_xlabel(_label(a, units) + f" ({METRICS[a].better} is better)")
        ax.set_ylabel(_label(b, units) + f" ({METRICS[b].better} is better)")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        name = f"pareto_{a}_{b}.png"
        save(fig, folder / name)
    return name
