"""Running a study: tasks to a backend, finished tasks to disk, then files.

The designs are cut into tasks and sent to a backend, each finished task is
kept on disk, and the table and its files are written at the end
(docs/studies.md).

Every design's row is recorded once: a task whose worker is lost is run
again (Ray first runs it again by itself), then each of its designs alone,
and a design that still cannot be run becomes a row with the reason; a
task's rows are recorded only when all of them are back.
"""

from __future__ import annotations

from collections import deque
from typing import Any, Optional, TextIO

from .._io import open_folder
from ..errors import InternalError
from .backends import chunk_size, make_backend
from .metrics import failed_row, reach_method
from .report import StudyProgress
from .store import Store
from .table import StudyResult

__all__ = ["run", "TASK_RETRIES"]

#: Times the runner sends a lost task again (a lost task of several designs is
#: sent again as one task per design).
TASK_RETRIES = 2
#: Tasks in flight per worker slot: enough that no worker waits for the next.
IN_FLIGHT_PER_SLOT = 2


def _fingerprint(spec) -> tuple[str, Optional[str]]:
    """The study's fingerprint and the reach method its table depends on."""
    reach = None
    if spec.targets or spec.region is not None:
        reach = reach_method().name
    fp = spec.fingerprint()
    return (f"{fp}-{reach}" if reach else fp), reach


def run(
    spec,
    out=None,
    *,
    backend: str = "local",
    address: Optional[str] = None,
    workers: Optional[int] = None,
    force: bool = False,
    restart: bool = False,
    progress: Optional[bool] = None,
    stream: Optional[TextIO] = None,
    plots: bool = True,
) -> StudyResult:
    """Runs every design of ``spec`` not finished yet and returns the table.

    ``out``: the output folder (finished designs are kept there as they come
    back, and a run in a folder holding the same study resumes it); ``backend``
    ``"local"`` (``workers`` processes, default one per core) or ``"ray"``
    (``address``: ``HOST:PORT``, ``auto``, or None to start Ray here);
    ``force`` writes into a folder hyperarm did not make; ``restart`` drops
    the finished designs of another study in ``out``; ``progress`` shows the
    progress on ``stream`` (default standard error; None: when there is a
    terminal or a folder). The backend is connected before any work is sent
    or any file written: an unreachable address raises
    :class:`~hyperarm.ClusterError`.
    """
    fingerprint, reach = _fingerprint(spec)
    be = make_backend(backend, address, workers)
    try:
        store, done = None, {}
        if out is not None:
            folder = open_folder(out, force=force)
            about = {**spec.describe(), "reach_method": reach}
            store = Store(folder, fingerprint, about, restart=restart)
            done = store.load()
        todo = [d for d in spec.designs() if d.index not in done]
        show = (out is not None) if progress is None else progress
        rep = StudyProgress(len(spec), len(done), stream=stream, enabled=show)
        rows = dict(done)
        try:
            _drive(be, spec, todo, rows, store, rep)
        finally:
            rep.close()
        info = {**be.describe(), "reach_method": reach, "resumed": len(done)}
    finally:
        be.close()
    result = StudyResult(
        spec.columns, [rows[i] for i in sorted(rows)], spec.parameters, spec.metrics, info
    )
    if out is not None:
        from .outputs import write_outputs

        write_outputs(result, spec, folder, plots=plots)
    return result


def _drive(be, spec, todo: list, rows: dict, store, rep: StudyProgress) -> None:
    """Sends the designs ``todo`` in tasks and records the rows as tasks finish."""
    size = chunk_size(len(todo), be.slots, spec.settings.get("chunk"))
    queue = deque((todo[i : i + size], 0) for i in range(0, len(todo), size))
    pending: dict[Any, tuple[list, int]] = {}
    window = IN_FLIGHT_PER_SLOT * be.slots
    failed = sum(r["status"] != "ok" for r in rows.values())
    if queue:
        be.start(spec)
    while queue or pending:
        while queue and len(pending) < window:
            designs, attempt = queue.popleft()
            pending[be.submit(designs)] = (designs, attempt)
        for token, got in be.poll(set(pending)):
            designs, attempt = pending.pop(token)
            if isinstance(got, BaseException):
                be.recover()
                if attempt < TASK_RETRIES:
                    split = [[d] for d in designs] if len(designs) > 1 else [designs]
                    queue.extend((s, attempt + 1) for s in split)
                    continue
                reason = f"lost: the task failed {attempt + 1} times ({type(got).__name__})"
                got = [failed_row(spec, d, reason) for d in designs]
            _record(designs, got, rows)
            failed += sum(r["status"] != "ok" for r in got)
            if store is not None:
                store.add(got)
            rep.update(len(rows), min(len(pending), be.slots), failed)


def _record(designs: list, got: list, rows: dict) -> None:
    """Adds one task's rows, each design exactly once."""
    if [r["design"] for r in got] != [d.index for d in designs]:
        raise InternalError("a task returned rows for other designs than it was given")
    for r in got:
        if r["design"] in rows:
            raise InternalError(f"design {r['design']} was recorded twice")
        rows[r["design"]] = r
