"""Read an arm of the hyperarm family back from a URDF file.

:func:`arm_from_urdf` (and :meth:`hyperarm.Arm.from_urdf`) accepts the files
:func:`hyperarm.interop.export.to_urdf` writes and hand-edited or hand-written
ones that describe the same kinematics. It does not rely on link or joint
names; it reads the geometry at the zero pose and checks it against the
convention of the paper (eqs. 1-3):

- only ``revolute`` and ``fixed`` joints; the revolute joints form one serial
  chain, an even number of them, taken two by two as universal joints;
- the two axes of a universal joint are perpendicular and meet at one point,
  the joint centre;
- in every segment, universal joint j (1-based) turns about y (pitch) then x
  (yaw) for odd j and x then y for even j, in the frame of the segment's base
  at the zero pose; there is no twist between consecutive joints, and the
  link from one joint centre to the next runs along +z;
- a segment starts at a universal joint without ``<mimic>`` (its active
  joint); every other joint of the segment mimics the active joint of the same
  kind with multiplier 1 and offset 0 (eq. 1);
- all links of a segment have the same length;
- the end of the last link is a link named ``end_effector`` (or the single
  leaf after the last revolute joint) reached by fixed joints, with the
  orientation of the last link. Without one, the last link gets its segment's
  link length (all links of a segment are equal), which needs n_i >= 2.

The base pose is the frame of the first joint centre at the zero pose (fixed
joints before the first revolute joint and the first joint's origin). The
limits of segment i are, per kind of axis, the intersection of the limits of
the segment's joints of that kind (the passive joints follow the active one,
so the tightest limit binds).

Geometric checks use a tolerance of :data:`TOL` (rad, and metres relative to
the link length); a file hyperarm wrote reads back exactly.

Any violation raises :class:`hyperarm.ConfigError` whose message starts with
the file name and names the joint and the rule (and at most
:data:`NAMES_SHOWN` names where many are wrong); a missing file raises
:class:`hyperarm.InputFileNotFoundError`.

Reading takes time linear in the size of the file. A file over
:data:`MAX_BYTES`, or with more links or joints than the largest arm has
(:data:`MAX_ELEMENTS`), is refused before it is parsed or walked.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from typing import Dict, List, Optional

import numpy as np

from .. import _core
from ..errors import ConfigError, HyperarmError, InputError, InputFileNotFoundError
from .export import rpy_to_rotation

__all__ = ["arm_from_urdf", "urdf_arm_parameters", "TOL", "MAX_BYTES", "MAX_ELEMENTS"]

#: The most links, and the most joints, a file may have: those of the largest
#: arm (two links and two revolute joints per universal joint, ``MAX_AXES``
#: axes) twice over, for the fixed frames a hand-made file adds.
MAX_ELEMENTS = 2 * _core.MAX_AXES + 64
#: The largest file read (bytes): four times hyperarm's own export of the
#: largest arm (about 1 kB per axis).
MAX_BYTES = 4 * 1024 * _core.MAX_AXES
#: How many names a message lists at most.
NAMES_SHOWN = 3

#: Tolerance of the geometric checks (rad; metres, relative to max(1, L)).
TOL = 1e-9
_SNAP = 1e-12  # a frame this close to the identity is taken as the identity


class _Joint:
    __slots__ = ("name", "type", "parent", "child", "origin", "axis", "limit", "mimic")

    def __init__(self, name, type_, parent, child, origin, axis, limit, mimic):
        self.name = name
        self.type = type_
        self.parent = parent
        self.child = child
        self.origin = origin
        self.axis = axis
        self.limit = limit
        self.mimic = mimic


def _rigid_inv(t: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    r = t[:3, :3].T
    out[:3, :3] = r
    out[:3, 3] = -r @ t[:3, 3]
    return out


def _deg(rad: float) -> str:
    return f"{math.degrees(rad):.6g} deg"


def _vec(v) -> str:
    return "(" + ", ".join(f"{x:.6g}" for x in v) + ")"


def _names(names) -> str:
    """At most :data:`NAMES_SHOWN` names, and how many there are in all."""
    names = list(names)
    shown = ", ".join(repr(n) for n in names[:NAMES_SHOWN])
    return shown if len(names) <= NAMES_SHOWN else f"{shown}, ... ({len(names)} in all)"


_INERTIA_ATTRS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


class _Reader:
    def __init__(self, path):
        self.path = os.fspath(path)

    def fail(self, msg: str) -> ConfigError:
        return ConfigError(f"{self.path}: {msg}")

    # ---- parsing -------------------------------------------------------
    def floats(self, text: Optional[str], count: int, what: str, default=None) -> list:
        if text is None:
            if default is None:
                raise self.fail(f"{what}: missing")
            return list(default)
        parts = text.split()
        try:
            vals = [float(p) for p in parts]
        except ValueError:
            raise self.fail(f"{what}: expected {count} numbers, got {text!r}") from None
        if len(vals) != count:
            raise self.fail(f"{what}: expected {count} numbers, got {text!r}")
        if not all(math.isfinite(v) for v in vals):
            raise self.fail(f"{what}: numbers must be finite, got {text!r}")
        return vals

    def number(self, el, attr: str, what: str, default=None) -> float:
        return self.floats(
            el.get(attr), 1, f"{what} {attr}", None if default is None else [default]
        )[0]

    def parse(self):
        if not os.path.exists(self.path):
            raise InputFileNotFoundError(f"URDF file not found: {self.path}")
        if os.path.isdir(self.path):
            raise self.fail("is a folder, not a URDF file")
        size = os.path.getsize(self.path)
        if size > MAX_BYTES:
            raise self.fail(
                f"is {size / 2**20:.0f} MiB: a URDF of the largest arm hyperarm builds "
                f"is under {MAX_BYTES // 2**20} MiB"
            )
        try:
            root = ET.parse(self.path).getroot()
        except ET.ParseError as e:
            raise self.fail(f"not well-formed XML ({e})") from None
        except OSError as e:
            raise InputError(f"{self.path}: cannot read: {e.strerror or e}") from None
        if root.tag != "robot":
            raise self.fail(f"root element is <{root.tag}>, a URDF has <robot>")
        link_els, joint_els = root.findall("link"), root.findall("joint")
        for what, els in (("links", link_els), ("joints", joint_els)):
            if len(els) > MAX_ELEMENTS:
                raise self.fail(
                    f"has {len(els)} {what}: an arm hyperarm builds has at most "
                    f"{_core.MAX_AXES} axes and so at most {MAX_ELEMENTS} {what}"
                )
        links: Dict[str, None] = {}  # in file order, with fast lookup
        for el in link_els:
            name = el.get("name")
            if not name:
                raise self.fail("a <link> has no name")
            if name in links:
                raise self.fail(f"link {name!r} is defined twice")
            links[name] = None
        if not links:
            raise self.fail("has no <link>")
        joints = {}
        for el in joint_els:
            joints_name = el.get("name")
            if not joints_name:
                raise self.fail("a <joint> has no name")
            if joints_name in joints:
                raise self.fail(f"joint {joints_name!r} is defined twice")
            joints[joints_name] = self.joint(el, joints_name, links)
        return list(links), joints

    def joint(self, el, name: str, links) -> _Joint:
        what = f"joint {name!r}"
        type_ = el.get("type")
        if type_ is None:
            raise self.fail(f"{what} has no type")
        ends = {}
        for tag in ("parent", "child"):
            sub = el.find(tag)
            link = None if sub is None else sub.get("link")
            if not link:
                raise self.fail(f"{what} has no <{tag} link=...>")
            if link not in links:
                raise self.fail(f"{what}: {tag} link {link!r} is not defined")
            ends[tag] = link
        origin = np.eye(4)
        o = el.find("origin")
        if o is not None:
            xyz = self.floats(o.get("xyz"), 3, f"{what} <origin xyz>", (0.0, 0.0, 0.0))
            rpy = self.floats(o.get("rpy"), 3, f"{what} <origin rpy>", (0.0, 0.0, 0.0))
            if any(rpy):
                origin[:3, :3] = rpy_to_rotation(*rpy)
            origin[:3, 3] = xyz
        axis = None
        limit = None
        mimic = None
        if type_ == "revolute":
            a = el.find("axis")
            axis = np.array(
                self.floats(None if a is None else a.get("xyz"), 3, f"{what} <axis xyz>", (1, 0, 0))
            )
            n = float(np.linalg.norm(axis))
            if n < 1e-12:
                raise self.fail(f"{what}: <axis xyz> is the zero vector")
            axis = axis / n
            lim = el.find("limit")
            if lim is None:
                raise self.fail(f"{what} is revolute but has no <limit lower upper>")
            for attr in ("lower", "upper"):
                if lim.get(attr) is None:
                    raise self.fail(f"{what}: <limit> needs {attr} (rad)")
            limit = (
                self.number(lim, "lower", f"{what} <limit>"),
                self.number(lim, "upper", f"{what} <limit>"),
            )
            if limit[0] > limit[1]:
                raise self.fail(
                    f"{what}: <limit> lower {limit[0]!r} is above upper {limit[1]!r} (rad)"
                )
            m = el.find("mimic")
            if m is not None:
                target = m.get("joint")
                if not target:
                    raise self.fail(f"{what}: <mimic> has no joint")
                mult = self.number(m, "multiplier", f"{what} <mimic>", 1.0)
                off = self.number(m, "offset", f"{what} <mimic>", 0.0)
                mimic = (target, mult, off)
        return _Joint(name, type_, ends["parent"], ends["child"], origin, axis, limit, mimic)

    # ---- structure -----------------------------------------------------
    def read(self) -> dict:
        links, joints = self.parse()
        parent_joint, children, root = self.tree(links, joints)
        for j in joints.values():
            if j.type not in ("revolute", "fixed"):
                raise self.fail(
                    f"joint {j.name!r} is {j.type}: a hyperarm URDF has only revolute joints "
                    "(one per universal-joint axis) and fixed joints"
                )

        def path_to(link):
            """Joints from the root down to link."""
            out = []
            while link in parent_joint:
                j = parent_joint[link]
                out.append(j)
                link = j.parent
            return out[::-1]

        spine = self.spine(joints, path_to)

        def fixed_between(upper_link, lower_link):
            """Product of the fixed joints' origins from upper_link down to lower_link."""
            t = np.eye(4)
            chain = []
            link = lower_link
            while link != upper_link:
                j = parent_joint[link]
                chain.append(j)
                link = j.parent
            for j in reversed(chain):
                t = t @ j.origin
            return t

        base0 = fixed_between(root, spine[0].parent) @ spine[0].origin
        between = [
            fixed_between(a.child, b.parent) @ b.origin for a, b in zip(spine[:-1], spine[1:])
        ]
        end = self.end_transform(links, children, path_to, spine[-1])
        return self.arm_parameters(spine, between, base0, end, joints)

    def tree(self, links, joints):
        """The parent joint of each link, the child joints of each link and the root
        link, checked: one tree, every link connected."""
        parent_joint: Dict[str, _Joint] = {}
        children: Dict[str, List[_Joint]] = {link: [] for link in links}
        for j in joints.values():
            if j.child in parent_joint:
                raise self.fail(
                    f"link {j.child!r} is the child of two joints, "
                    f"{parent_joint[j.child].name!r} and {j.name!r}"
                )
            parent_joint[j.child] = j
            children[j.parent].append(j)
        roots = [link for link in links if link not in parent_joint]
        if len(roots) != 1:
            if not roots:
                raise self.fail("the joints form a loop (no root link)")
            raise self.fail(f"several root links ({_names(roots)}): a URDF is one tree")
        root = roots[0]
        seen = {root}
        stack = [root]
        while stack:
            for j in children[stack.pop()]:
                seen.add(j.child)
                stack.append(j.child)
        if len(seen) != len(links):
            lost = [link for link in links if link not in seen]
            raise self.fail(f"links {_names(lost)} are not connected to the root link {root!r}")
        return parent_joint, children, root

    @staticmethod
    def revolute_depths(joints) -> Dict[str, int]:
        """How many revolute joints lie from the root down to each joint, itself
        included (each joint's count from its parent's: linear in the joints)."""
        by_child = {j.child: j for j in joints.values()}
        depth: Dict[str, int] = {}
        for start in joints.values():
            chain = []
            j = start
            while j is not None and j.name not in depth:
                chain.append(j)
                j = by_child.get(j.parent)
            above = 0 if j is None else depth[j.name]
            for k in reversed(chain):
                above += k.type == "revolute"
                depth[k.name] = above
        return depth

    def spine(self, joints, path_to) -> List[_Joint]:
        """The revolute joints in chain order, checked: one serial chain, an even number."""
        revolute = [j for j in joints.values() if j.type == "revolute"]
        if not revolute:
            raise self.fail("has no revolute joint")
        depths = self.revolute_depths(joints)
        tip = max(revolute, key=lambda j: depths[j.name])
        spine = [p for p in path_to(tip.child) if p.type == "revolute"]
        on_spine = {j.name for j in spine}
        for j in revolute:
            if j.name not in on_spine:
                raise self.fail(
                    f"joints {j.name!r} and {tip.name!r} are on different branches: the "
                    "revolute joints of a hyperarm form one serial chain"
                )
        if len(spine) % 2:
            raise self.fail(
                f"has {len(spine)} revolute joints: a universal joint has two axes, so a "
                "hyperarm URDF has an even number of them"
            )
        return spine

    def end_transform(self, links, children, path_to, last):
        """The fixed transform from the last revolute joint to the end link (or None)."""
        if "end_effector" in links:
            p = path_to("end_effector")
            if last not in p:
                raise self.fail(
                    f"link 'end_effector' does not come after the last revolute joint {last.name!r}"
                )
            chain = p[p.index(last) + 1 :]
        else:
            leaves = []
            stack = [(last.child, [])]
            while stack:
                link, chain = stack.pop()
                if not children[link]:
                    leaves.append(chain)
                for j in children[link]:
                    stack.append((j.child, [*chain, j]))
            leaves = [c for c in leaves if c]
            if not leaves:
                return None
            if len(leaves) > 1:
                names = sorted(c[-1].child for c in leaves)
                raise self.fail(
                    f"several links ({_names(names)}) follow the last revolute joint "
                    f"{last.name!r}: "
                    "name the end of the last link 'end_effector'"
                )
            chain = leaves[0]
        t = np.eye(4)
        for j in chain:
            t = t @ j.origin
        return t

    # ---- geometry and eq. 1 -------------------------------------------
    def arm_parameters(self, spine, between, base0, end, joints) -> dict:
        """The keyword arguments of the arm, from the revolute joints in chain order,
        the transforms between them and the base and end transforms."""
        pairs = [(spine[2 * p], spine[2 * p + 1]) for p in range(len(spine) // 2)]
        seg_of, j_of = self.segments(pairs)
        frames = [
            self.centre_frame(a, b, between[2 * p], j_of[p]) for p, (a, b) in enumerate(pairs)
        ]
        lengths = self.link_lengths(pairs, between, end, frames, seg_of, j_of)
        subsegments, link_length, limits = self.segment_table(pairs, lengths, seg_of, j_of, joints)
        if link_length[-1] is None:
            raise self.fail(
                f"cannot find the end of the last link after joint {pairs[-1][1].name!r}: add a "
                "fixed joint to a link named 'end_effector' at the end of the last link"
            )
        base = base0 @ frames[0]
        base[3] = [0.0, 0.0, 0.0, 1.0]
        params = {
            "segments": len(subsegments),
            "subsegments": subsegments,
            "link_length": link_length,
            "joint_limits": limits,
            "base": base,
        }
        firsts = [b.child for p, (a, b) in enumerate(pairs) if j_of[p] == 0]
        params.update(self.masses(firsts))
        return params

    def masses(self, links) -> dict:
        """``link_mass``, ``link_com`` and ``link_inertia`` per segment from the
        ``<inertial>`` of each segment's first link (its frame: origin at the
        joint centre, z along the link, as :func:`hyperarm.interop.export.to_urdf`
        writes it; a link without one has no mass); empty when no link has one."""
        root = ET.parse(self.path).getroot()
        by_name = {el.get("name"): el for el in root.findall("link")}
        mass, com, inertia = [], [], []
        found = False
        for name in links:
            el = by_name[name].find("inertial")
            if el is None:
                mass.append(0.0)
                com.append([0.0, 0.0, 0.0])
                inertia.append(np.zeros((3, 3)))
                continue
            found = True
            what = f"link {name!r} <inertial>"
            m_el = el.find("mass")
            if m_el is None:
                raise self.fail(f"{what}: no <mass>")
            mass.append(self.number(m_el, "value", f"{what} <mass>"))
            o = el.find("origin")
            xyz = self.floats(None if o is None else o.get("xyz"), 3, f"{what} xyz", [0, 0, 0])
            rpy = self.floats(None if o is None else o.get("rpy"), 3, f"{what} rpy", [0, 0, 0])
            i_el = el.find("inertia")
            if i_el is None:
                raise self.fail(f"{what}: no <inertia>")
            v = {a: self.number(i_el, a, f"{what} <inertia>", 0.0) for a in _INERTIA_ATTRS}
            i = np.array(
                [
                    [v["ixx"], v["ixy"], v["ixz"]],
                    [v["ixy"], v["iyy"], v["iyz"]],
                    [v["ixz"], v["iyz"], v["izz"]],
                ]
            )
            r = rpy_to_rotation(*rpy)
            com.append(list(xyz))
            inertia.append(r @ i @ r.T)
        if not found:
            return {}
        return {"link_mass": mass, "link_com": com, "link_inertia": np.array(inertia)}

    def segments(self, pairs) -> tuple[List[int], List[int]]:
        """The segment (0-based) of each universal joint and its place in the segment
        (0-based), from which joints mimic others (eq. 1)."""
        active = []
        for a, b in pairs:
            if (a.mimic is None) != (b.mimic is None):
                with_m, without = (a, b) if a.mimic is not None else (b, a)
                raise self.fail(
                    f"joint {with_m.name!r} has <mimic> but {without.name!r}, the other axis of "
                    "its universal joint, has none: a universal joint is either a segment's "
                    "active joint (no <mimic>) or follows it on both axes (eq. 1)"
                )
            active.append(a.mimic is None)
        if not active[0]:
            raise self.fail(
                f"the first universal joint ({pairs[0][0].name!r}, {pairs[0][1].name!r}) has "
                "<mimic>: the first joint of the arm is the active joint of segment 1"
            )
        seg_of: List[int] = []  # segment (0-based) per pair
        j_of: List[int] = []  # joint in the segment (0-based) per pair
        for act in active:
            if act:
                seg_of.append(seg_of[-1] + 1 if seg_of else 0)
                j_of.append(0)
            else:
                seg_of.append(seg_of[-1])
                j_of.append(j_of[-1] + 1)
        return seg_of, j_of

    def centre_frame(self, a, b, t12, j: int) -> np.ndarray:
        """The convention frame of the centre of the universal joint of axes ``a`` then
        ``b`` (``t12`` from a's frame to b's), joint ``j`` (0-based) of its segment, in
        a's frame."""
        a1 = a.axis
        a2 = t12[:3, :3] @ b.axis
        cosang = float(a1 @ a2)
        if abs(cosang) > TOL:
            raise self.fail(
                f"the axes of joints {a.name!r} and {b.name!r} are not perpendicular "
                f"(they make {_deg(math.acos(max(-1.0, min(1.0, cosang))))}): a universal "
                "joint turns about two perpendicular axes"
            )
        pt = t12[:3, 3]
        s = float(pt @ a1)
        gap = pt - s * a1 - float(pt @ a2) * a2
        scale = max(1.0, float(np.linalg.norm(pt)))
        if np.linalg.norm(gap) > TOL * scale:
            raise self.fail(
                f"the axes of joints {a.name!r} and {b.name!r} do not meet (they pass "
                f"{np.linalg.norm(gap):.3g} m apart): a universal joint turns about two "
                "axes through one point"
            )
        x, y = (a2, a1) if j % 2 == 0 else (a1, a2)
        y = y - (y @ x) * x
        y = y / np.linalg.norm(y)
        f = np.eye(4)
        z = (x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0])
        f[:3, 0], f[:3, 1], f[:3, 2] = x, y, z  # z = x cross y (np.cross is slow per call)
        f[:3, 3] = s * a1
        if np.abs(f - np.eye(4)).max() < _SNAP:
            f = np.eye(4)
        return f

    def link_lengths(self, pairs, between, end, frames, seg_of, j_of) -> List[Optional[float]]:
        """The length (m) of the link after each universal joint, checked to run along
        +z without a turn; None for the last when the file has no end link."""
        lengths: List[Optional[float]] = []
        for p, (a, b) in enumerate(pairs):
            last = p == len(pairs) - 1
            if last:
                if end is None:
                    lengths.append(None)
                    continue
                t = between[2 * p] @ end
                nxt = np.eye(4)
            else:
                t = between[2 * p] @ between[2 * p + 1]
                nxt = frames[p + 1]
            rel = _rigid_inv(frames[p]) @ t @ nxt
            # the link direction first: it does not depend on the next joint's axes
            tx, ty, tz = rel[:3, 3]
            scale = max(1.0, abs(tz))
            if abs(tx) > TOL * scale or abs(ty) > TOL * scale or tz <= 0.0:
                to = "the end of the last link" if last else f"joint {pairs[p + 1][0].name!r}"
                hint = ""
                if p == 0 and tz < 0.0:
                    hint = (
                        " (the first universal joint must turn about y then x, and the link "
                        "run along z = x cross y: are its axes swapped or reversed?)"
                    )
                raise self.fail(
                    f"the link from joint {a.name!r} to {to} is {_vec((tx, ty, tz))} m in the "
                    f"joint-centre frame: a link of the convention runs along +z{hint}"
                )
            rot_err = float(np.abs(rel[:3, :3] - np.eye(3)).max())
            if rot_err > TOL:
                if last:
                    ang = math.acos(max(-1.0, min(1.0, (np.trace(rel[:3, :3]) - 1.0) / 2.0)))
                    raise self.fail(
                        f"the end of the last link is turned by {_deg(ang)} relative to the link "
                        f"after joint {b.name!r}: hyperarm's end frame has the orientation of "
                        "the last link"
                    )
                raise self.axis_error(pairs, p, seg_of, j_of, frames, t, between)
            lengths.append(float(tz))
        return lengths

    def segment_table(self, pairs, lengths, seg_of, j_of, joints):
        """Subsegments, link length and joint limits per segment, checked: equal links
        in a segment, passive joints following the active one (eq. 1), limits that
        overlap."""
        nseg = seg_of[-1] + 1
        subsegments = [0] * nseg
        link_length: List[Optional[float]] = [None] * nseg
        limits = np.zeros((nseg, 2, 2))
        first_pair: Dict[int, int] = {}
        for p, (a, b) in enumerate(pairs):
            i = seg_of[p]
            subsegments[i] += 1
            if j_of[p] == 0:
                first_pair[i] = p
                limits[i, 0] = a.limit
                limits[i, 1] = b.limit
            L = lengths[p]
            L0 = link_length[i]
            if L is not None:
                if L0 is None:
                    link_length[i] = L
                elif abs(L - L0) > TOL * max(1.0, L0):
                    p0 = first_pair[i]
                    raise self.fail(
                        f"segment {i + 1}: the link after joint {b.name!r} is {L!r} m long but "
                        f"the one after {pairs[p0][1].name!r} is {L0!r} m: all links "
                        "of a segment have the same length"
                    )
            if j_of[p] == 0:
                continue
            pa, ya = pairs[first_pair[i]]
            kinds = (
                (("pitch", pa), ("yaw", ya)) if j_of[p] % 2 == 0 else (("yaw", ya), ("pitch", pa))
            )
            for jnt, (kind, want) in zip((a, b), kinds):
                self.check_mimic(jnt, kind, want, pa, ya, i, joints)
                k = 0 if kind == "pitch" else 1
                limits[i, k, 0] = max(limits[i, k, 0], jnt.limit[0])
                limits[i, k, 1] = min(limits[i, k, 1], jnt.limit[1])
                if limits[i, k, 0] > limits[i, k, 1]:
                    raise self.fail(
                        f"segment {i + 1}: the {kind} limits of its joints do not overlap "
                        f"(joint {jnt.name!r}): no {kind} angle is allowed"
                    )
        return subsegments, link_length, limits

    def check_mimic(self, jnt, kind, want, pa, ya, i, joints) -> None:
        target, mult, off = jnt.mimic
        axis = "y" if kind == "pitch" else "x"
        if target != want.name:
            if target == (ya if kind == "pitch" else pa).name:
                why = (
                    f"it turns about {axis} ({kind}) but {target!r} is the "
                    f"{'yaw' if kind == 'pitch' else 'pitch'} axis"
                )
            elif target not in joints or joints[target].type != "revolute":
                why = f"{target!r} is not a revolute joint of the file"
            else:
                why = f"{target!r} is not the active joint of segment {i + 1}"
            raise self.fail(
                f"joint {jnt.name!r} mimics {target!r}: {why}; by eq. 1 it must mimic "
                f"{want.name!r}, the {kind} axis of its segment's first joint"
            )
        if mult != 1.0 or off != 0.0:
            raise self.fail(
                f"joint {jnt.name!r}: <mimic multiplier={mult!r} offset={off!r}>: eq. 1 needs "
                "multiplier 1 and offset 0"
            )

    def axis_error(self, pairs, p, seg_of, j_of, frames, t, between) -> ConfigError:
        """Explains why the joint centre after pair p is turned relative to pair p's."""
        q = p + 1
        want_first = "y" if j_of[q] % 2 == 0 else "x"
        want_second = "x" if want_first == "y" else "y"
        # the two axes of pair q in the frame of pair p's centre
        m = _rigid_inv(frames[p]) @ t
        d1 = m[:3, :3] @ pairs[q][0].axis
        d2 = (m @ between[2 * q])[:3, :3] @ pairs[q][1].axis
        where = f"joint {j_of[q] + 1} of segment {seg_of[q] + 1}"
        rule = "(odd joints turn Ry * Rx, even joints Rx * Ry)"
        e = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}
        for d, want, jnt, order in (
            (d1, want_first, pairs[q][0], "first"),
            (d2, want_second, pairs[q][1], "then"),
        ):
            if np.abs(d - e[want]).max() <= TOL:
                continue
            got = next((k for k, v in e.items() if np.abs(d - v).max() <= TOL), None)
            neg = next((k for k, v in e.items() if np.abs(d + v).max() <= TOL), None)
            if got is not None:
                what = f"turns about {got}"
            elif neg is not None:
                what = f"turns about -{neg}"
            else:
                what = f"turns about {_vec(d)}"
            return self.fail(
                f"joint {jnt.name!r} {what} of the arm frame, but {where} must turn about "
                f"+{want} {order}: the axes do not alternate as the convention requires {rule}"
            )
        return self.fail(
            f"the joint centre of {pairs[q][0].name!r} is turned relative to the previous one: "
            "the convention has no twist between links"
        )  # pragma: no cover - the axes above explain every turn


def urdf_arm_parameters(path) -> dict:
    """The keyword arguments of :class:`hyperarm.Arm` that a URDF file describes.

    ``segments``, ``subsegments`` (list), ``link_length`` (list, m),
    ``joint_limits`` ((N, 2, 2) rad) and ``base`` ((4, 4)), and when the links
    carry ``<inertial>`` elements ``link_mass`` (kg), ``link_com`` (m) and
    ``link_inertia`` (kg m^2) per segment. Raises
    :class:`hyperarm.ConfigError` for a file that is not an arm of this family.
    """
    return _Reader(path).read()


def arm_from_urdf(path, cls):
    """The arm a URDF file describes (see the module docstring), built as
    ``cls(**urdf_arm_parameters(path))``: ``cls`` is :class:`hyperarm.Arm` or a
    subclass (:meth:`hyperarm.Arm.from_urdf` passes its class). An arm the
    class refuses is a :class:`hyperarm.ConfigError` naming the file.
    """
    params = urdf_arm_parameters(path)
    try:
        return cls(**params)
    except HyperarmError as e:
        if isinstance(e, ValueError):
            raise ConfigError(f"{os.fspath(path)}: {e}") from e
        raise
