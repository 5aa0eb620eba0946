"""Writing the outputs of a tracking run: CSV tables, summary.json, pictures.

Every file is first written into a staging folder inside the output folder
(through :mod:`hyperarm._io`: flushed to disk) and then renamed into place, so
a failed run leaves the previous complete output (or nothing) and a clear
error, never a half-written file. Data files
hold no timestamps: the same input gives byte-identical files (the run time
goes into summary.json only).
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import tempfile
from typing import TYPE_CHECKING, Callable

import numpy as np

from ._io import prepare_output_dir, sync_folder, write_text_atomic
from .errors import OutputError

if TYPE_CHECKING:
    from .tracking import TrackResult

__all__ = ["write_outputs", "write_plots", "csv_text", "summary_text"]


def csv_text(columns: list[str], data: np.ndarray, int_columns: int = 1) -> str:
    """CSV with a header; the first ``int_columns`` columns as integers, the rest
    with full double precision (``repr``)."""
    lines = [",".join(columns)]
    for row in data:
        head = [str(int(v)) for v in row[:int_columns]]
        tail = [repr(float(v)) for v in row[int_columns:]]
        lines.append(",".join(head + tail))
    return "\n".join(lines) + "\n"


def summary_text(summary: dict) -> str:
    """summary.json text: sorted keys, two-space indent, no NaN."""
    return json.dumps(summary, indent=2, sort_keys=True, allow_nan=False) + "\n"


def write_plots(result: TrackResult, folder) -> list[str]:
    """Writes errors.png, configurations.png and cables.png into ``folder``."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return _stage(folder, [(name, fn) for name, fn in _plot_jobs(result)])


def _plot_jobs(result: TrackResult) -> list[tuple[str, Callable[[pathlib.Path], None]]]:
    from . import plots

    tol = result.options
    obstacles = result.extra.get("obstacles")
    return [
        (
            "errors.png",
            lambda p: plots.plot_errors(
                result.t,
                result.pos_err,
                result.dir_err,
                p,
                tolerance_pos=tol["tol_pos"],
                tolerance_dir=tol["tol_dir"],
            ),
        ),
        (
            "configurations.png",
            lambda p: plots.plot_configurations(
                result.arm, result.theta, result.path.positions, p, obstacles=obstacles
            ),
        ),
        ("cables.png", lambda p: plots.plot_cables(result.t, result.cables()["displacements"], p)),
    ]


def write_outputs(
    result: TrackResult,
    folder,
    plots: bool = True,
    cables: bool = True,
    force: bool = False,
    extra: list[tuple[str, Callable[[pathlib.Path], None]]] | None = None,
    progress=None,
) -> list[str]:
    """Writes trajectory.csv, joints.csv, cables.csv, summary.json and (with
    ``plots``) the pictures into ``folder``; returns the file names written.

    An existing folder that holds files not written by hyperarm is refused
    unless ``force`` (:class:`~hyperarm.OutputError`).
    """
    folder = pathlib.Path(folder)
    prepare_output_dir(folder, force)
    jobs: list[tuple[str, Callable[[pathlib.Path], None]]] = []

    def text_job(text_fn):
        return lambda p: write_text_atomic(p, text_fn())

    jobs.append(("trajectory.csv", text_job(lambda: csv_text(*result.trajectory_table()))))
    jobs.append(("joints.csv", text_job(lambda: csv_text(*result.joints_table()))))
    if cables:
        jobs.append(("cables.csv", text_job(lambda: csv_text(*result.cables_table()))))
    for key, (cols, data) in result.extra.get("tables", {}).items():
        jobs.append((key, text_job(lambda c=cols, d=data: csv_text(c, d, int_columns=0))))
    jobs.append(("summary.json", text_job(lambda: summary_text(result.summary()))))
    if plots:
        jobs.extend(_plot_jobs(result))
    jobs.extend(extra or [])
    return _stage(folder, jobs, progress)


def _stage(folder: pathlib.Path, jobs, progress=None) -> list[str]:
    try:
        staging = pathlib.Path(tempfile.mkdtemp(dir=folder, prefix=".staging-"))
    except OSError as e:
        raise OutputError(f"{folder}: cannot write the output folder ({e.strerror})") from e
    try:
        for name, job in jobs:
            job(staging / name)
            if progress is not None:
                progress.update()
        for name, _ in jobs:
            os.replace(staging / name, folder / name)
        sync_folder(folder)
    except OutputError:
        raise
    except OSError as e:
        raise OutputError(
            f"{folder}: cannot write {e.filename or 'the outputs'} ({e.strerror})"
        ) from e
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return [name for name, _ in jobs]
