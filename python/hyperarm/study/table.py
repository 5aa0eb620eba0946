"""A study's results: the table, the best designs and the Pareto front.

See docs/studies.md#the-results-table.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from ..errors import InvalidParameterError
from .columns import METRICS, VOLATILE

__all__ = ["StudyResult", "csv_text", "parquet_bytes", "pareto_front"]


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if v != v else ("inf" if v > 0 else "-inf"))
    return str(v)


def csv_text(columns: list[str], rows: list[dict[str, Any]]) -> str:
    """The rows as CSV text with a header (an empty cell: not measured)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in columns])
    return buf.getvalue()


def parquet_bytes(columns: list[str], rows: list[dict[str, Any]]) -> Optional[bytes]:
    """The rows as a Parquet file, or None when pyarrow is not installed."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    data = {}
    for c in columns:
        vals = [r.get(c) for r in rows]
        kinds = {type(v) for v in vals if v is not None}
        if str in kinds and len(kinds) > 1:  # e.g. overall and per-segment link lengths
            vals = [None if v is None else _cell(v) for v in vals]
        elif kinds == {int, float}:
            vals = [None if v is None else float(v) for v in vals]
        data[c] = vals
    buf = io.BytesIO()
    pq.write_table(pa.table(data), buf)
    return buf.getvalue()


def pareto_front(a: np.ndarray, b: np.ndarray, better: tuple[str, str]) -> np.ndarray:
    """Indices of the points (a_i, b_i) no other point dominates (at least as
    good in both, better in one), ordered by ``a``; ``better`` is ``"min"`` or
    ``"max"`` per metric. NaNs are never on the front."""
    sa = a if better[0] == "min" else -a
    sb = b if better[1] == "min" else -b
    ok = np.flatnonzero(np.isfinite(sa) & np.isfinite(sb))
    order = ok[np.lexsort((sb[ok], sa[ok]))]
    front, best_b = [], math.inf
    for i in order:
        if sb[i] < best_b:
            front.append(i)
            best_b = sb[i]
    return np.array(front, dtype=np.int64)


@dataclass
class StudyResult:
    """The table of a study: one row per design, in design order.

    ``columns`` names the columns, ``rows`` holds one dict per design
    (``None`` where a metric was not measured, ``status`` ``"failed"`` and
    the ``reason`` for a design that failed). ``parameters`` and ``metrics``
    name the columns of each kind; ``info`` holds the run's settings.
    """

    columns: list[str]
    rows: list[dict[str, Any]]
    parameters: list[str]
    metrics: list[str]
    info: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.rows)

    def __repr__(self) -> str:
        return (
            f"StudyResult(designs={len(self)}, failed={self.failed}, "
            f"parameters={self.parameters}, metrics={self.metrics})"
        )

    @property
    def failed(self) -> int:
        """Number of designs that failed."""
        return sum(r["status"] != "ok" for r in self.rows)

    def column(self, name: str) -> np.ndarray:
        """A column as an array: float (NaN where empty) for numbers, else object."""
        if name not in self.columns:
            raise InvalidParameterError(f"column must be one of {self.columns}, got {name!r}")
        vals = [r.get(name) for r in self.rows]
        if all(v is None or isinstance(v, (int, float)) for v in vals):
            return np.array([np.nan if v is None else v for v in vals], dtype=float)
        return np.array(vals, dtype=object)

    def _metric(self, name: str) -> str:
        if name not in self.metrics:
            raise InvalidParameterError(f"metric must be one of {self.metrics}, got {name!r}")
        return METRICS[name].better

    def best(self, metric: str, count: int = 10) -> list[dict[str, Any]]:
        """The ``count`` designs best by ``metric`` (smallest or largest as the
        metric says), failed and unmeasured designs left out; ties by index."""
        better = self._metric(metric)
        v = self.column(metric)
        sign = 1.0 if better == "min" else -1.0
        ok = [i for i in range(len(v)) if np.isfinite(v[i]) and self.rows[i]["status"] == "ok"]
        ok.sort(key=lambda i: (sign * v[i], self.rows[i]["design"]))
        return [self.rows[i] for i in ok[:count]]

    def pareto(self, a: str, b: str) -> list[dict[str, Any]]:
        """The designs on the Pareto front of metrics ``a`` and ``b``, by ``a``."""
        better = (self._metric(a), self._metric(b))
        ok = np.array([r["status"] == "ok" for r in self.rows])
        va, vb = self.column(a), self.column(b)
        va[~ok] = np.nan
        return [self.rows[i] for i in pareto_front(va, vb, better)]

    def stable_rows(self) -> list[dict[str, Any]]:
        """The rows without the columns that differ between runs (the times):
        what two runs of one study share, whatever the backend."""
        return [{k: v for k, v in r.items() if k not in VOLATILE} for r in self.rows]

    def to_csv(self) -> str:
        """The table as CSV text."""
        return csv_text(self.columns, self.rows)
