"""The main job, ``hyperarm track``: outputs, formats, exit codes, task files."""

from __future__ import annotations

import csv
import json
import math
import pathlib

import numpy as np
import pytest

import hyperarm as ha
from hyperarm.cli import main
from hyperarm.tracking import TRAJECTORY_COLUMNS

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"


def _read(path):
    """(header, data) of a CSV written by hyperarm, past its comment line."""
    with open(path) as f:
        rows = [r for r in csv.reader(f) if not r[0].startswith("#")]
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "out"
    assert main(["track", "--out", str(out), "--quiet"]) == 0
    return out


def test_paper_run_writes_every_output(paper_run):
    names = {p.name for p in paper_run.iterdir()}
    for name in (
        "trajectory.csv",
        "joints.csv",
        "cables.csv",
        "summary.json",
        "errors.png",
        "configurations.png",
        "cables.png",
    ):
        assert name in names
    assert not [n for n in names if n.startswith(".staging")]


def test_trajectory_csv_columns_and_full_chain_values(paper_run):
    cols, data = _read(paper_run / "trajectory.csv")
    n = 5
    want = TRAJECTORY_COLUMNS + [f"{s}_{i}" for i in range(1, n + 1) for s in ("beta", "alpha")]
    want += [f"theta_{i}_{k}" for i in range(1, n + 1) for k in (1, 2)]
    assert cols == want
    assert data.shape == (101, len(want))
    c = {name: data[:, i] for i, name in enumerate(cols)}
    np.testing.assert_array_equal(c["node"], np.arange(101))
    np.testing.assert_allclose(c["t"], np.arange(101) * 0.1)
    theta = np.stack([[c[f"theta_{i}_1"], c[f"theta_{i}_2"]] for i in range(1, 6)]).transpose(
        2, 0, 1
    )
    t = ha.Arm.paper().fk_joints(theta)
    np.testing.assert_allclose(
        np.column_stack([c["px"], c["py"], c["pz"]]), t[:, :3, 3], atol=1e-15
    )
    np.testing.assert_allclose(
        np.column_stack([c["ax"], c["ay"], c["az"]]), t[:, :3, 2], atol=1e-15
    )
    target = np.column_stack([c["px_target"], c["py_target"], c["pz_target"]])
    np.testing.assert_allclose(
        c["pos_err"], np.linalg.norm(t[:, :3, 3] - target, axis=1), atol=1e-15
    )
    assert np.max(c["pos_err"]) < 1e-5 and np.max(np.degrees(c["dir_err"])) < 1e-3


def test_joints_and_cables_csv(paper_run):
    cols, data = _read(paper_run / "joints.csv")
    assert cols[:2] == ["node", "t"] and len(cols) == 62 and data.shape == (101, 62)
    arm = ha.Arm.paper()
    _, traj = _read(paper_run / "trajectory.csv")
    np.testing.assert_array_equal(data[:, 1], traj[:, 1])  # the same times
    theta = traj[:, -10:].reshape(101, 5, 2)
    np.testing.assert_array_equal(data[:, 2:], np.array([arm.expand(t) for t in theta]))
    cols, data = _read(paper_run / "cables.csv")
    assert cols[:2] == ["node", "t"] and "length_1_1" in cols and "motor_speed_5_3" in cols
    lengths = data[:, 2:17].reshape(101, 5, 3)
    np.testing.assert_allclose(lengths, arm.cable_lengths(theta), atol=1e-15)


@pytest.mark.parametrize("name", ["trajectory.csv", "joints.csv", "cables.csv"])
def test_csv_files_state_the_version_and_units(paper_run, name):
    first = (paper_run / name).read_text().splitlines()[0]
    assert first.startswith(f"# hyperarm {ha.__version__}; units: ")
    assert "t in s" in first and " rad" in first


def test_summary_states_the_version_and_units(paper_run):
    s = json.loads((paper_run / "summary.json").read_text())
    assert s["hyperarm_version"] == ha.__version__
    assert s["units"]["length"] == "m" and s["units"]["angle"] == "rad"


def test_summary(paper_run):
    s = json.loads((paper_run / "summary.json").read_text())
    assert s["ok"] is True and s["nodes"] == 101 and s["all_within_limits"] is True
    assert s["max_pos_err"] < 1e-5 and s["max_dir_err"] < math.radians(1e-3)
    assert s["path"]["direction"].startswith("fixed direction (1, 0, 0)")
    assert s["arm"]["segments"] == 5 and s["options"]["node_time"] == 0.1
    assert s["iterations"]["per_node"] == 100 and "run_time_s" in s


def test_same_input_same_output(paper_run, tmp_path):
    out = tmp_path / "again"
    assert main(["track", "--out", str(out), "--quiet"]) == 0
    for name in (
        "trajectory.csv",
        "joints.csv",
        "cables.csv",
        "errors.png",
        "configurations.png",
        "cables.png",
    ):
        assert (out / name).read_bytes() == (paper_run / name).read_bytes(), name
    a = json.loads((out / "summary.json").read_text())
    b = json.loads((paper_run / "summary.json").read_text())
    a.pop("run_time_s"), b.pop("run_time_s")
    assert a == b


def test_rerun_and_foreign_folder(tmp_path, capsys):
    out = tmp_path / "o"
    run = ["track", "--out", str(out), "--quiet", "--no-plots", "--nodes", "5", "--node-time", "1"]
    assert main(run) == 0
    assert main(run) == 0  # the second run replaces the first one's files
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    capsys.readouterr()
    assert main(["track", "--out", str(foreign), "--quiet", "--no-plots", "--nodes", "5"]) == 4
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("hyperarm: error:") and "--force" in err[0]
    assert (foreign / "notes.txt").read_text() == "keep me"
    assert (
        main(
            [
                "track",
                "--out",
                str(foreign),
                "--quiet",
                "--no-plots",
                "--force",
                "--nodes",
                "5",
                "--node-time",
                "1",
            ]
        )
        == 0
    )
    assert (foreign / "notes.txt").exists() and (foreign / "trajectory.csv").exists()


def test_planning_failure_exits_3(tmp_path, capsys):
    code = main(
        [
            "track",
            "--out",
            str(tmp_path / "o"),
            "--quiet",
            "--no-plots",
            "--path",
            "line",
            "--start",
            "0,0,3.5",
            "--end",
            "0.5,0,3.5",
            "--nodes",
            "3",
            "--allow-unreachable",
        ]
    )
    assert code == 3
    err = capsys.readouterr().err
    assert "hyperarm: error: 3 of 3 nodes failed; first: node 0" in err
    assert (tmp_path / "o" / "summary.json").exists()
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["ok"] is False


_BEYOND = ["--path", "line", "--start", "0,0,2.5", "--end", "0,0,3.5", "--nodes", "5"]


def test_unreachable_nodes_are_refused_before_tracking(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["track", *_BEYOND, "--out", str(out), "--quiet"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err  # one line, the first unreachable node, why and how far
    line = err[0]
    assert line.startswith("hyperarm: error: node 3 (0, 0, 3.25) m cannot be reached: ")
    assert "beyond reach: the target is 3.2500 m from the base" in line
    assert "3.0000 m long; move it at least 0.2500 m closer" in line
    assert "1 more of 5 nodes unreachable (nodes 4)" in line
    assert "--allow-unreachable" in line
    assert not out.exists()  # nothing written


def test_unreachable_nodes_tracked_when_allowed(tmp_path, capsys):
    out = tmp_path / "o"
    code = main(["track", *_BEYOND, "--out", str(out), "--quiet", "--allow-unreachable"])
    assert code == 3  # the run went ahead and its unreachable nodes failed
    err = capsys.readouterr().err
    assert "2 of 5 nodes cannot be reached" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ok"] is False
    # the same from the task file
    task = tmp_path / "task.toml"
    task.write_text(
        '[path]\nkind = "line"\nstart = [0, 0, 2.5]\nend = [0, 0, 3.5]\nnodes = 5\n'
        "allow_unreachable = true\n"
    )
    out2 = tmp_path / "o2"
    assert main(["track", "--config", str(task), "--out", str(out2), "--quiet"]) == 3
    assert (out2 / "summary.json").exists()
    task.write_text(task.read_text().replace("true", '"yes"'))
    assert main(["track", "--config", str(task), "--out", str(tmp_path / "o3")]) == 2
    assert "allow_unreachable" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--dt", "0"], "--dt must be finite and > 0 s, got 0"),
        (["--nodes", "0"], "--nodes must be >= 2, got 0"),
        (["--path", "arc"], "path.centre is required"),
        (["--centre", "1,2"], "expected 3 comma-separated numbers"),
        (["--centre", "1,2,z"], "--centre: expected x,y,z numbers, got '1,2,z'"),
        (["--eta-deg", "10"], "expected 2 comma-separated numbers (START,END), got '10'"),
        (["--eta-deg", "0,ninety"], "--eta-deg: expected START,END numbers"),
        (["--coordinates", "polar"], "invalid choice"),
        (["--segments", "0"], "segments must be >= 1, got 0"),
        (["--config", "/nonexistent/task.toml"], "task file not found"),
        (["--start-pose", "0.1,0.2,0.3"], "start"),
    ],
)
def test_usage_errors_exit_2(tmp_path, capsys, argv, fragment):
    code = main(["track", "--out", str(tmp_path / "o"), "--quiet", "--no-plots", *argv])
    err = capsys.readouterr().err.strip().splitlines()
    assert code in (2, 4) and len(err) == 1 and err[0].startswith("hyperarm: error:")
    assert fragment in err[0]
    if "not found" not in fragment:
        assert code == 2


@pytest.mark.parametrize(
    "text, fragment",
    [
        (
            "[path]\nnodes = 0\nkind = 'arc'\ncentre=[0,0,1]\nnormal=[0,0,1]\nradius=[1,0,0]",
            "path.nodes must be >= 2, got 0",
        ),
        ("[arm]\nsegmentz = 5\n", "arm.segmentz is not a known key"),
        ("[solver]\ndt = 'fast'\n", "solver.dt must be a number, got 'fast'"),
        ("[solver]\ndt = -1.0\n", "solver.dt must be finite and > 0 s, got -1"),
        ("[arm\nsegments = 5\n", "malformed TOML"),
        ("[robot]\nx = 1\n", "robot is not a known table"),
        ("[path]\nkind = 'spiral'\n", "path.kind must be one of"),
        ("[path]\nkind = 'line'\nstart = [0,0,1]\n", "path.end is required"),
        (
            "[path]\nkind = 'line'\nstart=[0,0,1]\nend=[1,0,1]\ncentre=[0,0,0]\n",
            "path.centre does not apply",
        ),
        ("[solver]\nmethod = 'magic'\n", "solver.method must be one of"),
        ("[solver.approach]\nrestarts = 1.5\n", "solver.approach.restarts must be an integer"),
        (
            "[arm]\nlink_length = -0.1\n",
            "arm.link_length must be finite, > 0 and <= 1000 m, got -0.1",
        ),
        ("[output]\nprofile = 'cubic'\n", "output.profile must be one of"),
        ("[path]\nkind = 'waypoints'\nfile = 'missing.csv'\n", "waypoint file not found"),
    ],
)
def test_task_file_errors(tmp_path, capsys, text, fragment):
    f = tmp_path / "task.toml"
    f.write_text(text)
    code = main(["track", "--config", str(f), "--out", str(tmp_path / "o"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code in (2, 4) and len(err) == 1, err
    assert str(f) in err[0] and fragment in err[0], err[0]


def test_command_line_overrides_task_file(tmp_path):
    f = tmp_path / "task.toml"
    f.write_text("[path]\nkind = 'paper-arc'\nnodes = 51\n[solver]\nnode_time = 0.05\n")
    out = tmp_path / "o"
    assert (
        main(
            [
                "track",
                "--config",
                str(f),
                "--node-time",
                "0.1",
                "--out",
                str(out),
                "--quiet",
                "--no-plots",
            ]
        )
        == 0
    )
    s = json.loads((out / "summary.json").read_text())
    assert s["nodes"] == 51 and s["options"]["node_time"] == 0.1


@pytest.mark.parametrize("example", sorted(p.name for p in EXAMPLES.glob("*.toml")))
def test_examples_run(example, tmp_path):
    assert (
        main(
            [
                "track",
                "--config",
                str(EXAMPLES / example),
                "--out",
                str(tmp_path / "o"),
                "--quiet",
                "--no-plots",
            ]
        )
        == 0
    )
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["ok"] is True


def test_time_limit_exceeded_is_a_planning_failure_with_one_line(tmp_path, capsys):
    out = tmp_path / "out"
    rc = main(["track", "--time-limit", "1e-9", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 3, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("hyperarm: error: time_limit exceeded: "), err
    assert lines[0].endswith(
        "> time_limit = 0.000000001 s, after 0 of 101 nodes "
        "(raise --time-limit or solver.time_limit)"
    ), err
    assert not out.exists()


def test_time_limit_default_and_task_file(tmp_path, capsys):
    from hyperarm.commands.track import DEFAULT_TIME_LIMIT

    assert DEFAULT_TIME_LIMIT == 600.0
    assert main(["track", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    assert "--time-limit SECONDS" in help_text and "default 600" in help_text
    line = "--no-plots --quiet"
    # the command line's default is recorded in summary.json ...
    assert main(["track", *line.split(), "--out", str(tmp_path / "a")]) == 0
    s = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert s["options"]["time_limit"] == 600.0
    # ... a task file's solver.time_limit replaces it, --time-limit replaces both
    task = tmp_path / "task.toml"
    task.write_text("[solver]\ntime_limit = 30.0\n")
    assert main(["track", *line.split(), "--config", str(task), "--out", str(tmp_path / "b")]) == 0
    s = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert s["options"]["time_limit"] == 30.0
    argv = [*line.split(), "--config", str(task), "--time-limit", "45"]
    assert main(["track", *argv, "--out", str(tmp_path / "c")]) == 0
    s = json.loads((tmp_path / "c" / "summary.json").read_text())
    assert s["options"]["time_limit"] == 45.0


def _untracked(monkeypatch) -> list:
    """Makes a tracking run fail the test: the calls it would make are kept."""
    from hyperarm.commands import track as command

    calls: list = []

    def no_tracking(*args, **kwargs):
        calls.append(args)
        raise AssertionError("the motion options must be checked before any tracking")

    monkeypatch.setattr(command, "_track", no_tracking)
    return calls


@pytest.mark.parametrize(
    ("flags", "needle"),
    [
        (["--max-joint-speed", "-1"], "--max-joint-speed must be finite and > 0 rad/s, got -1"),
        (["--max-joint-accel", "0"], "--max-joint-accel must be finite and > 0 rad/s^2, got 0"),
        (["--max-cable-speed", "nan"], "--max-cable-speed must be finite and > 0 m/s, got NaN"),
        (["--max-motor-speed", "-2"], "--max-motor-speed must be finite and > 0 rad/s, got -2"),
        (["--max-motor-accel", "inf"], "--max-motor-accel must be finite and > 0 rad/s^2, got inf"),
        (["--max-joint-speed", "1,2,3"], "--max-joint-speed: expected 1 value or 10 (one per"),
        (["--max-joint-speed", "0.5," * 9 + "0"], "--max-joint-speed[9] must be finite and > 0"),
        (["--max-cable-speed", "0.1,0.1"], "--max-cable-speed: expected 1 value or 15 (one per"),
        (["--timing", "optimal"], "--max-joint-accel must be set (or --max-motor-accel)"),
        (["--timing", "optimal", "--max-joint-speed", "0.1"], "--max-joint-accel must be set"),
        # 101 nodes of 1 s at 1 MHz: more samples than the motion may have
        (["--rate", "1000000", "--node-time", "1"], "--rate must be such that at most"),
        (["--rate", "0"], "--rate must be finite and > 0 Hz, got 0"),
        (["--rate", "-5", "--profile", "linear"], "--rate must be finite and > 0 Hz, got -5"),
        (["--rate", "1e9", "--profile", "quintic"], "--rate must be such that at most"),
        (["--profile", "linear", "--max-joint-speed", "1"], "it needs --profile smooth"),
    ],
)
def test_a_bad_motion_option_stops_the_run_before_tracking(
    tmp_path, capsys, monkeypatch, flags, needle
):
    calls = _untracked(monkeypatch)
    out = tmp_path / "out"
    argv = ["track", *(["--rate", "1000"] if "--rate" not in flags else []), *flags]
    code = main([*argv, "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and needle in err[0], err
    assert calls == [] and not out.exists()


def test_a_motion_limit_without_a_rate_is_refused(tmp_path, capsys, monkeypatch):
    calls = _untracked(monkeypatch)
    out = tmp_path / "out"
    code = main(["track", "--max-joint-speed", "0.5", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert "--max-joint-speed = 0.5" in err[0] and "--rate" in err[0], err
    assert calls == [] and not out.exists()


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("rate = 100.0\nmax_joint_speed = -1.0\n", "output.max_joint_speed must be finite and > 0"),
        ("rate = 100.0\nmax_motor_accel = [1.0, 2.0]\n", "output.max_motor_accel: expected 1"),
        ("rate = 0.0\n", "output.rate must be finite and > 0 Hz, got 0"),
        ("rate = 100.0\ntiming = 'fastest'\n", "output.timing must be one of"),
        (
            "rate = 100.0\ntiming = 'optimal'\n",
            "output.max_joint_accel must be set (or output.max_motor_accel)",
        ),
        ("max_cable_speed = 0.1\n", "output.max_cable_speed = 0.1 sets the smooth motion"),
    ],
)
def test_a_bad_motion_key_of_a_task_file_stops_the_run_before_tracking(
    tmp_path, capsys, monkeypatch, text, needle
):
    calls = _untracked(monkeypatch)
    f = tmp_path / "task.toml"
    f.write_text("[output]\n" + text)
    out = tmp_path / "out"
    code = main(["track", "--config", str(f), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert str(f) in err[0] and needle in err[0], err[0]
    assert calls == [] and not out.exists()


def test_good_motion_options_pass_the_check_and_track(tmp_path, monkeypatch):
    from hyperarm.commands import track as command

    calls = []
    real = command._track
    monkeypatch.setattr(command, "_track", lambda *a: calls.append(1) or real(*a))
    out = tmp_path / "out"
    flags = ["--rate", "100", "--max-joint-speed", ",".join(["0.5"] * 10), "--no-plots"]
    assert main(["track", *flags, "--out", str(out), "--quiet"]) == 0
    assert calls == [1] and (out / "samples.csv").exists()
