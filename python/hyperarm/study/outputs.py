"""The files of a study (docs/studies.md#outputs).

All are written through :mod:`hyperarm._io`:

- ``results.csv`` (and ``results.parquet`` when pyarrow is installed): the
  table, one row per design in design order;
- ``best.csv``: the best designs by ``study.best``; ``pareto.csv``: the
  Pareto front of ``study.pareto``;
- ``summary.json``: counts, settings, the best design;
- ``pictures/``: each metric against each design parameter, the Pareto front;
- ``study.json`` and ``designs/``: the study and its finished designs (resume).
"""

from __future__ import annotations

import json
import pathlib

from .._io import write_bytes_atomic, write_text_atomic
from ..errors import OutputError
from .table import StudyResult, csv_text, parquet_bytes

__all__ = ["write_outputs"]


def write_outputs(result: StudyResult, spec, folder: pathlib.Path, plots: bool = True) -> list[str]:
    """Writes the table, the best designs, the front, the summary and (with
    ``plots``) the pictures into ``folder``; returns the file names."""
    folder = pathlib.Path(folder)
    names = ["results.csv"]
    write_text_atomic(folder / "results.csv", result.to_csv())
    pq = parquet_bytes(result.columns, result.rows)
    if pq is not None:
        write_bytes_atomic(folder / "results.parquet", pq)
        names.append("results.parquet")
    s = spec.settings
    best = result.best(s["best"], s["best_count"])
    write_text_atomic(folder / "best.csv", csv_text(result.columns, best))
    names.append("best.csv")
    pareto = s.get("pareto")
    if pareto:
        write_text_atomic(folder / "pareto.csv", csv_text(result.columns, result.pareto(*pareto)))
        names.append("pareto.csv")
    summary = {
        "designs": len(result),
        "failed": result.failed,
        "best_by": s["best"],
        "best": best[0] if best else None,
        "pareto": pareto,
        "run": result.info,
    }
    write_text_atomic(folder / "summary.json", json.dumps(summary, indent=2) + "\n")
    names.append("summary.json")
    if plots:
        from .pictures import metric_figures, pareto_figure

        pics = folder / "pictures"
        try:
            pics.mkdir(exist_ok=True)
        except OSError as e:
            raise OutputError(f"cannot create {pics}: {e.strerror or e}") from e
        names += [f"pictures/{n}" for n in metric_figures(result, pics)]
        if pareto and any(r["status"] == "ok" for r in result.rows):
            names.append(f"pictures/{pareto_figure(result, *pareto, pics)}")
    return names
