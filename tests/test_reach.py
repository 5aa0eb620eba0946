"""hyperarm.ik / ik_many / workspace from Python: solved targets verified on
the full chain, failure reasons, bad input named, the CLI commands."""

from __future__ import annotations

import numpy as np
import pytest

import hyperarm as ha
from hyperarm.cli import main
from hyperarm.errors import (
    DTypeError,
    InvalidParameterError,
    NonFiniteError,
    OutputError,
    ShapeError,
    UnreachableError,
)

LIMIT = np.radians(15.0)


def _random_targets(arm, k, seed):
    rng = np.random.default_rng(seed)
    thetas = rng.uniform(-LIMIT, LIMIT, size=(k, arm.segments, 2))
    frames = np.array([arm.fk_joints(t) for t in thetas])
    return frames[:, :3, 3], frames[:, :3, 2], frames[:, :3, :3]


TOL_DIR = np.radians(1e-4)


def _check_solution(arm, theta, p, a=None, tol_pos=1e-6, tol_dir=TOL_DIR):
    assert arm.within_limits(theta)
    t = arm.fk_joints(theta)
    assert np.linalg.norm(t[:3, 3] - p) <= tol_pos
    if a is not None:
        c = np.clip(t[:3, 2] @ a / np.linalg.norm(a), -1.0, 1.0)
        assert np.arccos(c) <= tol_dir * 1.000001


def test_fifty_random_targets_of_the_paper_arm_are_solved_and_verified():
    arm = ha.Arm.paper()
    p, a, _ = _random_targets(arm, 50, 2026)
    r = ha.ik_many(arm, p, a)
    assert r.theta.shape == (50, 5, 2) and r.q.shape == (50, 10)
    assert r.ok.all(), r.message
    for i in range(50):
        _check_solution(arm, r.theta[i], p[i], a[i])
    assert np.allclose(r.q, arm.equivalent(r.theta))


def test_ik_matches_ik_many_and_is_deterministic():
    arm = ha.Arm.paper()
    p, a, rot = _random_targets(arm, 6, 7)
    many = ha.ik_many(arm, p, a)
    for i in range(6):
        one = ha.ik(arm, p[i], a[i])
        assert one.ok is True and one.reason is None and one.kind is None
        assert np.array_equal(one.theta, many.theta[i])
        assert one.iterations == many.iterations[i]
    pose = ha.ik(arm, p[0], orientation=rot[0])
    assert pose.ok
    position_only = ha.ik(arm, p[0])
    assert position_only.ok and position_only.dir_err == 0.0


def test_a_warm_start_at_the_solution_needs_no_iteration():
    arm = ha.Arm.paper()
    rng = np.random.default_rng(3)
    theta = rng.uniform(-LIMIT, LIMIT, size=(5, 2))
    t = arm.fk_joints(theta)
    r = ha.ik(arm, t[:3, 3], t[:3, 2], seed=theta)
    assert r.ok and r.iterations == 0


def test_failure_reasons():
    arm = ha.Arm.paper()
    far = ha.ik(arm, [0.0, 1.0, 3.5], [0.0, 0.0, 1.0])
    assert not far.ok and far.kind == "beyond_reach"
    assert far.reason["distance"] == pytest.approx(np.hypot(1.0, 3.5))
    assert far.reason["reach"] == pytest.approx(3.0)
    sideways = ha.ik(arm, [0.0, 0.0, 0.999 * 3.0], [1.0, 0.0, 0.0])
    assert not sideways.ok and sideways.kind == "direction_unreachable"
    assert sideways.pos_err <= 1e-6 and sideways.reason["angle"] > 0.5
    short = ha.Arm(segments=3, subsegments=4)
    below = ha.ik(short, [0.0, 0.0, -0.6])
    assert not below.ok and below.kind == "outside_workspace"
    nearest = np.array(below.reason["nearest"])
    assert np.linalg.norm(nearest - [0.0, 0.0, -0.6]) == pytest.approx(below.reason["distance"])
    assert "outside the workspace" in below.message


@pytest.mark.parametrize(
    "call, error, name",
    [
        (lambda a: ha.ik(a, [np.nan, 0, 1]), NonFiniteError, "position"),
        (lambda a: ha.ik(a, [0, 1]), ShapeError, "position"),
        (lambda a: ha.ik(a, [0, 0, 1], [0, 0, 0]), InvalidParameterError, "direction"),
        (
            lambda a: ha.ik(a, [0, 0, 1], [0, 0, 1], orientation=np.eye(3)),
            InvalidParameterError,
            "direction",
        ),
        (
            lambda a: ha.ik(a, [0, 0, 1], orientation=2 * np.eye(3)),
            InvalidParameterError,
            "orientation",
        ),
        (lambda a: ha.ik(a, [0, 0, 1], seed=np.zeros((4, 2))), ShapeError, "seed"),
        (lambda a: ha.ik(a, [0, 0, 1], max_restarts=-1), InvalidParameterError, "max_restarts"),
        (lambda a: ha.ik(a, [0, 0, 1], tol_pos=0.0), InvalidParameterError, "tol_pos"),
        (
            lambda a: ha.ik(a, [0, 0, 1], max_iterations=1.5),
            InvalidParameterError,
            "max_iterations",
        ),
        (lambda a: ha.ik(a, [0, 0, 1], diagnose=1), InvalidParameterError, "diagnose"),
        (lambda a: ha.ik(a, [0, 0, 1], colour=1), InvalidParameterError, "colour"),
        (lambda a: ha.ik(a, ["x", 0, 1]), DTypeError, "position"),
        (lambda a: ha.ik(a, np.zeros((2, 3))), ShapeError, "position"),
        (lambda a: ha.ik_many(a, np.zeros((2, 3)), np.ones((3, 3))), ShapeError, "direction"),
        (lambda a: ha.workspace(a, resolution=1e-5), InvalidParameterError, "resolution"),
        (lambda a: ha.workspace(a, resolution=-1.0), InvalidParameterError, "resolution"),
        (lambda a: ha.workspace(a, samples=0), InvalidParameterError, "samples"),
        (lambda a: ha.workspace(a, max_memory=1000), InvalidParameterError, "^max_memory"),
        (lambda a: ha.workspace(a, direction_bins=40), InvalidParameterError, "direction_bins"),
    ],
)
def test_bad_input_is_a_typed_error_naming_the_argument(call, error, name):
    with pytest.raises(error, match=name):
        call(ha.Arm.paper())


def test_workspace_contains_reachable_points_and_round_trips(tmp_path):
    arm = ha.Arm(segments=3, subsegments=4)
    w = ha.workspace(arm, resolution=0.03, samples=1 << 20)
    p, _, _ = _random_targets(arm, 200, 11)
    held = w.contains(p)
    assert held.dtype == bool and held.mean() > 0.95
    d = w.dexterity(p)
    assert ((d > 0) == held).all() and (d <= 1).all()
    assert not w.contains([0.0, 0.0, -0.6]) and w.dexterity([5.0, 0, 0]) == 0.0
    lo, hi = w.bounds
    assert (lo >= -arm.reach - 0.03).all() and (hi <= arm.reach + 0.03).all()
    assert 0 < w.volume < 4 / 3 * np.pi * arm.reach**3
    centres, dex = w.voxels()
    assert centres.shape == (w.reached_voxels, 3) and w.contains(centres).all()
    few, few_dex = w.voxels(max_points=500)  # every ceil(voxels / 500)-th, in order
    every = -(-w.reached_voxels // 500)
    assert len(few) <= 500 and np.array_equal(few, centres[::every])
    assert np.array_equal(few_dex, dex[::every])
    assert len(w.voxels(max_points=0)[0]) == 0
    with pytest.raises(InvalidParameterError, match="max_points"):
        w.voxels(max_points=-1)
    s = w.slice(0.3)
    assert s.dexterity.ndim == 2 and (s.dexterity > 0).any()
    path = tmp_path / "map.hws"
    w.save(path)
    with pytest.raises(OutputError):
        w.save(path)
    back = ha.Workspace.load(path)
    assert back.to_bytes() == w.to_bytes() and back.matches(arm)
    assert not back.matches(ha.Arm.paper())
    with pytest.raises(InvalidParameterError, match="workspace file"):
        ha.Workspace.from_bytes(b"HYARMWS\0" + b"\x09\x00\x00\x00")
    # a map of the arm sharpens the diagnosis: still outside
    r = ha.ik(arm, [0.0, 0.0, -0.6], workspace=w)
    assert r.kind == "outside_workspace"
    with pytest.raises(InvalidParameterError, match="workspace"):
        ha.ik(ha.Arm.paper(), [0.0, 0.0, 1.0], workspace=w)


def test_cli_ik(capsys):
    assert main(["ik", "--position", "0.35,0.25,1.45", "--direction", "1,0,0"]) == 0
    assert "solved" in capsys.readouterr().out
    assert main(["ik", "--position", "0,0,4"]) == 1
    assert "beyond reach" in capsys.readouterr().out
    assert main(["ik", "--position", "0,0"]) != 0
    assert "--position" in capsys.readouterr().err
    assert main(["ik", "--position", "0,0,1", "--direction", "0,0,0"]) != 0
    assert "--direction" in capsys.readouterr().err
    assert main(["ik", "--position", "0,0,1", "--max-restarts", "-2"]) != 0
    assert "--max-restarts" in capsys.readouterr().err


def test_cli_workspace(tmp_path, capsys):
    out = tmp_path / "ws"
    args = ["workspace", "--segments", "2", "--subsegments", "3", "--resolution", "0.05"]
    assert main([*args, "--samples", "65536", "--out", str(out)]) == 0
    for name in ("workspace.hws", "slices.png", "workspace.html"):
        assert (out / name).stat().st_size > 0
    assert "volume" in capsys.readouterr().out
    assert ha.Workspace.load(out / "workspace.hws").matches(ha.Arm(segments=2, subsegments=3))
    assert main([*args[:-1], "1e-6", "--out", str(out)]) != 0
    assert "--resolution" in capsys.readouterr().err


def test_cli_track_refuses_the_paper_arc_on_another_arm(tmp_path, capsys):
    code = main(["track", "--segments", "3", "--subsegments", "4", "--out", str(tmp_path / "o")])
    assert code != 0
    err = capsys.readouterr().err
    assert "paper's arc" in err and "--path" in err


def test_cli_track_names_the_unreachable_nodes(tmp_path, capsys):
    code = main(
        [
            "track",
            "--path", "line", "--start", "0,0,2.5", "--end", "0,0,3.5", "--nodes", "5",
            "--out", str(tmp_path / "o"), "--allow-unreachable",
        ]
    )  # fmt: skip
    assert code == 3
    err = capsys.readouterr().err
    assert "2 of 5 nodes cannot be reached" in err and "beyond reach" in err
    warned = err.split("hyperarm: failed")[0]
    assert "node 3:" in warned and "node 4:" in warned and "node 2:" not in warned


def test_unreachable_error_class():
    assert issubclass(UnreachableError, ha.HyperarmError)


def test_module_examples_run():
    import doctest
    import importlib

    for name in ("hyperarm.reach", "hyperarm.workspace"):
        m = importlib.import_module(name)
        r = doctest.testmod(m)
        assert r.attempted >= 2 and r.failed == 0, m.__name__


def test_ik_benchmark_rows():
    from hyperarm import bench_ik

    arm = ha.Arm.paper()
    p, a = bench_ik.targets(arm, 20)
    rows = bench_ik.hyperarm_rows(arm, p, a)
    assert rows["solved"] == 1.0
    assert 0 < rows["median_us"] <= rows["p99_us"]
    pin = bench_ik.pinocchio_rows(arm, p[:2], a[:2])
    assert pin is not None and 0 < pin["median_us"] and 0 <= pin["solved"] <= 1
    u = bench_ik.unreachable_rows(arm)
    for kind, row in u.items():
        assert row["wrong_ok"] == 0 and row["right_reason"] == row["targets"], kind
    ws = bench_ik.workspace_rows([(0.2, 1), (0.1, 2)])
    assert [r["resolution"] for r in ws] == [0.2, 0.1]
    assert all(r["seconds"] > 0 for r in ws) and ws[0]["voxels"] < ws[1]["voxels"]
    text = bench_ik.format_report(
        {
            "targets": 20,
            "pinocchio_targets": 2,
            "arms": {
                "paper": {
                    "hyperarm": rows,
                    "pinocchio": pin,
                    "speedup_median": 2,
                    "speedup_mean": 3,
                }
            },
            "unreachable": u,
            "workspace": ws,
        }
    )
    assert (
        "paper" in text and "wrongly ok" in text and "median 2x, mean (time per solve) 3x" in text
    )
    assert "10 cm / 20 cm" in text and f"{ws[1]['voxels']:,} voxels" in text
