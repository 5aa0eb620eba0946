"""Bad inputs across the Python API and the command line (docs/errors.md).

One table row per bad input: the Python API rows assert the error class and
a fragment of the message; the command-line rows assert the documented exit
code, exactly one line ``hyperarm: error: ...`` on stderr with the fragment,
and no traceback (``--debug`` adds the traceback). Extend the tables as new
entry points land. See docs/errors.md.
"""

from __future__ import annotations

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import _io
from hyperarm.cli import EXIT_INTERNAL, EXIT_IO, EXIT_PLANNING, EXIT_USAGE, main

PAPER = ha.Arm.paper()
Q0 = np.zeros(10)
TH0 = np.zeros((5, 2))


def _nan_at(shape, index):
    a = np.zeros(shape)
    a[index] = np.nan
    return a


def _urdf_with(tmp, text):
    p = tmp / "arm.urdf"
    p.write_text(text)
    return p


def _prismatic_urdf(tmp):
    text = ha.Arm(segments=1, subsegments=1).to_urdf()
    return _urdf_with(tmp, text.replace('type="revolute"', 'type="prismatic"', 1))


def _foreign_folder(tmp):
    d = tmp / "theirs"
    d.mkdir()
    (d / "notes.txt").write_text("not hyperarm's")
    return d


def _track2(**options):
    return ha.track(ha.Arm(segments=2, subsegments=2), _line(), **options)


def _line():
    return ha.paths.line([0.0, 0.0, 0.3], [0.0, 0.1, 0.35], nodes=3, direction=(0, 0, 1))


# (id, call(tmp_path), error class, fragment of the message)
API_CASES = [
    # arrays: NaN / inf, shapes, dtypes
    ("fk-nan", lambda t: PAPER.fk(_nan_at(10, 4)), ha.NonFiniteError, "q[4] must be finite"),
    (
        "fk-inf-batch",
        lambda t: PAPER.fk(np.full((3, 10), np.inf)),
        ha.NonFiniteError,
        "q[0][0] must be finite, got inf",
    ),
    # batches of 256 or more run in parallel blocks and check their inputs there
    (
        "fk-nan-parallel-batch",
        lambda t: PAPER.fk(_nan_at((1003, 10), (517, 3))),
        ha.NonFiniteError,
        "q[517][3] must be finite, got NaN",
    ),
    (
        "jacobian-inf-parallel-batch",
        lambda t: PAPER.jacobian(np.where(np.arange(3000).reshape(300, 10) == 2999, np.inf, 0.1)),
        ha.NonFiniteError,
        "q[299][9] must be finite, got inf",
    ),
    ("fk-strings", lambda t: PAPER.fk(["a"] * 10), ha.DTypeError, "q: expected"),
    ("fk-ragged", lambda t: PAPER.fk([[0.0] * 10, [0.0]]), ha.DTypeError, "could not convert"),
    (
        "fk_joints-shape",
        lambda t: PAPER.fk_joints(np.zeros((4, 2))),
        ha.ShapeError,
        "theta: expected shape (5, 2)",
    ),
    (
        "joint_jacobian-nan",
        lambda t: PAPER.joint_jacobian(_nan_at((5, 2), (2, 1))),
        ha.NonFiniteError,
        "theta[2][1] must be finite",
    ),
    (
        "segment_frames-batch",
        lambda t: PAPER.segment_frames(np.zeros((2, 10))),
        ha.ShapeError,
        "one configuration",
    ),
    (
        "fk_chain-length",
        lambda t: PAPER.fk_chain(np.zeros(59)),
        ha.ShapeError,
        "angles: expected shape (60,)",
    ),
    (
        "check_limits-beyond",
        lambda t: PAPER.check_limits(np.full((5, 2), 0.3)),
        ha.JointLimitError,
        "theta[0][0] = 0.3 rad is outside the joint limit",
    ),
    (
        "within_limits-shape",
        lambda t: PAPER.within_limits(np.zeros((3, 2))),
        ha.ShapeError,
        "theta: expected shape (5, 2)",
    ),
    (
        "within_limits-text",
        lambda t: PAPER.within_limits("x"),
        ha.DTypeError,
        "theta: expected an array of numbers",
    ),
    # the arm model
    ("arm-segments-0", lambda t: ha.Arm(segments=0), ha.InvalidParameterError, ">= 1, got 0"),
    (
        "arm-segments-huge",
        lambda t: ha.Arm(segments=2**70),
        ha.InvalidParameterError,
        "segments must be <= 256",
    ),
    (
        "arm-segments-float",
        lambda t: ha.Arm(segments=5.0),
        ha.InvalidParameterError,
        "segments must be an integer, got 5.0",
    ),
    (
        "arm-subsegments-0",
        lambda t: ha.Arm(subsegments=0),
        ha.InvalidParameterError,
        "subsegments must be >= 1, got 0",
    ),
    (
        "arm-subsegments-huge",
        lambda t: ha.Arm(subsegments=100000),
        ha.InvalidParameterError,
        "subsegments must be <= 256",
    ),
    (
        "arm-base-far",
        lambda t: ha.Arm(base=np.array([[1, 0, 0, 0], [0, 1, 0, 2e6], [0, 0, 1, 0], [0, 0, 0, 1]])),
        ha.InvalidParameterError,
        "base translation must be within +-1000000 m per axis, got 2000000",
    ),
    (
        "arm-limit-negative",
        lambda t: ha.Arm(joint_limit_deg=-1.0),
        ha.InvalidParameterError,
        "joint_limit_deg must be in [0, 90) deg, got -1",
    ),
    (
        "arm-limit-text",
        lambda t: ha.Arm(joint_limit_deg="15"),
        ha.InvalidParameterError,
        "joint_limit_deg must be a number",
    ),
    (
        "arm-limit-90",
        lambda t: ha.Arm(joint_limit_deg=90.0),
        ha.InvalidParameterError,
        "joint_limit_deg must be in [0, 90) deg, got 90",
    ),
    (
        "arm-limits-inverted",
        lambda t: ha.Arm(segments=1, joint_limits=[[[0.2, 0.1], [-0.1, 0.1]]]),
        ha.InvalidParameterError,
        "must be <= the upper limit 0.1, got 0.2",
    ),
    (
        "arm-base-scaled",
        lambda t: ha.Arm(base=np.diag([2.0, 2.0, 2.0, 1.0])),
        ha.InvalidParameterError,
        "base rotation must be a proper rotation",
    ),
    (
        "arm-base-row",
        lambda t: ha.Arm(base=2 * np.eye(4)),
        ha.InvalidParameterError,
        "base last row must be [0, 0, 0, 1]",
    ),
    (
        "arm-base-nan",
        lambda t: ha.Arm(
            base=np.array([[1, 0, 0, np.nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
        ),
        ha.NonFiniteError,
        "base[0][3] must be finite, got NaN",
    ),
    # the cable model
    (
        "cables-count",
        lambda t: ha.Arm(cables={"count": 2}),
        ha.InvalidParameterError,
        "cables.count must be >= 3, got 2",
    ),
    (
        "cables-key",
        lambda t: ha.Arm(cables={"holes": 0.01}),
        ha.InvalidParameterError,
        "cables.holes is not a cable routing key",
    ),
    (
        "cables-radius-huge",
        lambda t: ha.Arm(cables={"hole_radius": 1e6}),
        ha.InvalidParameterError,
        "hole_radius must be <= 1000 m",
    ),
    (
        "cables-drum-zero",
        lambda t: ha.Arm(cables={"drum_radius": 0.0}),
        ha.InvalidParameterError,
        "drum_radius must be finite and > 0 m",
    ),
    (
        "cables-inconsistent",
        lambda t: PAPER.joint_angles_from_cables(PAPER.cable_rest_lengths() + [[1e-3, 0, 0]] * 5),
        ha.InvalidParameterError,
        "consistent with the cable routing",
    ),
    (
        "cables-tolerance-zero",
        lambda t: PAPER.joint_angles_from_cables(PAPER.cable_rest_lengths(), tolerance=0.0),
        ha.InvalidParameterError,
        "options.tolerance must be finite and > 0 m",
    ),
    (
        "cables-tolerance-text",
        lambda t: PAPER.joint_angles_from_cables(PAPER.cable_rest_lengths(), tolerance="x"),
        ha.InvalidParameterError,
        "tolerance must be a number",
    ),
    (
        "cables-rates-nan",
        lambda t: PAPER.cable_velocities(TH0, _nan_at((5, 2), (0, 0))),
        ha.NonFiniteError,
        "theta_dot[0][0] must be finite",
    ),
    # files: URDF import and export
    (
        "urdf-missing",
        lambda t: ha.Arm.from_urdf(t / "none.urdf"),
        ha.InputFileNotFoundError,
        "URDF file not found",
    ),
    (
        "urdf-not-xml",
        lambda t: ha.Arm.from_urdf(_urdf_with(t, "<robot><link")),
        ha.ConfigError,
        "not well-formed XML",
    ),
    ("urdf-folder", lambda t: ha.Arm.from_urdf(t), ha.ConfigError, "is a folder"),
    (
        "urdf-prismatic",
        lambda t: ha.Arm.from_urdf(_prismatic_urdf(t)),
        ha.ConfigError,
        "is prismatic",
    ),
    (
        "urdf-out-missing-folder",
        lambda t: PAPER.to_urdf(t / "no" / "arm.urdf"),
        ha.OutputError,
        "does not exist",
    ),
    # output folders
    (
        "outdir-foreign",
        lambda t: _io.check_run(_foreign_folder(t), force=False),
        ha.OutputError,
        "use force=True",
    ),
    # paths and tracking
    (
        "line-zero-direction",
        lambda t: ha.paths.line([0, 0, 1], [0, 0, 2], nodes=3, direction=(0, 0, 0)),
        ha.InvalidParameterError,
        "must be a non-zero vector",
    ),
    (
        "line-nodes-1",
        lambda t: ha.paths.line([0, 0, 1], [0, 0, 2], nodes=1),
        ha.InvalidParameterError,
        "nodes must be >= 2, got 1",
    ),
    (
        "line-nodes-huge",
        lambda t: ha.paths.line([0, 0, 1], [0, 0, 2], nodes=10**9),
        ha.InvalidParameterError,
        "nodes must be <= 1000000",
    ),
    (
        "track-dt-zero",
        lambda t: _track2(dt=0),
        ha.InvalidParameterError,
        "dt must be finite and > 0 s, got 0",
    ),
    (
        "track-gain-negative",
        lambda t: _track2(gain=-1.0),
        ha.InvalidParameterError,
        "must be finite and > 0 1/s, got -1",
    ),
    (
        "track-gain-bound",
        lambda t: _track2(gain=1e4),
        ha.InvalidParameterError,
        "gain must be finite, > 0 and < 2 / dt = 2000 1/s, got 10000",
    ),
    (
        "track-gain-huge",
        lambda t: _track2(gain_direction=1.7e308),
        ha.InvalidParameterError,
        "gain_direction must be finite, > 0 and < 2 / dt = 2000 1/s, got 1.7e308",
    ),
    (
        "track-gain-bound-dt",
        lambda t: _track2(gain=50.0, dt=0.05, node_time=0.1),
        ha.InvalidParameterError,
        "gain must be finite, > 0 and < 2 / dt = 40 1/s, got 50",
    ),
    (
        "track-approach-gain-bound",
        lambda t: _track2(approach_gain=200.0),
        ha.InvalidParameterError,
        "approach_gain must be finite, > 0 and < 2 / approach.dt = 200 1/s, got 200",
    ),
    (
        "track-time-limit-text",
        lambda t: _track2(time_limit="10"),
        ha.InvalidParameterError,
        "time_limit must be a number or None, got '10'",
    ),
    (
        "track-time-limit-exceeded",
        lambda t: ha.track(time_limit=1e-9),
        ha.TimeLimitError,
        "time_limit exceeded: ",
    ),
    (
        "rust-panic",
        lambda t: ha._core._panic("index out of bounds"),
        ha.InternalError,
        "internal error in hyperarm: index out of bounds; please report this as a bug",
    ),
    (
        "track-tol-nan",
        lambda t: _track2(tol_pos=float("nan")),
        ha.InvalidParameterError,
        "tol_pos must be finite and > 0 m, got NaN",
    ),
    (
        "track-unknown-option",
        lambda t: _track2(gian=5),
        ha.InvalidParameterError,
        "gian is not a tracking option",
    ),
    (
        "track-start-beyond-limits",
        lambda t: _track2(start=np.full((2, 2), 0.9)),
        ha.JointLimitError,
        "start[0][0] = 0.9 rad is outside the joint limit",
    ),
    (
        "track-approach-iterations",
        lambda t: _track2(approach_max_iterations=0),
        ha.InvalidParameterError,
        "approach_max_iterations must be in 1..=",
    ),
    # redundancy: objectives, obstacles, avoidance
    (
        "obstacle-shape",
        lambda t: _track2(obstacles=[{"shape": "cone", "center": [0, 0, 1], "radius": 0.1}]),
        ha.InvalidParameterError,
        'obstacles[0].shape must be one of ["sphere", "capsule", "box"], got "cone"',
    ),
    (
        "obstacle-radius",
        lambda t: _track2(obstacles=[{"shape": "sphere", "center": [0, 0, 1], "radius": -0.1}]),
        ha.InvalidParameterError,
        "obstacles[0].radius must be finite and > 0 m",
    ),
    (
        "obstacle-nan",
        lambda t: _track2(obstacles=[{"shape": "sphere", "center": [0, np.nan, 1], "radius": 0.1}]),
        ha.NonFiniteError,
        "obstacles[0].center[1] must be finite",
    ),
    (
        "obstacle-key",
        lambda t: _track2(obstacles=[{"shape": "sphere", "centre": [0, 0, 1], "radius": 0.1}]),
        ha.InvalidParameterError,
        "obstacles[0].centre is not a known key",
    ),
    (
        "objective-unknown",
        lambda t: _track2(objectives={"happiness": 1.0}),
        ha.InvalidParameterError,
        "objectives.happiness is not a known key",
    ),
    (
        "objective-negative",
        lambda t: _track2(objectives={"posture": -1.0}),
        ha.InvalidParameterError,
        "objectives.posture must be finite and >= 0",
    ),
    (
        "avoidance-negative",
        lambda t: _track2(
            obstacles=[{"shape": "sphere", "center": [0, 0, 1], "radius": 0.1}],
            avoidance={"clearance": -1},
        ),
        ha.InvalidParameterError,
        "avoidance.clearance must be finite and >= 0 m",
    ),
]


def _check_api_error(e: pytest.ExceptionInfo, fragment: str) -> None:
    """The message holds the fragment; the class is a HyperarmError and, for bad
    values, a ValueError (or FileNotFoundError) too."""
    assert fragment in str(e.value), str(e.value)
    assert isinstance(e.value, ha.HyperarmError)
    if not isinstance(e.value, (ha.PlanningError, ha.InternalError, ha.OutputError)):
        assert isinstance(e.value, ValueError) or isinstance(e.value, FileNotFoundError)


@pytest.mark.parametrize(
    "call, cls, fragment", [c[1:] for c in API_CASES], ids=[c[0] for c in API_CASES]
)
def test_api_bad_input(call, cls, fragment, tmp_path):
    with pytest.raises(cls) as e:
        call(tmp_path)
    _check_api_error(e, fragment)


# classes of bad input: one test each, every member named in the message


@pytest.mark.parametrize(
    "q, fragment",
    [
        (np.zeros(9), "expected shape (10,) or (k, 10)"),
        (np.zeros(0), "got (0,)"),
        (np.zeros((2, 3, 10)), "got (2, 3, 10)"),
        (1.0, "got ()"),
    ],
    ids=["fk-short", "fk-empty", "fk-3d", "fk-scalar"],
)
def test_fk_refuses_arrays_of_the_wrong_shape(q, fragment):
    with pytest.raises(ha.ShapeError) as e:
        PAPER.fk(q)
    _check_api_error(e, fragment)


@pytest.mark.parametrize(
    "dtype, name",
    [(complex, "complex128"), (object, "object"), (bool, "bool")],
    ids=["fk-complex", "fk-object", "fk-bool"],
)
def test_fk_refuses_arrays_that_are_not_real_numbers(dtype, name):
    with pytest.raises(ha.DTypeError) as e:
        PAPER.fk(np.zeros(10, dtype=dtype))
    _check_api_error(e, f"dtype {name}")


@pytest.mark.parametrize(
    "length, shown",
    [(0.0, "0"), (float("nan"), "NaN"), (4.4e291, "4.4e291")],
    ids=["arm-link-zero", "arm-link-nan", "arm-link-huge"],
)
def test_arm_refuses_link_lengths_outside_0_to_1000_m(length, shown):
    with pytest.raises(ha.InvalidParameterError) as e:
        ha.Arm(link_length=length)
    _check_api_error(e, f"link_length must be finite, > 0 and <= 1000 m, got {shown}")


@pytest.mark.parametrize(
    "limit, shown",
    [(0.0, "0"), (-5, "-5"), (float("nan"), "NaN"), (float("inf"), "inf")],
    ids=[
        "track-time-limit-zero",
        "track-time-limit-negative",
        "track-time-limit-nan",
        "track-time-limit-inf",
    ],
)
def test_track_refuses_time_limits_that_are_not_positive_and_finite(limit, shown):
    with pytest.raises(ha.InvalidParameterError) as e:
        _track2(time_limit=limit)
    _check_api_error(e, f"time_limit must be finite and > 0 s, got {shown}")


# ---------------------------------------------------------------- command line


def _files(tmp):
    """The input files of the command-line rows."""
    files = {
        "seg0.toml": "[arm]\nsegments = 0\n",
        "typo.toml": "[arm]\nsegmnts = 5\n",
        "broken.toml": "[arm\nsegments = 5\n",
        "dt.toml": "[solver]\ndt = -1.0\n",
        "table.toml": "[arms]\nsegments = 5\n",
        "type.toml": '[arm]\nsegments = "five"\n',
        "far.toml": '[path]\nkind = "line"\nstart = [0.0, 0.0, 1.0]\nend = [9.0, 9.0, 9.0]\n'
        "nodes = 2\n",
        "nan.csv": "x,y,z\n0.3,0.2,1.4\n0.3,nan,1.4\n",
        "header.csv": "x,y\n1,2\n",
        "text.csv": "x,y,z\n0.3,0.2,one\n0.3,0.2,1.4\n",
        "single.csv": "x,y,z\n0.3,0.2,1.4\n",
        "obstacle.toml": '[[obstacle]]\nshape = "cone"\ncenter = [0.0, 0.0, 1.0]\nradius = 0.1\n',
        "objective.toml": "[objectives]\nhappiness = 1.0\n",
        "time_limit.toml": "[solver]\ntime_limit = -1.0\n",
        "time_limit_text.toml": '[solver]\ntime_limit = "1 h"\n',
        "gain.toml": "[solver]\ngain = 2500.0\n",
        "approach_gain.toml": "[solver.approach]\ngain = 500.0\n",
    }
    for name, text in files.items():
        (tmp / name).write_text(text)
    _foreign_folder(tmp)
    return tmp


# (id, argv with {t} for the temporary folder, exit code, fragment of the error line)
CLI_CASES = [
    ("no-command", ["no-such-command"], EXIT_USAGE, "invalid choice: 'no-such-command'"),
    ("bad-int", ["dh-table", "--segments", "x"], EXIT_USAGE, "invalid int value: 'x'"),
    ("segments-0", ["dh-table", "--segments", "0"], EXIT_USAGE, "segments must be >= 1, got 0"),
    ("subsegments-0", ["dh-table", "--subsegments", "0"], EXIT_USAGE, "subsegments must be >= 1"),
    (
        "limit-95",
        ["dh-table", "--joint-limit-deg", "95"],
        EXIT_USAGE,
        "--joint-limit-deg must be in [0, 90) deg, got 95",
    ),
    ("link-negative", ["fk", "--link-length", "-1"], EXIT_USAGE, "--link-length must be finite"),
    ("fk-q-text", ["fk", "--q", "1,2,x"], EXIT_USAGE, "--q: expected comma-separated numbers"),
    ("fk-q-short", ["fk", "--q", "1,2"], EXIT_USAGE, "q: expected shape (10,)"),
    ("fk-q-nan", ["fk", "--q", "nan" + ",0" * 9], EXIT_USAGE, "q[0] must be finite, got NaN"),
    ("urdf-out", ["urdf", "--out", "{t}/no/a.urdf"], EXIT_IO, "does not exist"),
    ("mjcf-out", ["mjcf", "--out", "/proc/self/hyperarm.xml"], EXIT_IO, "cannot write"),
    ("task-missing", ["track", "--config", "{t}/none.toml"], EXIT_IO, "task file not found"),
    ("task-seg0", ["track", "--config", "{t}/seg0.toml"], EXIT_USAGE, "segments must be >= 1"),
    ("task-typo", ["track", "--config", "{t}/typo.toml"], EXIT_USAGE, "is not a known key"),
    ("task-table", ["track", "--config", "{t}/table.toml"], EXIT_USAGE, "is not a known table"),
    ("task-type", ["track", "--config", "{t}/type.toml"], EXIT_USAGE, "arm.segments must be"),
    ("task-toml", ["track", "--config", "{t}/broken.toml"], EXIT_USAGE, "malformed TOML"),
    (
        "task-dt",
        ["track", "--config", "{t}/dt.toml"],
        EXIT_USAGE,
        "dt.toml: solver.dt must be finite and > 0 s",
    ),
    ("task-obstacle", ["track", "--config", "{t}/obstacle.toml"], EXIT_USAGE, "must be one of"),
    ("task-objective", ["track", "--config", "{t}/objective.toml"], EXIT_USAGE, "happiness"),
    ("csv-nan", ["track", "--waypoints", "{t}/nan.csv"], EXIT_USAGE, "line 3: column y must be"),
    ("csv-header", ["track", "--waypoints", "{t}/header.csv"], EXIT_USAGE, "header must be"),
    ("csv-text", ["track", "--waypoints", "{t}/text.csv"], EXIT_USAGE, "not a number: 'one'"),
    ("csv-single", ["track", "--waypoints", "{t}/single.csv"], EXIT_USAGE, "at least 2"),
    ("csv-missing", ["track", "--waypoints", "{t}/none.csv"], EXIT_IO, "waypoint file not found"),
    ("nodes-0", ["track", "--nodes", "0"], EXIT_USAGE, "--nodes must be >= 2, got 0"),
    ("dt-0", ["track", "--dt", "0"], EXIT_USAGE, "--dt must be finite and > 0 s, got 0"),
    (
        "gain-negative",
        ["track", "--gain", "-5"],
        EXIT_USAGE,
        "--gain must be finite and > 0 1/s, got -5",
    ),
    ("tol-0", ["track", "--tol-pos", "0"], EXIT_USAGE, "--tol-pos must be finite and > 0 m, got 0"),
    (
        "gain-bound",
        ["track", "--gain", "5000"],
        EXIT_USAGE,
        "--gain must be finite, > 0 and < 2 / dt = 2000 1/s, got 5000",
    ),
    (
        "gain-bound-dt",
        ["track", "--gain", "100", "--dt", "0.05", "--node-time", "0.1"],
        EXIT_USAGE,
        "< 2 / dt = 40 1/s, got 100",
    ),
    ("task-gain", ["track", "--config", "{t}/gain.toml"], EXIT_USAGE, "< 2 / dt = 2000 1/s"),
    (
        "task-approach-gain",
        ["track", "--config", "{t}/approach_gain.toml"],
        EXIT_USAGE,
        "approach_gain.toml: solver.approach.gain must be finite, > 0 and < 2 / approach.dt"
        " = 200 1/s, got 500",
    ),
    (
        "time-limit-0",
        ["track", "--time-limit", "0"],
        EXIT_USAGE,
        "--time-limit must be finite and > 0 s, got 0",
    ),
    ("time-limit-text", ["track", "--time-limit", "x"], EXIT_USAGE, "invalid float value: 'x'"),
    (
        "time-limit-inf",
        ["track", "--time-limit", "inf"],
        EXIT_USAGE,
        "--time-limit must be finite and > 0 s, got inf",
    ),
    (
        "task-time-limit",
        ["track", "--config", "{t}/time_limit.toml"],
        EXIT_USAGE,
        "solver.time_limit must be finite and > 0 s, got -1",
    ),
    (
        "task-time-limit-text",
        ["track", "--config", "{t}/time_limit_text.toml"],
        EXIT_USAGE,
        "solver.time_limit must be a number, got '1 h'",
    ),
    (
        "time-limit-exceeded",
        ["track", "--time-limit", "1e-9", "--no-plots", "--quiet"],
        EXIT_PLANNING,
        "time_limit exceeded: ",
    ),
    (
        "damping-negative",
        ["track", "--damping", "-1"],
        EXIT_USAGE,
        "--damping must be finite and >= 0, got -1",
    ),
    ("rate-0", ["track", "--rate", "0"], EXIT_USAGE, "--rate must be finite and > 0 Hz"),
    (
        "node-time",
        ["track", "--node-time", "0.0001", "--dt", "0.001"],
        EXIT_USAGE,
        "--node-time must be finite and >= dt",
    ),
    ("direction-zero", ["track", "--direction", "0,0,0"], EXIT_USAGE, "non-zero vector"),
    ("direction-text", ["track", "--direction", "1,x,0"], EXIT_USAGE, "expected x,y,z numbers"),
    ("start-shape", ["track", "--start-pose", "1,2,3"], EXIT_USAGE, "--start-pose: expected 10"),
    (
        "start-limits",
        ["track", "--start-pose", "0.9" + ",0" * 9],
        EXIT_USAGE,
        "--start-pose angle 1 (theta_1_1) = 0.9 rad is outside the joint limit",
    ),
    ("out-foreign", ["track", "--out", "{t}/theirs"], EXIT_IO, "not written by hyperarm"),
    ("out-unwritable", ["track", "--out", "/proc/self/hyperarm"], EXIT_IO, "/proc/self/hyperarm"),
    ("view-missing", ["view", "--trajectory", "{t}/none"], EXIT_IO, "trajectory file not found"),
    ("bench-option", ["bench", "--repeat", "0"], EXIT_USAGE, "unrecognized arguments: --repeat"),
    (
        "bench-json-out",
        ["bench", "--quick", "--no-pinocchio", "--no-batch", "--json", "{t}/no/b.json"],
        EXIT_IO,
        "does not exist",
    ),
    (
        "unreachable",
        ["track", "--config", "{t}/far.toml", "--no-plots", "--quiet"],
        EXIT_PLANNING,
        "node 1 (9, 9, 9) m cannot be reached: beyond reach",
    ),
    (
        "unreachable-allowed",
        ["track", "--config", "{t}/far.toml", "--no-plots", "--quiet", "--allow-unreachable"],
        EXIT_PLANNING,
        "1 of 2 nodes failed",
    ),
]


def _run(argv, tmp, capsys):
    args = [a.replace("{t}", str(tmp)) for a in argv]
    if args[0] == "track" and "--out" not in args:
        args += ["--out", str(tmp / "out")]
    rc = main(args)
    cap = capsys.readouterr()
    return rc, cap.err


@pytest.mark.parametrize(
    "argv, code, fragment", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES]
)
def test_cli_bad_input(argv, code, fragment, tmp_path, capsys):
    tmp = _files(tmp_path)
    rc, err = _run(argv, tmp, capsys)
    assert rc == code, err
    lines = err.strip().splitlines()
    errors = [ln for ln in lines if ln.startswith("hyperarm: error: ")]
    assert len(errors) == 1 and lines[-1] == errors[0], err
    assert fragment in errors[0], errors[0]
    assert "Traceback" not in err and "please report" not in err
    if code != EXIT_PLANNING:  # a planning failure also lists each failed node first
        assert len(lines) == 1, err


def test_tables_are_large_enough():
    assert len(API_CASES) + len(CLI_CASES) >= 40
    assert len({c[0] for c in API_CASES}) == len(API_CASES)
    assert len({c[0] for c in CLI_CASES}) == len(CLI_CASES)


@pytest.mark.parametrize(
    "argv", [["dh-table", "--segments", "0"], ["track", "--config", "{t}/typo.toml"]]
)
def test_debug_shows_the_traceback(argv, tmp_path, capsys):
    tmp = _files(tmp_path)
    rc, err = _run(["--debug", *argv], tmp, capsys)
    assert rc == EXIT_USAGE
    assert "Traceback (most recent call last)" in err
    assert err.strip().splitlines()[-1].startswith("hyperarm: error: ")


def test_internal_errors_ask_for_a_bug_report(monkeypatch, capsys):
    from hyperarm.commands import fk

    def boom(args):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(fk, "run", boom)
    rc = main(["fk"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == EXIT_INTERNAL == 1
    assert err == [
        "hyperarm: error: internal error (ZeroDivisionError: division by zero); "
        "please report this as a bug"
    ]
