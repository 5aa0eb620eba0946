"""Trajectory tracking by kinematic equivalence (paper section IV, eqs. 13-19).

:func:`track` runs the resolved-rate loop in the Rust core and returns a
:class:`TrackResult` whose errors are measured on the real arm's full chain.
``hyperarm.track(hyperarm.Arm.paper(), hyperarm.paths.paper_arc())`` is the
paper's simulation (section V) without files or plots.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from . import _check, _core, results
from .arm import Arm
from .errors import InvalidParameterError
from .paths import Path, paper_arc
from .redundancy import AVOIDANCE_DEFAULTS, OBJECTIVES
from .results import CLEARANCE_COLUMNS, OBJECTIVE_COLUMNS, TRAJECTORY_COLUMNS, jsonable

__all__ = [
    "track",
    "Tracker",
    "TrackResult",
    "Failure",
    "DEFAULTS",
    "TRAJECTORY_COLUMNS",
    "OBJECTIVE_COLUMNS",
    "CLEARANCE_COLUMNS",
]

#: Defaults of :func:`track`: the paper scenario (docs/tracking.md), as the
#: Rust core defines them (``TrackOptions::default()``).
DEFAULTS: dict[str, Any] = dict(_core.TRACK_DEFAULTS)


@dataclass(frozen=True)
class Failure:
    """A node that was not reached, with its full-chain errors and the reason;
    for a contact with an obstacle (or a node the obstacles kept the arm from
    reaching) also the link, the obstacle and their distance (m)."""

    node: int
    pos_err: float
    dir_err: float
    reason: str
    link: Optional[int] = None
    obstacle: Optional[int] = None
    distance: Optional[float] = None

    def __str__(self) -> str:
        return (
            f"node {self.node}: position error {self.pos_err:.3e} m, "
            f"direction error {self.dir_err:.3e} rad: {self.reason}"
        )


@dataclass
class TrackResult:
    """What :func:`track` measured, per node (k nodes, N segments).

    ``theta`` (k, N, 2) real active angles (rad), ``q`` (k, 2N) equivalent
    coordinates, ``position`` / ``direction`` (k, 3) of the full chain driven by
    ``theta``, ``pos_err`` (m) and ``dir_err`` (rad) against the targets,
    ``iterations`` per node, ``ok`` when every node was reached within the
    tolerances with every real joint within its limits.

    Secondary objectives and obstacles (docs/redundancy.md): ``objectives``
    holds the value of every objective per node (k,) -- computed whether or
    not it was optimised -- and ``objective_weights`` the weights asked for;
    with obstacles, ``min_clearance`` (k,) is the smallest distance between a
    link and an obstacle per node (m, full chain), ``clearance_link`` and
    ``clearance_obstacle`` (k,) the pair, and ``extra["obstacles"]`` the
    obstacles (drawn by the pictures and the viewer).
    """

    arm: Arm
    path: Path
    options: dict[str, Any]
    theta: np.ndarray
    q: np.ndarray
    position: np.ndarray
    direction: np.ndarray
    pos_err: np.ndarray
    dir_err: np.ndarray
    iterations: np.ndarray
    reached: np.ndarray
    within_limits: np.ndarray
    approach_iterations: int
    approach_restarts: int
    approach_converged: bool
    limit_violations: int
    all_within_limits: bool
    failures: list[Failure]
    ok: bool
    node_time: float
    total_iterations: int
    steps_per_node: int
    run_time: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)
    objectives: dict[str, np.ndarray] = field(default_factory=dict)
    objective_weights: dict[str, Any] = field(default_factory=dict)
    obstacles: list[dict[str, Any]] = field(default_factory=list)
    avoidance: dict[str, float] = field(default_factory=dict)
    min_clearance: Optional[np.ndarray] = None
    clearance_link: Optional[np.ndarray] = None
    clearance_obstacle: Optional[np.ndarray] = None

    @property
    def objectives_on(self) -> bool:
        """Whether any secondary objective had a weight > 0."""
        return any(float(v) > 0 for k, v in self.objective_weights.items() if k in OBJECTIVES)

    @property
    def t(self) -> np.ndarray:
        """Time of each node (s): node i at ``i * node_time``."""
        return np.arange(len(self.pos_err)) * self.node_time

    @property
    def max_pos_err(self) -> float:
        """Largest full-chain position error over the nodes (m)."""
        return float(np.max(self.pos_err))

    @property
    def max_dir_err(self) -> float:
        """Largest full-chain direction error over the nodes (rad)."""
        return float(np.max(self.dir_err))

    def __repr__(self) -> str:
        return (
            f"TrackResult(nodes={len(self.pos_err)}, ok={self.ok}, "
            f"max_pos_err={self.max_pos_err:.3e} m, max_dir_err={self.max_dir_err:.3e} rad, "
            f"failures={len(self.failures)})"
        )

    # ---- tables and files: results.py knows the formats, outputs.py writes them
    def trajectory_table(self) -> tuple[list[str], np.ndarray]:
        """The rows of trajectory.csv: (column names, values (k, columns))."""
        return results.trajectory_table(self)

    def joints_table(self) -> tuple[list[str], np.ndarray]:
        """The rows of joints.csv: every axis angle in DH-table order (eq. 1)."""
        return results.joints_table(self)

    def cables(self) -> dict[str, np.ndarray]:
        """Cable space per node: ``lengths``, ``displacements``, ``velocities``
        (central differences of theta over ``node_time``), ``motor_angles``,
        ``motor_speeds``, each (k, N, cables)."""
        return results.cables(self)

    def cables_table(self) -> tuple[list[str], np.ndarray]:
        """The rows of cables.csv: per cable (segment i, cable m) its length,
        change from rest, velocity, motor angle and motor speed."""
        return results.cables_table(self)

    def resample(
        self, rate: float, profile: Optional[str] = None, accel_fraction: Optional[float] = None
    ):
        """The active angles sampled at ``rate`` Hz with a time-scaling profile
        between nodes (``"linear"``, ``"trapezoidal"``, ``"quintic"``; the
        defaults of ``profile`` and ``accel_fraction`` are
        ``hyperarm._core.RESAMPLE_DEFAULTS``):
        (t (s,), theta (s, N, 2), theta_dot (s, N, 2))."""
        return results.resample(self, rate, profile, accel_fraction)

    def motion(self, rate: Optional[float] = None, **options: Any):
        """The motion a controller runs through these nodes: one continuous
        trajectory from the start pose, C2 in the active angles, within the
        limits given (``max_joint_speed``, ``max_joint_accel``,
        ``max_cable_speed``, ``max_motor_speed``, ``max_motor_accel``, or
        ``limits={...}``), timed by ``node_time`` (default this run's) or
        ``timing="optimal"``, checked on the full chain at ``rate`` Hz
        (default 1000) against the continuous task path: a
        :class:`~hyperarm.motion.Motion` (docs/motion.md). Unlike
        :meth:`resample`, which interpolates the node angles per node and
        stops (quintic) or kinks (linear) at every node."""
        from . import motion

        return motion.plan(self, rate, **options)

    def summary(self) -> dict[str, Any]:
        """Settings and figures of the run (JSON-friendly, SI units)."""
        return results.summary(self)

    def to_csv(self, folder, cables: bool = True, force: bool = False) -> list[str]:
        """Writes trajectory.csv, joints.csv (and cables.csv) and summary.json
        as the whole content of ``folder``; returns the file names. The rules
        of :meth:`write` apply."""
        from . import outputs  # imported when used: it brings the pictures

        cables = _check.boolean("cables", cables)
        force = _check.boolean("force", force)
        return outputs.write_outputs(self, folder, plots=False, cables=cables, force=force)

    def plot(self, folder, force: bool = False) -> list[str]:
        """Writes errors.png, configurations.png and cables.png into ``folder``,
        beside what it holds (a picture that hyperarm did not write is
        replaced only with ``force=True``); returns the file names."""
        from . import outputs

        force = _check.boolean("force", force)
        return outputs.write_plots(self, folder, force=force)

    def write(self, folder, plots: bool = True, force: bool = False) -> list[str]:
        """Writes every output of ``hyperarm track`` as the whole content of
        ``folder`` (it then holds this run only, complete, or the previous one
        if writing fails or is interrupted); returns the file names. A folder
        holding files hyperarm did not write is refused unless ``force=True``,
        which writes beside them and never replaces one (:func:`write_outputs`)."""
        from . import outputs

        plots = _check.boolean("plots", plots)
        force = _check.boolean("force", force)
        return outputs.write_outputs(self, folder, plots=plots, cables=True, force=force)


def track(
    arm: Optional[Arm] = None,
    path: Optional[Path] = None,
    *,
    objectives: Optional[dict[str, Any]] = None,
    obstacles: Optional[list[dict[str, Any]]] = None,
    avoidance: Optional[dict[str, Any]] = None,
    **options: Any,
) -> TrackResult:
    """Tracks ``path`` with ``arm`` by resolved rates (eqs. 13-19) in the Rust core.

    Defaults (:data:`DEFAULTS`) are the paper scenario: the paper's arm and arc
    with a_t = +x, active-joint coordinates with the chain-rule Jacobian,
    damped least squares (lambda = 1e-4), the exact joint limits of eq. 28,
    K_p = 100 1/s, dt = 1 ms, 0.1 s per node, after an approach from the
    straight arm. Options:

    - ``coordinates``: ``"joint"`` (theta) or ``"equivalent"`` (the paper's beta, alpha)
    - ``task``: ``"pointing"`` (position + direction, 5 rows) or ``"full"`` (6 rows, eq. 17)
    - ``solver``: ``"dls"`` (``damping`` lambda), ``"pinv"`` (eq. 18), ``"adaptive"``
      (``max_damping``, ``threshold``)
    - ``limits``: ``"exact"`` (eq. 28 on the real joints) or ``"eq29"`` (the paper's box)
    - ``gain`` (or ``gain_position``, ``gain_direction``) K_p in 1/s; ``dt`` (s);
      ``node_time`` (s per node); ``stop_at_tolerance``
    - ``tol_pos`` (m), ``tol_dir`` (rad): when a node counts as reached (full chain)
    - ``start``: start pose theta (N, 2), default the straight arm
    - ``approach_gain``, ``approach_dt``, ``approach_max_iterations``,
      ``approach_damping``, ``approach_restarts``: the approach to the first node
    - ``release_saturated``: take joints at their limits out of the solve (default True)
    - ``time_limit``: wall-clock budget of the run in s, approach included
      (default None: no limit; ``hyperarm track`` uses 600 s); a run over it
      raises :class:`~hyperarm.TimeLimitError`

    Beyond the paper (docs/redundancy.md; joint coordinates only):

    - ``objectives``: weights (>= 0) of secondary objectives optimised in the
      null space of the task, ``{"joint_limits": w, "posture": w,
      "posture_theta": theta (N, 2), "manipulability": w, "motion": w,
      "tensions": w}``; ``"tensions"`` keeps the cable tensions below
      ``"max_tension"`` (N, required with it), with ``"min_tension"`` (N)
      and ``"payload"`` as in :meth:`Arm.cable_tensions`
      (docs/statics.md#tension-limits-in-tracking)
    - ``obstacles``: a list of ``{"shape": "sphere", "center", "radius"}``,
      ``{"shape": "capsule", "a", "b", "radius"}``, ``{"shape": "box", "min",
      "max"}`` (m); the links are kept ``avoidance["clearance"]`` away
    - ``avoidance``: ``link_radius``, ``clearance``, ``margin`` (m),
      ``activation`` (m), ``gain`` (1/s)

    Bad options raise :class:`~hyperarm.InvalidParameterError` naming the
    option, the value and the rule (a gain must be < 2 / dt: the Euler step
    diverges beyond). A node that is missed is not an exception: it is listed
    in ``result.failures`` and ``result.ok`` is False.
    """
    arm = Arm.paper() if arm is None else arm
    path = paper_arc() if path is None else path
    _check_arm(arm)
    if not isinstance(path, Path):
        raise InvalidParameterError(
            f"path must be a hyperarm.paths.Path (arc, line, waypoints), got {type(path).__name__}"
        )
    merged = _merged_options(options)
    obstacles = _checked_redundancy(objectives, obstacles, avoidance)
    t0 = time.perf_counter()
    r = _core.track(
        arm,
        path.positions,
        path.directions,
        merged,
        objectives or None,
        obstacles or None,
        avoidance or None,
    )
    run_time = time.perf_counter() - t0
    record = {k: v for k, v in merged.items() if k != "start"}
    if "start" in options and options["start"] is not None:
        record["start"] = np.asarray(options["start"], dtype=float).tolist()
    return _result_from_core(r, arm, path, record, run_time, objectives, obstacles, avoidance)


def _result_from_core(
    r: dict[str, Any],
    arm: Arm,
    path: Path,
    record: dict[str, Any],
    run_time: float,
    objectives: Optional[dict[str, Any]],
    obstacles: list[dict[str, Any]],
    avoidance: Optional[dict[str, Any]],
) -> TrackResult:
    """The :class:`TrackResult` of the dict ``_core.track`` returns (``record``: the
    options as run; ``run_time`` in s)."""
    fields = {k: v for k, v in r.items() if k != "failures"}
    return TrackResult(
        arm=arm,
        path=path,
        options=record,
        **fields,
        failures=[Failure(**f) for f in r["failures"]],
        run_time=run_time,
        extra={"obstacles": jsonable(obstacles)} if obstacles else {},
        objective_weights=dict(objectives or {}),
        obstacles=obstacles,
        avoidance={**AVOIDANCE_DEFAULTS, **(avoidance or {})} if obstacles else {},
    )


def _check_arm(arm: Any) -> None:
    if not isinstance(arm, _core.Arm):
        raise InvalidParameterError(
            f"arm must be a hyperarm.Arm, got {_check.shown(arm)} ({type(arm).__name__})"
        )


def _merged_options(options: dict[str, Any]) -> dict[str, Any]:
    """The options of :func:`track` over :data:`DEFAULTS`; an unknown one is an error."""
    unknown = sorted(set(options) - set(_core.TRACK_OPTIONS))
    if unknown:
        raise InvalidParameterError(
            f"{unknown[0]} is not a tracking option; expected one of {sorted(_core.TRACK_OPTIONS)}"
        )
    merged = {**DEFAULTS, **{k: v for k, v in options.items() if v is not None}}
    if merged.get("solver") != "adaptive":
        merged.pop("max_damping", None)
        merged.pop("threshold", None)
    return merged


def _checked_redundancy(objectives: Any, obstacles: Any, avoidance: Any) -> list[Any]:
    """Checks the container types of :func:`track`'s ``objectives``,
    ``obstacles`` and ``avoidance``; returns the obstacles as a list of dicts."""
    if obstacles is not None and not isinstance(obstacles, (list, tuple)):
        raise InvalidParameterError(f"obstacles must be a list of dicts, got {obstacles!r}")
    if objectives is not None and not isinstance(objectives, dict):
        raise InvalidParameterError(f"objectives must be a dict, got {objectives!r}")
    if avoidance is not None and not isinstance(avoidance, dict):
        raise InvalidParameterError(f"avoidance must be a dict, got {avoidance!r}")
    return [dict(o) if isinstance(o, dict) else o for o in obstacles] if obstacles else []


class Tracker(_core.Tracker):
    """The resolved-rate loop of :func:`track` one step at a time, for control
    loops written in Python: each :meth:`step` runs in the Rust core, with
    buffers kept from step to step (its time from Python:
    docs/performance.md#from-python-one-configuration-one-step).

    ``Tracker(arm=None, *, objectives=None, obstacles=None, avoidance=None,
    **options)`` takes the options of :func:`track` (default the paper's:
    active-joint coordinates, the pointing task, damped least squares with
    lambda = 1e-4, the exact joint limits, K_p = 100 1/s, dt = 1 ms) and its
    secondary objectives and obstacles (``node_time``, ``stop_at_tolerance``
    and ``time_limit`` are :func:`track`'s schedule: the loop's caller
    decides when to step). A state ``x`` (2N,) is in the
    solver's ``coordinates``: theta flattened for ``"joint"``, q = [beta_1,
    alpha_1, ...] for ``"equivalent"`` (rad); :meth:`theta` and :meth:`q`
    convert it.

    - ``initial_state()``: the option ``start`` (default the straight arm)
    - ``approach(x, position, direction)``: the approach of :func:`track`
      (without its restarts from other poses), returns ``(x, steps, converged)``
    - ``step(x, position, direction)``: one Euler step of eq. 19 towards the
      target (m, a direction normalised), returns the next state;
      ``last_errors`` holds ``(position error m, direction error rad)`` at ``x``
    - ``measure(x, position, direction)``: those errors without a step
    - ``objectives_active``, ``set_motion_reference(x)``: :func:`track` turns
      the objectives off for the approach and on for the first half of each
      node's steps, and sets the motion reference at each node's start; a
      loop with the same schedule gives its node angles bit for bit

    >>> import hyperarm as ha
    >>> tr = ha.Tracker(ha.Arm.paper())
    >>> p, a = ha.paths.paper_arc().positions, ha.paths.paper_arc().directions
    >>> x, steps, ok = tr.approach(tr.initial_state(), p[0], a[0])
    >>> for _ in range(100):
    ...     x = tr.step(x, p[1], a[1])
    >>> bool(tr.measure(x, p[1], a[1])[0] < 1e-6), tr.theta(x).shape
    (True, (5, 2))
    """

    __slots__ = ()

    def __new__(
        cls,
        arm: Optional[Arm] = None,
        *,
        objectives: Optional[dict[str, Any]] = None,
        obstacles: Optional[list[dict[str, Any]]] = None,
        avoidance: Optional[dict[str, Any]] = None,
        **options: Any,
    ) -> Tracker:
        arm = Arm.paper() if arm is None else arm
        _check_arm(arm)
        merged = _merged_options(options)
        obstacles = _checked_redundancy(objectives, obstacles, avoidance)
        return super().__new__(
            cls, arm, merged, objectives or None, obstacles or None, avoidance or None
        )

    def __repr__(self) -> str:
        return f"Tracker({self.arm!r}, coordinates={self.coordinates!r}, dt={self.dt!r})"
