"""Design studies on a real Ray cluster on this machine: a head and a worker
node started with ``ray start`` (tests/ray_cluster.py). The table must be
the local one row for row, also when a worker process is killed while it
runs a task."""

from __future__ import annotations

import os
import signal

import pytest
import ray

import hyperarm as ha
from hyperarm.study import report
from ray_cluster import Cluster
from study_common import grid


@pytest.fixture(scope="module")
def cluster():
    c = Cluster()
    os.environ["RAY_AUTH_TOKEN"] = c.token
    try:
        with c:
            ray.init(address=c.address, log_to_driver=False, configure_logging=False)
            try:
                c.wait_for_nodes(ray, 2)
                assert ray.cluster_resources()["CPU"] == 2
            finally:
                ray.shutdown()
            yield c
    finally:
        os.environ.pop("RAY_AUTH_TOKEN", None)


@pytest.fixture(scope="module")
def study():
    s = ha.study.parse_study(grid(104), source="grid.toml")
    assert len(s) >= 100
    return s


@pytest.fixture(scope="module")
def local(study):
    return study.run(workers=1)


def test_ray_table_equals_the_local_table(cluster, study, local, tmp_path):
    r = study.run(tmp_path / "o", backend="ray", address=cluster.address, plots=False)
    assert r.info["backend"] == "ray" and r.info["workers"] == 2
    assert len(r) == len(study) and r.failed == local.failed
    assert r.stable_rows() == local.stable_rows()
    assert (tmp_path / "o" / "results.csv").read_text().count("\n") == len(study) + 1


def test_a_killed_ray_worker_loses_no_design(cluster, study, local, monkeypatch):
    study.settings["chunk"] = 4
    real = report.StudyProgress.update
    killed: list[int] = []

    def kill_a_busy_worker(self, *a):
        real(self, *a)
        if not killed:
            busy = cluster.task_workers("evaluate_chunk")
            if busy:
                os.kill(busy[0], signal.SIGKILL)
                killed.append(busy[0])

    monkeypatch.setattr(report.StudyProgress, "update", kill_a_busy_worker)
    try:
        r = study.run(backend="ray", address=cluster.address)
    finally:
        study.settings.pop("chunk")
    assert killed, "no worker was busy when the first tasks came back"
    assert [x["design"] for x in r.rows] == list(range(len(study)))
    assert r.stable_rows() == local.stable_rows()


def test_a_study_stopped_locally_resumes_on_ray(cluster, study, local, tmp_path, monkeypatch):
    study.settings["chunk"] = 8
    real = report.StudyProgress.update
    calls = {"n": 0}

    def stop_after_three_tasks(self, *a):
        real(self, *a)
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(report.StudyProgress, "update", stop_after_three_tasks)
    try:
        with pytest.raises(KeyboardInterrupt):
            study.run(tmp_path / "o", workers=1, plots=False)
        monkeypatch.setattr(report.StudyProgress, "update", real)
        r = study.run(tmp_path / "o", backend="ray", address=cluster.address, plots=False)
    finally:
        study.settings.pop("chunk")
    assert r.info["resumed"] == 24
    assert r.stable_rows() == local.stable_rows()
