"""The motion of ``hyperarm track --rate``: its options checked by the core
before any tracking, then planned (or the node angles resampled) and
written as samples.csv, trajectory.json and motion.png (docs/motion.md)."""

from __future__ import annotations

import json
import re

import numpy as np

from .. import _core
from ..errors import ConfigError, HyperarmError

#: The profiles of --rate; the first is the default.
PROFILES = ("smooth", *_core.RESAMPLE_PROFILES)
#: The limit flags of the smooth profile (``--max-<flag>``) and their units.
MOTION_FLAGS = {
    "joint-speed": "rad/s",
    "joint-accel": "rad/s^2",
    "cable-speed": "m/s",
    "motor-speed": "rad/s",
    "motor-accel": "rad/s^2",
}


def _add_samples(result, rate: float, profile: str) -> None:
    """Adds samples.csv (theta and theta_dot at ``rate`` Hz) to the result's tables."""
    t, th, td = result.resample(rate, profile)
    n = result.arm.segments
    cols = ["t"] + [f"theta_{i + 1}_{k + 1}" for i in range(n) for k in range(2)]
    cols += [f"theta_dot_{i + 1}_{k + 1}" for i in range(n) for k in range(2)]
    data = np.column_stack([t, th.reshape(len(t), -1), td.reshape(len(t), -1)])
    result.extra.setdefault("tables", {})["samples.csv"] = (cols, data)
    result.extra["samples"] = {"rate_hz": rate, "profile": profile, "count": len(t)}


#: The output keys of the motion of the smooth profile (a flag each:
#: ``max_joint_speed`` is ``--max-joint-speed``).
MOTION_KEYS = tuple(f"max_{f.replace('-', '_')}" for f in MOTION_FLAGS) + (
    "timing",
    "approach_time",
    "fail_on_limit",
)


def _motion_options(out: dict) -> dict:
    """The motion options the task sets (limits and timing)."""
    return {k: out[k] for k in MOTION_KEYS if k in out}


def _check_motion(task, arm, nodes: int, options: dict) -> None:
    """The motion of ``--rate`` checked by the core before any tracking: its
    rate, limits and timing for ``arm`` and a path of ``nodes`` nodes (with
    the fixed timing, a rate that needs too many samples), the resampled
    profiles' rate likewise; a motion option without the smooth motion of a
    rate to apply to is refused. Errors name the flag or the task-file key."""
    from ..motion import check

    out = task.output
    given = _motion_options(out)
    profile = out.get("profile", PROFILES[0])
    node_time = options.get("node_time", _node_time_default())
    if given and (not out.get("rate") or profile != "smooth"):
        key = next(iter(given))
        needs = "a --rate (task file: output.rate)" if not out.get("rate") else "--profile smooth"
        raise task.error(
            f"output.{key}", f"= {given[key]!r} sets the smooth motion of --rate; it needs {needs}"
        )
    if "rate" not in out:
        return
    try:
        if profile == "smooth":
            check(arm, nodes, float(out["rate"]), node_time=node_time, **given)
        else:
            _core.resample_count(nodes, node_time, out["rate"], profile)
    except HyperarmError as e:
        raise _motion_error(task, e, given) from e


def _motion_error(task, e: HyperarmError, given: dict) -> HyperarmError:
    """``e``, an error of the motion's options, naming the flag or the
    task-file key that set the option (the time per node's too, for a
    limit that ``fail_on_limit`` refuses), and the other motion options it
    mentions as typed."""
    renamed = task.renamed("output", e, {k: k for k in (*given, "rate")})
    msg = str(e).splitlines()[0] if str(e) else ""
    cli = task.source == "command line"
    if renamed is None and msg.startswith("node_time"):
        typed = "solver.node_time" in task.flags or not cli
        first = task.where("solver.node_time") if typed else "--node-time"
        renamed = ConfigError(first + msg[len("node_time") :])
    if renamed is not None:
        return ConfigError(_as_typed(task, str(renamed)))
    for k in MOTION_KEYS:  # an option the user did not set (a missing limit)
        if msg.startswith(k):
            first = f"--{k.replace('_', '-')}" if cli else task.where(f"output.{k}")
            return ConfigError(first + _as_typed(task, msg[len(k) :]))
    return e


def _as_typed(task, text: str) -> str:
    """``text`` with the motion options it names as the user types them:
    their flags on the command line, their keys in a task file."""
    cli = task.source == "command line"
    for other in MOTION_KEYS:
        typed = f"--{other.replace('_', '-')}" if cli else f"output.{other}"
        text = re.sub(rf"(?<![-.]){other}\b", typed, text)
    return text


def _add_motion(result, task, rate: float) -> None:
    """Plans the motion at ``rate`` Hz with the limits of the task's outputs
    and adds samples.csv, trajectory.json and motion.png to the outputs;
    errors name the flag (or the task-file key) the user typed."""
    options = _motion_options(task.output)
    try:
        m = result.motion(rate, **options)
    except HyperarmError as e:
        raise _motion_error(task, e, options) from e
    result.extra.setdefault("tables", {})["samples.csv"] = m.samples_table()
    result.extra["_motion"] = m
    result.extra["motion"] = m.summary()
    result.extra["samples"] = {"rate_hz": rate, "profile": "smooth", "count": len(m.t)}


def _motion_files(result, plots: bool, all_axes: bool) -> list:
    """trajectory.json and motion.png of a planned motion: (name, writer) pairs."""
    m = result.extra.get("_motion")
    if m is None:
        return []
    from .._io import write_text_atomic

    files = [
        (
            "trajectory.json",
            lambda p: write_text_atomic(
                p, json.dumps(m.joint_trajectory(all_axes), separators=(",", ":")) + "\n"
            ),
        )
    ]
    if plots:
        from ..viz.motion_plot import plot_motion

        files.append(("motion.png", lambda p: plot_motion(m, p)))
    return files


def _node_time_default() -> float:
    from ..tracking import DEFAULTS

    return DEFAULTS["node_time"]
