"""Tracking (eqs. 13-19) through the Python API: the paper's claim, checked
independently on the full chain, both solver coordinates, failures, paths."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import paths
from hyperarm.tracking import track


def _full_chain_errors(arm, result):
    """Position and direction errors recomputed here from the theta columns."""
    t = arm.fk_joints(result.theta)
    pos = np.linalg.norm(t[:, :3, 3] - result.path.positions, axis=1)
    cosd = np.einsum("ij,ij->i", t[:, :3, 2], result.path.directions)
    sind = np.linalg.norm(np.cross(t[:, :3, 2], result.path.directions), axis=1)
    return pos, np.arctan2(sind, cosd)


@pytest.fixture(scope="module")
def paper_result():
    return track(ha.Arm.paper(), paths.paper_arc())


def test_paper_claim(paper_result):
    """Section V: every node within 0.01 mm and 0.001 deg, every joint within +-15 deg."""
    r = paper_result
    arm = r.arm
    assert len(r.pos_err) == 101 and r.ok and not r.failures
    pos, ang = _full_chain_errors(arm, r)
    assert np.max(pos) < 0.01e-3
    assert np.max(np.degrees(ang)) < 0.001
    np.testing.assert_allclose(pos, r.pos_err, atol=1e-15)
    assert np.max(np.abs(r.theta)) <= math.radians(15) + 1e-12
    assert r.all_within_limits and r.limit_violations == 0
    assert r.approach_iterations > 0 and np.all(r.iterations == 100)
    # the equivalent coordinates map to the same theta
    np.testing.assert_allclose(arm.joint_angles(r.q), r.theta, atol=1e-12)


def test_eq29_box_lets_real_joints_leave_their_limits():
    r = track(ha.Arm.paper(), paths.paper_arc(), limits="eq29")
    assert r.limit_violations > 0 and not r.all_within_limits and not r.ok
    assert np.max(np.abs(r.theta)) > math.radians(15.5)
    assert any("limit" in f.reason for f in r.failures)
    # it still tracks closely: the violation is the point
    assert r.max_pos_err < 1e-5


@pytest.mark.parametrize(
    "opts",
    [
        {"coordinates": "equivalent"},
        {"solver": "pinv"},
        {"solver": "adaptive"},
        {"task": "full"},
        {"coordinates": "equivalent", "solver": "pinv"},
    ],
)
def test_other_solver_settings_reach_the_paper_arc(opts):
    r = track(ha.Arm.paper(), paths.paper_arc(), **opts)
    pos, ang = _full_chain_errors(r.arm, r)
    assert r.ok, r.failures[:2]
    assert np.max(pos) < 0.01e-3 and np.max(np.degrees(ang)) < 0.001


def test_random_start_poses_converge(rng):
    arm = ha.Arm.paper()
    path = paths.arc((0.35, -0.05, 1.45), (0, 0, 1), (0, 0.3, 0), 0.0, 0.3, 6, (1.0, 0, 0))
    lim = math.radians(15)
    for start in rng.uniform(-lim, lim, size=(4, 5, 2)):
        r = track(arm, path, start=start)
        assert r.ok, r.failures[:1]


def test_target_out_of_reach_fails_clearly_and_quickly():
    arm = ha.Arm.paper()
    path = paths.line((0.0, 0.0, 3.5), (0.5, 0.0, 3.5), 5)
    t0 = time.perf_counter()
    r = track(arm, path)
    assert time.perf_counter() - t0 < 30
    assert not r.ok and len(r.failures) == 5
    f = r.failures[0]
    assert f.node == 0 and f.pos_err > 0.4 and "reach" in f.reason
    assert np.all(np.isfinite(r.pos_err)) and np.all(np.isfinite(r.theta))


def test_opposite_direction_gives_finite_numbers():
    """phi = pi: the straight arm points +z, the target asks for -z."""
    arm = ha.Arm.paper()
    path = paths.line((0.0, 0.0, 2.9), (0.01, 0.0, 2.9), 2, direction=(0.0, 0.0, -1.0))
    r = track(arm, path, approach_max_iterations=200, approach_restarts=0)
    for a in (r.theta, r.q, r.pos_err, r.dir_err, r.position, r.direction):
        assert np.all(np.isfinite(a))
    assert not r.ok


def test_bad_options():
    arm = ha.Arm.paper()
    p = paths.paper_arc()
    cases = [
        ({"dt": 0.0}, "dt must be finite and > 0 s, got 0"),
        ({"gain": -1.0}, "gain"),
        ({"node_time": 1e-5}, "node_time"),
        ({"tol_pos": 0.0}, "tol_pos must be finite and > 0"),
        ({"coordinates": "polar"}, "coordinates must be one of"),
        ({"solver": "magic"}, "solver must be one of"),
        ({"limits": "none"}, "limits must be one of"),
        ({"damping": -1.0}, "damping must be finite and >= 0"),
        ({"start": np.full((5, 2), 0.5)}, "outside the joint limit"),
        ({"start": np.zeros((4, 2))}, "start: expected shape (5, 2)"),
        ({"bogus": 1}, "bogus is not a tracking option"),
        ({"gain": 2000.0}, "gain must be finite, > 0 and < 2 / dt = 2000 1/s"),
        ({"time_limit": 0.0}, "time_limit must be finite and > 0 s, got 0"),
    ]
    for opts, fragment in cases:
        with pytest.raises(ha.HyperarmError) as e:
            track(arm, p, **opts)
        assert fragment in str(e.value), (opts, str(e.value))
        assert isinstance(e.value, ValueError)


def test_time_limit_error_class_and_message():
    """A run over its wall-clock budget raises TimeLimitError: a PlanningError
    (exit code 3 on the command line) and a builtin TimeoutError, whose
    message names the option, the limit, the time spent and the nodes done."""
    assert issubclass(ha.TimeLimitError, ha.PlanningError)
    assert issubclass(ha.TimeLimitError, ha.HyperarmError)
    assert issubclass(ha.TimeLimitError, TimeoutError)
    assert not issubclass(ha.TimeLimitError, ValueError)
    assert "TimeLimitError" in ha.__all__
    with pytest.raises(TimeoutError) as e:
        track(ha.Arm.paper(), paths.paper_arc(), time_limit=1e-9)
    assert type(e.value) is ha.TimeLimitError
    msg = str(e.value)
    assert msg.startswith("time_limit exceeded: "), msg
    # the approach (284 steps from the straight arm) is cut after 64 steps
    assert msg.endswith(" s elapsed > time_limit = 0.000000001 s, after 0 of 101 nodes"), msg
    elapsed = float(msg[len("time_limit exceeded: ") :].split(" s elapsed")[0])
    assert elapsed > 1e-9


def test_time_limit_none_or_generous_changes_nothing():
    arm = ha.Arm.paper()
    p = paths.line((0.6, -0.3, 1.9), (0.6, 0.3, 1.9), nodes=6, direction="tangent")
    plain = track(arm, p)
    assert plain.options["time_limit"] is None
    for limit in (None, 1e6):
        r = track(arm, p, time_limit=limit)
        np.testing.assert_array_equal(r.theta, plain.theta)
        np.testing.assert_array_equal(r.pos_err, plain.pos_err)
        assert r.total_iterations == plain.total_iterations
    assert track(arm, p, time_limit=1e6).options["time_limit"] == 1e6


def test_paths():
    a = paths.paper_arc()
    assert len(a) == 101 and a.kind == "arc"
    np.testing.assert_allclose(a.positions[0], [0.35, 0.25, 1.45], atol=1e-15)
    np.testing.assert_allclose(a.directions, np.tile([1.0, 0, 0], (101, 1)))
    q = paths.arc((0, 0, 1), (0, 0, 1), (0.3, 0, 0), 0.0, math.pi / 2, 3)
    np.testing.assert_allclose(q.positions[-1], [0.0, 0.3, 1.0], atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(q.directions, axis=1), 1.0)
    np.testing.assert_allclose(
        np.einsum("ij,ij->i", q.directions, q.positions - [0, 0, 1]), 0, atol=1e-15
    )
    line = paths.line((0, 0, 1), (1, 0, 1), 11)
    np.testing.assert_array_equal(line.positions[[0, -1]], [[0, 0, 1], [1, 0, 1]])
    w = paths.waypoints([[0, 0, 1], [1, 0, 1], [1, 1, 1]])
    np.testing.assert_allclose(w.directions[1], np.array([1, 1, 0]) / math.sqrt(2))
    for bad, frag in [
        (lambda: paths.arc((0, 0, 1), (0, 0, 0), (0.3, 0, 0), 0, 1, 5), "normal"),
        (lambda: paths.arc((0, 0, 1), (0, 0, 1), (0.3, 0, 0.1), 0, 1, 5), "perpendicular"),
        (lambda: paths.arc((0, 0, 1), (0, 0, 1), (0.3, 0, 0), 0, 1, 1), "nodes"),
        (lambda: paths.line((0, 0, 1), (0, 0, 1), 5), "different from line.start"),
        (lambda: paths.line((0, 0, 1), (1, 0, 1), 5, direction=(0, 0, 0)), "direction"),
        (lambda: paths.line((0, 0, np.nan), (1, 0, 1), 5), "finite"),
        (lambda: paths.waypoints([[0, 0, 1], [0, 0, 1]]), "different from"),
    ]:
        with pytest.raises(ha.HyperarmError, match=frag):
            bad()


def test_read_waypoints(tmp_path):
    f = tmp_path / "w.csv"
    f.write_text("x,y,z,ax,ay,az\n0,0,1,1,0,0\n1,0,1,0,0,2\n")
    w = paths.read_waypoints(f)
    np.testing.assert_allclose(w.directions, [[1, 0, 0], [0, 0, 1]])
    for text, frag in [
        ("", "empty waypoint file"),
        ("x,y\n0,0\n", "header must be x,y,z"),
        ("x,y,z\n0,0,1\n", "at least 2 waypoints"),
        ("x,y,z\n0,0,1\n1,0\n", "line 3: expected 3 values, got 2"),
        ("x,y,z\n0,0,1\n1,a,1\n", "line 3: column y: not a number"),
        ("x,y,z\n0,0,1\n1,nan,1\n", "column y must be finite"),
    ]:
        f.write_text(text)
        with pytest.raises(ha.ConfigError, match=frag):
            paths.read_waypoints(f)
    with pytest.raises(ha.InputFileNotFoundError):
        paths.read_waypoints(tmp_path / "missing.csv")


def test_resample_time_scaling(paper_result):
    t, th, td = paper_result.resample(50.0, "quintic")
    assert th.shape == (len(t), 5, 2) and td.shape == th.shape
    np.testing.assert_allclose(t[1] - t[0], 0.02)
    # quintic: nodes hit exactly, zero velocity at the nodes
    at_nodes = np.isclose(np.mod(t + 1e-9, 0.1), 0, atol=1e-6)
    np.testing.assert_allclose(th[at_nodes], paper_result.theta[: at_nodes.sum()], atol=1e-12)
    np.testing.assert_allclose(td[at_nodes], 0, atol=1e-9)
    with pytest.raises(ha.InvalidParameterError, match="profile must be one of"):
        paper_result.resample(50.0, "cubic")
