"""The C ABI (crates/hyperarm-c): the library built with cargo, the C and C++
examples compiled with the system's gcc and g++ and run, their numbers equal
to the Python ones bit for bit; the URDF reader and the errors through
ctypes."""

from __future__ import annotations

import ctypes
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import hyperarm as ha
from hyperarm.bench_c import build_library

ROOT = pathlib.Path(__file__).resolve().parent.parent
INCLUDE = ROOT / "crates" / "hyperarm-c" / "include"
#: The command line of the installed CLI.
CLI = [sys.executable, "-c", "import sys; from hyperarm.cli import main; sys.exit(main())"]


@pytest.fixture(scope="module")
def libs() -> dict[str, pathlib.Path]:
    assert shutil.which("cargo"), "cargo is needed to build the C library"
    # the test profile, whose build of the core the Rust tests share
    return build_library(ROOT, "test")


def _run(cmd: list[str], **kw) -> str:
    out = subprocess.run(cmd, capture_output=True, text=True, check=False, **kw)
    assert out.returncode == 0, f"{' '.join(map(str, cmd))}:\n{out.stdout}\n{out.stderr}"
    return out.stdout


def _compile_c(name: str, libs, tmp_path_factory) -> pathlib.Path:
    exe = tmp_path_factory.mktemp("c") / name
    src = ROOT / "examples" / "c" / f"{name}.c"
    flags = ["-std=c11", "-Wall", "-Wextra", "-Werror", "-O2", f"-I{INCLUDE}"]
    _run(
        [
            "gcc",
            *flags,
            str(src),
            str(libs["staticlib"]),
            "-lpthread",
            "-ldl",
            "-lm",
            "-o",
            str(exe),
        ]
    )
    return exe


@pytest.fixture(scope="module")
def c_output(libs, tmp_path_factory) -> str:
    return _run([str(_compile_c("paper_loop", libs, tmp_path_factory))])


@pytest.fixture(scope="module")
def cpp_output(libs, tmp_path_factory) -> str:
    exe = tmp_path_factory.mktemp("cpp") / "paper_loop_cpp"
    src = ROOT / "examples" / "cpp" / "paper_loop.cpp"
    lib_dir = libs["cdylib"].parent
    flags = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-O2", f"-I{INCLUDE}"]
    link = [f"-L{lib_dir}", "-lhyperarm", f"-Wl,-rpath,{lib_dir}"]
    _run(["g++", *flags, str(src), *link, "-o", str(exe)])
    return _run([str(exe)])


def parse(text: str) -> dict[str, list[float]]:
    """The example's lines `name v1 v2 ...` as lists of floats."""
    out = {}
    for line in text.splitlines():
        name, *values = line.split()
        out[name] = [float(v) for v in values]
    return out


def bits(values) -> list[str]:
    return [float(v).hex() for v in np.ravel(values)]


@pytest.fixture(scope="module")
def python_run():
    return ha.track()


def test_a_motion_sampled_from_c_at_1_khz_stays_on_the_path(libs, tmp_path_factory):
    out = parse(_run([str(_compile_c("motion_sample", libs, tmp_path_factory))]))
    (duration,), (dev,) = out["duration"], out["sampled_max_pos_deviation"]
    assert out["samples"] == [np.floor(duration * 1000.0) + 1]
    assert 0 < out["path_samples"][0] < out["samples"][0]
    # the samples of the loop are the plan's own: the same largest deviation
    assert dev == out["report_max_pos_deviation"][0] and out["report_within_tolerance"] == [1]
    assert dev <= 1e-5
    path = ha.paths.paper_arc()
    assert np.linalg.norm(np.array(out["end_position"]) - path.positions[-1]) < 1e-5


def test_the_c_loop_reaches_the_python_numbers_bit_for_bit(c_output, python_run):
    c, r = parse(c_output), python_run
    assert c["nodes"] == [len(r.theta)] == [101]
    assert c["approach_steps"] == [r.approach_iterations]
    assert c["approach_converged"] == [1.0] and r.approach_converged
    assert c["steps"] == [101 * r.steps_per_node]
    assert bits(c["theta"]) == bits(r.theta[-1])
    assert bits(c["position"]) == bits(r.position[-1])
    assert bits(c["direction"]) == bits(r.direction[-1])
    assert bits(c["pos_err"]) == bits(r.pos_err[-1])
    assert bits(c["dir_err"]) == bits(r.dir_err[-1])
    assert bits(c["max_pos_err"]) == bits(r.max_pos_err)
    assert bits(c["max_dir_err"]) == bits(r.max_dir_err)
    # and what it reached is the paper's accuracy
    assert c["max_pos_err"][0] < 1e-5 and c["max_dir_err"][0] < np.radians(1e-3)


def test_the_cpp_loop_prints_what_the_c_loop_prints(cpp_output, c_output):
    assert cpp_output == c_output


def test_the_c_loop_is_the_python_tracker_loop(c_output):
    """The same loop written against ha.Tracker in Python ends in the same state."""
    tr = ha.Tracker(ha.Arm.paper())
    path = ha.paths.paper_arc()
    x, steps, ok = tr.approach(tr.initial_state(), path.positions[0], path.directions[0])
    for p, a in zip(path.positions, path.directions):
        for _ in range(100):
            x = tr.step(x, p, a)
    c = parse(c_output)
    assert ok and c["approach_steps"] == [steps]
    assert bits(c["theta"]) == bits(tr.theta(x))


#: The ball of examples/c/limits_obstacle.c.
BALL = {"shape": "sphere", "center": [0.0, 0.9, 1.0], "radius": 0.05}


@pytest.fixture(scope="module")
def limits_obstacle(libs, tmp_path_factory) -> dict[str, list[float]]:
    return parse(_run([str(_compile_c("limits_obstacle", libs, tmp_path_factory))]))


def test_a_tracker_with_an_obstacle_from_c_is_the_python_one(limits_obstacle):
    c = limits_obstacle
    tr = ha.Tracker(ha.Arm.paper(), obstacles=[BALL])
    path = ha.paths.paper_arc()
    x, steps, ok = tr.approach(tr.initial_state(), path.positions[0], path.directions[0])
    for p, a in zip(path.positions, path.directions):
        for _ in range(100):
            x = tr.step(x, p, a)
    assert ok and c["approach_steps"] == [steps]
    assert bits(c["tracker_theta"]) == bits(tr.theta(x))
    # the ball is not idle: without it the loop ends elsewhere
    free = ha.track()
    assert bits(c["tracker_theta"]) != bits(free.theta[-1])


def test_limits_per_joint_and_cable_and_an_obstacle_from_c_are_the_python_motion(
    limits_obstacle,
):
    c = limits_obstacle
    joint_speed = [0.02 + 0.002 * i for i in range(10)]
    r = ha.track(obstacles=[BALL])
    m = r.motion(rate=1000.0, max_joint_speed=joint_speed, max_cable_speed=[0.004] * 15)
    assert bits(c["duration"]) == bits(m.duration)
    assert bits(c["approach_duration"]) == bits(m.report["approach_duration"])
    assert c["samples"] == [len(m.t)]
    assert bits(c["max_pos_deviation"]) == bits(m.report["max_pos_deviation"])
    assert bits(c["max_limit_ratio"]) == bits(m.report["max_limit_ratio"])
    assert c["limit_excesses"] == [len(m.report["limit_excesses"])]
    for k in (1234, 5678):
        assert bits(c[f"theta_{k}"]) == bits(m.theta[k])
        assert bits(c[f"theta_dot_{k}"]) == bits(m.theta_dot[k])
        assert bits(c[f"theta_ddot_{k}"]) == bits(m.theta_ddot[k])
    # each joint is held to its own limit: the slowest limits bind
    ratio = np.abs(m.theta_dot.reshape(len(m.t), 10)) / np.array(joint_speed)
    assert bits(c["max_joint_speed_ratio"]) == bits(ratio.max())
    assert m.report["min_clearance"] is not None and m.report["clearance_violations"] == 0


# ---- through ctypes: the URDF reader and the errors ------------------------


class Segment(ctypes.Structure):
    _fields_ = [
        ("subsegments", ctypes.c_size_t),
        ("link_length", ctypes.c_double),
        ("lower", ctypes.c_double * 2),
        ("upper", ctypes.c_double * 2),
    ]


@pytest.fixture(scope="module")
def lib(libs):
    so = ctypes.CDLL(str(libs["cdylib"]))
    so.hyperarm_last_error_message.restype = ctypes.c_size_t
    so.hyperarm_last_error_message.argtypes = [ctypes.c_char_p, ctypes.c_size_t]
    so.hyperarm_arm_from_urdf_text.argtypes = [ctypes.c_char_p, ctypes.c_void_p]
    so.hyperarm_arm_from_urdf_file.argtypes = [ctypes.c_char_p, ctypes.c_void_p]
    so.hyperarm_arm_free.argtypes = [ctypes.c_void_p]
    so.hyperarm_arm_sizes.argtypes = [ctypes.c_void_p] + [ctypes.c_void_p] * 3
    so.hyperarm_arm_parameters.argtypes = [
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_size_t,
        ctypes.c_void_p,
        ctypes.c_size_t,
    ]
    so.hyperarm_arm_new.argtypes = [
        ctypes.c_size_t,
        ctypes.c_size_t,
        ctypes.c_double,
        ctypes.c_double,
        ctypes.c_void_p,
    ]
    return so


def message(lib) -> str:
    buf = ctypes.create_string_buffer(lib.hyperarm_last_error_message(None, 0) + 1)
    lib.hyperarm_last_error_message(buf, len(buf))
    return buf.value.decode()


def read_arm(lib, path: pathlib.Path):
    """(status, segments, base 4x4) of the URDF file at path."""
    arm = ctypes.c_void_p()
    status = lib.hyperarm_arm_from_urdf_file(str(path).encode(), ctypes.byref(arm))
    if status != 0:
        return status, None, None
    n = ctypes.c_size_t()
    assert lib.hyperarm_arm_sizes(arm, ctypes.byref(n), None, None) == 0
    segs = (Segment * n.value)()
    base = (ctypes.c_double * 16)()
    assert lib.hyperarm_arm_parameters(arm, segs, n.value, base, 16) == 0
    lib.hyperarm_arm_free(arm)
    return status, list(segs), np.array(base).reshape(4, 4)


@pytest.mark.parametrize(
    "args",
    [
        [],
        [
            "--segments",
            "3",
            "--subsegments",
            "5",
            "--link-length",
            "0.07",
            "--joint-limit-deg",
            "20",
        ],
    ],
)
def test_an_exported_urdf_reads_back_as_its_arm(lib, tmp_path, args):
    out = tmp_path / "arm.urdf"
    _run([*CLI, "urdf", *args, "--out", str(out)])
    status, segs, base = read_arm(lib, out)
    assert status == 0, message(lib)
    arm = ha.Arm.from_urdf(out)
    assert len(segs) == arm.segments
    lim = np.asarray(arm.joint_limits)
    for s, n, length, (lo_hi) in zip(segs, arm.subsegments, arm.link_lengths, lim):
        assert s.subsegments == n and s.link_length == length
        assert list(s.lower) == list(lo_hi[:, 0]) and list(s.upper) == list(lo_hi[:, 1])
    assert np.array_equal(base, np.asarray(arm.base))


@pytest.mark.parametrize(
    ("edit", "says"),
    [
        (
            lambda t: t.replace('"s1_j1_yaw" type="revolute"', '"s1_j1_yaw" type="prismatic"'),
            'joint "s1_j1_yaw" is prismatic',
        ),
        (
            lambda t: t.replace(
                '<mimic joint="s1_j1_pitch" multiplier="1"',
                '<mimic joint="s1_j1_pitch" multiplier="2"',
                1,
            ),
            'must mimic "s1_j1_pitch"',
        ),
        (lambda t: t.replace("<robot", "<rob", 1), "not well-formed XML"),
        (
            lambda t: t.replace('<axis xyz="0 1 0"/>', '<axis xyz="0 0 1"/>', 1),
            "turns about +y (pitch)",
        ),
    ],
)
def test_a_urdf_that_is_not_a_hyperarm_chain_is_refused(lib, tmp_path, edit, says):
    text = _run([*CLI, "urdf", "--segments", "2", "--subsegments", "2"])
    bad = tmp_path / "bad.urdf"
    bad.write_text(edit(text))
    status, _, _ = read_arm(lib, bad)
    assert status == 6  # HYPERARM_STATUS_URDF
    msg = message(lib)
    assert msg.startswith(str(bad)) and says in msg, msg


def test_bad_arguments_are_typed_errors_with_the_value_and_the_bound(lib, tmp_path):
    arm = ctypes.c_void_p()
    assert lib.hyperarm_arm_new(5, 6, -0.1, 0.2, ctypes.byref(arm)) == 3
    assert message(lib) == "link_length must be finite, > 0 and <= 1000 m, got -0.1"
    assert lib.hyperarm_arm_new(5, 6, 0.1, 2.0, ctypes.byref(arm)) == 3
    assert message(lib) == "joint_limit must be finite, >= 0 and < pi/2 rad, got 2"
    assert lib.hyperarm_arm_new(5, 6, 0.1, 0.2, None) == 1
    assert message(lib) == "out must not be NULL"
    assert (
        lib.hyperarm_arm_from_urdf_file(str(tmp_path / "none.urdf").encode(), ctypes.byref(arm))
        == 7
    )
    assert "none.urdf: cannot read" in message(lib)
