"""Beyond the paper (docs/redundancy.md): secondary objectives and obstacle avoidance
through the Python API, the task files and ``hyperarm track``.

Clearances are checked from the exported joint angles (the theta columns of
trajectory.csv) through the full chain (``Arm.joint_frames``) with a distance
computed here in numpy, independently of the core."""

from __future__ import annotations

import csv
import json
import math
import pathlib

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import paths
from hyperarm.cli import main
from hyperarm.errors import ConfigError, InvalidParameterError, ShapeError
from hyperarm.redundancy import link_clearances, manipulability
from hyperarm.tracking import OBJECTIVE_COLUMNS, TRAJECTORY_COLUMNS

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
SLOT = EXAMPLES / "slot.toml"
WALL = [
    {"shape": "box", "min": [0.28, -1.0, 0.5], "max": [0.32, 1.0, 1.12]},
    {"shape": "box", "min": [0.28, -1.0, 1.26], "max": [0.32, 1.0, 2.0]},
]
AVOID = {"link_radius": 0.03, "clearance": 0.02}


def _slot_path():
    return paths.line([0.6, -0.25, 1.2], [0.6, 0.25, 1.2], 21, direction=[1, 0, 0])


# ---- an independent distance --------------------------------------------------


def _sdf(o, p):
    """Signed distance from points p (..., 3) to an obstacle's surface."""
    if o["shape"] == "sphere":
        return np.linalg.norm(p - np.asarray(o["center"]), axis=-1) - o["radius"]
    if o["shape"] == "capsule":
        a, b = np.asarray(o["a"], float), np.asarray(o["b"], float)
        ab = b - a
        t = np.clip(((p - a) @ ab) / max(ab @ ab, 1e-300), 0, 1)
        return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1) - o["radius"]
    lo, hi = np.asarray(o["min"], float), np.asarray(o["max"], float)
    q = np.abs(p - (lo + hi) / 2) - (hi - lo) / 2
    return np.linalg.norm(np.maximum(q, 0), axis=-1) + np.minimum(q.max(axis=-1), 0)


def _segment_distance(o, p0, p1):
    """min over each segment p0[i]-p1[i] of the (convex) sdf: a grid of 201
    samples, then golden section around the best one (vectorised over the
    segments; a single segment gives a float)."""
    p0, p1 = np.atleast_2d(p0), np.atleast_2d(p1)
    u = p1 - p0
    ts = np.linspace(0, 1, 201)
    d = _sdf(o, p0[:, None, :] + ts[None, :, None] * u[:, None, :])
    i = np.argmin(d, axis=1)
    a, b = ts[np.maximum(i - 1, 0)], ts[np.minimum(i + 1, 200)]

    def f(t):
        return _sdf(o, p0 + t[:, None] * u)

    g = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c, e = b - g * (b - a), a + g * (b - a)
        left = f(c) < f(e)
        b = np.where(left, e, b)
        a = np.where(left, a, c)
    best = np.minimum(d[np.arange(len(i)), i], f((a + b) / 2))
    return float(best[0]) if len(best) == 1 else best


def _clearance(arm, theta, obstacles, link_radius):
    """Smallest link-obstacle clearance of each configuration, by the full
    chain's joint centres and the distance above."""
    out = []
    for th in np.asarray(theta).reshape(-1, arm.segments, 2):
        pts = arm.joint_frames(th)[:, :3, 3]
        out.append(
            min(_segment_distance(o, pts[:-1], pts[1:]).min() for o in obstacles) - link_radius
        )
    return np.array(out)


def _read(path):
    """(header, data) of a CSV written by hyperarm, past its comment line."""
    with open(path) as f:
        rows = [r for r in csv.reader(f) if not r[0].startswith("#")]
    return rows[0], np.array(rows[1:], dtype=float)


def _theta_columns(cols, data, n):
    idx = [cols.index(f"theta_{i}_{k}") for i in range(1, n + 1) for k in (1, 2)]
    return data[:, idx].reshape(len(data), n, 2)


# ---- distances and gradients --------------------------------------------------


def _random_obstacles(rng, arm, theta):
    pts = arm.joint_frames(theta)[:, :3, 3]
    p = pts[rng.integers(5, len(pts))]
    return [
        {"shape": "sphere", "center": (p + rng.uniform(-0.1, 0.1, 3)).tolist(), "radius": 0.05},
        {
            "shape": "capsule",
            "a": (p + rng.uniform(-0.1, 0.1, 3)).tolist(),
            "b": (p + rng.uniform(-0.3, 0.3, 3)).tolist(),
            "radius": 0.04,
        },
        {
            "shape": "box",
            "min": (p + rng.uniform(-0.1, 0.0, 3)).tolist(),
            "max": (p + rng.uniform(0.02, 0.1, 3)).tolist(),
        },
    ]


def test_core_distances_match_an_independent_numpy_computation(arm, rng):
    for _ in range(3):
        theta = rng.uniform(-0.26, 0.26, (5, 2))
        obs = _random_obstacles(rng, arm, theta)
        d, grad, points, normals = link_clearances(arm, theta, obs, 0.02)
        assert d.shape == (30, 3) and grad.shape == (30, 3, 5, 2) and points.shape == (30, 3, 3)
        pts = arm.joint_frames(theta)[:, :3, 3]
        for k in range(30):
            for j, o in enumerate(obs):
                ref = _segment_distance(o, pts[k], pts[k + 1]) - 0.02
                assert abs(d[k, j] - ref) < 1e-9, (k, o, d[k, j], ref)


def test_clearance_gradient_matches_central_differences(arm, rng):
    theta = rng.uniform(-0.26, 0.26, (5, 2))
    obs = _random_obstacles(rng, arm, theta)
    d, grad, _, _ = link_clearances(arm, theta, obs, 0.02)
    h = 1e-6
    for j in range(len(obs)):
        k = int(np.argmin(d[:, j]))
        fd = np.zeros((5, 2))
        for m in range(10):
            tp, tm = theta.copy(), theta.copy()
            tp.flat[m] += h
            tm.flat[m] -= h
            fd.flat[m] = (
                link_clearances(arm, tp, obs, 0.02)[0][k, j]
                - link_clearances(arm, tm, obs, 0.02)[0][k, j]
            ) / (2 * h)
        np.testing.assert_allclose(grad[k, j], fd, atol=1e-6)


def test_manipulability_gradient_matches_central_differences(arm, rng):
    theta = rng.uniform(-0.26, 0.26, (5, 2))
    w, g = manipulability(arm, theta)
    assert w > 0 and g.shape == (5, 2)
    h = 1e-6
    fd = np.zeros(10)
    for m in range(10):
        tp, tm = theta.copy(), theta.copy()
        tp.flat[m] += h
        tm.flat[m] -= h
        fd[m] = (manipulability(arm, tp)[0] - manipulability(arm, tm)[0]) / (2 * h)
    np.testing.assert_allclose(g.ravel(), fd, atol=1e-6 * w)


# ---- objectives -----------------------------------------------------------------


@pytest.fixture(scope="module")
def arc21():
    p = paths.paper_arc()
    return paths.waypoints(p.positions[::5], direction=p.directions[::5])


@pytest.fixture(scope="module")
def plain21(arc21):
    return ha.track(ha.Arm.paper(), arc21)


@pytest.mark.parametrize(
    "objectives, name, better",
    [
        ({"joint_limits": 1.0}, "joint_limits", "smaller"),
        (
            {"posture": 2.0, "posture_theta": [[-0.1, 0], [0, 0], [0.2, 0], [0.2, 0], [0, 0]]},
            "posture",
            "smaller",
        ),
        ({"manipulability": 0.5}, "manipulability", "larger"),
    ],
)
def test_objectives_improve_and_keep_the_task(arc21, plain21, objectives, name, better):
    r = ha.track(ha.Arm.paper(), arc21, objectives=objectives)
    assert r.ok and r.all_within_limits
    # the primary task, recomputed on the full chain from theta
    t = r.arm.fk_joints(r.theta)
    pos = np.linalg.norm(t[:, :3, 3] - arc21.positions, axis=1)
    assert np.all(pos <= r.options["tol_pos"]) and np.all(r.dir_err <= r.options["tol_dir"])
    assert np.max(np.abs(r.theta)) <= math.radians(15) + 1e-15
    a, b = float(np.mean(plain21.objectives[name])), float(np.mean(r.objectives[name]))
    assert (b < a) if better == "smaller" else (b > 1.05 * a), (name, a, b)
    if name == "posture":
        pref = np.array(objectives["posture_theta"])
        rms = np.sqrt(np.mean((r.theta - pref) ** 2, axis=(1, 2)))
        np.testing.assert_allclose(r.objectives["posture"], rms, atol=1e-12)
    if name == "joint_limits":
        np.testing.assert_allclose(
            r.objectives["joint_limits"],
            np.mean((r.theta / math.radians(15)) ** 2, axis=(1, 2)),
            atol=1e-12,
        )


def test_motion_objective_trades_against_the_others(arc21):
    arm = ha.Arm.paper()
    jl = ha.track(arm, arc21, objectives={"joint_limits": 1.0})
    both = ha.track(arm, arc21, objectives={"joint_limits": 1.0, "motion": 5.0})
    assert both.ok and np.mean(both.objectives["motion"][1:]) < np.mean(jl.objectives["motion"][1:])
    step = np.linalg.norm(np.diff(both.theta.reshape(21, 10), axis=0), axis=1)
    np.testing.assert_allclose(both.objectives["motion"][1:], step, atol=1e-12)


def test_objective_columns_and_summary(tmp_path, arc21):
    r = ha.track(ha.Arm.paper(), arc21, objectives={"joint_limits": 1.0})
    cols, data = r.trajectory_table()
    base = TRAJECTORY_COLUMNS + [f"{s}_{i}" for i in range(1, 6) for s in ("beta", "alpha")]
    base += [f"theta_{i}_{k}" for i in range(1, 6) for k in (1, 2)]
    assert cols == base + OBJECTIVE_COLUMNS
    np.testing.assert_array_equal(data[:, -2], r.objectives["manipulability"])
    s = r.summary()
    assert s["objectives"]["weights"] == {"joint_limits": 1.0}
    assert set(s["objectives"]["values"]) == {"joint_limits", "posture", "manipulability", "motion"}
    assert "avoidance" not in s
    json.dumps(s, allow_nan=False)
    # without objectives and obstacles the table is the paper's
    plain_cols, _ = ha.track(ha.Arm.paper(), arc21, node_time=0.05).trajectory_table()
    assert plain_cols == base


# ---- obstacles --------------------------------------------------------------------


@pytest.fixture(scope="module")
def slot_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("slot") / "o"
    assert main(["track", "--config", str(SLOT), "--out", str(out), "--quiet", "--no-plots"]) == 0
    return out


def test_slot_example_keeps_the_clearance_from_the_exported_angles(slot_run):
    cols, data = _read(slot_run / "trajectory.csv")
    arm = ha.Arm.paper()
    n_issue3 = len(TRAJECTORY_COLUMNS) + 20
    assert cols[n_issue3:] == ["min_clearance"]
    theta = _theta_columns(cols, data, 5)
    d = _clearance(arm, theta, WALL, 0.03)
    assert np.all(d >= 0.02), d.min()
    np.testing.assert_allclose(data[:, -1], d, atol=1e-9)
    s = json.loads((slot_run / "summary.json").read_text())
    assert s["ok"] is True and s["avoidance"]["clearance"] == 0.02
    assert s["avoidance"]["min_clearance"] >= 0.02 and s["avoidance"]["nodes_below_clearance"] == 0
    assert s["obstacles"] == WALL
    assert s["max_pos_err"] <= 1e-6


def test_the_plain_tracker_on_the_slot_path_hits_the_wall(tmp_path):
    # the same task file without its obstacles
    text = SLOT.read_text()
    plain = tmp_path / "plain.toml"
    plain.write_text(text.split("# the wall below")[0] + "[output]\nplots = false\n")
    out = tmp_path / "o"
    assert main(["track", "--config", str(plain), "--out", str(out), "--quiet"]) == 0
    cols, data = _read(out / "trajectory.csv")
    assert "min_clearance" not in cols
    d = _clearance(ha.Arm.paper(), _theta_columns(cols, data, 5), WALL, 0.03)
    assert d.min() < 0.0, d.min()  # the links enter the wall
    assert np.sum(d < 0.02) >= 15


def test_obstacles_reach_the_pictures_and_the_viewer(tmp_path):
    path = paths.line([0.6, -0.25, 1.2], [0.6, 0.25, 1.2], 6, direction=[1, 0, 0])
    r = ha.track(ha.Arm.paper(), path, obstacles=WALL, avoidance=AVOID, node_time=0.2)
    assert r.ok and r.extra["obstacles"] == WALL
    names = r.plot(tmp_path)
    assert "configurations.png" in names and (tmp_path / "configurations.png").stat().st_size > 0
    from hyperarm.viz.viewer import html_document

    doc = html_document(r.arm, r.theta, path.positions, obstacles=r.extra["obstacles"])
    assert '"obstacles":[[' in doc


def test_unavoidable_contact_fails_with_link_obstacle_and_distance(tmp_path, capsys):
    p = paths.paper_arc()
    target = p.positions[30].tolist()
    f = tmp_path / "task.toml"
    f.write_text(
        "[path]\nkind = 'paper-arc'\nnodes = 11\n"
        f"[[obstacle]]\nshape = 'sphere'\ncenter = {target}\nradius = 0.05\n"
        "[avoidance]\nlink_radius = 0.02\nclearance = 0.01\n[output]\nplots = false\n"
    )
    code = main(["track", "--config", str(f), "--out", str(tmp_path / "o"), "--quiet"])
    assert code == 3
    err = capsys.readouterr().err
    assert "obstacle 0 (sphere)" in err and "link" in err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["ok"] is False
    bad = [x for x in s["failures"] if x["obstacle"] is not None]
    assert bad and all(isinstance(x["link"], int) and x["distance"] is not None for x in bad)
    assert any(x["node"] == 3 for x in bad)


# ---- bad inputs --------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, cls, fragment",
    [
        (
            {"objectives": {"speed": 1.0}},
            InvalidParameterError,
            "objectives.speed is not a known key",
        ),
        (
            {"objectives": {"motion": -1.0}},
            InvalidParameterError,
            "objectives.motion must be finite and >= 0, got -1",
        ),
        (
            {"objectives": {"posture": 1.0, "posture_theta": np.zeros((4, 2))}},
            ShapeError,
            "objectives.posture_theta",
        ),
        (
            {"objectives": {"posture_theta": np.zeros((5, 2))}},
            InvalidParameterError,
            "without objectives.posture",
        ),
        (
            {"obstacles": [{"shape": "sphere", "center": [0, 0, 0], "radius": -1}]},
            InvalidParameterError,
            "obstacles[0].radius must be finite and > 0 m, got -1",
        ),
        (
            {"obstacles": [{"shape": "cone"}]},
            InvalidParameterError,
            "obstacles[0].shape must be one of",
        ),
        (
            {"obstacles": [{"shape": "box", "min": [0, 0, 0], "max": [1, 0, 1]}]},
            InvalidParameterError,
            "obstacles[0].min[1] must be < max[1]",
        ),
        (
            {"obstacles": [{"shape": "capsule", "a": [0, 0, 0], "radius": 0.1}]},
            InvalidParameterError,
            "obstacles[0].b is required",
        ),
        (
            {"obstacles": [{"shape": "sphere", "center": [0, 0], "radius": 0.1}]},
            ShapeError,
            "obstacles[0].center",
        ),
        (
            {"obstacles": [{"shape": "sphere", "centre": [0, 0, 0], "radius": 0.1}]},
            InvalidParameterError,
            "obstacles[0].centre is not a known key",
        ),
        (
            {"obstacles": {"shape": "sphere"}},
            InvalidParameterError,
            "obstacles must be a list of dicts",
        ),
        (
            {"avoidance": {"link_radius": -0.1}},
            InvalidParameterError,
            "avoidance.link_radius must be finite and >= 0 m",
        ),
        (
            {"avoidance": {"clearence": 0.1}},
            InvalidParameterError,
            "avoidance.clearence is not a known key",
        ),
        (
            {"objectives": {"joint_limits": 1.0}, "coordinates": "equivalent"},
            InvalidParameterError,
            "coordinates must be joint",
        ),
    ],
)
def test_bad_api_inputs(kwargs, cls, fragment):
    path = paths.line([0.6, -0.25, 1.2], [0.6, 0.25, 1.2], 2, direction=[1, 0, 0])
    with pytest.raises(cls) as e:
        ha.track(ha.Arm.paper(), path, **kwargs)
    assert fragment in str(e.value), str(e.value)


@pytest.mark.parametrize(
    "text, fragment",
    [
        (
            "[[obstacle]]\nshape='sphere'\ncenter=[0,0,1]\nradius=0.1\n[[obstacle]]\nshape='sphere'\ncenter=[0,0,2]\nradius=0.1\n"
            "[[obstacle]]\nshape='sphere'\ncenter=[0,0,3]\nradius=-1\n",
            "obstacle[2].radius must be > 0, got -1",
        ),
        (
            "[[obstacle]]\nshape='box'\nmin=[0,0,0]\nmax=[1,1,0]\n",
            "obstacle[0].min[2] must be < max[2] = 0.0, got 0.0",
        ),
        (
            "[[obstacle]]\nshape='sphere'\ncenter=[0,0]\nradius=1\n",
            "obstacle[0].center must be a 3-vector",
        ),
        ("[[obstacle]]\nshape='sphere'\nradius=1\n", "obstacle[0].center is required"),
        ("[[obstacle]]\ncenter=[0,0,0]\nradius=1\n", "obstacle[0].shape is required"),
        ("[[obstacle]]\nshape='torus'\n", "obstacle[0].shape must be one of"),
        (
            "[[obstacle]]\nshape='sphere'\ncenter=[0,0,0]\nradius=1\nmin=[0,0,0]\n",
            "obstacle[0].min does not apply",
        ),
        (
            "[[obstacle]]\nshape='capsule'\na=[0,0,0]\nb=[0,0,1]\nradius='big'\n",
            "obstacle[0].radius must be a number",
        ),
        ("[avoidance]\nclearance=-0.01\n", "avoidance.clearance must be >= 0, got -0.01"),
        ("[avoidance]\ngain=0\n", "avoidance.gain must be > 0, got 0"),
        ("[avoidance]\nradius=0.1\n", "avoidance.radius is not a known key"),
        ("[objectives]\nspeed=1\n", "objectives.speed is not a known key"),
        ("[objectives]\nmotion=-2\n", "objectives.motion must be >= 0, got -2"),
        ("[objectives]\nposture_theta=[[0,0]]\n", "objectives.posture (the weight) is required"),
        ("[objectives]\nposture=1\nposture_theta=[[0,0],[0,0]]\n", "objectives.posture_theta"),
        (
            "[objectives]\nposture=1\nposture_theta=[[0,0,0]]\n",
            "must be a list of [theta_i1, theta_i2] pairs",
        ),
    ],
)
def test_bad_task_files(tmp_path, capsys, text, fragment):
    f = tmp_path / "task.toml"
    f.write_text("[path]\nkind='paper-arc'\nnodes=2\n" + text)
    code = main(
        ["track", "--config", str(f), "--out", str(tmp_path / "o"), "--quiet", "--no-plots"]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert str(f) in err[0] and fragment in err[0], err[0]


def test_task_tables_parse_into_track_arguments():
    from hyperarm import config

    task = config.parse_task(SLOT.read_text(), source="slot.toml")
    opts = config.redundancy_options(task)
    assert opts["obstacles"] == WALL and opts["avoidance"] == AVOID
    assert set(config.EXTRA_TABLES) >= {"objectives", "obstacle", "avoidance"}
    t = config.parse_task("[objectives]\nposture = 1\nposture_theta_deg = [[10, 0], [0, 5]]\n")
    np.testing.assert_allclose(
        t.extra["objectives"]["posture_theta"], np.radians([[10, 0], [0, 5]])
    )
    with pytest.raises(ConfigError, match="both given"):
        config.parse_task(
            "[objectives]\nposture=1\nposture_theta=[[0,0]]\nposture_theta_deg=[[0,0]]\n"
        )
