"""Statics along a tracked path: the cable tensions and motor torques that hold
the arm at every node, and the task-file table that configures them.

The task file's ``[statics]`` table (all keys optional, SI units)::

    [statics]
    payload_mass = 0.2          # kg, held at the end
    payload_com = [0, 0, 0.02]  # m, end frame
    payload_inertia = [[1e-4, 0, 0], [0, 1e-4, 0], [0, 0, 1e-4]]  # kg m^2
    min_tension = 5.0           # N, the pretension (default DEFAULT_MIN_TENSION)
    max_tension = 2000.0        # N (default: none)

``hyperarm track`` then writes ``tensions.csv`` and ``tensions.png`` (with the
cable outputs) and reports the nodes no tensions within the limits hold, with
the binding cable. See ``docs/statics.md``.
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

from .errors import ConfigError

__all__ = ["TABLES", "payload_of", "tensions_along", "tensions_table", "shortfall_lines"]

_KEYS = ("payload_mass", "payload_com", "payload_inertia", "min_tension", "max_tension")


def _check(src: str, table: Any) -> dict:
    if not isinstance(table, dict):
        raise ConfigError(f"{src}: statics: must be a table")
    for key, value in table.items():
        if key not in _KEYS:
            raise ConfigError(
                f"{src}: statics.{key}: is not a known key; expected one of {sorted(_KEYS)}"
            )
        if key in ("payload_mass", "min_tension", "max_tension"):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(f"{src}: statics.{key}: must be a number, got {value!r}")
            if math.isnan(value):
                raise ConfigError(f"{src}: statics.{key}: must not be NaN, got {value}")
    if "payload_mass" not in table and ({"payload_com", "payload_inertia"} & set(table)):
        raise ConfigError(f"{src}: statics.payload_com: needs statics.payload_mass (kg)")
    return dict(table)


#: The task-file tables this module reads: name -> validator(src, value).
TABLES = {"statics": _check}


def payload_of(table: Optional[dict]) -> Optional[dict]:
    """The ``payload=`` argument of the arm's statics methods from a ``[statics]`` table."""
    if not table or "payload_mass" not in table:
        return None
    p: dict[str, Any] = {"mass": table["payload_mass"]}
    if "payload_com" in table:
        p["com"] = table["payload_com"]
    if "payload_inertia" in table:
        p["inertia"] = table["payload_inertia"]
    return p


def tensions_along(arm, theta, table: Optional[dict] = None) -> dict:
    """:meth:`Arm.cable_tensions_along` of the configurations ``theta`` (K, N, 2)
    with the payload and limits of a ``[statics]`` table."""
    table = table or {}
    return arm.cable_tensions_along(
        theta, payload_of(table), table.get("min_tension"), table.get("max_tension")
    )


def tensions_table(t, along: dict) -> tuple[list[str], np.ndarray]:
    """The rows of tensions.csv: per node its time, per cable (segment i, cable m,
    1-based as in cables.csv) the tension (N) and the motor torque (N m), whether
    the node is held, and the binding cable's segment and cable (0 when held)."""
    ten, mot = np.asarray(along["tensions"]), np.asarray(along["motor_torques"])
    k, n, m = ten.shape
    cols = ["node", "t"]
    cols += [f"tension_{i + 1}_{j + 1}" for i in range(n) for j in range(m)]
    cols += [f"motor_torque_{i + 1}_{j + 1}" for i in range(n) for j in range(m)]
    cols += ["held", "binding_segment", "binding_cable"]
    held = np.array([1.0 if f else 0.0 for f in along["feasible"]])
    seg = np.array([0.0 if s is None else s["segment"] + 1.0 for s in along["shortfalls"]])
    cab = np.array([0.0 if s is None else s["cable"] + 1.0 for s in along["shortfalls"]])
    data = np.hstack(
        [
            np.arange(k)[:, None],
            np.asarray(t, dtype=np.float64)[:, None],
            ten.reshape(k, n * m),
            mot.reshape(k, n * m),
            held[:, None],
            seg[:, None],
            cab[:, None],
        ]
    )
    return cols, data


def shortfall_lines(along: dict, limit: int = 5) -> list[str]:
    """One line per node that is not held (the first ``limit`` of them)."""
    bad = [(i, s) for i, s in enumerate(along["shortfalls"]) if s is not None]
    lines = [f"node {i}: {s['message']}" for i, s in bad[:limit]]
    if len(bad) > limit:
        lines.append(f"... and {len(bad) - limit} more nodes not held")
    return lines
