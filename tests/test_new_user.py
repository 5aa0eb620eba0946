"""What a new user reads first: the arm's repr, ``hyperarm fk``, ``--help``."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import hyperarm as ha
from hyperarm.cli import main


@pytest.mark.parametrize("deg", [15.0, 40.0, 7.5])
def test_repr_shows_the_joint_limit(deg):
    arm = ha.Arm(segments=3, subsegments=2, link_length=0.2, joint_limit_deg=deg)
    text = repr(arm)
    assert f"joint_limit_deg={deg:g}" in text
    back = eval(text, {"Arm": ha.Arm})  # noqa: S307 - the repr is the constructor call
    np.testing.assert_allclose(back.joint_limits, arm.joint_limits, atol=1e-12)


def test_repr_of_per_axis_limits_gives_their_range():
    lim = np.radians([[[-10.0, 20.0], [-5.0, 5.0]], [[-30.0, 1.0], [-2.0, 2.0]]])
    text = repr(ha.Arm(segments=2, joint_limits=lim))
    assert "-30 to 20 deg" in text and "joint_limit_deg" not in text


def test_fk_command_prints_the_roll_between_the_models(capsys):
    q = [0.6, 0.15, -0.4, 0.2, 0.3, 0.1]
    assert main(["fk", "--segments", "3", "--q", ",".join(map(str, q))]) == 0
    out = capsys.readouterr().out
    m = re.search(r"end roll about z from the equivalent to the real frame (\S+) rad", out)
    assert m, out
    arm = ha.Arm(segments=3)
    te, tr = arm.fk(q), arm.fk_joints(arm.joint_angles(q))
    r = te[:3, :3].T @ tr[:3, :3]
    np.testing.assert_allclose(r, [[math.cos(float(m[1])), -math.sin(float(m[1])), 0],
                                   [math.sin(float(m[1])), math.cos(float(m[1])), 0],
                                   [0, 0, 1]], atol=1e-6)  # fmt: skip
    assert abs(float(m[1])) > 1e-3  # a real roll, not zero
    assert "by design" in out


def _help(argv, capsys) -> str:
    assert main([*argv, "--help"]) == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("command", [[], ["track"], ["fk"], ["dh-table"], ["view"]])
def test_help_lists_the_exit_codes(command, capsys):
    text = _help(command, capsys)
    assert "exit codes:" in text
    for code in ("0  success", "2  usage or input error", "3  planning failure", "4  I/O error"):
        assert code in text


def test_track_help_explains_the_choices_and_shows_the_core_defaults(capsys):
    text = " ".join(_help(["track"], capsys).split())
    d = ha.tracking.DEFAULTS
    for flag, default in [
        ("--coordinates", d["coordinates"]),
        ("--task", d["task"]),
        ("--solver", d["solver"]),
        ("--gain", f"{d['gain']:g}"),
        ("--dt", f"{d['dt']:g}"),
        ("--damping", f"{d['damping']:g}"),
        ("--tol-pos", f"{d['tol_pos']:g}"),
        ("--tol-dir-deg", f"{math.degrees(d['tol_dir']):g}"),
        ("--segments", "5"),
        ("--joint-limit-deg", "15"),
    ]:
        part = text.split(flag + " ", 2)[-1][:400]
        assert f"default {default}" in part, (flag, part)
    assert "pseudo-inverse" in text and "eq. 17" in text and "chain-rule Jacobian" in text


def test_track_table_shows_and_marks_the_worst_nodes(tmp_path, capsys):
    # 23 nodes: rows every 2nd node, so a worst node at an odd index is added
    argv = ["track", "--nodes", "23", "--out", str(tmp_path / "o"), "--no-plots"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    s = ha.results.read_trajectory(tmp_path / "o")
    for err, name in (
        (s.pos_err, "largest position error"),
        (s.dir_err, "largest direction error"),
    ):
        i = int(np.argmax(err))
        row = [ln for ln in out.splitlines() if ln.split()[:1] == [str(i)]]
        assert row and name in row[0], out


def test_track_writes_a_line_per_stage_when_not_on_a_terminal(tmp_path, capsys):
    assert main(["track", "--nodes", "23", "--out", str(tmp_path / "o"), "--no-plots"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert [ln.split(":")[0] for ln in err] == ["tracking", "writing outputs"], err
    assert re.fullmatch(r"tracking: 23/23 done in \d+\.\ds", err[0])
    assert re.fullmatch(r"writing outputs: (\d+)/\1 done in \d+\.\ds", err[1])


def test_track_refuses_a_foreign_output_folder_before_the_run(tmp_path, capsys):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "thesis.tex").write_text("precious")
    assert main(["track", "--out", str(tmp_path / "mine")]) == 4
    out, err = capsys.readouterr()
    assert out == "" and err.startswith("hyperarm: error: output folder")
    assert "--force" in err and "tracking" not in err


def test_sim_extra_brings_both_simulators_and_the_readme_says_so():
    import pathlib
    import sys

    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    root = pathlib.Path(__file__).resolve().parent.parent
    extras = tomllib.loads((root / "pyproject.toml").read_text())["project"][
        "optional-dependencies"
    ]
    names = {re.split(r"[<>=\[; ]", d)[0] for d in extras["sim"]}
    assert names == {"pin", "mujoco"}
    # the test extra (which CI installs) covers them, so the sim extra is exercised
    assert names <= {re.split(r"[<>=\[; ]", d)[0] for d in extras["test"]}
    assert "hyperarm[sim]" in (root / "README.md").read_text()


@pytest.mark.parametrize("max_nodes", [1, 7, 23, 500])
def test_view_subsamples_a_long_trajectory(tmp_path, capsys, max_nodes):
    import json

    assert main(["track", "--nodes", "23", "--out", str(tmp_path / "o"), "--no-plots"]) == 0
    page = tmp_path / f"v{max_nodes}.html"
    argv = ["view", "--trajectory", str(tmp_path / "o"), "--out", str(page)]
    assert main([*argv, "--max-nodes", str(max_nodes)]) == 0
    text = page.read_text()
    data = json.loads(re.search(r'id="data"[^>]*>(.*?)</script>', text, re.S).group(1))
    want = ha.viz.animate.frame_nodes(23, max_nodes)  # evenly spaced, ends included
    assert data["nodes"] == len(want) == min(max_nodes, 23)
    traj = ha.results.read_trajectory(tmp_path / "o")
    pts = np.array(data["points"]).reshape(len(want), -1, 3)[:, -1]
    np.testing.assert_allclose(pts, traj.position[want], atol=1e-6)
    assert main([*argv, "--max-nodes", "0"]) == 2
    assert "--max-nodes must be >= 1, got 0" in capsys.readouterr().err
