"""``hyperarm track``: the paper's simulation by default, any path on request.

With no arguments: the 5 x 6 arm (L = 0.1 m, +-15 deg) tracks the arc of
eq. 27 (101 nodes, 0.1 s per node, a_t = +x) and the outputs go to
``hyperarm-out/``. Options override a task file given with ``--config``,
which overrides the defaults.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from .. import _core
from ..errors import (
    ConfigError,
    HyperarmError,
    NotConvergedError,
    PlanningError,
    ShapeError,
    TimeLimitError,
    UnreachableError,
)
from ._arm_args import add_arm_options, apply_arm_options

#: Wall-clock budget of ``hyperarm track`` (s) unless ``--time-limit`` or the
#: task file's ``solver.time_limit`` says otherwise.
DEFAULT_TIME_LIMIT = 600.0


def _floats(text: str, n: int, what: str) -> list[float]:
    """``text`` as ``n`` comma-separated numbers; ``what`` names them in errors."""
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what} numbers, got {text!r}") from None
    if len(v) != n:
        raise argparse.ArgumentTypeError(
            f"expected {n} comma-separated numbers ({what}), got {text!r}"
        )
    return v


def _xyz(text: str) -> list[float]:
    return _floats(text, 3, "x,y,z")


def _start_end(text: str) -> list[float]:
    return _floats(text, 2, "START,END")


def register(sub) -> None:
    p = sub.add_parser(
        "track",
        help="track a path (default: the paper's simulation) and write the outputs",
        description="Resolved-rate tracking by kinematic equivalence (eqs. 13-19), checked on "
        "the full chain. With no options it runs the paper's simulation (section V).",
    )
    p.add_argument("--config", metavar="TOML", help="task file (see examples/)")
    p.add_argument("--out", metavar="DIR", help="output folder (default hyperarm-out)")
    p.add_argument(
        "--force", action="store_true", help="write into an existing folder that holds other files"
    )
    add_arm_options(p)
    g = p.add_argument_group("path (default: the arc of eq. 27, a_t = +x)")
    g.add_argument("--path", choices=["paper-arc", "arc", "line", "waypoints"], default=None)
    g.add_argument("--centre", type=_xyz, metavar="X,Y,Z", help="arc centre O_c (m)")
    g.add_argument("--normal", type=_xyz, metavar="X,Y,Z", help="arc normal n_c")
    g.add_argument("--radius", type=_xyz, metavar="X,Y,Z", help="arc radius vector R_0 (m)")
    g.add_argument(
        "--eta-deg", type=_start_end, metavar="START,END", help="central angle range (deg)"
    )
    g.add_argument("--start", type=_xyz, metavar="X,Y,Z", help="line start (m)")
    g.add_argument("--end", type=_xyz, metavar="X,Y,Z", help="line end (m)")
    g.add_argument("--waypoints", metavar="CSV", help="waypoint file: x,y,z[,ax,ay,az] (m)")
    g.add_argument("--nodes", type=int, help="number of nodes (paper: 101)")
    g.add_argument(
        "--direction",
        metavar="tangent|X,Y,Z",
        help="target direction a_t: the path tangent or a fixed vector",
    )
    s = p.add_argument_group("solver (default: the paper scenario, see docs/tracking.md)")
    s.add_argument("--coordinates", choices=_core.TRACK_CHOICES["coordinates"])
    s.add_argument("--task", choices=_core.TRACK_CHOICES["task"], dest="task_rows")
    s.add_argument("--solver", choices=_core.TRACK_CHOICES["solver"])
    s.add_argument("--damping", type=float, help="DLS damping lambda")
    s.add_argument("--gain", type=float, help="K_p (1/s)")
    s.add_argument("--dt", type=float, help="Euler step (s)")
    s.add_argument("--node-time", type=float, help="time per node (s, paper: 0.1)")
    s.add_argument(
        "--stop-at-tolerance",
        action="store_true",
        default=None,
        help="stop a node's steps once within tolerance",
    )
    s.add_argument("--tol-pos", type=float, help="position tolerance (m)")
    s.add_argument("--tol-dir-deg", type=float, help="direction tolerance (deg)")
    s.add_argument(
        "--limits",
        choices=_core.TRACK_CHOICES["limits"],
        help="exact per-axis limits (eq. 28) or the paper's (beta, alpha) box (eq. 29)",
    )
    s.add_argument("--start-pose", metavar="T11,T12,...", help="start active angles (rad)")
    s.add_argument(
        "--time-limit",
        type=float,
        metavar="SECONDS",
        help=f"wall-clock budget of the tracking, approach included (s, default "
        f"{DEFAULT_TIME_LIMIT:g}, or solver.time_limit of the task file); a run over it "
        "stops with exit code 3",
    )
    o = p.add_argument_group("outputs")
    o.add_argument("--rate", type=float, help="also write samples.csv at this rate (Hz)")
    o.add_argument(
        "--profile",
        choices=["linear", "trapezoidal", "quintic"],
        help="time scaling between nodes for --rate (default quintic)",
    )
    o.add_argument("--no-plots", action="store_true", help="skip the PNG pictures")
    o.add_argument("--animate", action="store_true", help="also write arm.gif")
    o.add_argument("--html", action="store_true", help="also write view.html")
    o.add_argument("--quiet", action="store_true", help="no table on the terminal")
    p.set_defaults(func=run)


def _task_from_args(args):
    from .. import config

    task = config.load_task(args.config) if args.config else config.TaskFile(source="command line")
    apply_arm_options(args, task.arm)
    _apply_path_options(args, task.path)
    typed = _apply_solver_options(args, task.solver)
    _apply_output_options(args, task.output)
    config._check_values(task)
    return task, frozenset(typed)


def _apply_path_options(args, pth: dict) -> None:
    """The path options over the task file's [path] table (another kind replaces it)."""
    cli_path = {
        "centre": args.centre,
        "normal": args.normal,
        "radius": args.radius,
        "start": args.start,
        "end": args.end,
        "nodes": args.nodes,
    }
    if args.path is not None and args.path != pth.get("kind"):
        pth.clear()
        pth["kind"] = args.path
    elif args.waypoints and pth.get("kind") != "waypoints":
        pth.clear()
        pth["kind"] = "waypoints"
    if args.waypoints:
        pth["file"] = args.waypoints
    if args.eta_deg:
        pth.pop("eta_start", None)
        pth.pop("eta_end", None)
        pth["eta_start_deg"], pth["eta_end_deg"] = args.eta_deg
    for k, v in cli_path.items():
        if v is not None:
            pth[k] = v
    if args.direction is not None:
        pth["direction"] = "tangent" if args.direction == "tangent" else _xyz(args.direction)
    if pth and "kind" not in pth:
        pth["kind"] = "paper-arc"


def _apply_solver_options(args, s: dict) -> set:
    """The solver options over the task file's [solver] table; the
    :func:`~hyperarm.track` options the command line gave."""
    typed = set()
    for cli, key in (
        ("coordinates", "coordinates"),
        ("task_rows", "task"),
        ("solver", "method"),
        ("damping", "damping"),
        ("gain", "gain"),
        ("dt", "dt"),
        ("node_time", "node_time"),
        ("stop_at_tolerance", "stop_at_tolerance"),
        ("tol_pos", "tol_pos"),
        ("tol_dir_deg", "tol_dir_deg"),
        ("limits", "limits"),
        ("time_limit", "time_limit"),
    ):
        v = getattr(args, cli)
        if v is not None:
            s[key] = v
            typed.add("solver" if key == "method" else key)
            if key == "tol_dir_deg":
                s.pop("tol_dir", None)
    s.setdefault("time_limit", DEFAULT_TIME_LIMIT)
    if args.start_pose:
        try:
            s["start"] = np.array([float(x) for x in args.start_pose.split(",")]).reshape(-1, 2)
        except ValueError as e:
            raise ShapeError(
                f"--start-pose: expected 2N comma-separated angles (rad), got {args.start_pose!r}"
            ) from e
        typed.add("start")
    return typed


def _apply_output_options(args, out: dict) -> None:
    """The output options over the task file's [output] table."""
    for cli, key in (("out", "dir"), ("rate", "rate"), ("profile", "profile")):
        v = getattr(args, cli)
        if v is not None:
            out[key] = v
    if args.no_plots:
        out["plots"] = False
    if args.animate:
        out["animate"] = True
    if args.html:
        out["html"] = True


def _table(result, every: int) -> str:
    lines = [
        f"{'node':>5} {'t (s)':>7} {'pos err (mm)':>13} {'dir err (deg)':>14} {'steps':>6} "
        f"{'max |theta| (deg)':>18}"
    ]
    k = len(result.pos_err)
    for i in sorted(set(range(0, k, every)) | {k - 1}):
        lines.append(
            f"{i:>5} {result.t[i]:>7.2f} {result.pos_err[i] * 1e3:>13.3e} "
            f"{math.degrees(result.dir_err[i]):>14.3e} {result.iterations[i]:>6d} "
            f"{math.degrees(np.max(np.abs(result.theta[i]))):>18.3f}"
        )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from .. import config

    task, typed = _task_from_args(args)
    arm = config.build_arm(task)
    _refuse_paper_arc(args, arm)
    path = config.build_path(task)
    _check_options(task, arm, typed)
    _check_reach(arm, path)
    out = task.output
    folder = out.get("dir", "hyperarm-out")
    if not args.quiet:
        print(
            f"hyperarm track: {arm!r}, {path.kind} path with {len(path)} nodes, "
            f"target direction: {path.direction_rule}"
        )
    result = _track(task, arm, path)
    for hook in task.extra.get("_post_track", []):
        hook(result)
    if out.get("rate"):
        _add_samples(result, float(out["rate"]), out.get("profile", "quintic"))
    names = _write(result, folder, out, force=args.force)
    if not args.quiet:
        _report(result, path, names, folder)
    if not result.ok:
        for f in result.failures[:10]:
            print(f"hyperarm: failed: {f}", file=sys.stderr)
        first = result.failures[0] if result.failures else None
        raise NotConvergedError(
            f"{len(result.failures)} of {len(path)} nodes failed; first: {first}"
            if first
            else "tracking failed"
        )
    return 0


def _is_paper_arm(arm) -> bool:
    from ..arm import Arm

    paper = Arm.paper()
    return (
        arm.segments == paper.segments
        and list(arm.subsegments) == list(paper.subsegments)
        and np.array_equal(arm.link_lengths, paper.link_lengths)
        and np.array_equal(arm.joint_limits, paper.joint_limits)
        and np.array_equal(arm.base, paper.base)
    )


def _refuse_paper_arc(args, arm) -> None:
    """No path given and an arm that is not the paper's: the default path, the
    paper's arc, was made for the paper's arm; refuse it with a hint."""
    from .. import config

    given = args.path is not None or bool(args.waypoints)
    if not given and args.config:
        given = bool(config.load_task(args.config).path)
    if given or _is_paper_arm(arm):
        return
    raise UnreachableError(
        f"no path given: the default path is the paper's arc, made for the paper's "
        f"5 x 6 arm, and this arm ({arm!r}) is another; give a path "
        f"(--path line --start X,Y,Z --end X,Y,Z, --path arc ..., --waypoints FILE, or a "
        f"[path] table in the task file); `hyperarm workspace` shows what the arm reaches "
        f"and `hyperarm ik --position X,Y,Z` checks one target"
    )


def _check_reach(arm, path) -> None:
    """Solves every node by global inverse kinematics (docs/reach.md) before
    the run and names, on stderr, the nodes the arm cannot reach (beyond its
    reach, outside its joint-limited workspace, or not with the node's
    direction) with the reason; the run then goes ahead (its outputs record
    the failures)."""
    from ..reach import ik_many

    r = ik_many(arm, path.positions, path.directions)
    final = ("beyond_reach", "outside_workspace", "direction_unreachable")
    bad = [i for i, why in enumerate(r.reason) if why is not None and why["kind"] in final]
    if not bad:
        return
    print(
        f"hyperarm: warning: {len(bad)} of {len(path)} nodes cannot be reached "
        f"(checked by inverse kinematics before tracking):",
        file=sys.stderr,
    )
    for i in bad[:10]:
        print(f"hyperarm:   node {i}: {r.reason[i]['message']}", file=sys.stderr)
    if len(bad) > 10:
        print(f"hyperarm:   ... and {len(bad) - 10} more", file=sys.stderr)


def _check_options(task, arm, typed: frozenset) -> None:
    """The core's checks of the [solver] options and the redundancy tables
    against ``arm``, before anything runs; errors name the task-file key, or
    the flag for what the command line gave."""
    from .. import config
    from ..tracking import Tracker

    try:
        Tracker(arm, **config.redundancy_options(task), **config.solver_options(task))
    except HyperarmError as e:
        err = config.option_error(task, e, typed)
        if err is e and task.source != "command line" and not _named_option(e, typed):
            raise ConfigError(f"{task.source}: {e}") from e
        raise err from e


def _named_option(error: HyperarmError, typed: frozenset) -> bool:
    """Whether ``error`` names one of the options in ``typed``."""
    return any(str(error).startswith((t + " ", t + "[")) for t in typed)


def _track(task, arm, path):
    """:func:`hyperarm.track` with the task's options; errors name what to change."""
    from .. import config
    from ..tracking import track

    options = config.solver_options(task)
    redundancy = config.redundancy_options(task)
    try:
        return track(arm, path, **redundancy, **options)
    except TimeLimitError as e:
        raise TimeLimitError(f"{e} (raise --time-limit or solver.time_limit)") from e
    except HyperarmError as e:
        # a bad [objectives] / [[obstacle]] / [avoidance] value the core found
        # (e.g. a preferred posture of the wrong size): name the file
        if redundancy and not isinstance(e, PlanningError) and task.source != "command line":
            raise ConfigError(f"{task.source}: {e}") from e
        raise


def _add_samples(result, rate: float, profile: str) -> None:
    """Adds samples.csv (theta and theta_dot at ``rate`` Hz) to the result's tables."""
    t, th, td = result.resample(rate, profile)
    n = result.arm.segments
    cols = ["t"] + [f"theta_{i + 1}_{k + 1}" for i in range(n) for k in range(2)]
    cols += [f"theta_dot_{i + 1}_{k + 1}" for i in range(n) for k in range(2)]
    data = np.column_stack([t, th.reshape(len(t), -1), td.reshape(len(t), -1)])
    result.extra.setdefault("tables", {})["samples.csv"] = (cols, data)
    result.extra["samples"] = {"rate_hz": rate, "profile": profile, "count": len(t)}


def _extra_files(result, out: dict) -> list:
    """The viewer and the animation, when the task asks for them: (name, writer) pairs."""
    arm, targets = result.arm, result.path.positions
    obstacles = result.extra.get("obstacles")
    extra = []
    if out.get("html"):
        from ..viz.viewer import write_html

        extra.append(
            (
                "view.html",
                lambda p: write_html(
                    arm,
                    result.theta,
                    targets,
                    p,
                    title="hyperarm track",
                    obstacles=obstacles,
                    pos_err=result.pos_err,
                    dir_err=result.dir_err,
                    t=result.t,
                ),
            )
        )
    if out.get("animate"):
        from ..viz.animate import animate

        extra.append(
            (
                "arm.gif",
                lambda p: animate(
                    arm,
                    result.theta,
                    targets,
                    p,
                    obstacles=obstacles,
                    t=result.t,
                    pos_err=result.pos_err,
                ),
            )
        )
    return extra


def _write(result, folder: str, out: dict, force: bool) -> list[str]:
    """Writes every output into ``folder`` with a progress bar; returns the file names."""
    from ..outputs import write_outputs
    from ..progress import progress

    extra = _extra_files(result, out)
    plots = out.get("plots", True)
    n_files = 5 + (3 if plots else 0) + len(extra) + len(result.extra.get("tables", {}))
    with progress(n_files, "writing outputs") as bar:
        return write_outputs(
            result,
            folder,
            plots=plots,
            cables=out.get("cables", True),
            force=force,
            extra=extra,
            progress=bar,
        )


def _report(result, path, names: list[str], folder: str) -> None:
    """Prints the table of nodes and the figures of the run."""
    print(_table(result, max(1, len(path) // 10)))
    print(
        f"max position error {result.max_pos_err * 1e3:.3e} mm, max direction error "
        f"{math.degrees(result.max_dir_err):.3e} deg (full chain), approach "
        f"{result.approach_iterations} steps, {result.steps_per_node} steps per node, "
        f"every joint within limits: {result.all_within_limits}"
        + (
            f" (eq. 29 let a joint leave its limit at {result.limit_violations} nodes)"
            if result.limit_violations
            else ""
        )
    )
    if result.objectives_on:
        vals = ", ".join(f"{name} {float(np.mean(v)):.4g}" for name, v in result.objectives.items())
        print(f"secondary objectives (mean over the nodes): {vals}")
    if result.min_clearance is not None:
        i = int(np.argmin(result.min_clearance))
        print(
            f"minimum clearance {result.min_clearance[i] * 1e3:.3f} mm at node {i} "
            f"(link {result.clearance_link[i]}, obstacle {result.clearance_obstacle[i]}), "
            f"requested {result.avoidance.get('clearance', 0.0) * 1e3:.3f} mm"
        )
    print(f"wrote {', '.join(names)} to {folder}/")
