"""``hyperarm urdf --config`` and ``hyperarm mjcf --config``: the arm of a task
file's [arm] table, overridden by the command-line arm options."""

from __future__ import annotations

import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import config
from hyperarm.cli import EXIT_IO, EXIT_OK, EXIT_USAGE, main

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
ODD = EXAMPLES / "waypoints_odd.toml"  # a 4 x 5 arm, L = 0.12 m, +-20 deg

CUSTOM = """
[arm]
segments = 3
subsegments = [4, 1, 3]
link_length = [0.05, 0.12, 0.08]
joint_limits = [
  [[-0.2, 0.25], [-0.1, 0.3]],
  [[-0.26, 0.05], [-0.15, 0.15]],
  [[-0.3, 0.3], [-0.05, 0.2]],
]
base = [[0.0, -1.0, 0.0, 0.4], [1.0, 0.0, 0.0, -0.25], [0.0, 0.0, 1.0, 1.2], [0.0, 0.0, 0.0, 1.0]]

[path]
kind = "line"
start = [0.1, 0.0, 1.5]
end = [0.2, 0.0, 1.5]
"""


def _task(tmp_path, text=CUSTOM, name="task.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _same_arm(a, b):
    assert (a.segments, a.subsegments) == (b.segments, b.subsegments)
    np.testing.assert_allclose(a.link_lengths, b.link_lengths, rtol=0, atol=1e-15)
    np.testing.assert_allclose(a.joint_limits, b.joint_limits, rtol=0, atol=1e-15)
    np.testing.assert_allclose(a.base, b.base, rtol=0, atol=1e-15)
    rng = np.random.default_rng(3)
    lim = b.joint_limits
    for _ in range(10):
        t = rng.uniform(lim[:, :, 0], lim[:, :, 1])
        np.testing.assert_allclose(a.fk_joints(t), b.fk_joints(t), rtol=0, atol=1e-12)


def _hinges(path):
    """(name, lower, upper) of every hinge of an MJCF file."""
    world = ET.parse(path).getroot().find("worldbody")
    out = []
    for j in world.iter("joint"):
        if j.get("type", "hinge") == "hinge":
            lo, hi = (float(x) for x in j.get("range").split())
            out.append((j.get("name"), lo, hi))
    return out


@pytest.mark.parametrize("task_file", ["waypoints_odd.toml", "paper.toml", "line_tangent.toml"])
def test_urdf_from_example_task_files(task_file, tmp_path):
    src = EXAMPLES / task_file
    out = tmp_path / "arm.urdf"
    assert main(["urdf", "--config", str(src), "--out", str(out)]) == EXIT_OK
    _same_arm(ha.Arm.from_urdf(out), config.build_arm(config.load_task(src)))


def test_urdf_config_with_lists_limits_and_base(tmp_path, capsys):
    src = _task(tmp_path)
    out = tmp_path / "arm.urdf"
    assert main(["urdf", "--config", str(src), "--out", str(out), "--name", "custom"]) == EXIT_OK
    assert "wrote" in capsys.readouterr().err
    arm = ha.Arm.from_urdf(out)
    assert arm.subsegments == [4, 1, 3]
    _same_arm(arm, config.build_arm(config.load_task(src)))
    assert ET.parse(out).getroot().get("name") == "custom"


def test_mjcf_from_task_file(tmp_path):
    out = tmp_path / "arm.xml"
    assert main(["mjcf", "--config", str(ODD), "--out", str(out)]) == EXIT_OK
    hinges = _hinges(out)
    assert len(hinges) == 2 * 4 * 5
    lim = math.radians(20.0)
    for _, lo, hi in hinges:
        assert lo == pytest.approx(-lim, abs=1e-15) and hi == pytest.approx(lim, abs=1e-15)


def test_mjcf_from_task_file_in_mujoco(tmp_path):
    mujoco = pytest.importorskip("mujoco")
    src = _task(tmp_path)
    out = tmp_path / "arm.xml"
    assert main(["mjcf", "--config", str(src), "--out", str(out)]) == EXIT_OK
    arm = config.build_arm(config.load_task(src))
    model = mujoco.MjModel.from_xml_path(str(out))
    data = mujoco.MjData(model)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "end_effector")
    assert model.njnt == arm.axis_count and model.neq == arm.axis_count - arm.dof
    rng = np.random.default_rng(5)
    lim = arm.joint_limits
    for _ in range(10):
        t = rng.uniform(lim[:, :, 0], lim[:, :, 1])
        data.qpos[:] = arm.expand(t)
        mujoco.mj_kinematics(model, data)
        ref = arm.fk_joints(t)
        np.testing.assert_allclose(data.site_xpos[site], ref[:3, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(
            data.site_xmat[site].reshape(3, 3), ref[:3, :3], rtol=0, atol=1e-12
        )


def test_to_standard_output(capsys):
    assert main(["urdf", "--config", str(ODD)]) == EXIT_OK
    text = capsys.readouterr().out
    assert text.startswith("<?xml") and text.count('type="revolute"') == 40
    assert main(["mjcf", "--config", str(ODD)]) == EXIT_OK
    assert capsys.readouterr().out.count("<joint ") >= 40


@pytest.mark.parametrize("command", ["urdf", "mjcf"])
def test_command_line_overrides_the_file(command, tmp_path):
    out = tmp_path / "arm.out"
    args = [command, "--config", str(ODD), "--out", str(out)]
    assert main([*args, "--segments", "2", "--link-length", "0.05"]) == EXIT_OK
    if command == "urdf":
        arm = ha.Arm.from_urdf(out)
        # subsegments and limits still from the file
        assert (arm.segments, arm.subsegments) == (2, [5, 5])
        np.testing.assert_allclose(arm.link_lengths, [0.05, 0.05], rtol=0, atol=1e-15)
        np.testing.assert_allclose(np.abs(arm.joint_limits), math.radians(20.0), atol=1e-15)
    else:
        assert len(_hinges(out)) == 2 * 2 * 5


def test_joint_limit_option_replaces_per_axis_limits(tmp_path):
    src = _task(tmp_path)
    out = tmp_path / "arm.urdf"
    assert main(["urdf", "--config", str(src), "--joint-limit-deg", "10", "--out", str(out)]) == 0
    arm = ha.Arm.from_urdf(out)
    np.testing.assert_allclose(np.abs(arm.joint_limits), math.radians(10.0), atol=1e-15)
    assert arm.subsegments == [4, 1, 3]


def test_without_config_the_paper_arm(tmp_path):
    out = tmp_path / "arm.urdf"
    assert main(["urdf", "--out", str(out)]) == EXIT_OK
    _same_arm(ha.Arm.from_urdf(out), ha.Arm.paper())


@pytest.mark.parametrize("command", ["urdf", "mjcf"])
def test_missing_task_file(command, tmp_path, capsys):
    missing = tmp_path / "none.toml"
    out = tmp_path / "arm.out"
    assert main([command, "--config", str(missing), "--out", str(out)]) == EXIT_IO
    err = capsys.readouterr().err
    assert "none.toml" in err and "not found" in err
    assert not out.exists()


@pytest.mark.parametrize(
    "text, words",
    [
        ("[arm]\nsegmentz = 3\n", ["arm.segmentz", "not a known key"]),
        ("[arm]\nsegments = 0\n", ["segments", ">= 1", "0"]),
        ("[arm]\nlink_length = -0.1\n", ["link_length", "-0.1"]),
        ("[arm]\nsegments = 'three'\n", ["arm.segments", "integer"]),
        ("[arm\nsegments = 3\n", ["malformed TOML"]),
        ("[robot]\nsegments = 3\n", ["robot", "not a known table"]),
    ],
)
def test_bad_task_files_name_the_file_and_the_key(text, words, tmp_path, capsys):
    src = _task(tmp_path, text, name="bad.toml")
    out = tmp_path / "arm.urdf"
    assert main(["urdf", "--config", str(src), "--out", str(out)]) == EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith("hyperarm: error: ") and len(err.splitlines()) == 1
    assert str(src) in err
    for w in words:
        assert w in err, (w, err)
    assert not out.exists()


def test_override_that_breaks_the_file_arm_names_the_file(tmp_path, capsys):
    """--segments 2 against three per-segment link lengths in the file."""
    src = _task(tmp_path)
    assert main(["mjcf", "--config", str(src), "--segments", "2"]) == EXIT_USAGE
    err = capsys.readouterr().err
    assert str(src) in err and "arm" in err
