"""Measures what docs/studies.md reports about running studies: designs per
second on this machine with 1 and 2 local processes and with 1 and 2 Ray
workers (a real local cluster, as the tests start it), and the overhead of
one Ray task. ``python scripts/study_scaling.py [STUDY.toml]`` prints a
Markdown table; the default study is examples/studies/line.toml. Every
rate is the median of ``REPEATS`` whole runs, beside the 1-minute load
average of the machine when it was taken (the machine may be shared)."""

from __future__ import annotations

import os

# one thread per design everywhere, as in the backends' workers, so that one
# process and one worker compare with two
os.environ["RAYON_NUM_THREADS"] = "1"

import pathlib  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import ray  # noqa: E402

import hyperarm as ha  # noqa: E402
from hyperarm.study.metrics import evaluate_many  # noqa: E402
from hyperarm.study.store import Store  # noqa: E402
from ray_cluster import Cluster  # noqa: E402

ROWS: list = []
#: Whole runs of the study per rate; the median is reported.
REPEATS = 3


def rate(spec, **kw) -> float:
    """Designs per second: the median of REPEATS runs of the whole study."""
    rates = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        r = spec.run(**kw)
        assert r.failed == 0, [x["reason"] for x in r.rows if x["reason"]]
        rates.append(len(spec) / (time.perf_counter() - start))
    ROWS[:] = r.rows
    return statistics.median(rates)


def task_overhead(spec, n: int = 200) -> tuple[float, float]:
    """(latency of one empty task in turn, s; time per empty task with many in flight, s)."""
    f = ray.remote(num_cpus=1)(evaluate_many)
    ref = ray.put(spec)
    ray.get(f.remote(ref, []))
    lat = []
    for _ in range(50):
        t = time.perf_counter()
        ray.get(f.remote(ref, []))
        lat.append(time.perf_counter() - t)
    t = time.perf_counter()
    ray.get([f.remote(ref, []) for _ in range(n)])
    return statistics.median(lat), (time.perf_counter() - t) / n


def part_write_time(n: int = 50) -> float:
    """Seconds to keep one finished task of 8 designs on disk."""
    rows = ROWS[:8]
    with tempfile.TemporaryDirectory() as d:
        store = Store(pathlib.Path(d), "x", {})
        t = time.perf_counter()
        for _ in range(n):
            store.add(rows)
        return (time.perf_counter() - t) / n


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else ROOT / "examples" / "studies" / "line.toml"
    spec = ha.study.load(path)
    out = {"designs": len(spec), "local 1": rate(spec, workers=1)}
    out["median design time, 1 process (s)"] = statistics.median(r["time"] for r in ROWS)
    out["local 2"] = rate(spec, workers=2)
    out["median design time, 2 processes (s)"] = statistics.median(r["time"] for r in ROWS)
    out["part file write (s)"] = part_write_time()
    out["load average"] = os.getloadavg()[0]
    print("| what | value |\n|---|---|")
    for k, v in out.items():
        print(f"| {k} | {v:.4g} |", flush=True)
    token = os.urandom(16).hex()  # one token: Ray keeps the first it reads
    os.environ["RAY_AUTH_TOKEN"] = token
    for nodes in (1, 2):
        c = Cluster(token=token)
        try:
            c.start(nodes)
            ray.init(address=c.address, log_to_driver=False, configure_logging=False)
            c.wait_for_nodes(ray, nodes)
            lat, per = task_overhead(spec)
            ray.shutdown()
            r = {f"ray {nodes}": rate(spec, backend="ray", address=c.address)}
            r[f"ray {nodes} median design time (s)"] = statistics.median(x["time"] for x in ROWS)
            r[f"ray {nodes} load average"] = os.getloadavg()[0]
            r[f"ray {nodes} task latency (s)"] = lat
            r[f"ray {nodes} time per task in flight (s)"] = per
            for k, v in r.items():
                print(f"| {k} | {v:.4g} |", flush=True)
        finally:
            if ray.is_initialized():
                ray.shutdown()
            c.stop()


if __name__ == "__main__":
    main()
