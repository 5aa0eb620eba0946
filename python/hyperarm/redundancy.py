"""Beyond the paper: secondary objectives in the null space of the task and
obstacle avoidance (docs/redundancy.md).

The maths and the loop are in the Rust core; this module holds the checks of
the task-file tables ``[objectives]``, ``[[obstacle]]`` and ``[avoidance]``
(registered in :data:`hyperarm.config.EXTRA_TABLES`) and thin wrappers of the
core's distance and manipulability functions:

- :func:`link_clearances`: the signed distance of every link (a capsule of
  ``link_radius`` between consecutive joint centres of the full chain) to
  every obstacle, with its gradient with respect to the active angles;
- :func:`manipulability`: the manipulability of the pointing task and its
  analytic gradient.

Obstacles are dicts: ``{"shape": "sphere", "center": [x, y, z], "radius": r}``,
``{"shape": "capsule", "a": [...], "b": [...], "radius": r}`` or
``{"shape": "box", "min": [...], "max": [...]}`` (metres).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _core
from .errors import ConfigError

__all__ = [
    "OBJECTIVES",
    "SHAPES",
    "AVOIDANCE_DEFAULTS",
    "link_clearances",
    "manipulability",
    "check_objectives",
    "check_obstacles",
    "check_avoidance",
    "TABLES",
]

#: The secondary objectives and what their weight means (docs/redundancy.md).
OBJECTIVES: tuple[str, ...] = tuple(_core.OBJECTIVES)

#: The keys of each obstacle shape.
SHAPES: dict[str, tuple[str, ...]] = {k: tuple(v) for k, v in _core.OBSTACLE_SHAPES.items()}

#: Defaults of ``[avoidance]`` (m, 1/s), as the Rust core defines them.
AVOIDANCE_DEFAULTS: dict[str, float] = dict(_core.AVOIDANCE_DEFAULTS)


def link_clearances(arm, theta, obstacles, link_radius: float = 0.0):
    """Clearances at the active angles ``theta`` (N, 2): ``(distances (L, M),
    gradients (L, M, N, 2), points (L, M, 3), normals (L, M, 3))`` for the L
    links and M obstacles. A distance is between the surfaces (m, negative
    when they overlap); ``points`` are the closest points on the links' axes."""
    return _core.link_clearances(arm, theta, list(obstacles), float(link_radius))


def manipulability(arm, theta):
    """The manipulability ``w`` of the pointing task (position and end
    direction) at ``theta`` (N, 2) and its analytic gradient (N, 2)."""
    return _core.manipulability(arm, theta)


# ---- task-file tables ------------------------------------------------------


def _num(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number(src: str, key: str, value: Any, rule: str) -> float:
    if not _num(value):
        raise ConfigError(f"{src}: {key} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ConfigError(f"{src}: {key} must be finite, got {value!r}")
    ok = value > 0 if rule == "> 0" else value >= 0
    if not ok:
        raise ConfigError(f"{src}: {key} must be {rule}, got {value!r}")
    return float(value)


def _vector(src: str, key: str, value: Any) -> list[float]:
    if not (isinstance(value, list) and len(value) == 3 and all(_num(v) for v in value)):
        raise ConfigError(f"{src}: {key} must be a 3-vector of numbers (m), got {value!r}")
    if not all(math.isfinite(v) for v in value):
        raise ConfigError(f"{src}: {key} must be finite, got {value!r}")
    return [float(v) for v in value]


def check_objectives(src: str, value: Any) -> dict[str, Any]:
    """``[objectives]``: ``joint_limits``, ``posture``, ``manipulability``,
    ``motion`` (weights >= 0) and ``posture_theta`` (rad) or
    ``posture_theta_deg``: the preferred posture, N pairs (default: the
    straight arm). Returns the ``objectives`` argument of :func:`hyperarm.track`."""
    if not isinstance(value, dict):
        raise ConfigError(f"{src}: objectives must be a table")
    allowed = [*OBJECTIVES, "posture_theta", "posture_theta_deg"]
    out: dict[str, Any] = {}
    for key, v in value.items():
        full = f"objectives.{key}"
        if key not in allowed:
            raise ConfigError(
                f"{src}: {full} is not a known key; expected one of {sorted(allowed)}"
            )
        if key in OBJECTIVES:
            out[key] = _number(src, full, v, ">= 0")
            continue
        if not (
            isinstance(v, list)
            and v
            and all(isinstance(p, list) and len(p) == 2 and all(_num(x) for x in p) for p in v)
        ):
            raise ConfigError(
                f"{src}: {full} must be a list of [theta_i1, theta_i2] pairs, one per segment, "
                f"got {v!r}"
            )
        if not all(math.isfinite(x) for p in v for x in p):
            raise ConfigError(f"{src}: {full} must be finite, got {v!r}")
        theta = np.array(v, dtype=float)
        out["posture_theta"] = np.radians(theta) if key.endswith("_deg") else theta
    if "posture_theta" in value and "posture_theta_deg" in value:
        raise ConfigError(
            f"{src}: objectives.posture_theta and objectives.posture_theta_deg are both given; "
            "keep one"
        )
    if "posture_theta" in out and "posture" not in out:
        raise ConfigError(
            f"{src}: objectives.posture (the weight) is required with a preferred posture"
        )
    return out


def check_obstacles(src: str, value: Any) -> list[dict[str, Any]]:
    """``[[obstacle]]`` tables: ``shape = "sphere"`` with ``center`` and
    ``radius``, ``"capsule"`` with ``a``, ``b`` and ``radius``, ``"box"`` with
    ``min`` and ``max`` (m). Returns the list of obstacle dicts."""
    if isinstance(value, dict):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(o, dict) for o in value):
        raise ConfigError(f"{src}: obstacle must be an array of tables ([[obstacle]])")
    out = []
    for i, o in enumerate(value):
        name = f"obstacle[{i}]"
        shape = o.get("shape")
        if shape is None:
            raise ConfigError(f"{src}: {name}.shape is required; one of {sorted(SHAPES)}")
        if shape not in SHAPES:
            raise ConfigError(f"{src}: {name}.shape must be one of {sorted(SHAPES)}, got {shape!r}")
        keys = SHAPES[shape]
        for key in o:
            if key != "shape" and key not in keys:
                raise ConfigError(
                    f"{src}: {name}.{key} does not apply to shape = {shape!r}; "
                    f"expected {list(keys)}"
                )
        d: dict[str, Any] = {"shape": shape}
        for key in keys:
            if key not in o:
                raise ConfigError(f"{src}: {name}.{key} is required for shape = {shape!r}")
            if key == "radius":
                d[key] = _number(src, f"{name}.radius", o[key], "> 0")
            else:
                d[key] = _vector(src, f"{name}.{key}", o[key])
        if shape == "box":
            for k in range(3):
                if not d["min"][k] < d["max"][k]:
                    raise ConfigError(
                        f"{src}: {name}.min[{k}] must be < max[{k}] = {d['max'][k]}, "
                        f"got {d['min'][k]}"
                    )
        out.append(d)
    return out


def check_avoidance(src: str, value: Any) -> dict[str, float]:
    """``[avoidance]``: ``link_radius``, ``clearance``, ``margin`` (m, >= 0),
    ``activation`` (m, > 0) and ``gain`` (1/s, > 0); see docs/redundancy.md."""
    if not isinstance(value, dict):
        raise ConfigError(f"{src}: avoidance must be a table")
    out = {}
    for key, v in value.items():
        full = f"avoidance.{key}"
        if key not in AVOIDANCE_DEFAULTS:
            raise ConfigError(
                f"{src}: {full} is not a known key; expected one of {sorted(AVOIDANCE_DEFAULTS)}"
            )
        out[key] = _number(src, full, v, "> 0" if key in ("activation", "gain") else ">= 0")
    return out


#: The task-file tables of this module, for :data:`hyperarm.config.EXTRA_TABLES`.
TABLES = {
    "objectives": check_objectives,
    "obstacle": check_obstacles,
    "avoidance": check_avoidance,
}
