"""``hyperarm view``: write a self-contained interactive 3D HTML viewer of a trajectory."""

from __future__ import annotations

import argparse
import os
import pathlib
import sys
from typing import Optional

from ..errors import ConfigError
from ._arm_args import add_arm_options

DEFAULT_TRAJECTORY = "hyperarm-out"


def add_trajectory_options(p: argparse.ArgumentParser, out_default: str, out_help: str) -> None:
    """Adds --trajectory, --out, --obstacles and the arm options."""
    p.add_argument(
        "--trajectory",
        default=DEFAULT_TRAJECTORY,
        metavar="DIR_OR_CSV",
        help="trajectory.csv written by 'hyperarm track', or its folder "
        f"(default: {DEFAULT_TRAJECTORY}/)",
    )
    p.add_argument(
        "--out",
        default=None,
        metavar="FILE",
        help=f"{out_help} (default: {out_default} next to trajectory.csv)",
    )
    p.add_argument(
        "--obstacles",
        default=None,
        metavar="JSON",
        help="obstacles to draw: a JSON list of {'shape': 'sphere'|'capsule'|'box', ...} "
        "(default: those in summary.json, if any)",
    )
    p.add_argument(
        "--force", action="store_true", help="replace an existing --out that hyperarm did not write"
    )
    add_arm_options(p)


def _read_obstacles(path: str) -> list:
    from .._io import read_json

    p = pathlib.Path(path)
    data = read_json(p, "obstacles file")
    if isinstance(data, dict) and "obstacles" in data:
        data = data["obstacles"]
    if not isinstance(data, list):
        raise ConfigError(f"{p}: expected a JSON list of obstacles (or {{'obstacles': [...]}})")
    from ..viz.geometry import obstacle_lines

    try:
        obstacle_lines(data)
    except ConfigError as e:
        raise ConfigError(f"{p}: {e}") from e
    return data


def _summary_obstacles(summary: Optional[dict], where: pathlib.Path) -> Optional[list]:
    from ..viz.geometry import obstacle_lines

    if not isinstance(summary, dict):
        return None
    found = summary.get("obstacles")
    if found is None and isinstance(summary.get("settings"), dict):
        found = summary["settings"].get("obstacles")
    if not found:
        return None
    try:
        obstacle_lines(found)
    except (ConfigError, TypeError, ValueError) as e:
        print(f"hyperarm: warning: {where}: obstacles not drawn ({e})", file=sys.stderr)
        return None
    return found


def load(args: argparse.Namespace, out_name: str):
    """Reads the trajectory and builds the arm; returns (trajectory, arm, obstacles, out)."""
    from ..results import arm_from_summary, read_trajectory

    traj = read_trajectory(args.trajectory)
    summary_path = traj.path.parent / "summary.json"
    overrides = {
        k: getattr(args, k, None)
        for k in ("segments", "subsegments", "link_length", "joint_limit_deg")
    }
    arm = arm_from_summary(traj.summary, overrides, where=str(summary_path))
    if arm.segments != traj.segments:
        src = "summary.json and the options" if traj.summary else "the arm options"
        raise ConfigError(
            f"{traj.path}: the theta columns describe {traj.segments} segments but the arm "
            f"({src}) has {arm.segments}; pass --segments {traj.segments} (and the other "
            "arm options)"
        )
    if args.obstacles is not None:
        obstacles = _read_obstacles(args.obstacles)
    else:
        obstacles = _summary_obstacles(traj.summary, summary_path)
    out = pathlib.Path(args.out) if args.out else traj.path.parent / out_name
    return traj, arm, obstacles, out


def register(sub) -> None:
    p = sub.add_parser(
        "view",
        help="write an interactive 3D HTML viewer of a trajectory",
        description="Write one self-contained HTML file (no network needed to open it) that "
        "shows the real arm in 3D at every node of a trajectory written by 'hyperarm track', "
        "with the target path, a slider and a play button. Drag to rotate, wheel to zoom. "
        "The arm comes from summary.json next to trajectory.csv; arm options override it. "
        "See docs/visualisation.md.",
    )
    add_trajectory_options(p, "view.html", "output HTML file")
    p.add_argument("--title", default=None, help="page title (default: from the file name)")
    p.add_argument(
        "--max-nodes",
        type=int,
        default=None,
        metavar="K",
        help="show at most K nodes, evenly spaced, first and last included (default: every "
        "node; the page takes about 1 kB per node)",
    )
    p.set_defaults(func=run)


def _subsample(traj, max_nodes: Optional[int]):
    """The node indices shown: all, or ``max_nodes`` evenly spaced ones (as
    ``hyperarm animate`` picks its frames)."""
    import numpy as np

    from ..viz.animate import frame_nodes

    if max_nodes is None:
        return np.arange(len(traj.node))
    if max_nodes < 1:
        raise ConfigError(f"--max-nodes must be >= 1, got {max_nodes}")
    return frame_nodes(len(traj.node), max_nodes)


def run(args: argparse.Namespace) -> int:
    from .._io import write_output_by
    from ..viz.viewer import write_html

    traj, arm, obstacles, out = load(args, "view.html")
    idx = _subsample(traj, args.max_nodes)
    title = args.title or f"hyperarm: {traj.path}"

    def pick(v):
        return None if v is None else v[idx]

    w = write_output_by(
        out,
        lambda p: write_html(
            arm,
            traj.theta[idx],
            traj.target[idx],
            p,
            title=title,
            obstacles=obstacles,
            pos_err=pick(traj.pos_err),
            dir_err=pick(traj.dir_err),
            t=traj.t[idx],
            node_ids=traj.node[idx],
        ),
        force=args.force,
        force_name="--force",
    )
    shown = f"{len(idx)} of {len(traj.node)}" if len(idx) < len(traj.node) else f"{len(idx)}"
    print(f"wrote {w.describe()}: {shown} nodes of {arm!r}{size(w)}", file=sys.stderr)
    return 0


def size(w) -> str:
    """``, 12 kB``: the size of the file written (nothing for a special file)."""
    return "" if w.special else f", {os.stat(w.real).st_size // 1024} kB"
