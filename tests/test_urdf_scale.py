"""URDF import at scale: the largest arms read back, and files far from an
arm refused early with short messages (every check linear in the file)."""

from __future__ import annotations

import pytest

import hyperarm as ha
from hyperarm.interop import urdf_import


@pytest.mark.parametrize("segments, subsegments", [(256, 32), (32, 256), (2, 2)])
def test_a_large_exported_arm_reads_back(segments, subsegments, tmp_path):
    arm = ha.Arm(segments=segments, subsegments=subsegments, link_length=0.01)
    path = tmp_path / "big.urdf"
    arm.to_urdf(path)
    back = ha.Arm.from_urdf(path)
    assert back.segments == segments and back.subsegments == [subsegments] * segments
    assert back.axis_count == arm.axis_count


def _stray(count: int, kind: str) -> str:
    """A robot of one universal joint with ``count`` extra links that are roots of their own,
    or not connected to the root, or extra joints off the arm."""
    body = ['<robot name="r">', '<link name="a"/>', '<link name="b"/>', '<link name="b2"/>']
    for name, parent, child, axis in (("j1", "a", "b", "0 1 0"), ("j2", "b", "b2", "1 0 0")):
        body.append(
            f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{child}"/><axis xyz="{axis}"/><limit lower="-0.1" upper="0.1"/></joint>'
        )
    if kind == "roots":
        body += [f'<link name="stray{i}"/>' for i in range(count)]
    elif kind == "loops":
        body += [f'<link name="c{i}"/>' for i in range(count)]
        body += [
            f'<joint name="f{i}" type="fixed"><parent link="c{i}"/>'
            f'<child link="c{(i + 1) % count}"/></joint>'
            for i in range(count)
        ]
    elif kind == "branches":
        body += [f'<link name="c{i}"/>' for i in range(count)]
        body += [
            f'<joint name="f{i}" type="fixed"><parent link="b2"/><child link="c{i}"/></joint>'
            for i in range(count)
        ]
    body.append("</robot>")
    return "\n".join(body)


@pytest.mark.parametrize(
    "kind, message",
    [
        ("roots", "several root links ('a', 'stray0', 'stray1', ... (80001 in all))"),
        ("loops", "links 'c0', 'c1', 'c2', ... (80000 in all) are not connected to the root"),
        ("branches", "several links ('c0', 'c1', 'c10', ... (80000 in all)) follow the last"),
    ],
)
def test_many_stray_elements_give_one_short_message(kind, message, tmp_path):
    path = tmp_path / "stray.urdf"
    path.write_text(_stray(80_000, kind))
    with pytest.raises(ha.ConfigError) as e:
        ha.Arm.from_urdf(path)
    msg = str(e.value)
    assert message in msg and len(msg) < 300, msg[:500]


@pytest.mark.parametrize("links, joints, what", [(11, 0, "links"), (2, 11, "joints")])
def test_more_elements_than_the_largest_arm_are_refused_before_the_walk(
    links, joints, what, tmp_path, monkeypatch
):
    monkeypatch.setattr(urdf_import, "MAX_ELEMENTS", 10)
    body = [f'<link name="l{i}"/>' for i in range(links)]
    body += [
        f'<joint name="j{i}" type="fixed"><parent link="l0"/><child link="l1"/></joint>'
        for i in range(joints)
    ]
    path = tmp_path / "a.urdf"
    path.write_text('<robot name="r">' + "".join(body) + "</robot>")
    with pytest.raises(ha.ConfigError, match=rf"a.urdf: has 11 {what}: an arm hyperarm builds"):
        ha.Arm.from_urdf(path)


def test_a_file_over_the_size_guard_is_refused_unread(tmp_path, monkeypatch):
    monkeypatch.setattr(urdf_import, "MAX_BYTES", 1000)
    path = tmp_path / "huge.urdf"
    path.write_text("<robot>" + " " * 2000 + "</robot>")
    with pytest.raises(ha.ConfigError, match=r"huge.urdf: is 0 MiB: a URDF of the largest arm"):
        ha.Arm.from_urdf(path)


def test_the_guards_admit_the_largest_arm():
    axes = ha._core.MAX_AXES
    assert urdf_import.MAX_ELEMENTS >= axes + 3  # links: two per universal joint, three more
    per_axis = len(ha.Arm(segments=2, subsegments=4).to_urdf()) / 16
    assert urdf_import.MAX_BYTES >= 2 * per_axis * axes
