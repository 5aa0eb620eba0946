"""URDF and MJCF export checked with the real libraries (Pinocchio, MuJoCo), the URDF
import (round trips and bad files) and the ``urdf`` / ``mjcf`` commands."""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import hyperarm as ha
from hyperarm.cli import main
from hyperarm.interop.export import joint_names, rotation_to_quat, rotation_to_rpy, rpy_to_rotation

pin = pytest.importorskip("pinocchio")
mujoco = pytest.importorskip("mujoco")

TOL = 1e-12
SAMPLES = 50


def _rot(axis, ang):
    c, s = math.cos(ang), math.sin(ang)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _pose(r, p):
    t = np.eye(4)
    t[:3, :3] = r
    t[:3, 3] = p
    return t


BASE = _pose(_rot("z", 0.7) @ _rot("y", -1.1) @ _rot("x", 2.3), [0.4, -0.25, 1.2])
GIMBAL = _pose(_rot("z", 0.3) @ _rot("y", math.pi / 2) @ _rot("x", -0.8), [0.0, 0.1, -0.05])
ASYM = np.array(
    [
        [[-0.2, 0.25], [-0.1, 0.3]],
        [[-0.26, 0.05], [-0.15, 0.15]],
        [[-0.3, 0.3], [-0.05, 0.2]],
    ]
)


def make_arm(kind):
    if kind == "paper":
        return ha.Arm.paper()
    if kind == "odd_n":
        return ha.Arm(segments=3, subsegments=5, link_length=0.07, joint_limit_deg=12.0)
    if kind == "non_uniform":
        return ha.Arm(segments=2, subsegments=[2, 3], link_length=[0.1, 0.2])
    if kind == "based":
        return ha.Arm(
            segments=3,
            subsegments=[4, 1, 3],
            link_length=[0.05, 0.12, 0.08],
            joint_limits=ASYM,
            base=BASE,
        )
    if kind == "gimbal":
        return ha.Arm(segments=2, subsegments=[3, 2], link_length=[0.1, 0.15], base=GIMBAL)
    raise AssertionError(kind)


KINDS = ["paper", "odd_n", "non_uniform", "based", "gimbal"]


def thetas(arm, seed=7):
    """The straight pose, every corner of the limits, and SAMPLES random poses within them."""
    rng = np.random.default_rng(seed)
    lim = arm.joint_limits
    out = [np.zeros((arm.segments, 2)), lim[:, :, 1].copy(), lim[:, :, 0].copy()]
    out += [rng.uniform(lim[:, :, 0], lim[:, :, 1]) for _ in range(SAMPLES)]
    for t in out:
        assert arm.within_limits(t)
    return out


@pytest.fixture(params=KINDS)
def any_arm(request):
    return make_arm(request.param)


def _write_urdf(arm, tmp_path):
    path = tmp_path / "arm.urdf"
    text = arm.to_urdf(path)
    assert path.read_text() == text
    return path


# ---------------------------------------------------------------- Pinocchio


def _active_ids(model, arm):
    """Pinocchio joint ids of the active joints, in theta order (theta_11, theta_12, ...)."""
    ids = []
    for i in range(1, arm.segments + 1):
        for kind in ("pitch", "yaw"):
            jid = model.getJointId(f"s{i}_j1_{kind}")
            assert jid < model.njoints, f"s{i}_j1_{kind} missing"
            ids.append(jid)
    return ids


def _pin_q(model, arm, theta):
    q = pin.neutral(model)
    for jid, v in zip(_active_ids(model, arm), np.asarray(theta).ravel()):
        q[model.joints[jid].idx_q] = v
    return q


def _rot_close(a, b):
    return float(np.abs(a - b).max())


def test_pinocchio_mimic_model_matches_full_chain(any_arm, tmp_path):
    arm = any_arm
    path = _write_urdf(arm, tmp_path)
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    data = model.createData()
    assert model.nq == arm.dof == 2 * arm.segments
    assert model.nv == arm.dof
    # the active joints are the model's coordinates, one each, in theta order
    ids = _active_ids(model, arm)
    assert sorted(model.joints[j].idx_q for j in ids) == list(range(arm.dof))
    assert [model.joints[j].idx_q for j in ids] == list(range(arm.dof))
    fid = model.getFrameId("end_effector")
    assert fid < len(model.frames)
    worst_p = worst_r = 0.0
    for theta in thetas(arm):
        pin.forwardKinematics(model, data, _pin_q(model, arm, theta))
        pin.updateFramePlacements(model, data)
        got = data.oMf[fid]
        ref = arm.fk_joints(theta)
        worst_p = max(worst_p, float(np.abs(got.translation - ref[:3, 3]).max()))
        worst_r = max(worst_r, _rot_close(got.rotation, ref[:3, :3]))
    assert worst_p <= TOL, worst_p
    assert worst_r <= TOL, worst_r


def test_pinocchio_without_mimic_has_every_axis(any_arm, tmp_path):
    arm = any_arm
    path = _write_urdf(arm, tmp_path)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    assert model.nq == arm.axis_count == 2 * sum(arm.subsegments)
    names = joint_names(arm)
    assert list(model.names)[1:] == names
    fid = model.getFrameId("end_effector")
    for theta in thetas(arm)[:10]:
        angles = arm.expand(theta)
        q = np.zeros(model.nq)
        for name, v in zip(names, angles):
            q[model.joints[model.getJointId(name)].idx_q] = v
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        np.testing.assert_allclose(
            data.oMf[fid].homogeneous, arm.fk_joints(theta), atol=TOL, rtol=0
        )
        # every link end, not only the tool
        frames = arm.joint_frames(theta)
        k = 1
        for i, n in enumerate(arm.subsegments, start=1):
            for j in range(1, n + 1):
                link = data.oMf[model.getFrameId(f"s{i}_link{j}")].homogeneous
                if k < len(frames) - 1:  # the next joint centre is this link's end
                    tz = np.eye(4)
                    tz[2, 3] = arm.link_lengths[i - 1]
                    np.testing.assert_allclose(link @ tz, frames[k], atol=TOL, rtol=0)
                k += 1


def test_pinocchio_jacobian_matches_joint_jacobian(any_arm, tmp_path):
    arm = any_arm
    path = _write_urdf(arm, tmp_path)
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    data = model.createData()
    fid = model.getFrameId("end_effector")
    cols = [model.joints[j].idx_v for j in _active_ids(model, arm)]
    worst = 0.0
    for theta in thetas(arm)[:20]:
        q = _pin_q(model, arm, theta)
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        worst = max(worst, float(np.abs(jac[:, cols] - arm.joint_jacobian(theta)).max()))
    assert worst <= 1e-10, worst


# ---------------------------------------------------------------- MuJoCo


def _site_pose(model, data, name="end_effector"):
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    assert sid >= 0
    t = np.eye(4)
    t[:3, :3] = data.site_xmat[sid].reshape(3, 3)
    t[:3, 3] = data.site_xpos[sid]
    return t


def test_mujoco_mjcf_matches_full_chain(any_arm):
    arm = any_arm
    model = mujoco.MjModel.from_xml_string(arm.to_mjcf())
    data = mujoco.MjData(model)
    names = joint_names(arm)
    assert model.nq == model.njnt == arm.axis_count
    assert [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, k) for k in range(model.njnt)] == (
        names
    )
    assert list(model.jnt_qposadr) == list(range(arm.axis_count))
    assert np.all(model.body_mass[1:] > 0)
    worst_p = worst_r = 0.0
    for theta in thetas(arm):
        data.qpos[:] = arm.expand(theta)
        mujoco.mj_kinematics(model, data)
        got = _site_pose(model, data)
        ref = arm.fk_joints(theta)
        worst_p = max(worst_p, float(np.abs(got[:3, 3] - ref[:3, 3]).max()))
        worst_r = max(worst_r, _rot_close(got[:3, :3], ref[:3, :3]))
    assert worst_p <= TOL, worst_p
    assert worst_r <= TOL, worst_r


def test_mujoco_joint_ranges_and_equalities(any_arm):
    arm = any_arm
    model = mujoco.MjModel.from_xml_string(arm.to_mjcf())
    lim = arm.joint_limits
    jid = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, k): k for k in range(model.njnt)}
    for name, k in jid.items():
        i = int(name[1 : name.index("_")]) - 1
        kind = 0 if name.endswith("pitch") else 1
        assert model.jnt_limited[k]
        np.testing.assert_array_equal(model.jnt_range[k], lim[i, kind])
    expect = {}
    for i, n in enumerate(arm.subsegments, start=1):
        for j in range(2, n + 1):
            for kind in ("pitch", "yaw"):
                expect[jid[f"s{i}_j{j}_{kind}"]] = jid[f"s{i}_j1_{kind}"]
    assert model.neq == len(expect) == arm.axis_count - arm.dof
    got = {}
    for e in range(model.neq):
        assert model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT
        np.testing.assert_array_equal(model.eq_data[e, :5], [0, 1, 0, 0, 0])
        got[int(model.eq_obj1id[e])] = int(model.eq_obj2id[e])
    assert got == expect


def test_mujoco_equalities_measure_eq1(tmp_path):
    """The constraint residuals vanish on eq. 1 and measure a passive joint's deviation."""
    arm = make_arm("non_uniform")
    model = mujoco.MjModel.from_xml_string(arm.to_mjcf())
    data = mujoco.MjData(model)
    theta = np.array([[0.1, -0.2], [0.15, 0.05]])
    data.qpos[:] = arm.expand(theta)
    mujoco.mj_forward(model, data)
    eq_rows = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert eq_rows.sum() == model.neq
    assert np.abs(data.efc_pos[eq_rows]).max() <= 1e-15
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "s2_j3_yaw")
    data.qpos[model.jnt_qposadr[k]] += 0.01
    mujoco.mj_forward(model, data)
    res = np.sort(np.abs(data.efc_pos[data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY]))
    assert res[-1] == pytest.approx(0.01, abs=1e-15)
    assert res[-2] <= 1e-15
    # the constraint solver pulls the passive joints onto the active ones
    model.opt.gravity[:] = 0
    data = mujoco.MjData(model)
    active = [
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"s{i}_j1_{kind}")
        for i in (1, 2)
        for kind in ("pitch", "yaw")
    ]
    for k, v in zip(active, theta.ravel()):
        data.qpos[model.jnt_qposadr[k]] = v
    start = np.abs(data.qpos - arm.expand(theta)).max()
    for _ in range(2000):
        mujoco.mj_step(model, data)
    final = arm.expand(arm_active(model, data, arm))
    assert np.abs(data.qpos - final).max() < 1e-2 * start


def arm_active(model, data, arm):
    out = np.zeros((arm.segments, 2))
    for i in range(arm.segments):
        for c, kind in enumerate(("pitch", "yaw")):
            k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"s{i + 1}_j1_{kind}")
            out[i, c] = data.qpos[model.jnt_qposadr[k]]
    return out


def test_mujoco_accepts_the_urdf(any_arm, tmp_path):
    """MuJoCo's own URDF import: every link has a mass, the mimics become equalities."""
    arm = any_arm
    path = _write_urdf(arm, tmp_path)
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    names = joint_names(arm)
    assert model.nq == arm.axis_count
    assert model.neq == arm.axis_count - arm.dof
    for theta in thetas(arm)[:10]:
        for name, v in zip(names, arm.expand(theta)):
            k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
            data.qpos[model.jnt_qposadr[k]] = v
        mujoco.mj_kinematics(model, data)
        b = mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_BODY, f"s{arm.segments}_link{arm.subsegments[-1]}"
        )
        last = np.eye(4)
        last[:3, :3] = data.xmat[b].reshape(3, 3)
        last[:3, 3] = data.xpos[b]
        tz = np.eye(4)
        tz[2, 3] = arm.link_lengths[-1]
        np.testing.assert_allclose(last @ tz, arm.fk_joints(theta), atol=TOL, rtol=0)


# ---------------------------------------------------------------- the files themselves


def test_urdf_layout(tmp_path):
    arm = make_arm("non_uniform")
    root = ET.fromstring(arm.to_urdf())
    joints = {j.get("name"): j for j in root.findall("joint")}
    links = [link.get("name") for link in root.findall("link")]
    revolute = [n for n, j in joints.items() if j.get("type") == "revolute"]
    assert revolute == joint_names(arm)
    assert revolute[:4] == ["s1_j1_pitch", "s1_j1_yaw", "s1_j2_yaw", "s1_j2_pitch"]
    assert {"base_link", "base", "end_effector", "s1_j1_cross", "s2_link3"} <= set(links)
    assert len(links) == 3 + arm.axis_count
    for link in root.findall("link"):  # every moving link has a mass and an inertia
        if link.get("name") in ("base_link", "end_effector"):
            assert link.find("inertial") is None
            continue
        assert float(link.find("inertial/mass").get("value")) > 0
        assert float(link.find("inertial/inertia").get("ixx")) > 0
    for name in revolute:
        j = joints[name]
        m = j.find("mimic")
        if "_j1_" in name:
            assert m is None
        else:
            seg, _, kind = name.split("_")
            assert m.attrib == {"joint": f"{seg}_j1_{kind}", "multiplier": "1", "offset": "0"}
        axis = "0 1 0" if name.endswith("pitch") else "1 0 0"
        assert j.find("axis").get("xyz") == axis
        lim = j.find("limit")
        assert float(lim.get("lower")) == -math.radians(15.0)
        assert float(lim.get("upper")) == math.radians(15.0)
    # a disk per universal joint and a cylinder per link
    link = next(x for x in root.findall("link") if x.get("name") == "s2_link2")
    assert len(link.findall("visual")) == 2
    assert float(joints["s2_j3_pitch"].find("origin").get("xyz").split()[2]) == 0.2


def test_numbers_have_full_precision():
    arm = ha.Arm(segments=1, subsegments=2, link_length=0.1 + 1e-15, base=BASE)
    text = arm.to_urdf()
    assert repr(0.1 + 1e-15) in text
    assert repr(float(BASE[0, 3])) in text
    assert repr(float(arm.joint_limits[0, 0, 0])) in text
    assert repr(0.1 + 1e-15) in arm.to_mjcf()


@pytest.mark.parametrize(
    "base", [np.eye(4), BASE, GIMBAL, _pose(_rot("y", -math.pi / 2), [1, 2, 3])]
)
def test_rotation_helpers(base):
    r = base[:3, :3]
    rpy = rotation_to_rpy(r)
    assert np.abs(rpy_to_rotation(*rpy) - r).max() <= 1e-15
    w, x, y, z = rotation_to_quat(r)
    q = pin.Quaternion(w, x, y, z)
    assert np.abs(q.toRotationMatrix() - r).max() <= 1e-15


def test_atomic_write(tmp_path):
    arm = ha.Arm.paper()
    path = tmp_path / "a.urdf"
    path.write_text("old")
    with pytest.raises(ha.OutputError, match="not written by hyperarm; use force=True"):
        arm.to_urdf(path)
    assert path.read_text() == "old"
    arm.to_urdf(path, force=True)
    arm.to_mjcf(str(tmp_path / "a.xml"))
    assert sorted(os.listdir(tmp_path)) == ["a.urdf", "a.xml"]
    assert path.read_text().startswith("<?xml")
    with pytest.raises(ha.OutputError, match="does not exist"):
        arm.to_urdf(tmp_path / "no" / "such" / "a.urdf")


def test_exported_files_get_the_mode_of_a_new_file(tmp_path):
    """Readable by others as the umask allows, like every output (not 0600)."""
    arm = ha.Arm.paper()
    old = os.umask(0o022)
    try:
        arm.to_urdf(tmp_path / "a.urdf")
        arm.to_mjcf(tmp_path / "a.xml")
    finally:
        os.umask(old)
    for name in ("a.urdf", "a.xml"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o644, name


# ---------------------------------------------------------------- import


@pytest.mark.parametrize("kind", KINDS)
def test_urdf_round_trip(kind, tmp_path):
    arm = make_arm(kind)
    path = _write_urdf(arm, tmp_path)
    back = ha.Arm.from_urdf(path)
    assert type(back) is ha.Arm
    assert back.segments == arm.segments
    assert back.subsegments == arm.subsegments
    assert back.link_lengths == arm.link_lengths
    np.testing.assert_array_equal(back.joint_limits, arm.joint_limits)
    np.testing.assert_allclose(back.base, arm.base, atol=1e-15, rtol=0)
    for theta in thetas(arm)[:10]:
        np.testing.assert_allclose(back.fk_joints(theta), arm.fk_joints(theta), atol=TOL, rtol=0)
    if np.array_equal(back.base, arm.base):  # and the second export is the first
        assert back.to_urdf() == arm.to_urdf()
        assert back.to_mjcf() == arm.to_mjcf()


def _tree(arm):
    return ET.ElementTree(ET.fromstring(arm.to_urdf()))


def _joint(tree, name):
    return next(j for j in tree.getroot().findall("joint") if j.get("name") == name)


def test_import_hand_written_variant(tmp_path):
    """No base link, the base pose on the first joint, renamed links, a fixed joint inside
    the chain, reversed axes with a turned frame, no end_effector link."""
    arm = ha.Arm(segments=2, subsegments=[3, 2], link_length=[0.1, 0.15], base=BASE)
    tree = _tree(arm)
    root = tree.getroot()
    # the base pose goes onto the first revolute joint
    first = _joint(tree, "s1_j1_pitch")
    first.find("origin").attrib = dict(_joint(tree, "base_joint").find("origin").attrib)
    first.find("parent").set("link", "base_link")
    for el in list(root):
        if el.get("name") in ("base_joint", "base", "end_effector_joint", "end_effector"):
            root.remove(el)
    # segment 2's first cross link turned by pi about z: its second axis (x) reversed
    j = _joint(tree, "s2_j1_yaw")
    j.find("origin").set("rpy", f"0 0 {math.pi!r}")
    j.find("axis").set("xyz", "-1 0 0")
    # the following joint sees its parent turned back
    nxt = _joint(tree, "s2_j2_yaw")
    nxt.find("origin").set("rpy", f"0 0 {-math.pi!r}")
    # a fixed joint in the middle of the chain: s1_link2's child joint moves to a spacer
    j = _joint(tree, "s1_j3_pitch")
    j.find("parent").set("link", "spacer")
    j.find("origin").set("xyz", "0 0 0.04")
    ET.SubElement(root, "link", name="spacer")
    fixed = ET.SubElement(root, "joint", name="spacer_joint", type="fixed")
    ET.SubElement(fixed, "parent", link="s1_link2")
    ET.SubElement(fixed, "child", link="spacer")
    ET.SubElement(fixed, "origin", xyz="0 0 0.06", rpy="0 0 0")
    # renamed links
    for el in root.iter():
        for attr in ("name", "link"):
            v = el.get(attr)
            if v and "_link" in v and el.tag in ("link", "parent", "child"):
                el.set(attr, v.replace("_link", "_rod"))
    path = tmp_path / "hand.urdf"
    tree.write(path)
    back = ha.Arm.from_urdf(path)
    assert back.subsegments == [3, 2]
    np.testing.assert_allclose(back.link_lengths, arm.link_lengths, atol=1e-15)
    np.testing.assert_allclose(back.base, arm.base, atol=1e-15)
    for theta in thetas(arm)[:10]:
        np.testing.assert_allclose(back.fk_joints(theta), arm.fk_joints(theta), atol=TOL)
    # Pinocchio reads the same kinematics from the edited file
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    data = model.createData()
    fid = model.getFrameId("s2_rod2")
    theta = thetas(arm)[5]
    pin.forwardKinematics(model, data, _pin_q(model, arm, theta))
    pin.updateFramePlacements(model, data)
    tz = np.eye(4)
    tz[2, 3] = 0.15
    np.testing.assert_allclose(data.oMf[fid].homogeneous @ tz, arm.fk_joints(theta), atol=TOL)


def _bad(tmp_path, edit, arm=None):
    tree = _tree(arm or ha.Arm(segments=2, subsegments=3, link_length=0.1))
    edit(tree.getroot(), lambda name: _joint(tree, name))
    path = tmp_path / "bad.urdf"
    tree.write(path)
    return path


def _set(attr, **kw):
    def edit(root, joint):
        for name, value in kw.items():
            el = joint(name).find(attr) if attr else joint(name)
            key = {"origin": "xyz", "axis": "xyz"}.get(attr, "type")
            el.set(key, value)

    return edit


def _swap_axes(root, joint):
    joint("s1_j2_yaw").find("axis").set("xyz", "0 1 0")
    joint("s1_j2_pitch").find("axis").set("xyz", "1 0 0")


def _swap_first(root, joint):
    joint("s1_j1_pitch").find("axis").set("xyz", "1 0 0")
    joint("s1_j1_yaw").find("axis").set("xyz", "0 1 0")


def _mimic(name, **attrs):
    def edit(root, joint):
        m = joint(name).find("mimic")
        for k, v in attrs.items():
            m.set(k, v)

    return edit


def _drop_mimic(name):
    def edit(root, joint):
        j = joint(name)
        j.remove(j.find("mimic"))

    return edit


def _add_mimic(root, joint):
    ET.SubElement(joint("s2_j1_yaw"), "mimic", joint="s1_j1_yaw")


def _drop_limit(root, joint):
    j = joint("s1_j2_pitch")
    j.remove(j.find("limit"))


def _branch(root, joint):
    ET.SubElement(root, "link", name="side")
    j = ET.SubElement(root, "joint", name="side_joint", type="revolute")
    ET.SubElement(j, "parent", link="s1_link1")
    ET.SubElement(j, "child", link="side")
    ET.SubElement(j, "limit", lower="-1", upper="1", effort="1", velocity="1")


def _turn_end(root, joint):
    joint("end_effector_joint").find("origin").set("rpy", "0 0 0.1")


BAD = [
    (_set(None, s1_j2_yaw="prismatic"), "is prismatic: a hyperarm URDF has only revolute"),
    (_set(None, s2_j3_pitch="continuous"), "is continuous"),
    (_swap_axes, "the axes do not alternate as the convention requires"),
    (_swap_first, "are its axes swapped or reversed?"),
    (
        _set("axis", s1_j2_yaw="-1 0 0"),
        "joint 's1_j2_yaw' turns about -x of the arm frame, but joint 2 of segment 1 must turn "
        "about +x",
    ),
    (_set("axis", s2_j1_pitch="0 0 1"), "joint 's2_j1_pitch' turns about z"),
    (_set("axis", s1_j1_yaw="0.6 0.8 0"), "are not perpendicular"),
    (_set("origin", s1_j1_yaw="0 0 0.01"), "do not meet"),
    (
        _set("origin", s1_j3_pitch="0 0 0.12"),
        "the link after joint 's1_j2_pitch' is 0.12 m long but the one after 's1_j1_yaw' is 0.1 m",
    ),
    (_set("origin", s1_j2_yaw="0.01 0 0.1"), "a link of the convention runs along +z"),
    (_mimic("s1_j2_yaw", joint="s1_j1_pitch"), "by eq. 1 it must mimic 's1_j1_yaw'"),
    (_mimic("s2_j2_pitch", joint="s1_j1_pitch"), "is not the active joint of segment 2"),
    (_mimic("s1_j3_yaw", joint="nope"), "'nope' is not a revolute joint"),
    (_mimic("s1_j3_yaw", multiplier="-1"), "eq. 1 needs multiplier 1 and offset 0"),
    (_mimic("s1_j3_yaw", offset="0.1"), "eq. 1 needs multiplier 1 and offset 0"),
    (_drop_mimic("s1_j2_pitch"), "has <mimic> but 's1_j2_pitch'"),
    (_add_mimic, "has <mimic> but 's2_j1_pitch'"),
    (_drop_limit, "has no <limit lower upper>"),
    (_set(None, s2_j3_yaw="fixed"), "has 11 revolute joints"),
    (_branch, "are on different branches"),
    (_turn_end, "the end of the last link is turned by"),
    (_set("origin", base_joint="0 0 x"), "<origin xyz>: expected 3 numbers"),
]


@pytest.mark.parametrize(("edit", "message"), BAD)
def test_bad_urdf_raises_config_error(edit, message, tmp_path):
    path = _bad(tmp_path, edit)
    with pytest.raises(ha.ConfigError) as e:
        ha.Arm.from_urdf(path)
    assert str(e.value).startswith(f"{path}: ")
    assert message in str(e.value)


def test_bad_urdf_files(tmp_path):
    p = tmp_path / "broken.urdf"
    p.write_text("<robot><link name='a'></robot>")
    with pytest.raises(ha.ConfigError, match="broken.urdf: not well-formed XML"):
        ha.Arm.from_urdf(p)
    p.write_text("<mujoco/>")
    with pytest.raises(ha.ConfigError, match="root element is <mujoco>"):
        ha.Arm.from_urdf(p)
    p.write_text("<robot name='r'><link name='a'/></robot>")
    with pytest.raises(ha.ConfigError, match="has no revolute joint"):
        ha.Arm.from_urdf(p)
    with pytest.raises(ha.InputFileNotFoundError, match="no-such.urdf"):
        ha.Arm.from_urdf(tmp_path / "no-such.urdf")

    # the arm's own rules are reported as file errors too
    def wide(root, joint):
        for j in root.iter("limit"):
            j.set("upper", "2")

    path = _bad(tmp_path, wide)
    with pytest.raises(ha.ConfigError, match=r"bad.urdf: .*inside \(-pi/2, pi/2\)"):
        ha.Arm.from_urdf(path)
    # one link only, no end
    arm = ha.Arm(segments=1, subsegments=1, link_length=0.1)

    def drop_end(root, joint):
        for el in list(root):
            if el.get("name") in ("end_effector_joint", "end_effector"):
                root.remove(el)

    with pytest.raises(ha.ConfigError, match="cannot find the end of the last link"):
        ha.Arm.from_urdf(_bad(tmp_path, drop_end, arm))


# ---------------------------------------------------------------- commands


def test_urdf_and_mjcf_commands(tmp_path, capsys):
    out = tmp_path / "a.urdf"
    assert main(["urdf", "--out", str(out)]) == 0
    assert out.exists()
    model = pin.buildModelFromUrdf(str(out), mimic=True)
    assert model.nq == 10
    assert ha.Arm.from_urdf(out).subsegments == [6] * 5
    out = tmp_path / "a.xml"
    assert main(["mjcf", "--out", str(out), "--segments", "2", "--subsegments", "3"]) == 0
    assert mujoco.MjModel.from_xml_path(str(out)).nq == 12
    capsys.readouterr()
    assert main(["urdf", "--segments", "1", "--subsegments", "2", "--name", "demo"]) == 0
    text = capsys.readouterr().out
    assert ET.fromstring(text).get("name") == "demo"
    assert main(["mjcf", "--segments", "1"]) == 0
    assert ET.fromstring(capsys.readouterr().out).tag == "mujoco"
    assert main(["urdf", "--out", str(tmp_path / "missing" / "a.urdf")]) == 4
    assert "does not exist" in capsys.readouterr().err
