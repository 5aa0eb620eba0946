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
