"""Design studies: the study file, the runner on this machine, resume, the
table, the best designs, the Pareto front, the pictures and the command."""

from __future__ import annotations

import csv
import io
import json
import os
import re
import signal
import textwrap

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import study as hs
from hyperarm.cli import main
from hyperarm.study import reach_api, report, runner
from hyperarm.study.table import pareto_front
from study_common import SMALL, grid

ROOT = __import__("pathlib").Path(__file__).resolve().parent.parent


def _spec(text=SMALL):
    return hs.parse_study(text, source="s.toml")


def test_design_space_grid_and_columns():
    s = _spec()
    assert len(s) == 12
    assert s.parameters == ["segments", "subsegments", "arm_length", "joint_limit_deg"]
    designs = s.designs()
    assert [d.index for d in designs] == list(range(12))
    assert {d.params["joint_limit_deg"] for d in designs} == {10.0, 15.0, 20.0}
    assert len({d.seed for d in designs}) == 12
    assert [d.seed for d in designs] == [d.seed for d in _spec().designs()]
    for m in ("path_reached", "max_error", "targets_reached", "dexterity", "time"):
        assert m in s.columns
    assert "min_clearance" not in s.columns  # no obstacles


def test_example_study_file_parses():
    s = hs.load(ROOT / "examples" / "studies" / "line.toml")
    assert len(s) == 3 * 3 * 2 * 2
    arm = ha.Arm(**s.designs()[0].arm_kwargs(s.arm))
    assert np.isclose(sum(arm.link_lengths) * arm.subsegments[0], 2.4)


def test_random_sampling_is_deterministic_and_within_ranges():
    text = SMALL.replace("[study]", "[study]\nsampling = 'random'\nsamples = 30\nseed = 7").replace(
        ", count = 3}", "}"
    )
    a, b = _spec(text).designs(), _spec(text).designs()
    assert len(a) == 30 and a == b
    lims = [d.params["joint_limit_deg"] for d in a]
    assert min(lims) >= 10 and max(lims) <= 20 and len(set(lims)) == 30
    other = _spec(text.replace("seed = 7", "seed = 8")).designs()
    assert [d.params for d in other] != [d.params for d in a]


def test_link_lengths_per_segment_and_routing_radius():
    text = SMALL.replace(
        "segments = [2, 3]\n",
        "segments = 2\nlink_length = [[0.1, 0.12], [0.08, 0.1]]\nrouting_radius = [0.01, 0.02]\n",
        1,
    ).replace("arm_length = 0.6\n", "")
    s = _spec(text)
    d = s.designs()[-1]
    arm = ha.Arm(**d.arm_kwargs(s.arm))
    assert arm.link_lengths == [0.08, 0.1]
    assert np.allclose(arm.cable_routing["hole_radius"], 0.02)


BAD = [
    ("[design]\n", "design is empty"),
    ("[design]\nsegments = []\n", "design.segments is empty"),
    ("[design]\nsegments = 0\n", "design.segments must be in 1..", "got 0"),
    ("[design]\nsegments = [2, 0]\n", "design.segments must be in 1..", "got 0"),
    ("[design]\nlink_length = -0.1\n", "design.link_length must be finite and > 0 m, got -0.1"),
    ("[design]\narm_length = [1.0, -2]\n", "design.arm_length must be finite and > 0 m, got -2"),
    ("[design]\njoint_limit_deg = 90\n", "design.joint_limit_deg must be in (0, 90) deg, got 90"),
    ("[design]\njoint_limit_deg = 0.0\n", "design.joint_limit_deg must be in (0, 90) deg, got 0"),
    ("[design]\njoint_limit_deg = {min = 5, max = 95, count = 3}\n", "(0, 90) deg, got 95"),
    ("[design]\nsegments = {min = 5, max = 3, step = 1}\n", "design.segments.min must be <="),
    ("[design]\nsegments = {min = 2, max = 3, count = 2}\n", "design.segments.count"),
    ("[design]\nrouting_radius = 0\n", "design.routing_radius must be finite and > 0 m, got 0"),
    ("[design]\nlegs = 3\n", "design.legs is not a design parameter"),
    ("[design]\nsegments = 2\nlink_length = [[0.1, 0.1, 0.1]]\n", "has 3 values but"),
    ("[design]\nsegments = 2\n[arm]\nsegments = 3\n", "arm.segments belongs in [design]"),
    ("[design]\nsegments = 2\n[study]\nbest = 'speed'\n", "study.best must be one of"),
    ("[design]\nsegments = 2\n[study]\nseed = -1\n", "study.seed must be an integer >= 0, got -1"),
    ("[design]\nsegments = 2\n[region]\nmin = [0, 0, 0]\nmax = [1, 1, 0]\n", "region.min[2]"),
    ("[design]\nsegments = 2\n[foo]\n", "foo is not a known table"),
]


@pytest.mark.parametrize("case", BAD, ids=[c[1] for c in BAD])
def test_bad_study_files_name_the_key_and_value(case):
    text, *parts = case
    if "[region]" not in text and "[path]" not in text:
        text += "[[target]]\nposition = [0.0, 0.0, 0.5]\n"
    with pytest.raises(ha.ConfigError) as e:
        _spec(text)
    msg = str(e.value)
    assert msg.startswith("s.toml: "), msg
    for p in parts:
        assert p in msg, msg


def test_a_task_it_cannot_evaluate_is_refused():
    with pytest.raises(ha.ConfigError, match="nothing to evaluate"):
        _spec("[design]\nsegments = [2, 3]\n")
    obstacle = "[[obstacle]]\nshape = 'sphere'\ncenter = [0, 0, 1]\nradius = 0.1\n"
    with pytest.raises(ha.ConfigError, match=r"obstacle needs a \[path\]"):
        _spec("[design]\nsegments = 2\n[[target]]\nposition = [0, 0, 1]\n" + obstacle)
    with pytest.raises(ha.ConfigError, match="study.pareto.* is not measured by this task"):
        _spec(SMALL.replace("[study]", "[study]\npareto = ['min_clearance', 'max_error']"))
    with pytest.raises(ha.ConfigError, match="solver"):
        _spec(SMALL.replace("node_time = 0.1", "node_time = 0.1\nmethod = 'magic'"))


def test_api_and_file_give_the_same_study():
    s = ha.study(
        design={"segments": [2, 3], "subsegments": [2, 3], "joint_limit_deg": [10.0, 20.0]},
        path=ha.paths.line([0.08, -0.05, 0.5], [0.08, 0.05, 0.5], 5, direction=[0, 0, 1]),
        targets=[([0.05, 0.0, 0.55], [0.0, 0.0, 1.0])],
        solver={"node_time": 0.02},
        workspace_samples=500,
    )
    assert len(s) == 8 and s.settings["workspace_samples"] == 500
    with pytest.raises(ha.ConfigError, match="design.segments must be in 1.., got 0|got 0"):
        ha.study(design={"segments": 0}, targets=[([0, 0, 1], None)])


def test_local_table_is_the_same_for_any_workers_and_chunks():
    s = _spec()
    one = s.run(workers=1)
    assert len(one) == 12 and one.failed == 0, [r["reason"] for r in one.rows]
    assert [r["design"] for r in one.rows] == list(range(12))
    two = s.run(workers=2)
    s.settings["chunk"] = 1
    chunked = s.run(workers=2)
    assert one.stable_rows() == two.stable_rows() == chunked.stable_rows()
    for r in one.rows:
        assert 0 <= r["path_reached"] <= 1 and 0 <= r["targets_reached"] <= 1
        assert r["max_error"] >= 0 and r["max_joint_speed"] >= 0 and r["max_cable_speed"] >= 0
        assert 0 <= r["region_coverage"] <= 1 and 0 <= r["dexterity"] <= 1
        assert r["time"] > 0


def test_metrics_tell_the_designs_apart():
    r = _spec().run(workers=1)
    by = {(x["segments"], x["subsegments"], x["joint_limit_deg"]): x for x in r.rows}
    assert by[(3, 3, 20.0)]["path_reached"] == 1.0 and by[(3, 3, 20.0)]["max_error"] < 1e-5
    assert all(by[(2, n, lim)]["path_reached"] < 1 for n in (2, 3) for lim in (10.0, 15.0, 20.0))
    assert by[(3, 3, 20.0)]["targets_reached"] > by[(2, 2, 10.0)]["targets_reached"]
    assert r.best("max_error", 1)[0]["segments"] == 3


def test_metrics_agree_with_a_direct_run():
    s = _spec()
    row = s.run(workers=1).rows[5]
    d = s.designs()[5]
    arm = ha.Arm(**d.arm_kwargs(s.arm))
    r = ha.track(arm, s.path, **s.track)
    assert row["max_error"] == r.max_pos_err
    assert row["path_reached"] == float(np.mean(r.reached))
    # the speeds are those of the planned motion's path phase, as a
    # controller sampling it at the study's rate sees them
    assert s.settings["motion_rate"] == 100.0
    m = r.motion(rate=100.0)
    on_path = m.phase == 1
    assert row["max_joint_speed"] == float(np.abs(m.theta_dot[on_path]).max())
    assert row["max_cable_speed"] == float(np.abs(m.cable_speeds[on_path]).max())
    # not the finite differences of the node angles
    fd = float(np.abs(np.gradient(r.theta, r.node_time, axis=0)).max())
    assert row["max_joint_speed"] != fd


@pytest.mark.parametrize(
    ("value", "needle"),
    [
        ("0.0", "study.motion_rate must be finite and > 0 Hz, got 0"),
        ("1e9", "study.motion_rate must be <= 1e6 Hz, got 1000000000"),
        ("'fast'", "study.motion_rate must be a number (Hz), got 'fast'"),
    ],
)
def test_a_bad_motion_rate_is_refused_before_any_design_runs(value, needle):
    with pytest.raises(ha.ConfigError, match=re.escape(needle)):
        _spec(
            SMALL.replace(
                "workspace_samples = 500", f"workspace_samples = 500\nmotion_rate = {value}"
            )
        )


def test_a_failing_design_is_a_row_with_its_reason():
    s = _spec(SMALL.replace("node_time = 0.1", "node_time = 0.1\ntime_limit = 1e-9"))
    r = s.run(workers=1)
    assert len(r) == 12 and r.failed == 12
    for row in r.rows:
        assert row["status"] == "failed" and row["reason"].startswith("TimeLimitError: ")
        assert row["max_error"] is None and row["segments"] in (2, 3)


def test_region_metrics_are_bounded_and_respond_to_the_region():
    s = _spec()
    rows = s.run(workers=1).rows
    far = SMALL.replace("min = [-0.4, -0.4, 0.0]", "min = [5.0, 5.0, 5.0]").replace(
        "max = [0.4, 0.4, 0.9]", "max = [6.0, 6.0, 6.0]"
    )
    far_rows = _spec(far).run(workers=1).rows
    assert all(r["region_coverage"] == 0 and r["workspace_volume"] == 0 for r in far_rows)
    assert all(r["workspace_volume"] > 0 for r in rows)
    assert all(r["workspace_volume"] <= 0.8 * 0.8 * 0.9 + 1e-12 for r in rows)
    # more joints with wider limits cover more of the box
    by = {(r["segments"], r["subsegments"], r["joint_limit_deg"]): r for r in rows}
    assert by[(3, 3, 20.0)]["region_coverage"] > by[(2, 2, 10.0)]["region_coverage"]


def test_reach_metrics_are_those_of_ik_and_the_workspace_map():
    s = _spec()
    rows = s.run(workers=1).rows
    cells, volume = reach_api.region_cells(s.region)
    for d, row in zip(s.designs()[::5], rows[::5]):
        arm = ha.Arm(**d.arm_kwargs(s.arm))
        (p0, d0), (p1, _) = s.targets
        ok = [ha.ik(arm, p0, d0).ok, ha.ik(arm, p1).ok]
        assert row["targets_reached"] == np.mean(ok)
        w = ha.workspace(
            arm, s.region["resolution"], samples=s.settings["workspace_samples"], seed=d.seed
        )
        inside = np.asarray(w.contains(cells), dtype=bool)
        assert row["region_coverage"] == np.mean(inside)
        assert row["workspace_volume"] == np.count_nonzero(inside) * volume
        assert row["dexterity"] == np.mean(w.dexterity(cells[inside]))


def test_pareto_front_matches_brute_force(rng):
    a, b = rng.random(200), rng.random(200)
    a[3] = np.nan
    front = set(pareto_front(a, b, ("min", "max")).tolist())
    for i in range(200):
        if not np.isfinite(a[i]):
            assert i not in front
            continue
        dominated = any(
            a[j] <= a[i] and b[j] >= b[i] and (a[j] < a[i] or b[j] > b[i])
            for j in range(200)
            if np.isfinite(a[j])
        )
        assert (i in front) == (not dominated), i


def test_best_sorts_by_the_metric_and_leaves_failures_out():
    r = _spec().run(workers=1)
    best = r.best("max_error", 5)
    errs = [b["max_error"] for b in best]
    assert errs == sorted(errs) and errs[0] == np.nanmin(r.column("max_error"))
    most = r.best("region_coverage", 3)
    assert most[0]["region_coverage"] == np.nanmax(r.column("region_coverage"))
    with pytest.raises(ha.InvalidParameterError, match="metric must be one of"):
        r.best("min_clearance")


def _csv(path):
    return list(csv.DictReader(io.StringIO(path.read_text())))


def test_outputs_table_best_pareto_pictures(tmp_path):
    from PIL import Image

    s = _spec()
    r = s.run(tmp_path / "out")
    out = tmp_path / "out"
    rows = _csv(out / "results.csv")
    assert len(rows) == 12 and list(rows[0]) == s.columns
    assert [float(x["max_error"]) for x in rows] == list(r.column("max_error"))
    best = _csv(out / "best.csv")
    assert best[0]["design"] == str(r.best(s.settings["best"], 1)[0]["design"])
    a, b = s.settings["pareto"]
    assert [x["design"] for x in _csv(out / "pareto.csv")] == [
        str(x["design"]) for x in r.pareto(a, b)
    ]
    pics = sorted(p.name for p in (out / "pictures").iterdir())
    varied = [p for p in s.parameters if len(s.axes[p]) > 1]  # not arm_length: one value
    assert varied == ["segments", "subsegments", "joint_limit_deg"]
    assert pics == sorted([f"metrics_vs_{p}.png" for p in varied] + [f"pareto_{a}_{b}.png"])
    for p in pics:
        with Image.open(out / "pictures" / p) as im:
            assert im.size[0] > 300 and im.getextrema() != ((255, 255),) * len(im.getbands())
    summary = json.loads((out / "summary.json").read_text())
    assert summary["designs"] == 12 and summary["failed"] == 0
    try:
        import pyarrow.parquet as pq
    except ImportError:
        assert not (out / "results.parquet").exists()
    else:
        t = pq.read_table(out / "results.parquet")
        assert t.num_rows == 12 and t.column_names == s.columns


def test_interrupted_study_resumes_and_counts_no_design_twice(tmp_path, monkeypatch):
    s = _spec()
    s.settings["chunk"] = 2
    whole = s.run(workers=1)
    calls = {"n": 0}
    real = report.StudyProgress.update

    def interrupt(self, *a):
        real(self, *a)
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(report.StudyProgress, "update", interrupt)
    with pytest.raises(KeyboardInterrupt):
        s.run(tmp_path / "o", workers=1)
    parts = sorted((tmp_path / "o" / "designs").iterdir())
    assert len(parts) == 3 and not (tmp_path / "o" / "results.csv").exists()
    monkeypatch.setattr(report.StudyProgress, "update", real)
    again = s.run(tmp_path / "o", workers=1)
    assert again.info["resumed"] == 6
    assert again.stable_rows() == whole.stable_rows()
    # a third run has nothing left to do and gives the same table
    third = s.run(tmp_path / "o", workers=1)
    assert third.info["resumed"] == 12 and third.rows == again.rows


def test_another_study_in_the_folder_is_refused_unless_restart(tmp_path):
    _spec().run(tmp_path / "o", workers=1, plots=False)
    other = _spec(SMALL.replace("count = 3", "count = 2"))
    with pytest.raises(ha.OutputError, match="holds another study"):
        other.run(tmp_path / "o", workers=1)
    r = other.run(tmp_path / "o", workers=1, restart=True, plots=False)
    assert len(r) == 8 and r.info["resumed"] == 0
    assert len(_csv(tmp_path / "o" / "results.csv")) == 8


def test_a_foreign_folder_is_refused_without_force(tmp_path):
    (tmp_path / "mine.txt").write_text("keep")
    with pytest.raises(ha.OutputError, match="force=True"):
        _spec().run(tmp_path, workers=1)
    _spec().run(tmp_path, workers=1, force=True, plots=False)
    assert (tmp_path / "mine.txt").read_text() == "keep"


def _children(pid):
    out = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            out += [int(x) for x in f.read().split()]
    return out


def test_a_lost_local_worker_loses_no_design(monkeypatch):
    s = hs.parse_study(grid(48), source="g.toml")
    s.settings["chunk"] = 2
    whole = s.run(workers=1)
    real = report.StudyProgress.update
    killed = []

    def kill_one(self, *a):
        real(self, *a)
        if not killed:
            kids = [p for p in _children(os.getpid()) if _is_python(p)]
            if kids:
                os.kill(kids[-1], signal.SIGKILL)
                killed.append(kids[-1])

    monkeypatch.setattr(report.StudyProgress, "update", kill_one)
    r = s.run(workers=2)
    assert killed
    assert r.stable_rows() == whole.stable_rows()
    assert [x["design"] for x in r.rows] == list(range(len(s)))


def _is_python(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return b"multiprocessing" in f.read()
    except OSError:
        return False


def test_progress_on_a_terminal_and_in_a_log():
    buf = io.StringIO()
    p = report.StudyProgress(10, 2, stream=buf, terminal=False, interval=0.0)
    p.update(5, 2, 1)
    p.close()
    lines = buf.getvalue().strip().splitlines()
    assert lines[0].startswith("study: 5/10 done, running 2, failed 1, ")
    assert "designs/s" in lines[0] and lines[0].endswith("left")
    tty = io.StringIO()
    p = report.StudyProgress(10, 0, stream=tty, terminal=True)
    p.update(10, 0, 0)
    p.close()
    assert "10/10" in tty.getvalue() and "failed 0" in tty.getvalue()
    quiet = io.StringIO()
    p = report.StudyProgress(10, 0, stream=quiet, terminal=False, interval=3600)
    p.update(3, 1, 0)
    assert quiet.getvalue() == ""
    assert report.duration(3725) == "1h02m" and report.duration(65) == "1m05s"


def test_command_line(tmp_path, capsys, monkeypatch):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SMALL)
    monkeypatch.setattr(report, "LOG_INTERVAL", 0.0)
    monkeypatch.setattr(report.StudyProgress.__init__, "__defaults__", (0, None, None, 0.0, True))
    rc = main(["study", "--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "1"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert "12 designs, 0 failed" in out
    assert "study: 12/12 done" in err  # a line per interval when not on a terminal
    assert (tmp_path / "o" / "results.csv").exists()


def test_command_line_errors_are_one_line(tmp_path, capsys):
    cfg = tmp_path / "s.toml"
    cfg.write_text("[design]\nsegments = 0\n[[target]]\nposition = [0, 0, 1]\n")
    assert main(["study", "--config", str(cfg), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "design.segments must be in 1.." in err[0] and "got 0" in err[0]
    assert not (tmp_path / "o").exists()
    cfg.write_text(SMALL)
    rc = main(["study", "--config", str(cfg), "--out", str(tmp_path / "o"), "--address", "auto"])
    assert rc == 2
    assert "--address applies to --backend ray only" in capsys.readouterr().err


def test_unreachable_ray_address_is_refused_before_any_work(tmp_path, capsys):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SMALL)
    out = tmp_path / "o"
    for address, text in (
        ("127.0.0.1:1", "address 127.0.0.1:1: no Ray cluster answers there"),
        ("nohost", "address must be HOST:PORT"),
        ("127.0.0.1:99999", "address must be HOST:PORT (port 1..65535)"),
    ):
        argv = ["study", "--config", str(cfg), "--out", str(out), "--backend", "ray"]
        rc = main([*argv, "--address", address])
        err = capsys.readouterr().err
        assert rc == 2, err
        assert text in err and len(err.strip().splitlines()) == 1, err
        assert not out.exists()
    with pytest.raises(ha.ClusterError):
        _spec().run(backend="ray", address="127.0.0.1:1")


def test_runner_records_each_design_once():
    s = _spec()
    d = s.designs()[:2]
    rows: dict = {}
    runner._record(d, [{"design": 0}, {"design": 1}], rows)
    with pytest.raises(ha.InternalError, match="recorded twice"):
        runner._record(d[:1], [{"design": 0}], rows)
    with pytest.raises(ha.InternalError, match="other designs"):
        runner._record(d, [{"design": 1}, {"design": 0}], {})


def test_study_doc_example_file_is_documented():
    doc = (ROOT / "docs" / "studies.md").read_text()
    assert "examples/studies/line.toml" in doc
    for key in ("segments", "subsegments", "link_length", "arm_length", "joint_limit_deg"):
        assert f"`{key}`" in doc
    assert textwrap.dedent("hyperarm study --config") in doc


def test_fingerprint_ignores_what_changes_no_row():
    base = _spec().fingerprint()
    same = _spec(SMALL.replace("[study]", "[study]\nchunk = 3\nbest = 'dexterity'\nbest_count = 2"))
    assert same.fingerprint() == base
    assert _spec(SMALL.replace("[study]", "[study]\nseed = 3")).fingerprint() != base
    assert _spec(SMALL.replace("nodes = 5", "nodes = 6")).fingerprint() != base


@pytest.mark.parametrize("how", ["script without a main guard", "code piped in"])
def test_worker_processes_do_not_run_the_callers_main_module(how, tmp_path):
    import subprocess
    import sys

    code = textwrap.dedent(
        f"""
        import sys
        sys.path.insert(0, {str(ROOT / "tests")!r})
        from study_common import grid
        import hyperarm as ha
        r = ha.study.parse_study(grid(8)).run(workers=2)
        print("rows", len(r), "failed", r.failed)
        """
    )
    if how.startswith("script"):
        script = tmp_path / "study_script.py"
        script.write_text(code)
        argv, stdin = [sys.executable, str(script)], None
    else:
        argv, stdin = [sys.executable, "-"], code
    r = subprocess.run(
        argv, input=stdin, capture_output=True, text=True, cwd=tmp_path, timeout=300, check=False
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines() == ["rows 8 failed 0"], r.stdout + r.stderr


def test_an_interrupted_command_says_how_to_resume(tmp_path, capsys, monkeypatch):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SMALL.replace("[study]", "[study]\nchunk = 2"))

    def interrupt(self, *a):
        raise KeyboardInterrupt

    monkeypatch.setattr(report.StudyProgress, "update", interrupt)
    argv = ["study", "--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "1"]
    assert main(argv) == 130
    err = capsys.readouterr().err
    assert "run the same command again to resume" in err and "interrupted" in err
    monkeypatch.undo()
    assert main([*argv, "--no-plots"]) == 0
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["run"]["resumed"] == 2
