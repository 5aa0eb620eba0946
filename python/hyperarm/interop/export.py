"""Export the real arm as a URDF (ROS, Pinocchio, RViz) or an MJCF (MuJoCo) model.

Both files describe the full chain of 2 * sum(n_i) revolute axes in SI units
(metres, radians, kilograms), every number written with ``repr`` precision
(the shortest text that reads back as the same double), so a loader gets the
arm exactly:

- universal joint j (1-based) of segment i is two revolute joints at the same
  point, ``s{i}_j{j}_pitch`` (about the local y, driven by theta_i1) and
  ``s{i}_j{j}_yaw`` (about the local x, driven by theta_i2); odd j turns pitch
  then yaw, even j yaw then pitch (the Pitch-Yaw-Yaw-Pitch layout of the paper,
  ``Ry * Rx`` / ``Rx * Ry``);
- between the two axes sits the intermediate link ``s{i}_j{j}_cross``, then the
  link ``s{i}_link{j}`` whose frame is at the joint centre and whose length
  L_i runs along its z axis to the next joint centre;
- the passive joints (j >= 2) follow the active joint of the same kind of
  their segment (eq. 1): URDF ``<mimic multiplier="1" offset="0"/>``, MJCF
  ``<equality><joint polycoef="0 1 0 0 0"/>``;
- the root link ``base_link`` is the world frame; the fixed joint
  ``base_joint`` puts the link ``base`` at the arm's base pose; the fixed joint
  ``end_effector_joint`` puts the link ``end_effector`` (MJCF: the site
  ``end_effector``) at the end of the last link, with the orientation of the
  last link: its pose is :meth:`Arm.fk_joints`.

The masses and inertias are **placeholders** (:data:`PLACEHOLDER_MASS`,
:data:`PLACEHOLDER_INERTIA`), not the real arm's: they are there only because
simulators reject massless moving links. The same goes for the ``effort`` and
``velocity`` of the URDF limits. The visuals are simple shapes scaled by the
link length: a disk per universal joint and a cylinder per link.

See ``docs/export.md``.
"""

from __future__ import annotations

import math
import os
from typing import List, Optional, Union

import numpy as np

from .. import _check
from .._io import SIGNATURE, write_output

__all__ = [
    "to_urdf",
    "to_mjcf",
    "joint_names",
    "PLACEHOLDER_MASS",
    "PLACEHOLDER_INERTIA",
    "PLACEHOLDER_EFFORT",
    "PLACEHOLDER_VELOCITY",
]

#: Mass of every link (kg): a placeholder so that simulators accept the model.
PLACEHOLDER_MASS = 1e-3
#: Principal moment of inertia of every link (kg m^2), about each axis: a placeholder.
PLACEHOLDER_INERTIA = 1e-6
#: ``effort`` of every URDF joint limit (N m): a placeholder.
PLACEHOLDER_EFFORT = 1.0
#: ``velocity`` of every URDF joint limit (rad/s): a placeholder.
PLACEHOLDER_VELOCITY = 1.0

PathLike = Union[str, "os.PathLike[str]"]


def _f(x: float) -> str:
    """A float at full double precision (shortest round-trip text)."""
    v = float(x)
    if v == 0.0:
        return "0"  # also folds -0.0
    r = repr(v)
    return r[:-2] if r.endswith(".0") else r


def _v(xs) -> str:
    return " ".join(_f(x) for x in xs)


def joint_names(arm) -> List[str]:
    """The revolute joint names in chain order (the order of :meth:`Arm.expand`)."""
    names: List[str] = []
    for i, n in enumerate(arm.subsegments, start=1):
        for j in range(1, n + 1):
            kinds = ("pitch", "yaw") if j % 2 == 1 else ("yaw", "pitch")
            names.extend(f"s{i}_j{j}_{k}" for k in kinds)
    return names


def _axes(j: int):
    """The (kind, axis) pairs of universal joint j (1-based), in chain order."""
    pitch = ("pitch", (0.0, 1.0, 0.0))
    yaw = ("yaw", (1.0, 0.0, 0.0))
    return (pitch, yaw) if j % 2 == 1 else (yaw, pitch)


def rotation_to_rpy(r) -> tuple:
    """URDF roll, pitch, yaw (rad) of a rotation, ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Well conditioned everywhere, the gimbal lock (pitch = +-pi/2) included:
    an error in the yaw there is absorbed by the roll.
    """
    r = np.asarray(r, dtype=np.float64)
    yaw = math.atan2(r[1, 0], r[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    rz_t = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    rp = rz_t @ r  # = Ry(pitch) Rx(roll)
    pitch = math.atan2(-rp[2, 0], rp[0, 0])
    roll = math.atan2(-rp[1, 2], rp[1, 1])
    return roll, pitch, yaw


def rpy_to_rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)``, the URDF convention."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return rz @ ry @ rx


def rotation_to_quat(r) -> tuple:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method), w >= 0."""
    m = np.asarray(r, dtype=np.float64)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0.0:
        s = 2.0 * math.sqrt(1.0 + tr)
        w, x, y, z = (
            0.25 * s,
            (m[2, 1] - m[1, 2]) / s,
            (m[0, 2] - m[2, 0]) / s,
            (m[1, 0] - m[0, 1]) / s,
        )
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x, y, z = (
            (m[2, 1] - m[1, 2]) / s,
            0.25 * s,
            (m[0, 1] + m[1, 0]) / s,
            (m[0, 2] + m[2, 0]) / s,
        )
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x, y, z = (
            (m[0, 2] - m[2, 0]) / s,
            (m[0, 1] + m[1, 0]) / s,
            0.25 * s,
            (m[1, 2] + m[2, 1]) / s,
        )
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x, y, z = (
            (m[1, 0] - m[0, 1]) / s,
            (m[0, 2] + m[2, 0]) / s,
            (m[1, 2] + m[2, 1]) / s,
            (0.25 * s),
        )
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    n = math.sqrt(w * w + x * x + y * y + z * z)
    return w / n, x / n, y / n, z / n


def _sizes(arm):
    """Visual sizes (m) per segment: disk radius, disk thickness, rod radius."""
    return [(0.3 * L, 0.04 * L, 0.06 * L) for L in arm.link_lengths]


def _urdf_inertial(lines, ind, com_z: float = 0.0) -> None:
    i = _f(PLACEHOLDER_INERTIA)
    lines += [
        f"{ind}<inertial>",
        f'{ind}  <origin xyz="0 0 {_f(com_z)}" rpy="0 0 0"/>',
        f'{ind}  <mass value="{_f(PLACEHOLDER_MASS)}"/>',
        f'{ind}  <inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/>',
        f"{ind}</inertial>",
    ]


def _urdf_cylinder(lines, ind, radius, length, z, material) -> None:
    lines += [
        f"{ind}<visual>",
        f'{ind}  <origin xyz="0 0 {_f(z)}" rpy="0 0 0"/>',
        f'{ind}  <geometry><cylinder radius="{_f(radius)}" length="{_f(length)}"/></geometry>',
        f'{ind}  <material name="{material}"/>',
        f"{ind}</visual>",
    ]


def to_urdf(
    arm, path: Optional[PathLike] = None, name: str = "hyperarm", force: bool = False
) -> str:
    """The real arm as a URDF document (text); also written to ``path`` if given.

    2 * sum(n_i) revolute joints ``s{i}_j{j}_pitch`` / ``s{i}_j{j}_yaw`` in
    chain order (:func:`joint_names`), the passive ones as ``<mimic>`` of their
    segment's active joint of the same kind (eq. 1), limits from
    ``arm.joint_limits``, the base pose in the fixed joint ``base_joint`` and
    the frame ``end_effector`` at the end of the last link. Masses, inertias,
    effort and velocity limits are placeholders (module docstring). ``name``
    (the robot's) follows :data:`hyperarm._check.NAME_RULE`: letters, digits,
    ``_``, ``-`` and ``.``, starting with a letter or ``_``, at most 64.
    ``path`` is written by the write policy (:func:`hyperarm._io.write_output`):
    an existing file hyperarm did not write is replaced only with ``force``;
    a link is written through to its target, a special file directly.
    """
    name = _check.name("name", name)
    force = _check.boolean("force", force)
    lines = _urdf_base(arm, name)
    parent, last_length = _urdf_chain(lines, arm)
    lines += [
        '  <joint name="end_effector_joint" type="fixed">',
        f'    <parent link="{parent}"/>',
        '    <child link="end_effector"/>',
        f'    <origin xyz="0 0 {_f(last_length)}" rpy="0 0 0"/>',
        "  </joint>",
        '  <link name="end_effector">',
    ]
    _urdf_inertial(lines, "    ")
    lines += ["  </link>", "</robot>", ""]
    text = "\n".join(lines)
    if path is not None:
        write_output(path, text, force=force)
    return text


def _urdf_base(arm, name: str) -> list[str]:
    """The URDF up to the link ``base``: header, materials, ``base_link``, ``base_joint``."""
    from xml.sax.saxutils import quoteattr  # here: it loads urllib, slow to import

    base = np.asarray(arm.base)
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- {SIGNATURE.decode()} (see docs/export.md): {arm!r}.",
        "     SI units (m, rad, kg). Masses, inertias, effort and velocity limits are",
        "     placeholders, not the real arm's. -->",
        f"<robot name={quoteattr(name)}>",
        '  <material name="active"><color rgba="0.9 0.45 0.1 1"/></material>',
        '  <material name="passive"><color rgba="0.6 0.6 0.65 1"/></material>',
        '  <material name="link"><color rgba="0.25 0.3 0.4 1"/></material>',
        '  <link name="base_link">',
    ]
    _urdf_inertial(lines, "    ")
    lines.append("  </link>")
    roll, pitch, yaw = rotation_to_rpy(base[:3, :3])
    lines += [
        '  <joint name="base_joint" type="fixed">',
        '    <parent link="base_link"/>',
        '    <child link="base"/>',
        f'    <origin xyz="{_v(base[:3, 3])}" rpy="{_v((roll, pitch, yaw))}"/>',
        "  </joint>",
        '  <link name="base">',
    ]
    _urdf_inertial(lines, "    ")
    r0, t0, _ = _sizes(arm)[0]
    _urdf_cylinder(lines, "    ", 1.2 * r0, t0, -0.5 * t0, "link")
    lines.append("  </link>")
    return lines


def _urdf_chain(lines: list[str], arm) -> tuple[str, float]:
    """Appends the revolute joints and their links; returns the last link and its length (m)."""
    lim = np.asarray(arm.joint_limits)
    sizes = _sizes(arm)
    parent = "base"
    prev_len = 0.0  # the joint centre is prev_len along the parent link's z
    for i, (n, L) in enumerate(zip(arm.subsegments, arm.link_lengths), start=1):
        r_disk, t_disk, r_rod = sizes[i - 1]
        lo_hi = {"pitch": lim[i - 1, 0], "yaw": lim[i - 1, 1]}
        for j in range(1, n + 1):
            cross = f"s{i}_j{j}_cross"
            link = f"s{i}_link{j}"
            for k, ((kind, axis), child) in enumerate(zip(_axes(j), (cross, link))):
                z = prev_len if k == 0 else 0.0
                lo, hi = lo_hi[kind]
                lines += [
                    f'  <joint name="s{i}_j{j}_{kind}" type="revolute">',
                    f'    <parent link="{parent}"/>',
                    f'    <child link="{child}"/>',
                    f'    <origin xyz="0 0 {_f(z)}" rpy="0 0 0"/>',
                    f'    <axis xyz="{_v(axis)}"/>',
                    f'    <limit lower="{_f(lo)}" upper="{_f(hi)}" '
                    f'effort="{_f(PLACEHOLDER_EFFORT)}" velocity="{_f(PLACEHOLDER_VELOCITY)}"/>',
                ]
                if j > 1:
                    lines.append(f'    <mimic joint="s{i}_j1_{kind}" multiplier="1" offset="0"/>')
                lines.append("  </joint>")
                lines.append(f'  <link name="{child}">')
                if child == cross:
                    _urdf_inertial(lines, "    ")
                else:
                    _urdf_inertial(lines, "    ", 0.5 * L)
                    mat = "active" if j == 1 else "passive"
                    _urdf_cylinder(lines, "    ", r_disk, t_disk, 0.0, mat)
                    _urdf_cylinder(lines, "    ", r_rod, L, 0.5 * L, "link")
                lines.append("  </link>")
                parent = child
            prev_len = L
    return parent, prev_len


def to_mjcf(
    arm, path: Optional[PathLike] = None, name: str = "hyperarm", force: bool = False
) -> str:
    """The real arm as a MuJoCo MJCF document (text); also written to ``path`` if given.

    The same bodies and joint names as :func:`to_urdf` (hinge joints with
    ``limited="true"`` ranges in radians), the coupling of eq. 1 as joint
    equality constraints ``<joint joint1="passive" joint2="active"
    polycoef="0 1 0 0 0"/>``, the base pose on the body ``base`` and the site
    ``end_effector`` at the end of the last link. ``qpos`` is in the order of
    :meth:`Arm.expand`. Masses and inertias are placeholders; geoms do not
    collide. ``name`` (the model's) follows the rule of :func:`to_urdf`.
    """
    name = _check.name("name", name)
    force = _check.boolean("force", force)
    lines = _mjcf_base(arm, name)
    equalities = _mjcf_chain(lines, arm)
    lines.append("  </worldbody>")
    if equalities:
        lines.append("  <equality>")
        for passive, active in equalities:
            lines.append(
                f'    <joint name="eq_{passive}" joint1="{passive}" joint2="{active}" '
                'polycoef="0 1 0 0 0"/>'
            )
        lines.append("  </equality>")
    lines += ["</mujoco>", ""]
    text = "\n".join(lines)
    if path is not None:
        write_output(path, text, force=force)
    return text


def _mjcf_base(arm, name: str) -> list[str]:
    """The MJCF up to the inside of the body ``base``: header, defaults, materials."""
    from xml.sax.saxutils import quoteattr  # here: it loads urllib, slow to import

    base = np.asarray(arm.base)
    r0, t0, _ = _sizes(arm)[0]
    quat = _v(rotation_to_quat(base[:3, :3]))
    return [
        f"<!-- {SIGNATURE.decode()} (see docs/export.md): {arm!r}.",
        "     SI units (m, rad, kg). Masses and inertias are placeholders, not the real arm's.",
        "     qpos order = Arm.expand(theta). -->",
        f"<mujoco model={quoteattr(name)}>",
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        "  <default>",
        '    <geom contype="0" conaffinity="0"/>',
        "  </default>",
        "  <asset>",
        '    <material name="active" rgba="0.9 0.45 0.1 1"/>',
        '    <material name="passive" rgba="0.6 0.6 0.65 1"/>',
        '    <material name="link" rgba="0.25 0.3 0.4 1"/>',
        "  </asset>",
        "  <worldbody>",
        f'    <body name="base" pos="{_v(base[:3, 3])}" quat="{quat}">',
        f'      <inertial pos="0 0 0" mass="{_f(PLACEHOLDER_MASS)}" '
        f'diaginertia="{_v([PLACEHOLDER_INERTIA] * 3)}"/>',
        f'      <geom name="base_disk" type="cylinder" size="{_f(1.2 * r0)} {_f(0.5 * t0)}" '
        f'pos="0 0 {_f(-0.5 * t0)}" material="link"/>',
    ]


def _mjcf_chain(lines: list[str], arm) -> list[tuple[str, str]]:
    """Appends the nested bodies of the chain, the end site and the closing tags of
    the bodies; returns the (passive, active) joint pairs of eq. 1."""
    lim = np.asarray(arm.joint_limits)
    sizes = _sizes(arm)
    m, inert = _f(PLACEHOLDER_MASS), _v([PLACEHOLDER_INERTIA] * 3)
    ind = "      "
    depth = 1
    prev_len = 0.0
    equalities = []
    for i, (n, L) in enumerate(zip(arm.subsegments, arm.link_lengths), start=1):
        r_disk, t_disk, r_rod = sizes[i - 1]
        lo_hi = {"pitch": lim[i - 1, 0], "yaw": lim[i - 1, 1]}
        for j in range(1, n + 1):
            for k, (kind, axis) in enumerate(_axes(j)):
                body = f"s{i}_j{j}_cross" if k == 0 else f"s{i}_link{j}"
                z = prev_len if k == 0 else 0.0
                lo, hi = lo_hi[kind]
                jname = f"s{i}_j{j}_{kind}"
                lines += [
                    f'{ind}<body name="{body}" pos="0 0 {_f(z)}">',
                    f'{ind}  <inertial pos="0 0 {_f(0.5 * L if k == 1 else 0.0)}" mass="{m}" '
                    f'diaginertia="{inert}"/>',
                    f'{ind}  <joint name="{jname}" type="hinge" axis="{_v(axis)}" '
                    f'limited="true" range="{_f(lo)} {_f(hi)}"/>',
                ]
                if k == 1:
                    mat = "active" if j == 1 else "passive"
                    lines += [
                        f'{ind}  <geom name="s{i}_disk{j}" type="cylinder" '
                        f'size="{_f(r_disk)} {_f(0.5 * t_disk)}" material="{mat}"/>',
                        f'{ind}  <geom name="s{i}_rod{j}" type="cylinder" '
                        f'size="{_f(r_rod)} {_f(0.5 * L)}" pos="0 0 {_f(0.5 * L)}" '
                        'material="link"/>',
                    ]
                if j > 1:
                    equalities.append((jname, f"s{i}_j1_{kind}"))
                ind += "  "
                depth += 1
            prev_len = L
    r0 = sizes[0][0]
    lines.append(f'{ind}<site name="end_effector" pos="0 0 {_f(prev_len)}" size="{_f(r0 / 3)}"/>')
    while depth > 0:
        ind = ind[:-2]
        lines.append(f"{ind}</body>")
        depth -= 1
    return equalities
