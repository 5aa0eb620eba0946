"""Errors in the user's terms: a message names what the user typed (the
flag, the task file's key, the Python keyword), a value typed in degrees is
reported in degrees, no internal names, options are checked before the run
starts, and a folder given for a file says so."""

from __future__ import annotations

import pytest

import hyperarm as ha
from hyperarm.cli import EXIT_IO, EXIT_USAGE, main

ZEROS = ",".join(["0"] * 10)
BAD_START = "2," + ",".join(["0"] * 9)
ARC = ["--path", "arc", "--centre", "0.3,0,1.5", "--normal", "0,0,1", "--radius", "0.3,0,0"]

# (argv, exit code, fragments the one-line message holds, fragments it must not)
CASES = [
    (["--joint-limit-deg", "200"], EXIT_USAGE,
     ["--joint-limit-deg must be in [0, 90) deg, got 200"], ["rad", "segments[", "command line"]),
    (["--start-pose", BAD_START], EXIT_USAGE,
     ["--start-pose angle 1 (theta_1_1) = 2 rad", "[-15, 15] deg"], ["start["]),
    (["--start-pose", ZEROS[:-2] + ",nan"], EXIT_USAGE,
     ["--start-pose angle 10 (theta_5_2) must be finite"], ["start["]),
    (["--start-pose", "0.1,0.2"], EXIT_USAGE,
     ["--start-pose: expected 10 comma-separated angles", "got 2"], ["shape"]),
    (["--segments", "2", "--start-pose", "0,0,0,0,0,0"], EXIT_USAGE,
     ["--start-pose: expected 4 comma-separated angles", "got 6"], []),
    (["--direction", "0,0,0"], EXIT_USAGE,
     ["--direction must be a non-zero"], ["rule", "Fixed", "path:"]),
    (["--gain", "5000"], EXIT_USAGE, ["--gain must be finite, > 0 and < 2 / dt"], ["gains"]),
    (["--gain", "-1"], EXIT_USAGE, ["--gain must be finite and > 0"], ["solver.", "command line"]),
    (["--node-time", "0.0001"], EXIT_USAGE, ["--node-time must be"], ["node_time"]),
    (["--path", "line", "--start", "0,0,0", "--end", "0,0,0"], EXIT_USAGE,
     ["--end must be a finite point different"], ["path:", "command line"]),
    ([*ARC, "--eta-deg", "10,10"], EXIT_USAGE,
     ["--eta-deg must be different from the start, 10 deg, got 10 deg"], ["rad", "arc."]),
    ([*ARC, "--eta-deg", "nan,10"], EXIT_USAGE, ["--eta-deg must be finite (deg)"], ["rad"]),
]  # fmt: skip


@pytest.mark.parametrize("argv, code, has, has_not", CASES, ids=[" ".join(c[0]) for c in CASES])
def test_track_errors_name_the_flag_before_the_run_starts(
    tmp_path, capsys, argv, code, has, has_not
):
    assert main(["track", *argv, "--out", str(tmp_path / "o"), "--no-plots"]) == code
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hyperarm: error: "), err
    for frag in has:
        assert frag in lines[0], lines[0]
    for frag in has_not:
        assert frag not in lines[0], lines[0]
    assert out == ""  # no run header: the options are checked first
    assert not (tmp_path / "o").exists()


def _task(tmp_path, text):
    p = tmp_path / "task.toml"
    p.write_text(text)
    return p


FILE_CASES = [
    ("[arm]\njoint_limit_deg = 200\n", [],
     "task.toml: arm.joint_limit_deg must be in [0, 90) deg, got 200"),
    ("[solver]\ngain = 5000.0\n", [], "task.toml: solver.gain must be finite, > 0 and < 2 / dt"),
    ("[solver]\ngain = 50.0\n", ["--gain", "5000"], "error: --gain must be finite"),
    ("[solver]\nstart = [[2.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]]\n", [],
     "task.toml: solver.start[0][0] = 2 rad is outside the joint limit"),
    ("[path]\nkind = 'line'\nstart = [0.0, 0.0, 1.0]\nend = [0.0, 0.0, 1.0]\n", [],
     "task.toml: path.end must be a finite point different"),
    ("[path]\nkind = 'line'\nstart = [0.0, 0.0, 1.0]\nend = [0.0, 0.0, 1.0]\n",
     ["--end", "0,0,1.5", "--direction", "0,0,0"], "error: --direction must be a non-zero"),
]  # fmt: skip


@pytest.mark.parametrize("text, argv, want", FILE_CASES)
def test_task_file_errors_name_the_key_or_the_flag_that_set_it(tmp_path, capsys, text, argv, want):
    task = _task(tmp_path, text)
    assert main(["track", "--config", str(task), *argv, "--out", str(tmp_path / "o")]) == 2
    out, err = capsys.readouterr()
    assert want in err, err
    if argv:
        assert "task.toml" not in err  # the flag's value, not the file's
    assert out == ""


@pytest.mark.parametrize("flag", ["--config", "--waypoints"])
def test_a_folder_given_as_a_file_says_it_is_a_folder(tmp_path, capsys, flag):
    folder = tmp_path / "inputs"
    folder.mkdir()
    assert main(["track", flag, str(folder), "--out", str(tmp_path / "o")]) == EXIT_IO
    err = capsys.readouterr().err
    assert f"{folder}: is a folder, expected a" in err and "not found" not in err


def test_view_obstacles_folder_says_it_is_a_folder(tmp_path, capsys):
    assert main(["view", "--trajectory", str(tmp_path), "--obstacles", str(tmp_path)]) != 0
    # the missing trajectory is found first; the obstacles folder is the API's error
    from hyperarm.commands.view import _read_obstacles

    with pytest.raises(ha.InputFileNotFoundError, match="is a folder"):
        _read_obstacles(str(tmp_path))


def test_python_direction_error_names_the_keyword():
    with pytest.raises(ha.InvalidParameterError) as e:
        ha.paths.line([0.5, 0, 1], [0.6, 0, 1], 3, direction=[0.0, 0.0, 0.0])
    assert str(e.value).startswith("direction must be a non-zero")
    assert "rule" not in str(e.value)


def test_python_output_refusal_names_the_keyword(tmp_path):
    r = ha.track(
        ha.Arm(segments=2, subsegments=2), ha.paths.line([0.05, 0, 0.35], [0.1, 0, 0.35], 3)
    )
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(ha.OutputError) as e:
        r.write(tmp_path)
    assert "use force=True" in str(e.value) and "--force" not in str(e.value)
