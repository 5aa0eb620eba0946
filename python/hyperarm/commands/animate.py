"""``hyperarm animate``: write an animated GIF (or MP4) of the arm following a trajectory."""

from __future__ import annotations

import argparse
import sys

from .view import add_trajectory_options, load, size


def register(sub) -> None:
    p = sub.add_parser(
        "animate",
        help="write an animated GIF (or MP4) of a trajectory",
        description="Write an animation of the real arm following a trajectory written by "
        "'hyperarm track': .gif always, .mp4 when ffmpeg is on PATH. Long trajectories are "
        "subsampled to --max-frames frames. The arm comes from summary.json next to "
        "trajectory.csv; arm options override it. See docs/visualisation.md.",
    )
    add_trajectory_options(p, "arm.gif", "output file, .gif or .mp4")
    p.add_argument("--fps", type=float, default=10.0, help="frames per second (default: 10)")
    p.add_argument(
        "--max-frames",
        type=int,
        default=60,
        metavar="K",
        help="at most K frames, evenly spaced over the nodes (default: 60)",
    )
    p.add_argument("--dpi", type=int, default=80, help="resolution: 80 gives 512 x 448 pixels")
    p.add_argument("--title", default=None, help="title over the frames")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from .._io import write_output_by
    from ..viz.animate import animate, frame_nodes

    traj, arm, obstacles, out = load(args, "arm.gif")
    w = write_output_by(
        out,
        lambda p: animate(
            arm,
            traj.theta,
            traj.target,
            p,
            fps=args.fps,
            obstacles=obstacles,
            max_frames=args.max_frames,
            title=args.title,
            t=traj.t,
            pos_err=traj.pos_err,
            node_ids=traj.node,
            dpi=args.dpi,
        ),
        force=args.force,
        force_name="--force",
    )
    frames = len(frame_nodes(len(traj.node), args.max_frames))
    print(
        f"wrote {w.describe()}: {frames} frames of {len(traj.node)} nodes{size(w)}", file=sys.stderr
    )
    return 0
