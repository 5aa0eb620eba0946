"""motion.png: the joint, cable and motor speeds and accelerations of a
planned motion against their limits, and its deviation from the task path
(drawn in deg/s, mm/s and mm)."""

from __future__ import annotations

import math

import numpy as np

from .figure import new_figure, save, style

#: (width, height) in inches of motion.png.
MOTION_SIZE = (9.0, 11.0)


def _limit(ax, value, scale: float) -> None:
    """Dashed lines at +-limit (the largest of one value or a list)."""
    if value is None:
        return
    v = float(np.max(np.asarray(value, dtype=float))) * scale
    for s in (v, -v):
        ax.axhline(s, color="tab:red", linestyle="--", linewidth=1.0)


def plot_motion(motion, path) -> None:
    """Draws ``motion`` (a :class:`~hyperarm.motion.Motion`) into ``path``."""
    o = motion.options
    s = len(motion.t)
    deg = 180.0 / math.pi
    rows = [
        (
            "joint speed (deg/s)",
            motion.theta_dot.reshape(s, -1) * deg,
            o.get("max_joint_speed"),
            deg,
        ),
        (
            "joint accel. (deg/s^2)",
            motion.theta_ddot.reshape(s, -1) * deg,
            o.get("max_joint_accel"),
            deg,
        ),
        (
            "cable speed (mm/s)",
            motion.cable_speeds.reshape(s, -1) * 1e3,
            o.get("max_cable_speed"),
            1e3,
        ),
        (
            "motor speed (deg/s)",
            motion.motor_speeds.reshape(s, -1) * deg,
            o.get("max_motor_speed"),
            deg,
        ),
        (
            "motor accel. (deg/s^2)",
            motion.motor_accelerations.reshape(s, -1) * deg,
            o.get("max_motor_accel"),
            deg,
        ),
    ]
    with style():
        fig = new_figure(MOTION_SIZE)
        axes = fig.subplots(len(rows) + 1, 1, sharex=True)
        for ax, (label, data, lim, scale) in zip(axes, rows):
            ax.plot(motion.t, data, linewidth=0.7)
            _limit(ax, lim, scale)
            ax.set_ylabel(label, fontsize=8)
        ax = axes[-1]
        ax.plot(motion.t, motion.pos_deviation * 1e3, color="tab:blue", linewidth=0.8)
        ax.axhline(
            float(motion.report["tol_pos"]) * 1e3, color="tab:red", linestyle="--", linewidth=1.0
        )
        ax.set_ylabel("deviation (mm)", fontsize=8)
        ax.set_xlabel("t (s)")
        save(fig, path)
