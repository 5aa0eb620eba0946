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
