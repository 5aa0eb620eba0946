"""The motion a controller runs (docs/motion.md): from the start pose through
every node without stopping, on the arc between the nodes at 1 kHz, within
the limits, against toppra for the time-optimal timing, and its files."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import ruckig
import toppra
import toppra.algorithm
import toppra.constraint

import hyperarm as ha
from hyperarm.interop.export import joint_names
from hyperarm.paths import PAPER_ARC


@pytest.fixture(scope="module")
def paper():
    return ha.track()


@pytest.fixture(scope="module")
def motion(paper):
    return paper.motion(rate=1000.0)


def arc_point(eta: np.ndarray) -> np.ndarray:
    """The paper's arc (eqs. 25-27) at central angles ``eta``, by Rodrigues."""
    c, n, r = (np.asarray(PAPER_ARC[k], dtype=float) for k in ("centre", "normal", "radius"))
    n = n / np.linalg.norm(n)
    e = np.asarray(eta)[:, None]
    return c + r * np.cos(e) + np.cross(n, r) * np.sin(e) + n * (n @ r) * (1 - np.cos(e))


def eta_of(s: np.ndarray) -> np.ndarray:
    a = PAPER_ARC
    return a["eta_start"] + (a["eta_end"] - a["eta_start"]) * s / (a["nodes"] - 1)


def test_starts_at_the_straight_arm_and_stays_on_the_arc(motion):
    m = motion
    assert m.t[0] == 0.0 and m.phase[0] == 0 and m.phase[-1] == 1
    np.testing.assert_allclose(np.diff(m.t), 1e-3, atol=1e-12)
    assert np.all(m.theta[0] == 0.0)
    path = m.phase == 1
    # the deviation measured here, independently, on the full chain
    ends = np.array([m.arm.fk_joints(th)[:3, 3] for th in m.theta[path]])
    dev = np.linalg.norm(ends - arc_point(eta_of(m.s[path])), axis=1)
    assert dev.max() <= 1e-5
    assert m.max_deviation[0] == pytest.approx(dev.max(), rel=1e-6, abs=1e-12)
    assert m.max_deviation[1] <= np.radians(1e-3)
    assert m.report["ok"]


def test_arrays_are_evaluated_together_on_first_use(paper):
    m = paper.motion(rate=1000.0)
    assert "samples" not in m.__dict__  # planned and checked, not yet sampled
    theta = m.theta
    assert m.samples["theta"] is theta and m.cable_lengths is m.samples["cable_lengths"]
    assert len(m.t) == m.report["samples"] == m.axes["positions"].shape[0]


def test_moves_through_the_nodes_without_stopping(motion):
    times = np.asarray(motion.report["node_times"])[1:-1]
    idx = np.searchsorted(motion.t, times)
    speed = np.abs(motion.theta_dot[idx]).reshape(len(idx), -1).max(axis=1)
    assert np.all(speed > 1e-4)
    # the acceleration is continuous: no step between neighbouring samples
    # beyond what the largest jerk allows
    acc = motion.theta_ddot.reshape(len(motion.t), -1)
    assert np.abs(np.diff(acc, axis=0)).max() < 0.05 * np.abs(acc).max()


def distance_to_circle(points: np.ndarray) -> np.ndarray:
    """Distance of ``points`` from the circle of the paper's arc (closest point)."""
    c, n, r = (np.asarray(PAPER_ARC[k], dtype=float) for k in ("centre", "normal", "radius"))
    n = n / np.linalg.norm(n)
    d = points - c
    h = d @ n
    radial = np.linalg.norm(d - np.outer(h, n), axis=1)
    return np.hypot(h, radial - np.linalg.norm(r))


def test_is_closer_to_the_arc_than_the_resampled_nodes(paper, motion):
    # the resampled nodes leave the arc between the nodes (closest point:
    # the most favourable reading for them)
    t, theta, _ = paper.resample(100.0, "linear")
    ends = np.array([paper.arm.fk_joints(th)[:3, 3] for th in theta])
    before = distance_to_circle(ends).max()
    assert before > 1e-5
    assert motion.max_deviation[0] < 0.1 * before


def test_fixed_time_names_the_limit_it_breaks(paper):
    m = paper.motion(max_joint_speed=0.002)
    worst = m.report["limit_excesses"][0]
    assert worst["option"] == "max_joint_speed" and worst["ratio"] > 1.0
    assert "max_joint_speed" in worst["message"]
    slower = paper.motion(
        max_joint_speed=0.002,
        node_time=m.report["required_node_time"] * 1.001,
        approach_time=m.report["required_approach_time"] * 1.001,
    )
    assert slower.report["limits_ok"]


#: hyperarm's time-optimal path phase is at most this factor above toppra's
#: on the same path, limits and grid (docs/motion.md, "Measured").
TOPPRA_FACTOR = 1.10


def toppra_path_phase(paper, v: float, a: float, per: int = 4):
    """toppra (TOPP-RA, seidel) on hyperarm's path: the not-a-knot cubic
    spline through the node angles, ``per`` grid points per node interval
    (toppra's path parameter scaled to 0.01 per node: with one per node its
    solver finds the tiny path derivatives uncontrollable)."""
    nodes = np.asarray(paper.theta).reshape(len(paper.theta), -1)
    ss = np.arange(len(nodes), dtype=float) * 0.01
    path = toppra.SplineInterpolator(ss, nodes)
    dof = nodes.shape[1]
    pc_v = toppra.constraint.JointVelocityConstraint(np.tile([-v, v], (dof, 1)))
    pc_a = toppra.constraint.JointAccelerationConstraint(np.tile([-a, a], (dof, 1)))
    grid = np.linspace(0, ss[-1], per * (len(ss) - 1) + 1)
    algo = toppra.algorithm.TOPPRA([pc_v, pc_a], path, gridpoints=grid, solver_wrapper="seidel")
    traj = algo.compute_trajectory(0, 0)
    assert traj is not None
    return traj


def test_time_optimal_is_within_a_factor_of_toppra(paper):
    v, a = 0.05, 0.05
    m = paper.motion(timing="optimal", max_joint_speed=v, max_joint_accel=a)
    assert m.report["limits_ok"] and m.report["ok"]
    # every sample of both phases keeps both limits
    assert np.abs(m.theta_dot).max() <= v
    assert np.abs(m.theta_ddot).max() <= a
    ours = m.report["duration"] - m.report["approach_duration"]
    traj = toppra_path_phase(paper, v, a)
    theirs = traj.duration
    # toppra keeps the limits at its grid points only: its samples exceed
    # the acceleration limit between them; hyperarm keeps them at every
    # sample and is C2, so it is never faster than toppra's optimum
    t = np.arange(0.0, theirs, 1e-3)
    assert np.abs(traj(t, 2)).max() > a
    assert theirs * 0.98 <= ours <= theirs * TOPPRA_FACTOR, (ours, theirs)
    # through the nodes without stopping, the acceleration continuous
    path = m.phase == 1
    speed = np.abs(m.theta_dot[path]).reshape(path.sum(), -1).max(axis=1)
    assert speed[1:-1].min() > 0.0


#: hyperarm's time-optimal approach is at most this factor above ruckig's
#: (docs/motion.md, "Measured").
RUCKIG_FACTOR = 1.02


def ruckig_approach(start: np.ndarray, target: np.ndarray, v: float, a: float):
    """ruckig (community version) from rest at ``start`` to rest at
    ``target`` under per-joint limits ``v``, ``a`` and no jerk limit
    (hyperarm's law bounds none), phase-synchronised: straight in the
    joint space, as hyperarm's approach. Its duration and its positions,
    speeds and accelerations at 1 kHz."""
    dof = len(start)
    inp = ruckig.InputParameter(dof)
    inp.current_position = start.tolist()
    inp.target_position = target.tolist()
    for name in ("current_velocity", "current_acceleration"):
        setattr(inp, name, [0.0] * dof)
    for name in ("target_velocity", "target_acceleration"):
        setattr(inp, name, [0.0] * dof)
    inp.max_velocity = [v] * dof
    inp.max_acceleration = [a] * dof
    inp.max_jerk = [float("inf")] * dof
    inp.synchronization = ruckig.Synchronization.Phase
    traj = ruckig.Trajectory(dof)
    assert ruckig.Ruckig(dof).calculate(inp, traj) == ruckig.Result.Working
    states = [traj.at_time(t) for t in np.arange(0.0, traj.duration, 1e-3)]
    pos, vel, acc = (np.array([s[i] for s in states]) for i in range(3))
    return traj.duration, pos, vel, acc


def test_approach_is_within_a_factor_of_ruckig(paper):
    v, a = 0.05, 0.05
    m = paper.motion(timing="optimal", max_joint_speed=v, max_joint_accel=a)
    approach = m.phase == 0
    start = m.theta[0].reshape(-1)
    target = np.asarray(paper.theta[0]).reshape(-1)
    theirs, pos, vel, acc = ruckig_approach(start, target, v, a)
    ours = m.report["approach_duration"]
    # both keep both limits at every 1 kHz sample (ruckig up to rounding)
    assert np.abs(m.theta_dot[approach]).max() <= v
    assert np.abs(m.theta_ddot[approach]).max() <= a
    assert np.abs(vel).max() <= v * (1 + 1e-12) and np.abs(acc).max() <= a * (1 + 1e-12)
    # ruckig's is the exact rest-to-rest optimum of the limiting joint (a
    # trapezoid; its acceleration jumps), hyperarm's is C2: never shorter
    change = np.abs(target - start).max()
    assert theirs == pytest.approx(change / v + v / a, rel=1e-9)
    assert theirs * (1 - 1e-6) <= ours <= theirs * RUCKIG_FACTOR, (ours, theirs)
    # the same straight line in the active angles
    direction = (target - start) / np.linalg.norm(target - start)
    off = pos - start - np.outer((pos - start) @ direction, direction)
    assert np.abs(off).max() < 1e-9


def test_bad_input_names_the_option_value_and_bound(paper):
    with pytest.raises(ha.InvalidParameterError, match=r"rate must be finite and > 0 Hz, got 0"):
        paper.motion(rate=0.0)
    with pytest.raises(
        ha.InvalidParameterError, match=r"max_joint_speed must be .*> 0 rad/s, got -1"
    ):
        paper.motion(max_joint_speed=-1.0)
    with pytest.raises(ha.InvalidParameterError, match=r"max_motor_accel\[2\]"):
        paper.motion(max_motor_accel=[1.0, 1.0, float("nan")] + [1.0] * 12)
    with pytest.raises(ha.ShapeError, match="max_joint_accel"):
        paper.motion(max_joint_accel=[1.0, 2.0])
    with pytest.raises(ha.InvalidParameterError, match="max_joint_accel"):
        paper.motion(timing="optimal", max_joint_speed=1.0)
    with pytest.raises(ha.InvalidParameterError, match="node_time"):
        paper.motion(max_joint_speed=0.002, fail_on_limit=True)
    with pytest.raises(ha.InvalidParameterError, match="not a motion option"):
        paper.motion(max_speed=1.0)


def test_writes_samples_and_a_joint_trajectory(motion, tmp_path):
    names = motion.write(tmp_path, plots=True)
    assert names == ["samples.csv", "trajectory.json", "motion.png"]
    with open(tmp_path / "samples.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0][0].startswith("# hyperarm ") and "units:" in rows[0][0]
    rows = rows[1:]
    head = rows[0]
    assert head[:2] == ["t", "phase"] and "theta_ddot_5_2" in head and "motor_speed_5_3" in head
    assert {"px", "az", "pos_deviation", "cable_length_1_1", "cable_speed_1_1"} <= set(head)
    assert len(rows) == len(motion.t) + 1
    msg = json.loads((tmp_path / "trajectory.json").read_text())
    all_names = joint_names(motion.arm)
    assert len(msg["joint_names"]) == 10 and set(msg["joint_names"]) <= set(all_names)
    p = msg["points"][1234]
    assert p["time_from_start"] == {"sec": 1, "nanosec": 234_000_000}
    assert len(p["positions"]) == len(p["velocities"]) == len(p["accelerations"]) == 10
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    (theirs / "notes.txt").write_text("mine")
    with pytest.raises(ha.OutputError):
        motion.write(theirs, plots=False)
    full = motion.joint_trajectory(all_axes=True)
    assert full["joint_names"] == all_names
    np.testing.assert_allclose(
        full["points"][1234]["positions"], motion.arm.expand(motion.theta[1234])
    )


def test_track_command_writes_the_motion(tmp_path):
    from hyperarm.cli import main

    out = tmp_path / "out"
    assert (
        main(["track", "--rate", "500", "--max-joint-speed", "0.5", "--out", str(out), "--quiet"])
        == 0
    )
    for name in ("samples.csv", "trajectory.json", "motion.png", "summary.json"):
        assert (out / name).exists(), name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["motion"]["max_pos_deviation"] <= 1e-5
    with open(out / "samples.csv", newline="") as f:
        head = [r for r in csv.reader(f) if not r[0].startswith("#")][0]
    assert head[:3] == ["t", "phase", "theta_1_1"]
    assert len(json.loads((out / "trajectory.json").read_text())["joint_names"]) == 10
    out2 = tmp_path / "all"
    assert (
        main(["track", "--rate", "100", "--all-axes", "--no-plots", "--out", str(out2), "--quiet"])
        == 0
    )
    names = json.loads((out2 / "trajectory.json").read_text())["joint_names"]
    assert names == joint_names(ha.Arm.paper())


@pytest.mark.parametrize(
    ("flags", "needle"),
    [
        (["--max-joint-speed", "-1"], "--max-joint-speed must be finite and > 0 rad/s, got -1"),
        (["--max-motor-accel", "0"], "--max-motor-accel must be finite and > 0 rad/s^2, got 0"),
        (["--timing", "optimal"], "--max-joint-accel must be set"),
        (["--approach-time", "-1"], "--approach-time must be finite and > 0 s, got -1"),
        (
            ["--max-joint-speed", "0.001", "--fail-on-limit"],
            "--node-time must be >= 0.95",
        ),
    ],
)
def test_track_command_names_a_bad_limit_on_one_line(tmp_path, capsys, flags, needle):
    from hyperarm.cli import main

    out = tmp_path / "out"
    code = main(["track", "--rate", "100", *flags, "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip()
    errors = [ln for ln in err.splitlines() if ln.startswith("hyperarm:")]
    assert code != 0 and needle in err and len(errors) == 1, err
    assert not (out / "samples.csv").exists()


def test_track_command_sets_the_approach_time_and_names_limits_as_typed(tmp_path, capsys):
    from hyperarm.cli import main

    out = tmp_path / "out"
    flags = ["track", "--rate", "100", "--approach-time", "3", "--no-plots", "--quiet"]
    assert main([*flags, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["motion"]["approach_duration"] == 3.0
    code = main([*flags, "--max-joint-speed", "0.001", "--fail-on-limit", "--out", str(out)])
    err = capsys.readouterr().err
    assert code != 0 and "beyond --max-joint-speed = 0.001 rad/s" in err, err
    task = tmp_path / "task.toml"
    task.write_text("[output]\nrate = 100\nmax_joint_speed = 0.001\nfail_on_limit = true\n")
    code = main(["track", "--config", str(task), "--out", str(tmp_path / "t"), "--quiet"])
    err = capsys.readouterr().err
    assert code != 0 and "beyond output.max_joint_speed" in err, err


def test_obstacles_are_checked_at_every_sample():
    sphere = {"shape": "sphere", "center": [0.0, 0.9, 1.0], "radius": 0.05}
    r = ha.track(obstacles=[sphere])
    m = r.motion(rate=1000.0)
    # the closest approach over the samples is no farther than over the nodes
    assert m.report["min_clearance"] <= float(np.min(r.min_clearance)) + 1e-12
    assert m.report["clearance_violations"] == 0 and m.report["ok"]
