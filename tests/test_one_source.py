"""Every default and option list has one source, the core: the Python API,
the task-file schema and the CLI read it, and these tests fail if a copy
drifts."""

import pytest

import hyperarm as ha
from hyperarm import _core, config, redundancy, tracking
from hyperarm.cli import build_parser


def _track_parser():
    sub = next(a for a in build_parser()._actions if isinstance(a.choices, dict))
    return sub.choices["track"]


def test_python_defaults_are_the_cores():
    assert tracking.DEFAULTS == _core.TRACK_DEFAULTS
    assert set(tracking.DEFAULTS) <= set(_core.TRACK_OPTIONS)
    assert redundancy.AVOIDANCE_DEFAULTS == _core.AVOIDANCE_DEFAULTS
    assert ha.paths.PAPER_ARC == _core.PAPER_ARC


def test_every_track_option_has_one_task_file_key():
    keys = {f"solver.{k}" for k in config.SCHEMA["solver"]}
    keys |= {f"solver.approach.{k}" for k in config.SCHEMA["solver.approach"]}
    for option in _core.TRACK_OPTIONS:
        assert config.toml_key(option) in keys, option
    # the task file's own keys beyond the core's options
    extra = keys - {config.toml_key(o) for o in _core.TRACK_OPTIONS}
    assert extra == {"solver.tol_dir_deg", "solver.approach"}


def test_the_cli_choices_are_the_cores():
    by_dest = {a.dest: a for a in _track_parser()._actions}
    for option, dest in (
        ("coordinates", "coordinates"),
        ("task", "task_rows"),
        ("solver", "solver"),
        ("limits", "limits"),
    ):
        assert list(by_dest[dest].choices) == list(_core.TRACK_CHOICES[option])
    # the motion of --rate: the smooth motion, then the core's resample profiles
    assert list(by_dest["profile"].choices) == ["smooth", *_core.RESAMPLE_PROFILES]
    assert list(by_dest["timing"].choices) == list(_core.MOTION_CHOICES["timing"])


def test_motion_choices_are_the_ones_the_core_takes():
    r = ha.track()
    for timing in _core.MOTION_CHOICES["timing"]:
        options = {"max_joint_accel": 1.0} if timing == "optimal" else {}
        assert r.motion(rate=100.0, timing=timing, **options).t[-1] > 0
    with pytest.raises(ha.HyperarmError, match=r"timing must be one of .*optimal.*fastest"):
        r.motion(rate=100.0, timing="fastest")


@pytest.mark.parametrize(
    "table, key, value, fragment",
    [
        ("solver", "gain_direction", 1e9, "solver.gain_direction must be finite, > 0 and < 2 / dt"),
        ("solver", "tol_pos", -1.0, "solver.tol_pos must be finite and > 0 m, got -1"),
        ("solver", "method", '"newton"', "solver.method must be one of ['dls', 'pinv'"),
        ("solver.approach", "restarts", -1, "solver.approach.restarts must be >= 0, got -1"),
    ],
)
def test_the_core_checks_task_file_values_and_names_the_key(
    table, key, value, fragment, tmp_path, capsys
):
    from hyperarm.cli import main

    f = tmp_path / "task.toml"
    f.write_text(f"[{table}]\n{key} = {value}\n")
    rc = main(["track", "--config", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert rc == 2, err
    assert err.startswith(f"hyperarm: error: {f}: "), err
    assert fragment in err, err
    assert not (tmp_path / "out").exists()


def test_resample_defaults_are_the_cores():
    paper_result = ha.track()
    profiles, defaults = _core.RESAMPLE_PROFILES, _core.RESAMPLE_DEFAULTS
    assert defaults["profile"] in profiles
    given = paper_result.resample(100.0, defaults["profile"], defaults["accel_fraction"])
    for a, b in zip(paper_result.resample(100.0), given):
        assert (a == b).all()
    with pytest.raises(ha.HyperarmError, match=r"profile must be one of .*quintic.*cubic"):
        paper_result.resample(100.0, "cubic")
