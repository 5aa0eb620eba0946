"""Where a study's designs run (docs/studies.md#where-it-runs).

A backend runs tasks, each a chunk of designs, and hands back each task's
rows once:

- :class:`LocalBackend`: this machine, one process per core (no dependency
  beyond hyperarm), or in this process for one worker;
- :class:`RayBackend`: a Ray cluster (``pip install hyperarm[ray]``); a task
  whose worker is lost is run again by Ray.

Both evaluate a design with the same function and the design's own seed,
so the table does not depend on the backend, the number of workers or how
the designs are grouped into tasks.
"""

from __future__ import annotations

import contextlib
import math
import os
import socket
import sys
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any, Optional

from ..errors import ClusterError, InvalidParameterError
from .metrics import evaluate_many

__all__ = ["LocalBackend", "RayBackend", "make_backend", "chunk_size", "BACKENDS"]

BACKENDS = ("local", "ray")
#: Most designs in one task: enough to make a task's overhead small against
#: its work (docs/studies.md#the-arithmetic), few enough to balance the load.
MAX_CHUNK = 64
#: Tasks per worker slot a study is cut into, at least, to balance the load.
TASKS_PER_SLOT = 4
#: Times Ray runs a task again when its worker dies.
RAY_TASK_RETRIES = 3
#: Seconds to wait for a Ray head's port to answer.
CONNECT_TIMEOUT = 5.0


def chunk_size(designs: int, slots: int, fixed: Optional[int] = None) -> int:
    """Designs per task: ``fixed`` when given, else enough tasks for
    :data:`TASKS_PER_SLOT` per slot, at most :data:`MAX_CHUNK` designs each."""
    if fixed:
        return int(fixed)
    return max(1, min(MAX_CHUNK, math.ceil(designs / (max(slots, 1) * TASKS_PER_SLOT))))


_SPEC: Any = None


def _one_thread() -> None:
    """Keeps the core's batch functions (inverse kinematics, the workspace
    map) on one thread in a worker process: the backend already runs one
    design per core."""
    os.environ.setdefault("RAYON_NUM_THREADS", "1")


def _init_worker(spec: Any) -> None:
    global _SPEC
    _one_thread()
    _SPEC = spec


def evaluate_chunk(spec: Any, designs: list) -> list:
    """One Ray task: the rows of ``designs``."""
    _one_thread()
    return evaluate_many(spec, designs)


def _run_local(designs: list) -> list:
    return evaluate_many(_SPEC, designs)


@contextlib.contextmanager
def _main_hidden():
    """Starts worker processes that do not import the caller's main module.

    A spawned process imports the parent's ``__main__`` (its file, or its
    module for ``python -m``) before it runs anything: code typed at a prompt
    or piped in has no file to import, and a script without an
    ``if __name__ == "__main__"`` guard would run its study again in every
    worker. The workers need hyperarm only (the study is plain data), so the
    main module's ``__file__`` and ``__spec__`` are out of sight while they start.
    """
    main = sys.modules.get("__main__")
    saved = {k: main.__dict__[k] for k in ("__file__", "__spec__") if main and k in main.__dict__}
    try:
        if main is not None:
            main.__dict__.pop("__file__", None)
            if "__spec__" in saved:
                main.__spec__ = None
        yield
    finally:
        if main is not None:
            main.__dict__.update(saved)


class LocalBackend:
    """Designs on this machine: ``workers`` processes (default: one per core)."""

    name = "local"

    def __init__(self, workers: Optional[int] = None) -> None:
        if workers is not None and (
            isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
        ):
            raise InvalidParameterError(f"workers must be an integer >= 1, got {workers!r}")
        self.slots = workers or os.cpu_count() or 1
        self._pool: Optional[ProcessPoolExecutor] = None
        self._inline: list = []
        self._spec = None

    def start(self, spec: Any) -> None:
        self._spec = spec
        if self.slots > 1:
            import multiprocessing

            # spawn, not fork: the core's thread pool does not survive a fork
            ctx = multiprocessing.get_context("spawn")
            self._pool = ProcessPoolExecutor(
                self.slots, mp_context=ctx, initializer=_init_worker, initargs=(spec,)
            )

    def submit(self, designs: list) -> Any:
        if self._pool is None:
            token = object()
            self._inline.append((token, designs))
            return token
        with _main_hidden():  # the first submit starts the worker processes
            return self._pool.submit(_run_local, designs)

    def poll(self, pending: set) -> list[tuple[Any, Any]]:
        """At least one finished task of ``pending``: (token, rows or exception)."""
        if self._pool is None:
            token, designs = self._inline.pop(0)
            return [(token, evaluate_many(self._spec, designs))]
        done, _ = wait(pending, return_when=FIRST_COMPLETED)
        out = []
        for f in done:
            exc = f.exception()
            out.append((f, exc if exc is not None else f.result()))
        return out

    def recover(self) -> None:
        """Replaces a pool broken by a lost worker process."""
        if self._pool is not None and getattr(self._pool, "_broken", False):
            self._pool.shutdown(wait=False, cancel_futures=True)
            self.start(self._spec)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "workers": self.slots}


def parse_address(address: Optional[str]) -> Optional[tuple[str, int]]:
    """``HOST:PORT`` as (host, port); None for ``auto`` or no address."""
    if address is None or address == "auto":
        return None
    if not isinstance(address, str) or ":" not in address:
        raise ClusterError(f"address must be HOST:PORT or auto, got {address!r}")
    host, _, port = address.rpartition(":")
    host = host.strip("[]")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ClusterError(f"address must be HOST:PORT (port 1..65535) or auto, got {address!r}")
    return host, int(port)


def probe(address: str, host: str, port: int, timeout: float = CONNECT_TIMEOUT) -> None:
    """Raises :class:`ClusterError` when nothing answers at host:port."""
    try:
        with socket.create_connection((host, port), timeout=timeout):
            pass
    except OSError as e:
        why = e.strerror or type(e).__name__
        if isinstance(e, socket.timeout):
            why = f"no answer within {timeout:g} s"
        raise ClusterError(f"address {address}: no Ray cluster answers there ({why})") from e


class RayBackend:
    """Designs on a Ray cluster at ``address`` (``HOST:PORT`` of its head,
    ``auto`` for the cluster this machine belongs to, None to start Ray here)."""

    name = "ray"

    def __init__(self, address: Optional[str] = None) -> None:
        hp = parse_address(address)
        try:
            import ray
        except ImportError as e:
            raise ClusterError("the ray backend needs Ray: pip install 'hyperarm[ray]'") from e
        if hp is not None:
            probe(address, *hp)
        self.address = address
        self._ray = ray
        self._owned = not ray.is_initialized()
        if self._owned:
            try:
                ray.init(address=address, log_to_driver=False, configure_logging=False)
            except (ConnectionError, RuntimeError, ValueError) as e:
                first = str(e).splitlines()[0] if str(e) else type(e).__name__
                shown = address or "a new local Ray instance"
                raise ClusterError(f"address {shown}: cannot connect to Ray: {first}") from e
        self.slots = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._remote = None
        self._spec_ref = None

    def start(self, spec: Any) -> None:
        ray = self._ray
        self._spec_ref = ray.put(spec)
        self._remote = ray.remote(num_cpus=1, max_retries=RAY_TASK_RETRIES)(evaluate_chunk)

    def submit(self, designs: list) -> Any:
        return self._remote.remote(self._spec_ref, designs)

    def poll(self, pending: set) -> list[tuple[Any, Any]]:
        ray = self._ray
        done, _ = ray.wait(list(pending), num_returns=1)
        out = []
        for ref in done:
            try:
                out.append((ref, ray.get(ref)))
            except ray.exceptions.RayError as e:  # the task was lost beyond Ray's retries
                out.append((ref, e))
        return out

    def recover(self) -> None:
        pass

    def close(self) -> None:
        if self._owned and self._ray.is_initialized():
            self._ray.shutdown()

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "address": self.address, "workers": self.slots}


def make_backend(name: str, address: Optional[str] = None, workers: Optional[int] = None):
    """The backend ``name`` (``"local"`` or ``"ray"``), connected and ready.
    Raises :class:`ClusterError` when the Ray address cannot be reached."""
    if name not in BACKENDS:
        raise InvalidParameterError(f"backend must be one of {list(BACKENDS)}, got {name!r}")
    if name == "local":
        if address is not None:
            raise InvalidParameterError("address applies to backend = 'ray' only")
        return LocalBackend(workers)
    if workers is not None:
        raise InvalidParameterError("workers applies to backend = 'local' only (Ray has its own)")
    return RayBackend(address)
