"""The geometry the pictures, the animation and the viewer draw: the joint
centres of the real arm, the segment boundaries and wireframes of obstacles,
as arrays in m; and the checks of the arrays they are given.

Obstacles, where accepted, are a list of dicts (lengths in m):

- ``{"shape": "sphere", "center": [x, y, z], "radius": r}``
- ``{"shape": "capsule", "a": [x, y, z], "b": [x, y, z], "radius": r}``
  (``p0``/``p1`` or ``start``/``end`` are accepted for ``a``/``b``)
- ``{"shape": "box", "center": [x, y, z], "size": [sx, sy, sz]}`` with full edge
  lengths (or ``half_extents``, or ``min`` and ``max`` corners instead), and an
  optional ``rotation`` (3 x 3 matrix, box frame to world).
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

from ..errors import ConfigError, ShapeError

__all__ = ["checked_thetas", "checked_points3", "arm_points", "segment_starts", "obstacle_lines"]


def checked_thetas(arm, thetas) -> np.ndarray:
    """``thetas`` as a float64 array (nodes, N, 2) in rad (one (N, 2) configuration
    becomes one node); raises :class:`ShapeError` for any other shape."""
    th = np.asarray(thetas, dtype=np.float64)
    if th.ndim == 2:
        th = th[None]
    n = arm.segments
    if th.ndim != 3 or th.shape[1:] != (n, 2) or th.shape[0] < 1:
        raise ShapeError(f"thetas: expected shape (nodes, {n}, 2), got {np.shape(thetas)}")
    return th


def checked_points3(name: str, a, nodes: Optional[int] = None) -> np.ndarray:
    """``a`` as a float64 array of points (k, 3), with k = ``nodes`` if given;
    raises :class:`ShapeError` naming ``name`` for any other shape."""
    p = np.asarray(a, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or (nodes is not None and p.shape[0] != nodes):
        want = f"({nodes}, 3)" if nodes is not None else "(k, 3)"
        raise ShapeError(f"{name}: expected shape {want}, got {np.shape(a)}")
    return p


def arm_points(arm, thetas) -> np.ndarray:
    """Joint centres and end point of the real arm per node, shape (nodes, 1 + sum(n), 3).

    Point 0 is the base (the centre of the first universal joint), point j the
    end of link j (the centre of the next joint), the last point the end
    effector. ``thetas`` is (nodes, N, 2) or one (N, 2) configuration, in rad.
    """
    th = checked_thetas(arm, thetas)
    return np.stack([arm.joint_frames(t)[:, :3, 3] for t in th])


def segment_starts(arm) -> np.ndarray:
    """Indices into :func:`arm_points` of the segment boundaries, shape (N + 1,).

    Entry i is the active (first) joint of segment i + 1; the last is the end effector.
    """
    return np.concatenate([[0], np.cumsum(arm.subsegments)]).astype(int)


def _vec(ob: dict, where: str, *keys: str) -> np.ndarray:
    for k in keys:
        if k in ob:
            v = np.asarray(ob[k], dtype=np.float64)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ConfigError(f"{where}.{k}: expected 3 finite numbers, got {ob[k]!r}")
            return v
    raise ConfigError(f"{where}: missing key {keys[0]!r}")


def _radius(ob: dict, where: str) -> float:
    r = ob.get("radius")
    if not isinstance(r, (int, float)) or not math.isfinite(r) or r <= 0:
        raise ConfigError(f"{where}.radius: must be a finite number > 0 m, got {r!r}")
    return float(r)


def _circle(c, u, v, r, a0=0.0, a1=2 * math.pi, k=33) -> np.ndarray:
    a = np.linspace(a0, a1, k)
    return c + r * (np.cos(a)[:, None] * u + np.sin(a)[:, None] * v)


def _perp(axis: np.ndarray):
    u = axis / np.linalg.norm(axis)
    h = np.array([1.0, 0, 0]) if abs(u[0]) < 0.9 else np.array([0, 1.0, 0])
    v = np.cross(u, h)
    v /= np.linalg.norm(v)
    return u, v, np.cross(u, v)


def obstacle_lines(obstacles: Optional[Sequence[dict]]) -> list:
    """Wireframe polylines, a list of (k, 3) arrays in m, of every obstacle.

    See the module docstring for the accepted dicts; a malformed one raises
    :class:`ConfigError` naming ``obstacles[i]`` and the key.
    """
    out = []
    ex, ey, ez = np.eye(3)
    for i, ob in enumerate(obstacles or []):
        where = f"obstacles[{i}]"
        if not isinstance(ob, dict):
            raise ConfigError(f"{where}: expected a dict with a 'shape' key, got {ob!r}")
        shape = ob.get("shape")
        if shape == "sphere":
            c, r = _vec(ob, where, "center", "centre"), _radius(ob, where)
            for z in (-0.5, 0.0, 0.5):
                out.append(_circle(c + z * r * ez, ex, ey, r * math.sqrt(1 - z * z)))
            for a in np.linspace(0, math.pi, 4, endpoint=False):
                out.append(_circle(c, math.cos(a) * ex + math.sin(a) * ey, ez, r))
        elif shape == "capsule":
            a = _vec(ob, where, "a", "p0", "start")
            b = _vec(ob, where, "b", "p1", "end")
            r = _radius(ob, where)
            if np.linalg.norm(b - a) < 1e-12:
                u, v, w = ex, ey, ez
            else:
                u, v, w = _perp(b - a)
            for c in (a, b):
                out.append(_circle(c, v, w, r))
            for ang in np.linspace(0, 2 * math.pi, 4, endpoint=False):
                d = math.cos(ang) * v + math.sin(ang) * w
                out.append(np.array([a + r * d, b + r * d]))
            for ang in np.linspace(0, math.pi, 2, endpoint=False):
                d = math.cos(ang) * v + math.sin(ang) * w
                out.append(_circle(b, d, u, r, 0, math.pi, 17))
                out.append(_circle(a, d, -u, r, 0, math.pi, 17))
        elif shape == "box":
            if "min" in ob and "max" in ob:
                lo, hi = _vec(ob, where, "min"), _vec(ob, where, "max")
                c, h = (lo + hi) / 2, np.abs(hi - lo) / 2
            else:
                c = _vec(ob, where, "center", "centre")
                if "half_extents" in ob:
                    h = _vec(ob, where, "half_extents")
                else:
                    h = _vec(ob, where, "size") / 2
            rot = np.asarray(ob.get("rotation", np.eye(3)), dtype=np.float64)
            if rot.shape != (3, 3) or not np.all(np.isfinite(rot)):
                raise ConfigError(f"{where}.rotation: expected a 3 x 3 matrix")
            s = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
            corners = c + (s * h) @ rot.T
            for p in range(8):
                for q in range(p + 1, 8):
                    if np.sum(s[p] != s[q]) == 1:
                        out.append(corners[[p, q]])
        else:
            raise ConfigError(
                f"{where}.shape: unknown shape {shape!r} (expected 'sphere', 'capsule' or 'box')"
            )
    return out
