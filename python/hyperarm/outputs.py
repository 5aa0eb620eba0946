"""Writing the outputs of a tracking run: CSV tables, summary.json, pictures.

Every file is first written into a staging folder inside the output folder
(through :mod:`hyperarm._io`: flushed to disk) and then renamed into place, so
a failed run leaves the previous complete output (or nothing) and a clear
error, never a half-written file. What the files hold is
:mod:`hyperarm.results`.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import tempfile
from typing import Callable

from . import results
from ._io import prepare_output_dir, sync_folder, write_text_atomic
from .errors import OutputError
from .results import csv_text, summary_text
from .viz.plots import limit_events, plot_cables, plot_configurations, plot_errors

__all__ = ["write_outputs", "write_plots"]

#: A file to write: its name and the function that writes it to a given path.
Job = tuple[str, Callable[[pathlib.Path], None]]


def write_plots(result, folder) -> list[str]:
    """Writes errors.png, configurations.png and cables.png of ``result`` (a
    :class:`~hyperarm.TrackResult`) into ``folder``."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return _stage(folder, _plot_jobs(result))


def _plot_jobs(result) -> list[Job]:
    tol = result.options
    obstacles = result.extra.get("obstacles")
    return [
        (
            "errors.png",
            lambda p: plot_errors(
                result.t,
                result.pos_err,
                result.dir_err,
                p,
                tolerance_pos=tol["tol_pos"],
                tolerance_dir=tol["tol_dir"],
                paper=True,
                limit_events=limit_events(result.theta, result.arm.joint_limits),
            ),
        ),
        (
            "configurations.png",
            lambda p: plot_configurations(
                result.arm, result.theta, result.path.positions, p, obstacles=obstacles
            ),
        ),
        ("cables.png", lambda p: plot_cables(result.t, results.cables(result)["displacements"], p)),
    ]


def write_outputs(
    result,
    folder,
    plots: bool = True,
    cables: bool = True,
    force: bool = False,
    extra: list[Job] | None = None,
    progress=None,
) -> list[str]:
    """Writes trajectory.csv, joints.csv, cables.csv, summary.json and (with
    ``plots``) the pictures of ``result`` (a :class:`~hyperarm.TrackResult`)
    into ``folder``, then the files of ``extra``; returns the file names written.

    An existing folder that holds files not written by hyperarm is refused
    unless ``force`` (:class:`~hyperarm.OutputError`).
    """
    folder = pathlib.Path(folder)
    prepare_output_dir(folder, force)
    jobs: list[Job] = []

    def text_job(text_fn):
        return lambda p: write_text_atomic(p, text_fn())

    def table_job(name, table_fn, int_columns=1):
        units = results.UNITS.get(name)
        return text_job(lambda: csv_text(*table_fn(), int_columns=int_columns, units=units))

    jobs.append(
        ("trajectory.csv", table_job("trajectory.csv", lambda: results.trajectory_table(result)))
    )
    jobs.append(("joints.csv", table_job("joints.csv", lambda: results.joints_table(result))))
    if cables:
        jobs.append(("cables.csv", table_job("cables.csv", lambda: results.cables_table(result))))
    for key, table in result.extra.get("tables", {}).items():
        jobs.append((key, table_job(key, lambda t=table: t, int_columns=0)))
    jobs.append(("summary.json", text_job(lambda: summary_text(results.summary(result)))))
    if plots:
        jobs.extend(_plot_jobs(result))
    jobs.extend(extra or [])
    return _stage(folder, jobs, progress)


def _stage(folder: pathlib.Path, jobs, progress=None) -> list[str]:
    try:
        staging = pathlib.Path(tempfile.mkdtemp(dir=folder, prefix=".staging-"))
    except OSError as e:
        raise OutputError(f"{folder}: cannot write the output folder ({e.strerror})") from e
    if progress is not None:
        progress.total = len(jobs)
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
