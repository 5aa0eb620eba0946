"""The scalar arguments of the public Python API, checked by class of bad value.

Each public function's plain Python arguments (counts, flags, numbers,
choices, names) are checked strictly, by the bindings for what goes to the
core and by :mod:`hyperarm._check` for what Python uses itself. For every
argument of a kind, every member of each class of bad values (bools, strings and floats
for integers, truthy non-bools for flags, NaN and infinities and huge
integers for numbers, ...) must raise a ``HyperarmError`` that is also a
``ValueError``, on one line, naming the argument; nothing may be coerced
silently. Also the file readers' malformed inputs that used to escape as
plain Python errors (deep nesting, huge CSV fields, NaN in a result).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import _check, config, redundancy, results
from hyperarm.cli import EXIT_USAGE, main
from hyperarm.study.spec import parse_study
from hyperarm.viz.animate import frame_nodes

ARM = ha.Arm(segments=2, subsegments=2)


def _line(nodes=3, direction=(0, 0, 1)):
    return ha.paths.line([0.0, 0.0, 0.3], [0.0, 0.1, 0.35], nodes=nodes, direction=direction)


@pytest.fixture(scope="module")
def result():
    return ha.track(ARM, _line())


def _expect(call, arg: str):
    with pytest.raises(ha.HyperarmError) as e:
        call()
    msg = str(e.value)
    assert isinstance(e.value, ValueError), type(e.value)
    assert arg in msg and "\n" not in msg and len(msg) < 240, msg
    return msg


# (id, call(value, result), name in the message)
INTEGERS = [
    ("Arm-segments", lambda v, r: ha.Arm(segments=v), "segments"),
    ("Arm-subsegments", lambda v, r: ha.Arm(subsegments=v), "subsegments"),
    ("Arm-subsegments-list", lambda v, r: ha.Arm(segments=2, subsegments=[2, v]), "subsegments[1]"),
    ("line-nodes", lambda v, r: ha.paths.line([0, 0, 1], [0, 0, 2], nodes=v), "nodes"),
    ("arc-nodes", lambda v, r: ha.paths.arc([0, 0, 1], [0, 0, 1], [1, 0, 0], nodes=v), "nodes"),
    ("frame_nodes-max_frames", lambda v, r: frame_nodes(10, v), "max_frames"),
]
#: the arguments that default to None (None is valid for them)
OPTIONAL = {"segments", "subsegments", "link_length", "joint_limit_deg", "tolerance"}
OPTIONAL |= {"return_residual", "accel_fraction", "profile"}
BOUNDED = {"segments", "subsegments", "subsegments[1]", "nodes"}
NOT_INTEGERS = [True, False, 2.7, 2.0, "21", float("nan"), float("inf"), None, np.float64(3), [3]]
HUGE_INTEGERS = [10**30, -(10**30), 2**63]

BOOLEANS = [
    (
        "joint_angles_from_cables-return_residual",
        lambda v, r: ha.Arm.paper().joint_angles_from_cables(
            ha.Arm.paper().cable_rest_lengths(), return_residual=v
        ),
        "return_residual",
    ),
    ("write-plots", lambda v, r: r.write("never-written", plots=v), "plots"),
    ("write-force", lambda v, r: r.write("never-written", plots=False, force=v), "force"),
    ("to_csv-cables", lambda v, r: r.to_csv("never-written", cables=v), "cables"),
]
NOT_BOOLEANS = ["no", "yes", "", "False", 0, 1, 1.0, None, np.float64(1.0), [True]]

NUMBERS = [
    ("Arm-joint_limit_deg", lambda v, r: ha.Arm(joint_limit_deg=v), "joint_limit_deg"),
    ("Arm-link_length", lambda v, r: ha.Arm(segments=1, link_length=v), "link_length"),
    (
        "joint_angles_from_cables-tolerance",
        lambda v, r: ARM.joint_angles_from_cables(ARM.cable_rest_lengths(), tolerance=v),
        "tolerance",
    ),
    (
        "arc-eta_start",
        lambda v, r: ha.paths.arc([0, 0, 1], [0, 0, 1], [1, 0, 0], eta_start=v),
        "eta_start",
    ),
    (
        "arc-eta_end",
        lambda v, r: ha.paths.arc([0, 0, 1], [0, 0, 1], [1, 0, 0], eta_end=v),
        "eta_end",
    ),
    ("resample-rate", lambda v, r: r.resample(v), "rate"),
    ("resample-accel_fraction", lambda v, r: r.resample(10.0, "trapezoidal", v), "accel_fraction"),
    (
        "link_clearances-link_radius",
        lambda v, r: redundancy.link_clearances(ARM, np.zeros((2, 2)), [], link_radius=v),
        "link_radius",
    ),
]
NOT_NUMBERS = [True, "1", "", None, [[1.0]], 1j]
NOT_FINITE = [float("nan"), float("inf"), -float("inf"), 10**400]

CHOICES = [
    ("resample-profile", lambda v, r: r.resample(10.0, v), "profile"),
    ("line-direction", lambda v, r: _line(direction=v), "direction"),
]
NOT_CHOICES = ["x", "", "Quintic", "TANGENT", 5, None]

NAMES = [
    ("to_urdf-name", lambda v, r: ARM.to_urdf(name=v), "name"),
    ("to_mjcf-name", lambda v, r: ARM.to_mjcf(name=v), "name"),
]
BAD_NAMES = ["r\x00bot", "", "a b", "<x>", 'a"b', "a&b", "1arm", "x" * 65, "arm\n", "bras\u00e9", 5]


def _cases(calls, values):
    return [
        pytest.param(call, value, arg, id=f"{cid}-{value!r}"[:60])
        for cid, call, arg in calls
        for value in values
        if not (value is None and arg in OPTIONAL)
    ]


@pytest.mark.parametrize("call, value, arg", _cases(INTEGERS, NOT_INTEGERS))
def test_integers_are_real_ints(call, value, arg, result):
    msg = _expect(lambda: call(value, result), arg)
    assert "must be an integer" in msg or "must be >=" in msg or "expected" in msg, msg


@pytest.mark.parametrize(
    "call, value, arg", _cases([c for c in INTEGERS if c[2] in BOUNDED], HUGE_INTEGERS)
)
def test_huge_integers_are_range_errors_in_short_form(call, value, arg, result):
    msg = _expect(lambda: call(value, result), arg)
    assert "must be" in msg and str(abs(value)) not in msg, msg
    assert "e30" in msg or "e18" in msg, msg


@pytest.mark.parametrize("call, value, arg", _cases(BOOLEANS, NOT_BOOLEANS))
def test_flags_are_real_bools(call, value, arg, result, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    msg = _expect(lambda: call(value, result), arg)
    assert "must be True or False" in msg, msg
    assert not (tmp_path / "never-written").exists()


@pytest.mark.parametrize("call, value, arg", _cases(NUMBERS, NOT_NUMBERS))
def test_numbers_are_not_bools_or_text(call, value, arg, result):
    msg = _expect(lambda: call(value, result), arg)
    assert "must be a number" in msg, msg


@pytest.mark.parametrize("call, value, arg", _cases(NUMBERS, NOT_FINITE))
def test_numbers_are_finite(call, value, arg, result):
    msg = _expect(lambda: call(value, result), arg)
    assert "finite" in msg or "must be in" in msg, msg
    assert msg.endswith(("got NaN", "got inf", "got -inf", "got 1e400")), msg


@pytest.mark.parametrize("call, value, arg", _cases(CHOICES, NOT_CHOICES))
def test_choices_are_listed_strings(call, value, arg, result):
    _expect(lambda: call(value, result), arg)


@pytest.mark.parametrize("call, value, arg", _cases(NAMES, BAD_NAMES))
def test_model_names_follow_the_documented_rule(call, value, arg, result):
    msg = _expect(lambda: call(value, result), arg)
    assert "letters, digits" in msg, msg


@pytest.mark.parametrize("name", ["hyperarm", "a", "_x", "arm-2.v1", "A" * 64])
def test_allowed_names_give_well_formed_models(name):
    assert ET.fromstring(ARM.to_urdf(name=name)).get("name") == name
    assert ET.fromstring(ARM.to_mjcf(name=name)).get("model") == name


def test_every_valid_value_still_passes(result):
    """The checks refuse only what they should: numpy scalars and plain values pass."""
    assert ha.Arm(segments=np.int64(2), subsegments=np.int32(2)).segments == 2
    assert ha.Arm(segments=2, joint_limit_deg=np.float32(10.0), link_length=1).segments == 2
    assert len(ha.paths.line([0, 0, 1], [0, 0, 2], nodes=np.int64(4))) == 4
    theta, res = ARM.joint_angles_from_cables(ARM.cable_rest_lengths(), 1e-9, np.bool_(True))
    assert theta.shape == (2, 2) and res < 1e-12
    assert result.resample(np.float64(20.0), "linear", 0.25)[0].size > 0


@pytest.mark.parametrize("bad", ["arm", 5, None.__class__, ARM.to_urdf])
def test_track_and_tracker_name_a_wrong_arm(bad):
    for call in (lambda: ha.track(bad, _line()), lambda: ha.Tracker(bad)):
        with pytest.raises(ha.InvalidParameterError, match=r"^arm must be a hyperarm.Arm, got "):
            call()


def test_short_numbers():
    assert [_check.short(v) for v in (0.1, 2000.0, 5, 1e-300, 1.7e308, 1e16, 1e-7)] == [
        "0.1",
        "2000",
        "5",
        "1e-300",
        "1.7e308",
        "1e16",
        "1e-7",
    ]
    assert _check.short(10**30) == "1e30" and _check.short(-(12345 * 10**40)) == "-1.234e44"
    assert [_check.short(v) for v in (math.nan, math.inf, -math.inf)] == ["NaN", "inf", "-inf"]
    assert _check.shown("x" * 100).endswith("...'") and len(_check.shown("x" * 100)) == 40


# ---------------------------------------------------------------- files and results


def test_nan_in_a_result_is_refused_before_anything_is_written(result, tmp_path):
    import copy

    bad = copy.copy(result)
    bad.pos_err = result.pos_err.copy()
    bad.pos_err[1] = np.nan
    with pytest.raises(ha.NonFiniteError, match=r"result.pos_err\[1\] must be finite"):
        bad.write(tmp_path / "out")
    assert not (tmp_path / "out").exists()
    with pytest.raises(ha.NonFiniteError, match=r"summary.a.b\[1\] must be finite"):
        results.summary_text({"a": {"b": [1.0, math.inf]}})


def _deep_toml():
    return "a = " + "[" * 1000 + "]" * 1000 + "\n"


def test_deeply_nested_files_are_config_errors(tmp_path):
    with pytest.raises(ha.ConfigError, match="nested too deeply"):
        config.parse_task(_deep_toml(), source="deep.toml")
    with pytest.raises(ha.ConfigError, match="deep.toml: malformed TOML: nested too deeply"):
        parse_study(_deep_toml(), source="deep.toml")
    (tmp_path / "trajectory.csv").write_text(
        "node,t,px_target,py_target,pz_target,theta_1_1,theta_1_2\n0,0,0,0,1,0,0\n"
    )
    (tmp_path / "summary.json").write_text("[" * 100000 + "]" * 100000)
    with pytest.raises(ha.ConfigError, match="summary.json: not valid JSON"):
        results.read_trajectory(tmp_path)


def test_huge_csv_fields_are_config_errors(tmp_path):
    big = "1" * 140_000
    (tmp_path / "w.csv").write_text(f"x,y,z\n0.3,0.2,1.4\n{big},1,1\n")
    with pytest.raises(ha.ConfigError, match=r"w.csv: line 3: not valid CSV: a field is longer"):
        ha.paths.read_waypoints(tmp_path / "w.csv")
    (tmp_path / "trajectory.csv").write_text(f"node,t\n0,{big}\n")
    with pytest.raises(ha.ConfigError, match=r"trajectory.csv: line 2: not valid CSV"):
        results.read_trajectory(tmp_path)


@pytest.mark.parametrize("name, text", [("deep.toml", _deep_toml())])
def test_cli_malformed_task_file_is_a_usage_error(name, text, tmp_path, capsys):
    (tmp_path / name).write_text(text)
    assert main(["track", "--config", str(tmp_path / name), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nested too deeply" in err[0] and "internal" not in err[0]
    assert EXIT_USAGE == 2
