"""The motion a controller runs: one continuous trajectory from the start
pose through every node of a tracking run, C2 in the active angles, within
speed and acceleration limits of the joints, the drive cables and their
motors, on the task path between the nodes as well as at them, sampled at a
control rate (docs/motion.md).

``result.motion(rate=1000, max_joint_speed=0.5, ...)`` plans it in the Rust
core and returns a :class:`Motion`; ``motion.write(folder)`` writes
``samples.csv``, ``trajectory.json`` (ROS ``trajectory_msgs/JointTrajectory``
layout) and ``motion.png``.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from . import _core
from ._io import write_run, write_text_atomic
from .results import UNITS, csv_text

#: The core's motion defaults (the paper scenario at 1 kHz, 0.1 s per node).
MOTION_DEFAULTS: dict[str, Any] = dict(_core.MOTION_DEFAULTS)

#: The limit options, in the units a user thinks in.
LIMIT_OPTIONS = (
    "max_joint_speed",  # rad/s, one value or 2N
    "max_joint_accel",  # rad/s^2, one value or 2N
    "max_cable_speed",  # m/s, one value or N k
    "max_motor_speed",  # rad/s (cable speed / drum radius), one value or N k
    "max_motor_accel",  # rad/s^2, one value or N k
)


def _path_spec(path) -> dict[str, Any]:
    """What the core needs to rebuild the continuous task path of a Path."""
    rule = path.direction_rule
    spec: dict[str, Any] = {
        "kind": path.kind,
        "positions": np.asarray(path.positions, dtype=np.float64),
        "directions": np.asarray(path.directions, dtype=np.float64),
        "rule": "tangent"
        if rule == "tangent"
        else "fixed"
        if rule.startswith("fixed")
        else "per-node",
    }
    spec.update(path.params)
    return spec


class _Samples:
    """An array of a motion's samples (see :class:`Motion`)."""

    def __set_name__(self, owner, name: str) -> None:
        self.name = name

    def __get__(self, motion, owner=None):
        if motion is None:
            return self
        return motion.samples[self.name]


@dataclass
class Motion:
    """A planned motion sampled at ``rate`` Hz (S samples, N segments, k
    cables per segment).

    The plan, with its check of the full chain at every sample, is made
    when the motion is; the arrays of the samples are evaluated by the
    core, all together, the first time one is read (:attr:`samples`).

    ``t`` (S,) s from the start pose, ``phase`` (S,) 0 approach / 1 path,
    ``theta``, ``theta_dot``, ``theta_ddot`` (S, N, 2) in rad, rad/s,
    rad/s^2; ``position``, ``direction`` (S, 3) of the full chain;
    ``pos_deviation`` (m) and ``dir_deviation`` (rad) (S,) from the
    continuous task path (NaN on the approach); ``cable_lengths`` (m),
    ``cable_speeds`` (m/s), ``motor_angles`` (rad), ``motor_speeds`` (rad/s),
    ``motor_accelerations`` (rad/s^2) (S, N, k); ``axes`` every axis angle of
    the full chain (eq. 1); ``report`` what the plan measured; ``plan_time``
    the core's planning time (s).
    """

    arm: Any
    options: dict[str, Any]
    rate: float
    report: dict[str, Any]
    plan_time: float
    core: Any = field(repr=False)
    extra: dict[str, Any] = field(default_factory=dict)

    t = _Samples()
    phase = _Samples()
    s = _Samples()
    theta = _Samples()
    theta_dot = _Samples()
    theta_ddot = _Samples()
    position = _Samples()
    direction = _Samples()
    pos_deviation = _Samples()
    dir_deviation = _Samples()
    cable_lengths = _Samples()
    cable_speeds = _Samples()
    motor_angles = _Samples()
    motor_speeds = _Samples()
    motor_accelerations = _Samples()

    @functools.cached_property
    def samples(self) -> dict[str, np.ndarray]:
        """Every array of the samples by name (evaluated on first use)."""
        return self.core.samples()

    @property
    def max_deviation(self) -> tuple[float, float]:
        """The largest (position m, direction rad) deviation from the task
        path over every sample."""
        return float(self.report["max_pos_deviation"]), float(self.report["max_dir_deviation"])

    @functools.cached_property
    def axes(self) -> dict[str, np.ndarray]:
        """Every axis angle of the full chain (eq. 1), its speed and its
        acceleration, (S, 2 sum(n_i)) each under ``positions``,
        ``velocities`` and ``accelerations``: the active angles spread to
        the axes they drive (made on first use)."""
        n = self.theta.shape[1]
        source = self.arm.expand(np.arange(2.0 * n).reshape(n, 2)).astype(np.intp)
        s = len(self.t)
        return {
            key: np.ascontiguousarray(v.reshape(s, -1)[:, source])
            for key, v in (
                ("positions", self.theta),
                ("velocities", self.theta_dot),
                ("accelerations", self.theta_ddot),
            )
        }

    @property
    def duration(self) -> float:
        """Duration of the motion (s)."""
        return float(self.report["duration"])

    def __repr__(self) -> str:
        p, d = self.max_deviation
        return (
            f"Motion(samples={self.report['samples']}, rate={self.rate:g} Hz, "
            f"duration={self.duration:.4f} s, "
            f"max_deviation={p:.3e} m / {d:.3e} rad, ok={self.report['ok']})"
        )

    def samples_table(self) -> tuple[list[str], np.ndarray]:
        """The rows of samples.csv: t, phase, theta_i_j, theta_dot_i_j,
        theta_ddot_i_j, px..az (full chain), pos_deviation, dir_deviation,
        then per cable (segment i, cable m) its length, speed, motor angle
        and motor speed."""
        n = self.theta.shape[1]
        k = self.cable_lengths.shape[2]
        cols = ["t", "phase"]
        for pre in ("theta", "theta_dot", "theta_ddot"):
            cols += [f"{pre}_{i}_{j}" for i in range(1, n + 1) for j in (1, 2)]
        cols += ["px", "py", "pz", "ax", "ay", "az", "pos_deviation", "dir_deviation"]
        for pre in ("cable_length", "cable_speed", "motor_angle", "motor_speed"):
            cols += [f"{pre}_{i}_{m}" for i in range(1, n + 1) for m in range(1, k + 1)]
        s = len(self.t)
        data = np.column_stack(
            [
                self.t,
                self.phase,
                self.theta.reshape(s, -1),
                self.theta_dot.reshape(s, -1),
                self.theta_ddot.reshape(s, -1),
                self.position,
                self.direction,
                self.pos_deviation,
                self.dir_deviation,
                self.cable_lengths.reshape(s, -1),
                self.cable_speeds.reshape(s, -1),
                self.motor_angles.reshape(s, -1),
                self.motor_speeds.reshape(s, -1),
            ]
        )
        return cols, data

    def joint_trajectory(self, all_axes: bool = False) -> dict[str, Any]:
        """The motion as a ROS ``trajectory_msgs/JointTrajectory`` (a dict):
        ``joint_names`` as in the URDF export, ``points`` with
        ``positions``, ``velocities``, ``accelerations`` and
        ``time_from_start`` {``sec``, ``nanosec``}. The active joints (the
        first joint of each segment, two axes each) or, with ``all_axes``,
        every axis of the full chain."""
        from .interop.export import joint_names

        names = joint_names(self.arm)
        pos, vel, acc = (self.axes[k] for k in ("positions", "velocities", "accelerations"))
        if all_axes:
            cols = list(range(len(names)))
        else:
            starts = np.cumsum([0] + [2 * m for m in self.arm.subsegments[:-1]])
            cols = [int(c) + j for c in starts for j in (0, 1)]
        points = []
        for i, t in enumerate(self.t):
            ns = int(round(float(t) * 1e9))
            points.append(
                {
                    "positions": [float(x) for x in pos[i, cols]],
                    "velocities": [float(x) for x in vel[i, cols]],
                    "accelerations": [float(x) for x in acc[i, cols]],
                    "effort": [],
                    "time_from_start": {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000},
                }
            )
        return {
            "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "base_link"},
            "joint_names": [names[c] for c in cols],
            "points": points,
        }

    def summary(self) -> dict[str, Any]:
        """The report and the settings (JSON-friendly, SI units)."""
        r = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.report.items()}
        r = {k: v for k, v in r.items() if not (isinstance(v, float) and not math.isfinite(v))}
        return {"rate": self.rate, "plan_time": self.plan_time, "options": self.options, **r}

    def write(
        self, folder, plots: bool = True, all_axes: bool = False, force: bool = False
    ) -> list[str]:
        """Writes samples.csv, trajectory.json and (with ``plots``)
        motion.png as the whole content of ``folder`` (one run, whole, by
        :func:`~hyperarm._io.write_run`: a folder holding files hyperarm did
        not write is refused unless ``force``); returns the names."""
        table = self.samples_table()
        text = json.dumps(self.joint_trajectory(all_axes), separators=(",", ":")) + "\n"
        jobs = [
            (
                "samples.csv",
                lambda p: write_text_atomic(
                    p, csv_text(*table, int_columns=0, units=UNITS["samples.csv"])
                ),
            ),
            ("trajectory.json", lambda p: write_text_atomic(p, text)),
        ]
        if plots:
            from .viz.motion_plot import plot_motion

            jobs.append(("motion.png", lambda p: plot_motion(self, p)))
        return write_run(folder, jobs, force=force)


def _core_options(rate: Optional[float], node_time: Optional[float], options: dict) -> dict:
    """The options of :func:`plan` as the core reads them: ``limits={...}``
    merged in, ``rate``, and ``node_time`` for the fixed timing."""
    options = dict(options)
    limits = options.pop("limits", None) or {}
    opts = {**options, **limits}
    if rate is not None:
        opts["rate"] = rate
    fixed = opts.get("timing", "node_time") == "node_time"
    if node_time is not None and "node_time" not in opts and fixed:
        opts["node_time"] = node_time
    return opts


def check(
    arm, nodes: int, rate: Optional[float] = None, node_time: Optional[float] = None, **options
) -> None:
    """Checks the options of :func:`plan` for ``arm`` and a path of ``nodes``
    nodes tracked with ``node_time`` (s) per node, before the tracking run:
    the core's checks of every option, and with the fixed timing a rate
    that would need too many samples for the path. Raises the error
    :func:`plan` would raise, naming the option, the value and the bound."""
    _core.check_motion_options(arm, _core_options(rate, node_time, options), int(nodes))


def plan(result, rate: Optional[float] = None, **options: Any) -> Motion:
    """The motion through the nodes of ``result`` (a TrackResult) from its
    start pose; ``options`` as :data:`MOTION_DEFAULTS` and
    :data:`LIMIT_OPTIONS` (``limits={...}`` is merged in)."""
    opts = _core_options(rate, result.node_time, options)
    start = result.options.get("start")
    r = _core.plan_motion(
        result.arm,
        _path_spec(result.path),
        np.asarray(result.theta, dtype=np.float64),
        None if start is None else np.asarray(start, dtype=np.float64),
        opts,
        result.obstacles or None,
        result.avoidance or None,
    )
    used = {**MOTION_DEFAULTS, **opts}
    return Motion(
        arm=result.arm,
        options=used,
        rate=r["rate"],
        report=r["report"],
        plan_time=r["plan_time"],
        core=r["motion"],
    )
