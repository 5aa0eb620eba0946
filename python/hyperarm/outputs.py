"""Writing the outputs of a tracking run: CSV tables, summary.json, pictures.

The run is written as one unit by :func:`hyperarm._io.write_run`: in full
beside the output folder, then swapped in, so a failed or interrupted run
leaves the previous complete output (or nothing) and a clear error, never a
half-written file nor files of two runs. What the files hold is
:mod:`hyperarm.results`.
"""

from __future__ import annotations

from . import results
from ._io import Job, add_files, write_run, write_text_atomic
from .results import csv_text, summary_text
from .viz.plots import limit_events, plot_cables, plot_configurations, plot_errors

__all__ = ["write_outputs", "write_plots"]


def write_plots(result, folder, force: bool = False, force_name: str = "force=True") -> list[str]:
    """Writes errors.png, configurations.png and cables.png of ``result`` (a
    :class:`~hyperarm.TrackResult`) into ``folder``, beside what it holds (by
    the write policy of :func:`hyperarm._io.check_output`)."""
    return add_files(folder, _plot_jobs(result), force=force, force_name=force_name)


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
    force_name: str = "force=True",
) -> list[str]:
    """Writes trajectory.csv, joints.csv, cables.csv, summary.json and (with
    ``plots``) the pictures of ``result`` (a :class:`~hyperarm.TrackResult`)
    into ``folder``, then the files of ``extra``; returns the file names written.

    The folder then holds this run only, whole (:func:`hyperarm._io.write_run`).
    An existing folder that holds files not written by hyperarm is refused
    unless ``force``; ``force`` writes beside them and never replaces one
    (:class:`~hyperarm.OutputError`, naming ``force_name``). A result with a NaN or an
    infinity in its per-node arrays is refused before anything is written
    (:class:`~hyperarm.NonFiniteError` naming the entry).
    """
    results.check_finite(result)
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
    return write_run(folder, jobs, force=force, force_name=force_name, progress=progress)
