"""``hyperarm track``: the paper's simulation by default, any path on request.

With no arguments: the 5 x 6 arm (L = 0.1 m, +-15 deg) tracks the arc of
eq. 27 (101 nodes, 0.1 s per node, a_t = +x) and the outputs go to
``hyperarm-out/``. Options override a task file given with ``--config``,
which overrides the defaults.
"""

from __future__ import annotations

import argparse
import math
import re
import sys

import numpy as np

from .. import _core
from ..errors import (
    ConfigError,
    HyperarmError,
    JointLimitError,
    NotConvergedError,
    PlanningError,
    ShapeError,
    TimeLimitError,
    UnreachableError,
)
from ._arm_args import add_arm_options, apply_arm_options
from ._motion import (
    MOTION_FLAGS,
    PROFILES,
    _add_motion,
    _add_samples,
    _check_motion,
    _motion_files,
)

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


def _limit_value(text: str):
    """One number, or comma-separated numbers (one per joint or cable)."""
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a number or comma-separated numbers, got {text!r}"
        ) from None
    return values[0] if len(values) == 1 else values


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
        "--force",
        action="store_true",
        help="write into an existing folder that holds files hyperarm did not write "
        "(beside them: --force never replaces or deletes them)",
    )
    add_arm_options(p)
    _add_path_options(p)
    _add_solver_options(p)
    _add_output_options(p)
    p.set_defaults(func=run)


def _add_path_options(p) -> None:
    g = p.add_argument_group("path (default: the arc of eq. 27, a_t = +x)")
    g.add_argument("--path", choices=["paper-arc", "arc", "line", "waypoints"], default=None)
    g.add_argument("--centre", type=_xyz, metavar="X,Y,Z", help="arc centre O_c (m)")
    g.add_argument("--normal", type=_xyz, metavar="X,Y,Z", help="arc normal n_c")
    g.add_argument("--radius", type=_xyz, metavar="X,Y,Z", help="arc radius vector R_0 (m)")
    g.add_argument(
        "--eta-deg",
        type=_start_end,
        metavar="START,END",
        help="central angle range (deg, default 0,90)",
    )
    g.add_argument("--start", type=_xyz, metavar="X,Y,Z", help="line start (m)")
    g.add_argument("--end", type=_xyz, metavar="X,Y,Z", help="line end (m)")
    g.add_argument("--waypoints", metavar="CSV", help="waypoint file: x,y,z[,ax,ay,az] (m)")
    g.add_argument(
        "--nodes", type=int, help="number of nodes, ends included (default 101, 21 for a line)"
    )
    g.add_argument(
        "--direction",
        metavar="tangent|X,Y,Z",
        help="target direction a_t: the path tangent or a fixed vector (default: +x for the "
        "paper's arc, the tangent for the other paths)",
    )
    g.add_argument(
        "--allow-unreachable",
        action="store_true",
        default=None,
        help="track a path with nodes the arm cannot reach (checked by inverse kinematics "
        "before the run; refused without this flag or allow_unreachable = true in [path])",
    )


def _add_solver_options(p) -> None:
    d = _solver_defaults()
    s = p.add_argument_group("solver (default: the paper scenario, see docs/tracking.md)")
    s.add_argument(
        "--coordinates",
        choices=_core.TRACK_CHOICES["coordinates"],
        help="what the solver integrates: 'joint', the real active angles theta with the "
        "chain-rule Jacobian, or 'equivalent', the paper's (beta, alpha) of eq. 13 "
        f"(default {d['coordinates']})",
    )
    s.add_argument(
        "--task",
        choices=_core.TRACK_CHOICES["task"],
        dest="task_rows",
        help="the task rows: 'pointing', the end position and its z axis (5 rows), or "
        f"'full', eq. 17 (6 rows) (default {d['task']})",
    )
    s.add_argument(
        "--solver",
        choices=_core.TRACK_CHOICES["solver"],
        help="how the rates are solved: 'dls', damped least squares (--damping); 'pinv', "
        "the pseudo-inverse of eq. 18; 'adaptive', damping raised near singularities "
        f"(default {d['solver']})",
    )
    s.add_argument("--damping", type=float, help=f"DLS damping lambda (default {d['damping']:g})")
    s.add_argument("--gain", type=float, help=f"K_p (1/s, default {d['gain']:g})")
    s.add_argument("--dt", type=float, help=f"Euler step (s, default {d['dt']:g})")
    s.add_argument("--node-time", type=float, help=f"time per node (s, default {d['node_time']:g})")
    s.add_argument(
        "--stop-at-tolerance",
        action="store_true",
        default=None,
        help="stop a node's steps once within tolerance (default: every node runs "
        "node-time / dt steps)",
    )
    s.add_argument(
        "--tol-pos",
        type=float,
        help=f"position tolerance, on the full chain (m, default {d['tol_pos']:g})",
    )
    s.add_argument(
        "--tol-dir-deg",
        type=float,
        help=f"direction tolerance (deg, default {math.degrees(d['tol_dir']):g})",
    )
    s.add_argument(
        "--limits",
        choices=_core.TRACK_CHOICES["limits"],
        help="exact per-axis limits (eq. 28) or the paper's (beta, alpha) box (eq. 29) "
        f"(default {d['limits']})",
    )
    s.add_argument(
        "--start-pose",
        metavar="T11,T12,...",
        help="start active angles theta_1_1,theta_1_2,...,theta_N_2 (rad, default the "
        "straight arm)",
    )
    s.add_argument(
        "--time-limit",
        type=float,
        metavar="SECONDS",
        help=f"wall-clock budget of the tracking, approach included (s, default "
        f"{DEFAULT_TIME_LIMIT:g}, or solver.time_limit of the task file); a run over it "
        "stops with exit code 3",
    )
    st = p.add_argument_group("statics (tensions.csv; task file: [statics], docs/statics.md)")
    st.add_argument("--payload-mass", type=float, help="payload at the end (kg)")
    st.add_argument("--min-tension", type=float, help="pretension of every cable (N)")
    st.add_argument("--max-tension", type=float, help="largest tension of every cable (N)")


def _add_output_options(p) -> None:
    """The outputs group of ``hyperarm track``, with the motion of ``--rate``."""
    o = p.add_argument_group("outputs")
    o.add_argument(
        "--rate",
        type=float,
        help="also write the motion at this control rate (Hz): samples.csv, trajectory.json, "
        "motion.png (docs/motion.md)",
    )
    o.add_argument(
        "--profile",
        choices=list(PROFILES),
        help="the motion for --rate: smooth (default: from the start pose through every node "
        "without stopping, C2, on the path between the nodes, within the limits below), or "
        "the node angles resampled per node (linear, trapezoidal, quintic: stops at every node)",
    )
    o.add_argument(
        "--timing",
        choices=_core.MOTION_CHOICES["timing"],
        help="smooth profile: --node-time per node (default) or as fast as the limits allow",
    )
    o.add_argument(
        "--approach-time",
        type=float,
        metavar="S",
        help="smooth profile, fixed timing: the time from the start pose to node 0 (s; "
        "default: whole node times within the joint limits and "
        f"{_core.DEFAULT_APPROACH_SPEED:g} rad/s, docs/motion.md)",
    )
    o.add_argument(
        "--fail-on-limit",
        action="store_true",
        help="smooth profile, fixed timing: refuse a motion that breaks a --max-* limit, "
        "naming the time per node that would keep it (default: report it)",
    )
    o.add_argument(
        "--all-axes",
        action="store_true",
        help="trajectory.json with every axis of the full chain, not only the active joints",
    )
    for flag, unit in MOTION_FLAGS.items():
        o.add_argument(
            f"--max-{flag}",
            type=_limit_value,
            metavar="V[,V...]",
            help=f"smooth profile: largest {flag.replace('-', ' ')} ({unit}; one value, or one "
            "per active angle / per cable)",
        )
    o.add_argument("--no-plots", action="store_true", help="skip the PNG pictures")
    o.add_argument("--animate", action="store_true", help="also write arm.gif")
    o.add_argument("--html", action="store_true", help="also write view.html")
    o.add_argument("--quiet", action="store_true", help="no table on the terminal")


def _solver_defaults() -> dict:
    """The core's defaults of the tracking options (for --help)."""
    from ..tracking import DEFAULTS

    return DEFAULTS


def _task_from_args(args):
    from .. import config

    task = config.load_task(args.config) if args.config else config.TaskFile(source="command line")
    apply_arm_options(args, task.arm, task.flags)
    _apply_path_options(args, task.path, task.flags)
    _apply_solver_options(args, task.solver, task.flags)
    _apply_output_options(args, task.output, task.flags)
    for key in ("payload_mass", "min_tension", "max_tension"):
        if getattr(args, key) is not None:
            task.extra.setdefault("statics", {})[key] = getattr(args, key)
    config._check_values(task)
    return task


def _apply_path_options(args, pth: dict, flags: dict) -> None:
    """The path options over the task file's [path] table (another kind replaces it);
    ``flags`` records the flag of each key set."""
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
    if args.path is not None:
        flags["path.kind"] = "--path"
    if args.waypoints:
        pth["file"] = args.waypoints
        flags["path.file"] = "--waypoints"
    if args.eta_deg:
        pth.pop("eta_start", None)
        pth.pop("eta_end", None)
        pth["eta_start_deg"], pth["eta_end_deg"] = args.eta_deg
        flags["path.eta_start_deg"] = flags["path.eta_end_deg"] = "--eta-deg"
    for k, v in cli_path.items():
        if v is not None:
            pth[k] = v
            flags[f"path.{k}"] = f"--{k}"
    if args.direction is not None:
        pth["direction"] = "tangent" if args.direction == "tangent" else _xyz(args.direction)
        flags["path.direction"] = "--direction"
    if args.allow_unreachable:
        pth["allow_unreachable"] = True
        flags["path.allow_unreachable"] = "--allow-unreachable"
    if _path_given(pth) and "kind" not in pth:
        pth["kind"] = "paper-arc"


def _path_given(pth: dict) -> bool:
    """Whether the [path] table describes a path (not only how to check it)."""
    return any(k != "allow_unreachable" for k in pth)


def _apply_solver_options(args, s: dict, flags: dict) -> None:
    """The solver options over the task file's [solver] table; ``flags`` records
    the flag of each key set."""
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
            flag = "--task" if cli == "task_rows" else "--" + cli.replace("_", "-")
            flags[f"solver.{key}"] = flag
            if key == "tol_dir_deg":
                s.pop("tol_dir", None)
    s.setdefault("time_limit", DEFAULT_TIME_LIMIT)
    if args.start_pose:
        try:
            s["start"] = [float(x) for x in args.start_pose.split(",")]  # (2N,): _start_pose
        except ValueError as e:
            raise ShapeError(
                f"--start-pose: expected 2N comma-separated angles (rad), got {args.start_pose!r}"
            ) from e
        flags["solver.start"] = "--start-pose"


def _apply_output_options(args, out: dict, flags: dict) -> None:
    """The output options over the task file's [output] table; ``flags`` records
    the flag of each key set."""
    pairs = [("out", "dir"), ("rate", "rate"), ("profile", "profile"), ("timing", "timing")]
    pairs += [(f"max_{f.replace('-', '_')}",) * 2 for f in MOTION_FLAGS]
    pairs += [("approach_time", "approach_time")]
    if args.fail_on_limit:
        out["fail_on_limit"] = True
        flags["output.fail_on_limit"] = "--fail-on-limit"
    for cli, key in pairs:
        v = getattr(args, cli)
        if v is not None:
            out[key] = v
            flags[f"output.{key}"] = f"--{cli.replace('_', '-')}"
    if args.no_plots:
        out["plots"] = False
    if args.all_axes:
        out["all_axes"] = True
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
    worst = {}  # the nodes of the largest errors are always shown, and marked
    for name, err in (
        ("largest position error", result.pos_err),
        ("largest direction error", result.dir_err),
    ):
        if k and np.any(np.isfinite(err)):
            i = int(np.nanargmax(err))
            worst[i] = f"{worst[i]}, {name}" if i in worst else name
    for i in sorted(set(range(0, k, every)) | {k - 1} | set(worst)):
        mark = f"  <- {worst[i]}" if i in worst else ""
        lines.append(
            f"{i:>5} {result.t[i]:>7.2f} {result.pos_err[i] * 1e3:>13.3e} "
            f"{math.degrees(result.dir_err[i]):>14.3e} {result.iterations[i]:>6d} "
            f"{math.degrees(np.max(np.abs(result.theta[i]))):>18.3f}{mark}"
        )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from .. import config

    task = _task_from_args(args)
    arm = config.build_arm(task)
    path = config.build_path(task)
    options, redundancy = _checked_options(task, arm)
    _check_motion(task, arm, len(path), options)
    _refuse_paper_arc(task, arm)
    _check_reach(arm, path, bool(task.path.get("allow_unreachable", False)))
    out = task.output
    folder = out.get("dir", "hyperarm-out")
    from .._io import check_run

    check_run(folder, force=args.force, force_name="--force")  # before the run, not after
    if not args.quiet:
        print(
            f"hyperarm track: {arm!r}, {path.kind} path with {len(path)} nodes, "
            f"target direction: {path.direction_rule}"
        )
    from ..progress import progress

    with progress(len(path), "tracking") as bar:
        result = _track(task, arm, path, options, redundancy)
        bar.update(len(path))
    for hook in task.extra.get("_post_track", []):
        hook(result)
    if out.get("cables", True):
        _add_tensions(task, result)
    if out.get("rate"):
        profile = out.get("profile", PROFILES[0])
        if profile == "smooth":
            _add_motion(result, task, float(out["rate"]))
        else:
            _add_samples(result, float(out["rate"]), profile)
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


def _refuse_paper_arc(task, arm) -> None:
    """No path given and an arm that is not the paper's: the default path, the
    paper's arc, was made for the paper's arm; refuse it with a hint."""
    if _path_given(task.path) or _is_paper_arm(arm):
        return
    raise UnreachableError(
        f"no path given: the default path is the paper's arc, made for the paper's "
        f"5 x 6 arm, and this arm ({arm!r}) is another; give a path "
        f"(--path line --start X,Y,Z --end X,Y,Z, --path arc ..., --waypoints FILE, or a "
        f"[path] table in the task file); `hyperarm workspace` shows what the arm reaches "
        f"and `hyperarm ik --position X,Y,Z` checks one target"
    )


def _check_reach(arm, path, allow: bool) -> None:
    """Solves every node by global inverse kinematics (docs/reach.md) before
    the run. A node the arm cannot reach (beyond its reach, outside its
    joint-limited workspace, or not with the node's direction) refuses the
    run, naming the first one and why, unless ``allow``: then the nodes are
    named on stderr and the run goes ahead (its outputs record the failures)."""
    from ..reach import ik_many

    r = ik_many(arm, path.positions, path.directions)
    final = ("beyond_reach", "outside_workspace", "direction_unreachable")
    bad = [i for i, why in enumerate(r.reason) if why is not None and why["kind"] in final]
    if not bad:
        return
    if not allow:
        i = bad[0]
        x, y, z = path.positions[i]
        more = bad[1:]
        rest = (
            f"; {len(more)} more of {len(path)} nodes unreachable "
            f"(nodes {', '.join(map(str, more[:8]))}{', ...' if len(more) > 8 else ''})"
            if more
            else ""
        )
        raise UnreachableError(
            f"node {i} ({x:.4g}, {y:.4g}, {z:.4g}) m cannot be reached: "
            f"{r.reason[i]['message']}{rest}; nothing tracked "
            f"(--allow-unreachable, or allow_unreachable = true in [path], tracks it anyway)"
        )
    print(
        f"hyperarm: warning: {len(bad)} of {len(path)} nodes cannot be reached "
        f"(checked by inverse kinematics before tracking):",
        file=sys.stderr,
    )
    for i in bad[:10]:
        print(f"hyperarm:   node {i}: {r.reason[i]['message']}", file=sys.stderr)
    if len(bad) > 10:
        print(f"hyperarm:   ... and {len(bad) - 10} more", file=sys.stderr)


def _start_pose(task, arm) -> None:
    """``--start-pose`` (2N angles, rad) as the (N, 2) start of the task's solver."""
    if task.flags.get("solver.start") != "--start-pose":
        return
    flat, n = task.solver["start"], arm.segments
    if len(flat) != 2 * n:
        raise ShapeError(
            f"--start-pose: expected {2 * n} comma-separated angles (rad), theta_1_1,"
            f"theta_1_2,...,theta_{n}_2 for the {n} segments of the arm, got {len(flat)}"
        )
    task.solver["start"] = np.array(flat).reshape(n, 2)


def _checked_options(task, arm):
    """The :func:`hyperarm.track` options and the redundancy arguments of the task,
    checked (by making a :class:`~hyperarm.Tracker` with them) before the run
    starts; errors name the flag or the task file's key."""
    from .. import config
    from ..tracking import Tracker

    _start_pose(task, arm)
    options = config.solver_options(task)
    redundancy = config.redundancy_options(task)
    try:
        Tracker(arm, **redundancy, **options)
    except HyperarmError as e:
        raise _in_user_terms(task, arm, e, redundancy) from e
    return options, redundancy


#: The solver keys of a task whose :func:`hyperarm.track` keyword differs
#: (not tol_dir_deg: an error about tol_dir gives its value in rad, which
#: must not be shown as the degrees typed).
_TRACK_KEYWORD = {"method": "solver"}


def _in_user_terms(task, arm, e: HyperarmError, redundancy: dict) -> HyperarmError:
    """``e``, an error of :func:`hyperarm.track` about an option, naming the
    flag or the task file's key that set it."""
    msg = str(e).splitlines()[0] if str(e) else ""
    m = re.match(r"start\[(\d+)\]\[(\d+)\]", msg)
    if m and task.flags.get("solver.start") == "--start-pose":
        i, k = int(m[1]), int(m[2])
        text = f"--start-pose angle {2 * i + k + 1} (theta_{i + 1}_{k + 1}){msg[m.end() :]}"
        if isinstance(e, JointLimitError) and i < arm.segments and k < 2:
            lo, hi = np.degrees(arm.joint_limits[i, k])
            text += f" = [{lo:g}, {hi:g}] deg"
        return type(e)(text)
    keys = {_TRACK_KEYWORD.get(k, k): k for k in task.solver if k != "approach"}
    keys.update({f"approach_{k}": f"approach.{k}" for k in task.solver.get("approach", {})})
    renamed = task.renamed("solver", e, keys)
    if renamed is not None:
        return renamed
    # not a solver option: a bad [objectives] / [[obstacle]] / [avoidance]
    # value the core found (e.g. a preferred posture of the wrong size)
    if redundancy and task.source != "command line":
        return ConfigError(f"{task.source}: {msg}")
    return e


def _track(task, arm, path, options: dict, redundancy: dict):
    """:func:`hyperarm.track` with the task's checked options; errors name what to change."""
    from ..tracking import track

    try:
        return track(arm, path, **redundancy, **options)
    except TimeLimitError as e:
        raise TimeLimitError(f"{e} (raise --time-limit or solver.time_limit)") from e
    except HyperarmError as e:
        if isinstance(e, PlanningError):
            raise
        raise _in_user_terms(task, arm, e, redundancy) from e


def _add_tensions(task, result) -> None:
    """The tensions along the nodes with the task's ``[statics]`` table, kept in
    ``result.extra["tensions"]``; a bad value names the task file."""
    from ..statics import tensions_along

    try:
        along = tensions_along(result.arm, result.theta, task.extra.get("statics"))
    except HyperarmError as e:
        raise ConfigError(f"{task.source}: statics: {e}") from e
    result.extra["_tensions"] = along
    held = [i for i, f in enumerate(along["feasible"]) if f]
    result.extra["tensions"] = {
        "nodes_held": len(held),
        "max_tension": float(np.nanmax(along["tensions"][held])) if held else None,
        "not_held": [
            {"node": i, **{k: s[k] for k in ("segment", "cable", "bound", "required", "limit")}}
            for i, s in enumerate(along["shortfalls"])
            if s is not None
        ],
    }


def _extra_files(result, out: dict) -> list:
    """The viewer and the animation, when the task asks for them: (name, writer) pairs."""
    arm, targets = result.arm, result.path.positions
    obstacles = result.extra.get("obstacles")
    extra = _motion_files(result, out.get("plots", True), out.get("all_axes", False))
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


def _tension_files(result, plots: bool) -> list:
    """tensions.csv (and tensions.png): the cable tensions and motor torques that
    hold the arm at every node, with the task's ``[statics]`` table."""
    from .._io import write_text_atomic
    from ..results import UNITS, csv_text
    from ..statics import tensions_along, tensions_table

    along = result.extra.get("_tensions")
    if along is None:
        along = tensions_along(result.arm, result.theta)
    files = [
        (
            "tensions.csv",
            lambda p: write_text_atomic(
                p, csv_text(*tensions_table(result.t, along), units=UNITS["tensions.csv"])
            ),
        )
    ]
    if plots:
        from ..viz.plots import plot_cables

        files.append(
            (
                "tensions.png",
                lambda p: plot_cables(
                    result.t,
                    along["tensions"],
                    p,
                    title="Cable tensions that hold the arm at each node",
                    scale=1.0,
                    unit="N",
                ),
            )
        )
    return files


def _write(result, folder: str, out: dict, force: bool) -> list[str]:
    """Writes every output into ``folder`` with a progress bar; returns the file names."""
    from ..outputs import write_outputs
    from ..progress import progress

    extra = _extra_files(result, out)
    plots = out.get("plots", True)
    if out.get("cables", True):
        extra += _tension_files(result, plots)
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
            force_name="--force",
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
    along = result.extra.get("_tensions")
    if along is not None:
        from ..statics import shortfall_lines

        held = sum(along["feasible"])
        top = float(np.nanmax(along["tensions"])) if held else float("nan")
        print(f"cable tensions: {held} of {len(along['feasible'])} nodes held, largest {top:.4g} N")
        for line in shortfall_lines(along):
            print(f"  not held: {line}")
    print(f"wrote {', '.join(names)} to {folder}/")
