"""The files of a tracking run: what trajectory.csv, joints.csv, cables.csv and
summary.json hold, and how they are read back.

The tables and the summary are computed from a :class:`~hyperarm.TrackResult`
(any object with its fields and properties); :func:`csv_text` and
:func:`summary_text` turn them into the bytes of the files, and
:func:`read_trajectory` reads ``trajectory.csv`` and ``summary.json`` back
(``hyperarm view`` and ``hyperarm animate`` do). All values are in SI units
(m, rad, s); the columns are listed in docs/tracking.md#outputs-of-hyperarm-track.
Data files hold no timestamps: the same input gives byte-identical files (the
run time goes into summary.json only).
"""

from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import re
from typing import Any, Optional, Union

import numpy as np

from . import _check, _core
from ._io import read_csv_rows, read_json
from .arm import Arm
from .errors import ConfigError, HyperarmError, InputFileNotFoundError, NonFiniteError
from .interop.export import joint_names

__all__ = [
    "TRAJECTORY_COLUMNS",
    "UNITS",
    "SUMMARY_UNITS",
    "OBJECTIVE_COLUMNS",
    "CLEARANCE_COLUMNS",
    "trajectory_table",
    "joints_table",
    "cables",
    "cables_table",
    "resample",
    "summary",
    "csv_text",
    "summary_text",
    "check_finite",
    "jsonable",
    "Trajectory",
    "read_trajectory",
    "arm_settings_from_summary",
    "arm_from_summary",
]

PathLike = Union[str, os.PathLike]

#: The first columns of trajectory.csv, in order.
TRAJECTORY_COLUMNS = (
    "node,t,px_target,py_target,pz_target,ax_target,ay_target,az_target,"
    "px,py,pz,ax,ay,az,pos_err,dir_err"
).split(",")

#: Columns trajectory.csv appends after the theta columns when secondary
#: objectives are on (the value of every objective, docs/redundancy.md) ...
OBJECTIVE_COLUMNS = [
    "objective_joint_limits",
    "objective_posture",
    "objective_manipulability",
    "objective_motion",
]
#: ... and, after those, when obstacles are given.
CLEARANCE_COLUMNS = ["min_clearance"]

#: The units of the columns of each CSV file, as its first line states them
#: (``# hyperarm 0.1.0; units: ...``, see :func:`csv_text`).
UNITS = {
    "trajectory.csv": "node 0-based; t in s; px, py, pz (target and reached) in m; "
    "ax, ay, az unit vectors; pos_err in m; dir_err in rad; beta_i, alpha_i, theta_i_k in rad; "
    "objective_* without unit; min_clearance in m",
    "joints.csv": "node 0-based; t in s; every axis angle in rad, in DH-table order",
    "cables.csv": "node 0-based; t in s; length, change in m; velocity in m/s; "
    "motor_angle in rad; motor_speed in rad/s",
    "samples.csv": "t in s; phase 0 approach, 1 path; theta_i_k in rad, theta_dot_i_k in "
    "rad/s, theta_ddot_i_k in rad/s^2; px, py, pz and deviation in m; ax, ay, az unit vectors; "
    "cable lengths in m, cable speeds in m/s; motor angles in rad, motor speeds in rad/s",
    "tensions.csv": "node 0-based; t in s; tension_i_m in N and motor_torque_i_m in N m "
    "(segment i, cable m, 1-based); held 1 or 0; binding_segment, binding_cable 1-based "
    "(0 when held)",
}

#: The units of summary.json's values (its ``units`` entry).
SUMMARY_UNITS = {
    "length": "m",
    "angle": "rad",
    "time": "s",
    "gain": "1/s",
    "rate": "Hz",
    "note": "every value is SI; only keys ending in _deg are in degrees",
}


# ---------------------------------------------------------------------------
# the tables and the summary of a result


def trajectory_table(result) -> tuple[list[str], np.ndarray]:
    """The rows of trajectory.csv: (column names, values (k, columns))."""
    n = result.arm.segments
    cols = list(TRAJECTORY_COLUMNS)
    cols += [f"{s}_{i + 1}" for i in range(n) for s in ("beta", "alpha")]
    cols += [f"theta_{i + 1}_{k + 1}" for i in range(n) for k in range(2)]
    k = len(result.pos_err)
    blocks = [
        np.arange(k),
        result.t,
        result.path.positions,
        result.path.directions,
        result.position,
        result.direction,
        result.pos_err,
        result.dir_err,
        result.q,
        result.theta.reshape(k, 2 * n),
    ]
    if result.objectives_on:
        cols += OBJECTIVE_COLUMNS
        blocks += [result.objectives[c[len("objective_") :]] for c in OBJECTIVE_COLUMNS]
    if result.min_clearance is not None:
        cols += CLEARANCE_COLUMNS
        blocks.append(result.min_clearance)
    return cols, np.column_stack(blocks)


def joints_table(result) -> tuple[list[str], np.ndarray]:
    """The rows of joints.csv: every axis angle in DH-table order (eq. 1)."""
    angles = np.array([result.arm.expand(t) for t in result.theta])
    cols = ["node", "t", *joint_names(result.arm)]
    return cols, np.column_stack([np.arange(len(angles)), result.t, angles])


def cables(result) -> dict[str, np.ndarray]:
    """Cable space per node: ``lengths``, ``displacements``, ``velocities``
    (central differences of theta over ``node_time``), ``motor_angles``,
    ``motor_speeds``, each (k, N, cables)."""
    arm, th = result.arm, result.theta
    rates = np.gradient(th, result.node_time, axis=0) if len(th) > 1 else np.zeros_like(th)
    lengths = arm.cable_lengths(th)
    rest = arm.cable_rest_lengths()
    vel = np.array([arm.cable_velocities(t, r) for t, r in zip(th, rates)])
    drum = np.asarray(arm.cable_routing["drum_radius"])[None, :, None]
    disp = lengths - rest[None]
    return {
        "lengths": lengths,
        "displacements": disp,
        "velocities": vel,
        "motor_angles": disp / drum,
        "motor_speeds": vel / drum,
    }


def cables_table(result) -> tuple[list[str], np.ndarray]:
    """The rows of cables.csv: per cable (segment i, cable m) its length,
    change from rest, velocity, motor angle and motor speed."""
    c = cables(result)
    t = result.t
    n, m = c["lengths"].shape[1:]
    cols = ["node", "t"]
    blocks = [np.arange(len(t))[:, None], t[:, None]]
    for key, prefix in (
        ("lengths", "length"),
        ("displacements", "change"),
        ("velocities", "velocity"),
        ("motor_angles", "motor_angle"),
        ("motor_speeds", "motor_speed"),
    ):
        cols += [f"{prefix}_{i + 1}_{j + 1}" for i in range(n) for j in range(m)]
        blocks.append(c[key].reshape(len(t), n * m))
    return cols, np.hstack(blocks)


def resample(
    result, rate: float, profile: Optional[str] = None, accel_fraction: Optional[float] = None
):
    """The active angles sampled at ``rate`` Hz with a time-scaling profile
    between nodes (one of ``hyperarm._core.RESAMPLE_PROFILES``; the defaults
    are ``hyperarm._core.RESAMPLE_DEFAULTS``): (t (s,), theta (s, N, 2), theta_dot (s, N, 2))."""
    k, n = len(result.theta), result.arm.segments
    t, v, r = _core.resample(
        result.theta.reshape(k, 2 * n), result.node_time, rate, profile, accel_fraction
    )
    return t, v.reshape(-1, n, 2), r.reshape(-1, n, 2)


def summary(result) -> dict[str, Any]:
    """Settings and figures of the run (JSON-friendly, SI units): summary.json."""
    arm, options = result.arm, result.options
    return {
        "hyperarm_version": _core.__version__,
        "units": SUMMARY_UNITS,
        "ok": bool(result.ok),
        "arm": {
            "segments": arm.segments,
            "subsegments": arm.subsegments,
            "link_length": arm.link_lengths,
            "joint_limits": arm.joint_limits.tolist(),
            "base": arm.base.tolist(),
        },
        "path": result.path.describe(),
        "options": {
            k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in options.items()
        },
        "nodes": int(len(result.pos_err)),
        "max_pos_err": result.max_pos_err,
        "mean_pos_err": float(np.mean(result.pos_err)),
        "max_dir_err": result.max_dir_err,
        "mean_dir_err": float(np.mean(result.dir_err)),
        "tolerance": {"pos": options["tol_pos"], "dir": options["tol_dir"]},
        "nodes_reached": int(np.sum(result.reached)),
        "iterations": {
            "approach": int(result.approach_iterations),
            "approach_restarts": int(result.approach_restarts),
            "approach_converged": bool(result.approach_converged),
            "per_node": int(result.steps_per_node),
            "total": int(result.total_iterations),
        },
        "all_within_limits": bool(result.all_within_limits),
        "limit_violations": int(result.limit_violations),
        "max_abs_theta": float(np.max(np.abs(result.theta))),
        "failures": [f.__dict__ for f in result.failures],
        **_objectives_summary(result),
        **_avoidance_summary(result),
        "measured_by": "full-chain forward kinematics of the theta columns",
        "run_time_s": result.run_time,
        **{k: v for k, v in result.extra.items() if k not in ("tables",) and not k.startswith("_")},
    }


def _objectives_summary(result) -> dict[str, Any]:
    """The ``objectives`` entry of summary.json when secondary objectives were on."""
    if not result.objectives_on:
        return {}
    return {
        "objectives": {
            "weights": jsonable(result.objective_weights),
            "values": {
                name: {
                    "mean": float(np.mean(v)),
                    "min": float(np.min(v)),
                    "max": float(np.max(v)),
                    "first": float(v[0]),
                    "last": float(v[-1]),
                }
                for name, v in result.objectives.items()
            },
            "task_error": {
                "max_pos_err": result.max_pos_err,
                "max_dir_err": result.max_dir_err,
            },
        }
    }


def _avoidance_summary(result) -> dict[str, Any]:
    """The ``avoidance`` entry of summary.json when obstacles were given."""
    clearance = result.min_clearance
    if clearance is None:
        return {}
    i = int(np.argmin(clearance))
    req = float(result.avoidance.get("clearance", 0.0))
    return {
        "avoidance": {
            **{k: float(v) for k, v in result.avoidance.items()},
            "obstacles": len(result.obstacles),
            "min_clearance": float(clearance[i]),
            "min_clearance_node": i,
            "min_clearance_link": int(result.clearance_link[i]),
            "min_clearance_obstacle": int(result.clearance_obstacle[i]),
            "nodes_below_clearance": int(np.sum(clearance < req)),
            "measured_by": "full-chain joint centres of the theta columns, links as capsules",
        }
    }


def jsonable(obj: Any) -> Any:
    """Numpy arrays and scalars inside dicts and lists as plain lists and floats."""
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


# ---------------------------------------------------------------------------
# the bytes of the files


def csv_text(
    columns: list[str], data: np.ndarray, int_columns: int = 1, units: Optional[str] = None
) -> str:
    """CSV with a header; the first ``int_columns`` columns as integers, the rest
    with full double precision (``repr``). With ``units`` (e.g. ``UNITS[name]``)
    the header is preceded by one comment line ``# hyperarm <version>; units:
    <units>``: read such a file with ``pandas.read_csv(f, comment="#")`` or
    ``numpy.genfromtxt(f, delimiter=",", skip_header=1, names=True)``."""
    lines = [f"# hyperarm {_core.__version__}; units: {units}"] if units else []
    lines.append(",".join(columns))
    for row in data:
        head = [str(int(v)) for v in row[:int_columns]]
        tail = [repr(float(v)) for v in row[int_columns:]]
        lines.append(",".join(head + tail))
    return "\n".join(lines) + "\n"


def summary_text(summary: dict) -> str:
    """summary.json text: sorted keys, two-space indent. A NaN or an infinity
    (strict JSON has neither) is a :class:`~hyperarm.NonFiniteError` naming its key."""
    bad = _non_finite_key(summary, "summary")
    if bad is not None:
        key, value = bad
        raise NonFiniteError(
            f"{key} must be finite to be written to summary.json, got {_check.short(value)}"
        )
    return json.dumps(summary, indent=2, sort_keys=True, allow_nan=False) + "\n"


def _non_finite_key(obj: Any, key: str) -> Optional[tuple[str, float]]:
    """The first (key path, value) whose value is a float NaN or infinity."""
    if isinstance(obj, float):
        return None if np.isfinite(obj) else (key, obj)
    if isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, (list, tuple)):
        items = ((f"[{i}]", v) for i, v in enumerate(obj))
    else:
        return None
    for k, v in items:
        sub = f"{key}{k}" if str(k).startswith("[") else f"{key}.{k}"
        found = _non_finite_key(v, sub)
        if found is not None:
            return found
    return None


#: The per-node arrays of a result that must be finite to be written.
RESULT_ARRAYS = ("theta", "q", "position", "direction", "pos_err", "dir_err")


def check_finite(result) -> None:
    """Raises :class:`~hyperarm.NonFiniteError` naming the first non-finite
    entry of the result's per-node arrays (:data:`RESULT_ARRAYS`)."""
    for name in RESULT_ARRAYS:
        a = np.asarray(getattr(result, name), dtype=np.float64)
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            idx = "".join(f"[{int(i)}]" for i in bad[0])
            value = _check.short(a[tuple(bad[0])])
            raise NonFiniteError(f"result.{name}{idx} must be finite to be written, got {value}")


# ---------------------------------------------------------------------------
# reading trajectory.csv and summary.json back

_REQUIRED = ["node", "t", "px_target", "py_target", "pz_target"]
_THETA = re.compile(r"^theta_(\d+)_([12])$")


@dataclasses.dataclass
class Trajectory:
    """A trajectory read from ``trajectory.csv`` (SI units; m = number of nodes)."""

    #: the CSV file read
    path: pathlib.Path
    #: node index (m,)
    node: np.ndarray
    #: time (m,) in s
    t: np.ndarray
    #: target positions (m, 3) in m
    target: np.ndarray
    #: real active joint angles (m, N, 2) in rad
    theta: np.ndarray
    #: target directions (m, 3), if the file has them
    target_dir: Optional[np.ndarray] = None
    #: end positions (m, 3) in m (full-chain model), if the file has them
    position: Optional[np.ndarray] = None
    #: end directions (m, 3), if the file has them
    direction: Optional[np.ndarray] = None
    #: position error (m,) in m, if the file has it
    pos_err: Optional[np.ndarray] = None
    #: direction error (m,) in rad, if the file has it
    dir_err: Optional[np.ndarray] = None
    #: equivalent coordinates [beta_1, alpha_1, ...] (m, 2N), if the file has them
    q: Optional[np.ndarray] = None
    #: the contents of ``summary.json`` next to the CSV, if there is one
    summary: Optional[dict] = None

    @property
    def segments(self) -> int:
        return int(self.theta.shape[1])


def _trajectory_csv(path: PathLike) -> pathlib.Path:
    p = pathlib.Path(path)
    if p.is_dir():
        p = p / "trajectory.csv"
    if not p.exists():
        raise InputFileNotFoundError(
            f"trajectory file not found: {p} (expected trajectory.csv or its folder)"
        )
    if not p.is_file():
        raise InputFileNotFoundError(f"trajectory file not found: {p} (not a file)")
    return p


def read_trajectory(path: PathLike) -> Trajectory:
    """Reads ``trajectory.csv`` (a file, or a folder holding one) as written by
    ``hyperarm track``, and ``summary.json`` next to it if present.

    Needs the columns ``node, t, px_target, py_target, pz_target`` and
    ``theta_i_1, theta_i_2`` for i = 1..N; the other documented columns are
    read when present. Raises :class:`InputFileNotFoundError` for a missing
    file and :class:`ConfigError` naming the file, the line and the column
    for anything malformed.
    """
    p = _trajectory_csv(path)
    # the comment line (version and units) before the header is left out
    rows = [r for r in read_csv_rows(p, "trajectory file") if not r[1][0].startswith("#")]
    header = _header(p, rows)
    nseg = _theta_segments(p, header)
    columns = _Columns(p, header, *_numbers(p, header, rows[1:]))
    node = columns.get(["node"])[:, 0]
    if np.any(node != np.round(node)):
        raise ConfigError(f"{p}: column 'node' must hold integers")
    theta_cols = [f"theta_{i}_{k}" for i in range(1, nseg + 1) for k in (1, 2)]
    q_cols = [f"{n}_{i}" for i in range(1, nseg + 1) for n in ("beta", "alpha")]
    optional = {}
    for name, cols in [
        ("target_dir", ["ax_target", "ay_target", "az_target"]),
        ("position", ["px", "py", "pz"]),
        ("direction", ["ax", "ay", "az"]),
        ("pos_err", ["pos_err"]),
        ("dir_err", ["dir_err"]),
        ("q", q_cols),
    ]:
        v = columns.get(cols, required=False)
        if v is not None:
            optional[name] = v[:, 0] if len(cols) == 1 else v
    found = _summary_next_to(p)
    return Trajectory(
        path=p,
        node=node.astype(np.int64),
        t=columns.get(["t"])[:, 0],
        target=columns.get(["px_target", "py_target", "pz_target"]),
        theta=columns.get(theta_cols).reshape(-1, nseg, 2),
        summary=found,
        **optional,
    )


def _header(p: pathlib.Path, rows: list[tuple[int, list[str]]]) -> list[str]:
    """The column names, checked: present, unique, the required ones there."""
    if not rows:
        raise ConfigError(f"{p}: empty file, expected a header line starting with 'node,t,...'")
    header = [c.strip() for c in rows[0][1]]
    dup = sorted({c for c in header if header.count(c) > 1})
    if dup:
        raise ConfigError(f"{p}: column {dup[0]!r} appears more than once")
    for c in _REQUIRED:
        if c not in header:
            raise ConfigError(f"{p}: missing column {c!r} (header: {','.join(header[:6])},...)")
    return header


def _theta_segments(p: pathlib.Path, header: list[str]) -> int:
    """The number of segments N the theta columns describe (all 2N must be there)."""
    segs = sorted({int(m.group(1)) for c in header if (m := _THETA.match(c))})
    if not segs:
        raise ConfigError(f"{p}: missing columns theta_1_1, theta_1_2, ... (the joint angles)")
    nseg = max(segs)
    for i in range(1, nseg + 1):
        for k in (1, 2):
            if f"theta_{i}_{k}" not in header:
                raise ConfigError(f"{p}: missing column 'theta_{i}_{k}'")
    return nseg


def _numbers(
    p: pathlib.Path, header: list[str], rows: list[tuple[int, list[str]]]
) -> tuple[np.ndarray, list[int]]:
    """The data rows as numbers, (rows, columns), and their line numbers."""
    data = []
    for line, r in rows:
        if len(r) != len(header):
            raise ConfigError(f"{p}: line {line}: {len(r)} fields, the header has {len(header)}")
        vals = []
        for c, v in zip(header, r):
            try:
                vals.append(float(v))
            except ValueError:
                raise ConfigError(
                    f"{p}: line {line}, column {c!r}: not a number: {_check.shown(v)}"
                ) from None
        data.append(vals)
    if not data:
        raise ConfigError(f"{p}: no data rows after the header")
    return np.array(data), [line for line, _ in rows]


class _Columns:
    """Columns of the numbers by name; the required ones must be finite."""

    def __init__(
        self, p: pathlib.Path, header: list[str], data: np.ndarray, lines: list[int]
    ) -> None:
        self.p, self.data, self.lines = p, data, lines
        self.index = {c: i for i, c in enumerate(header)}

    def get(self, names: list[str], required: bool = True) -> Optional[np.ndarray]:
        if not all(n in self.index for n in names):
            return None
        v = self.data[:, [self.index[n] for n in names]]
        if required:
            bad = np.argwhere(~np.isfinite(v))
            if bad.size:
                r, c = bad[0]
                raise ConfigError(
                    f"{self.p}: line {self.lines[r]}, column {names[c]!r}: not finite"
                )
        return v


def _summary_next_to(p: pathlib.Path) -> Optional[dict]:
    """The contents of ``summary.json`` in the folder of ``p``; None if there is none."""
    sp = p.parent / "summary.json"
    if not sp.is_file():
        return None
    found = read_json(sp, "summary file")
    if not isinstance(found, dict):
        raise ConfigError(f"{sp}: expected a JSON object at the top level")
    return found


def _find_arm_settings(summary: Any) -> Optional[dict]:
    if not isinstance(summary, dict):
        return None
    if "segments" in summary:
        return summary
    for key in ("arm", "settings", "config"):
        found = _find_arm_settings(summary.get(key))
        if found is not None:
            return found
    return None


def arm_settings_from_summary(summary: Optional[dict]) -> dict:
    """The ``Arm(...)`` keyword arguments the arm settings of a ``summary.json`` give
    (found at the top level or under ``arm``/``settings``); {} if there are none."""
    s = _find_arm_settings(summary)
    if s is None:
        return {}
    kw: dict = {}
    for key in ("segments", "subsegments", "joint_limit_deg", "base"):
        if s.get(key) is not None:
            kw[key] = s[key]
    for key in ("link_length", "link_lengths"):
        if s.get(key) is not None:
            kw["link_length"] = s[key]
    lim = s.get("joint_limits")
    if isinstance(lim, list) and np.ndim(lim) == 3:
        kw["joint_limits"] = lim
    elif "joint_limit_deg" not in kw and s.get("joint_limits_deg") is not None:
        v = s["joint_limits_deg"]
        if isinstance(v, (int, float)):
            kw["joint_limit_deg"] = v
    return kw


def arm_from_summary(summary: Optional[dict], overrides: Optional[dict] = None, where=""):
    """The arm a ``summary.json`` describes (the paper's arm where it says nothing),
    with ``overrides`` (e.g. from command-line options) on top."""
    kw = {"segments": 5, "subsegments": 6, "link_length": 0.1, "joint_limit_deg": 15.0}
    settings = arm_settings_from_summary(summary)
    if "joint_limits" in settings:
        kw.pop("joint_limit_deg")
    kw.update(settings)
    given = {k: v for k, v in (overrides or {}).items() if v is not None}
    if "segments" in given or "joint_limit_deg" in given:  # per-segment limits no longer fit
        kw.pop("joint_limits", None)
        kw.setdefault("joint_limit_deg", 15.0)
    for key in ("subsegments", "link_length"):  # [6, 6, 6] -> 6: fits any --segments
        v = kw.get(key)
        if isinstance(v, list) and v and all(x == v[0] for x in v):
            kw[key] = v[0]
    kw.update(given)
    try:
        return Arm(**kw)
    except (HyperarmError, TypeError) as e:
        src = f"{where}: " if where else ""
        raise ConfigError(f"{src}arm settings: {str(e).splitlines()[0]}") from e
