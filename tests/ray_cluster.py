"""A real Ray cluster on this machine for the tests: a head and one worker
node, each started by ``ray start --block`` in its own session with its own
ports, temporary folder and object store, and torn down by the ids of the
processes it started.

Ray replaces a loopback node address by the machine's own address for the
nodes' records; the cluster is started with ``--node-ip-address 127.0.0.1``
and reached at ``127.0.0.1:PORT``. Ray's token authentication is on: the
nodes and the test process share a random token through ``RAY_AUTH_TOKEN``.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

#: Seconds to wait for the cluster to come up (two nodes on a loaded machine).
START_TIMEOUT = 120.0


def free_ports(n: int) -> list[int]:
    """``n`` ports free on the loopback address now."""
    socks = [socket.socket() for _ in range(n)]
    try:
        for s in socks:
            s.bind(("127.0.0.1", 0))
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


def _descendants(pid: int) -> list[int]:
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        try:
            tasks = os.listdir(f"/proc/{p}/task")
        except OSError:
            continue
        for t in tasks:
            try:
                with open(f"/proc/{p}/task/{t}/children") as f:
                    kids = [int(x) for x in f.read().split()]
            except OSError:
                continue
            out += kids
            todo += kids
    return out


def cmdline(pid: int) -> bytes:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read()
    except OSError:
        return b""


class Cluster:
    """``with Cluster() as c:`` a head and a worker node with one CPU each;
    ``c.address`` is ``127.0.0.1:PORT``."""

    def __init__(self, cpus_per_node: int = 1, token: str = "") -> None:
        self.cpus = cpus_per_node
        self.tmp = tempfile.mkdtemp(prefix="hyst", dir="/tmp")  # short: socket paths
        self.token = token or os.urandom(16).hex()
        self.port = free_ports(1)[0]
        self.address = f"127.0.0.1:{self.port}"
        self.procs: list[subprocess.Popen] = []

    def _node(self, head: bool) -> subprocess.Popen:
        p = free_ports(6)
        workers = ",".join(map(str, free_ports(10)))
        ray = os.path.join(os.path.dirname(sys.executable), "ray")
        args = [
            ray, "start", "--block", "--node-ip-address=127.0.0.1",
            f"--num-cpus={self.cpus}", "--disable-usage-stats",
            f"--node-manager-port={p[0]}", f"--object-manager-port={p[1]}",
            f"--worker-port-list={workers}", f"--metrics-export-port={p[2]}",
            f"--dashboard-agent-listen-port={p[3]}", f"--dashboard-agent-grpc-port={p[4]}",
            f"--runtime-env-agent-port={p[5]}", "--object-store-memory=80000000",
            f"--plasma-directory={self.tmp}",
        ]  # fmt: skip
        if head:
            args += ["--head", f"--port={self.port}", "--include-dashboard=false"]
            args.append(f"--temp-dir={self.tmp}")
        else:
            args.append(f"--address={self.address}")
        log = open(os.path.join(self.tmp, "head.log" if head else "worker.log"), "wb")
        env = {**os.environ, "RAY_AUTH_TOKEN": self.token}
        proc = subprocess.Popen(
            args, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True
        )
        log.close()
        self.procs.append(proc)
        return proc

    def _log(self) -> str:
        out = ""
        for name in ("head.log", "worker.log"):
            path = os.path.join(self.tmp, name)
            if os.path.exists(path):
                with open(path, errors="replace") as f:
                    out += f"--- {name}\n{f.read()[-3000:]}\n"
        return out

    def start(self, nodes: int = 2) -> Cluster:
        """Starts the head, waits for its port, then starts ``nodes - 1`` worker nodes."""
        head = self._node(True)
        deadline = time.monotonic() + START_TIMEOUT
        while True:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=1).close()
                break
            except OSError:
                if head.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError("the Ray head did not start\n" + self._log()) from None
                time.sleep(0.2)
        for _ in range(nodes - 1):
            self._node(False)
        return self

    def wait_for_nodes(self, ray, n: int = 2) -> None:
        """Waits until ``n`` nodes are alive (``ray`` connected to the cluster)."""
        deadline = time.monotonic() + START_TIMEOUT
        while sum(bool(x["Alive"]) for x in ray.nodes()) < n:
            if time.monotonic() > deadline or any(p.poll() is not None for p in self.procs):
                raise RuntimeError("the Ray worker node did not join\n" + self._log())
            time.sleep(0.2)

    def task_workers(self, name: str) -> list[int]:
        """Ids of the cluster's worker processes running a task ``name`` now."""
        tag = f"ray::{name}".encode()
        return [
            pid for p in self.procs for pid in _descendants(p.pid) if cmdline(pid).startswith(tag)
        ]

    def stop(self) -> None:
        """Stops the worker node, then the head (SIGTERM, then SIGKILL after a
        grace time), each by the ids of the processes its ``ray start`` started."""
        for proc in reversed(self.procs):
            pids = [proc.pid, *_descendants(proc.pid)]
            try:
                os.killpg(proc.pid, signal.SIGTERM)
            except OSError:
                pass
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
            for pid in pids:
                try:
                    os.kill(pid, signal.SIGKILL)
                except OSError:
                    pass
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except OSError:
                pass
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
        self.procs.clear()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def __enter__(self) -> Cluster:
        try:
            return self.start()
        except BaseException:
            self.stop()
            raise

    def __exit__(self, *exc) -> None:
        self.stop()
