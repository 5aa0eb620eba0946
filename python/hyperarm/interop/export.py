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

Every link ``s{i}_link{j}`` carries the arm's mass model (``arm.link_masses``,
``arm.link_coms``, ``arm.link_inertias``, see ``docs/statics.md``); the
intermediate links carry :data:`CROSS_MASS` with :data:`CROSS_INERTIA`
(MuJoCo rejects massless moving bodies), too small to change a torque by
more than a part in 1e11. The
``base`` link keeps :data:`PLACEHOLDER_MASS` (it is fixed to the world). The
``effort`` and ``velocity`` of the URDF limits are placeholders. The MJCF
also carries the drive cables (:func:`to_mjcf`). The visuals are simple shapes scaled by the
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
    "CROSS_MASS",
    "CROSS_INERTIA",
    "JOINT_DAMPING",
]

#: Mass of every link (kg): a placeholder so that simulators accept the model.
PLACEHOLDER_MASS = 1e-3
#: Principal moment of inertia of every link (kg m^2), about each axis: a placeholder.
PLACEHOLDER_INERTIA = 1e-6
#: ``effort`` of every URDF joint limit (N m): a placeholder.
PLACEHOLDER_EFFORT = 1.0
#: ``velocity`` of every URDF joint limit (rad/s): a placeholder.
PLACEHOLDER_VELOCITY = 1.0

#: Mass of every intermediate body between the two axes of a universal joint
#: (kg), in the URDF and the MJCF: MuJoCo needs a mass on every moving body.
#: It moves a torque by a part in 1e11 of the default arm's.
CROSS_MASS = 1e-12
#: Principal moment of inertia of every intermediate body (kg m^2).
CROSS_INERTIA = 1e-14
#: Viscous damping of every MJCF hinge (N m s/rad). It changes no static
#: balance; it slows the growth of small errors, because constant cable
#: tensions (force control) give a held pose no stiffness of its own
#: (docs/statics.md).
JOINT_DAMPING = 1.0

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


def _urdf_inertial(lines, ind, mass=PLACEHOLDER_MASS, com=(0.0, 0.0, 0.0), inertia=None) -> None:
    i = np.eye(3) * PLACEHOLDER_INERTIA if inertia is None else np.asarray(inertia)
    lines += [
        f"{ind}<inertial>",
        f'{ind}  <origin xyz="{_v(com)}" rpy="0 0 0"/>',
        f'{ind}  <mass value="{_f(mass)}"/>',
        f'{ind}  <inertia ixx="{_f(i[0, 0])}" ixy="{_f(i[0, 1])}" ixz="{_f(i[0, 2])}" '
        f'iyy="{_f(i[1, 1])}" iyz="{_f(i[1, 2])}" izz="{_f(i[2, 2])}"/>',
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
    the frame ``end_effector`` at the end of the last link. The links carry the
    arm's masses and inertias; effort and velocity limits are placeholders
    (module docstring). ``name``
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
        "     SI units (m, rad, kg). The links carry the arm's mass model; effort and",
        "     velocity limits are placeholders. -->",
        f"<robot name={quoteattr(name)}>",
        '  <material name="active"><color rgba="0.9 0.45 0.1 1"/></material>',
        '  <material name="passive"><color rgba="0.6 0.6 0.65 1"/></material>',
        '  <material name="link"><color rgba="0.25 0.3 0.4 1"/></material>',
        '  <link name="base_link">',
    ]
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
    masses, coms, inertias = arm.link_masses, arm.link_coms, arm.link_inertias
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
                    _urdf_inertial(lines, "    ", CROSS_MASS, inertia=np.eye(3) * CROSS_INERTIA)
                else:
                    if masses[i - 1] > 0:
                        _urdf_inertial(lines, "    ", masses[i - 1], coms[i - 1], inertias[i - 1])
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
    :meth:`Arm.expand`. The links carry the arm's mass model, every hinge a
    viscous damping of :data:`JOINT_DAMPING`; geoms do not collide. ``name``
    (the model's) follows the rule of :func:`to_urdf`.

    The drive cables are spatial tendons ``cable_s{i}_c{m}`` (0-based segment
    and cable, as :meth:`Arm.cable_lengths`) through sites at their holes
    (``h{i}_{m}_...``, the routing of ``docs/cables.md``: the lower and upper
    disk of every universal joint they cross), each with a motor
    ``motor_s{i}_c{m}`` of ``gear="-1"``: its ``ctrl`` is the cable tension in
    N (>= 0 pulls), so ``qfrc_actuator = -J_c^T t`` as in
    :meth:`Arm.cable_tensions`. The tendon lengths differ from
    :meth:`Arm.cable_lengths` by a constant (MuJoCo starts at the first site).
    """
    name = _check.name("name", name)
    force = _check.boolean("force", force)
    lines = _mjcf_base(arm, name)
    holes = _HoleSites(arm)
    equalities = _mjcf_chain(lines, arm, holes)
    lines.append("  </worldbody>")
    if equalities:
        lines.append("  <equality>")
        for passive, active in equalities:
            lines.append(
                f'    <joint name="eq_{passive}" joint1="{passive}" joint2="{active}" '
                'polycoef="0 1 0 0 0"/>'
            )
        lines.append("  </equality>")
    lines += _mjcf_tendons(arm, holes)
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
        "     SI units (m, rad, kg). The links carry the arm's mass model; the drive",
        "     cables are spatial tendons with motors (actuator ctrl = tension, N).",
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


def _mjcf_chain(lines: list[str], arm, holes) -> list[tuple[str, str]]:
    """Appends the nested bodies of the chain, the end site and the closing tags of
    the bodies; returns the (passive, active) joint pairs of eq. 1."""
    lim = np.asarray(arm.joint_limits)
    sizes = _sizes(arm)
    cross = f'mass="{_f(CROSS_MASS)}" diaginertia="{_v([CROSS_INERTIA] * 3)}"'
    masses, coms, inertias = arm.link_masses, arm.link_coms, arm.link_inertias
    ind = "      "
    holes.lower(lines, ind, "base", 0.0, 0, 0)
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
                if k == 0 or masses[i - 1] <= 0:
                    inertial = f'{ind}  <inertial pos="0 0 0" {cross}/>'
                else:
                    c, a = coms[i - 1], inertias[i - 1]
                    full = _v([a[0, 0], a[1, 1], a[2, 2], a[0, 1], a[0, 2], a[1, 2]])
                    inertial = (
                        f'{ind}  <inertial pos="{_v(c)}" mass="{_f(masses[i - 1])}" '
                        f'fullinertia="{full}"/>'
                    )
                lines += [
                    f'{ind}<body name="{body}" pos="0 0 {_f(z)}">',
                    inertial,
                    f'{ind}  <joint name="{jname}" type="hinge" axis="{_v(axis)}" '
                    f'limited="true" range="{_f(lo)} {_f(hi)}" damping="{_f(JOINT_DAMPING)}"/>',
                ]
                if k == 1:
                    holes.upper(lines, ind + "  ", body, i - 1, j - 1)
                    nxt = (i - 1, j) if j < n else (i, 0)
                    holes.lower(lines, ind + "  ", body, L, *nxt)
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


class _HoleSites:
    """The sites of the cable holes: for every universal joint a cable crosses, one
    on its lower disk (in the body before the joint) and one on its upper disk
    (in the link after it); ``path[c]`` lists the sites of cable c in order."""

    def __init__(self, arm):
        self.n = arm.segments
        self.k = arm.cables_per_segment
        self.angles = np.asarray(arm.cable_hole_angles())
        r = arm.cable_routing
        self.radius, self.h1, self.h2 = r["hole_radius"], r["h1"], r["h2"]
        self.path = {(i, m): [] for i in range(self.n) for m in range(self.k)}
        self.size = 0.05 * min(arm.link_lengths)

    def _site(self, lines, ind, name, cable, z) -> None:
        i, m = cable
        r, phi = self.radius[i], self.angles[i, m]
        pos = (r * math.cos(phi), r * math.sin(phi), z)
        lines.append(f'{ind}<site name="{name}" pos="{_v(pos)}" size="{_f(self.size)}"/>')
        self.path[cable].append(name)

    def lower(self, lines, ind, body, z_centre, seg, joint) -> None:
        """The lower-disk holes of joint ``joint`` of segment ``seg`` (0-based),
        whose centre is ``z_centre`` along the z of ``body``: every cable of
        segments >= seg (only segment seg's own at its first joint and beyond it
        none)."""
        if seg >= self.n:
            return
        segs = range(seg, self.n) if joint == 0 else range(seg + 1, self.n)
        for i in segs:
            for m in range(self.k):
                name = f"h{i}_{m}_s{seg}_j{joint}_lo"
                self._site(lines, ind, name, (i, m), z_centre - self.h1[seg])

    def upper(self, lines, ind, body, seg, joint) -> None:
        """The upper-disk holes of joint ``joint`` of segment ``seg`` in its link."""
        segs = range(seg, self.n) if joint == 0 else range(seg + 1, self.n)
        for i in segs:
            for m in range(self.k):
                name = f"h{i}_{m}_s{seg}_j{joint}_up"
                self._site(lines, ind, name, (i, m), self.h2[seg])


def _mjcf_tendons(arm, holes) -> list[str]:
    """The ``<tendon>`` and ``<actuator>`` sections: one spatial tendon per cable
    through its hole sites (``holes``, filled by the chain) and a motor on it
    (ctrl = tension, N)."""
    width = _f(0.01 * min(arm.link_lengths))
    lines = ["  <tendon>"]
    for (i, m), sites in holes.path.items():
        lines.append(f'    <spatial name="cable_s{i}_c{m}" width="{width}">')
        lines += [f'      <site site="{s}"/>' for s in sites]
        lines.append("    </spatial>")
    lines += ["  </tendon>", "  <actuator>"]
    for i, m in holes.path:
        lines.append(f'    <motor name="motor_s{i}_c{m}" tendon="cable_s{i}_c{m}" gear="-1"/>')
    lines.append("  </actuator>")
    return lines
