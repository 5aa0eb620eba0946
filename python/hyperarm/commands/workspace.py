"""``hyperarm workspace``: the arm's workspace map, its slices and a 3D view."""

from __future__ import annotations

import argparse
import math
import pathlib

import numpy as np

from ._arm_args import add_arm_options, arm_from_args

#: Azimuths (deg) of the slice pictures and of the outlines in the 3D view.
SLICE_AZIMUTHS_DEG = (0.0, 45.0, 90.0, 135.0)


def register(sub) -> None:
    p = sub.add_parser(
        "workspace",
        help="the workspace map of the arm: volume, slices, 3D view",
        description="Builds the workspace map of the arm (docs/reach.md#workspace): the voxels "
        "its end reaches within the joint limits, with their dexterity (the share of "
        "directions reachable there), by a flood fill over the voxels and batch forward "
        "kinematics on all cores. Writes the "
        "map (workspace.hws), pictures of slices through the base axis (slices.png) and a 3D "
        "view (workspace.html: the reached voxels as a cloud of their centres coloured by "
        "dexterity (evenly subsampled, see docs/visualisation.md), the slice outlines and the "
        "task's path with the arm at its nodes when --task is given).",
    )
    add_arm_options(p)
    p.add_argument("--resolution", type=float, default=None, metavar="M", help="voxel side (m)")
    p.add_argument(
        "--samples",
        type=int,
        default=None,
        metavar="K",
        help="configurations drawn for the dexterity",
    )
    p.add_argument("--task", default=None, metavar="FILE", help="task file: its arm and path")
    p.add_argument("--out", default="workspace-out", metavar="DIR", help="output folder")
    p.add_argument("--force", action="store_true", help="write into a folder hyperarm did not make")
    p.set_defaults(func=run)


def _outline(ws, azimuth: float) -> list[np.ndarray]:
    """The edges between reached and unreached cells of the slice at ``azimuth``
    (rad), as 2-point polylines (m, world frame)."""
    s = ws.slice(azimuth)
    mask = s.dexterity > 0
    h = s.resolution
    rows, cols = mask.shape
    pad = np.zeros((rows + 2, cols + 2), bool)
    pad[1:-1, 1:-1] = mask
    lines = []

    def point(si, tj):
        return s.centre + s.radial * (s.origin[0] + si * h) + s.axis * (s.origin[1] + tj * h)

    # vertical edges (between columns) and horizontal edges (between rows)
    dv = pad[1:-1, 1:] != pad[1:-1, :-1]  # (rows, cols + 1)
    for j, i in zip(*np.nonzero(dv)):
        lines.append(np.array([point(i - 0.5, j - 0.5), point(i - 0.5, j + 0.5)]))
    dh = pad[1:, 1:-1] != pad[:-1, 1:-1]  # (rows + 1, cols)
    for j, i in zip(*np.nonzero(dh)):
        lines.append(np.array([point(i - 0.5, j - 0.5), point(i + 0.5, j - 0.5)]))
    return lines


def _slices_picture(ws, path: pathlib.Path) -> None:
    from ..viz.figure import new_figure, save

    fig = new_figure((4.0 * len(SLICE_AZIMUTHS_DEG), 4.2))
    for k, az in enumerate(SLICE_AZIMUTHS_DEG):
        ax = fig.add_subplot(1, len(SLICE_AZIMUTHS_DEG), k + 1)
        s = ws.slice(math.radians(az))
        d = np.where(s.dexterity > 0, s.dexterity, np.nan)
        im = ax.imshow(d, origin="lower", extent=s.extent, vmin=0.0, vmax=1.0, cmap="viridis")
        ax.set_title(f"azimuth {az:g} deg")
        ax.set_xlabel("radial (m)")
        if k == 0:
            ax.set_ylabel("along the base axis (m)")
        ax.set_aspect("equal")
    fig.colorbar(im, ax=fig.axes, shrink=0.8, label="dexterity (share of directions)")
    save(fig, path)


def run(args: argparse.Namespace) -> int:
    from .. import _io
    from ..reach import ik_many
    from ..viz.viewer import CLOUD_MAX_POINTS, write_html
    from ..workspace import workspace

    path = None
    if args.task is not None:
        from ..config import build_arm, build_path, load_task

        task = load_task(args.task)
        arm = (
            arm_from_args(args, task.arm)
            if any(getattr(args, k, None) is not None for k in ("segments", "subsegments"))
            else build_arm(task)
        )
        path = build_path(task)
    else:
        arm = arm_from_args(args)
    _io.check_run(args.out, force=args.force, force_name="--force")  # before the work
    kw = {}
    if args.resolution is not None:
        kw["resolution"] = args.resolution
    if args.samples is not None:
        kw["samples"] = args.samples
    try:
        ws = workspace(arm, **kw)
    except Exception as e:  # noqa: BLE001 - renamed to the flag, then raised
        msg = str(e)
        for name in ("resolution", "samples"):
            if msg.startswith(name):
                raise type(e)(f"--{name}" + msg[len(name) :]) from None
        raise
    lines = [ln for az in SLICE_AZIMUTHS_DEG for ln in _outline(ws, math.radians(az))]
    if path is not None:
        r = ik_many(arm, path.positions, path.directions)
        thetas, targets = r.theta, path.positions
    else:
        thetas, targets = (
            np.zeros((1, arm.segments, 2)),
            np.asarray(arm.fk_joints(np.zeros((arm.segments, 2))))[None, :3, 3],
        )
    jobs = [
        ("workspace.hws", lambda p: ws.save(p, force=True)),
        ("slices.png", lambda p: _slices_picture(ws, p)),
        (
            "workspace.html",
            lambda p: write_html(
                arm,
                thetas,
                targets,
                p,
                title=f"hyperarm workspace ({ws.volume:.4g} m^3)",
                lines=lines,
                cloud=ws.voxels(max_points=CLOUD_MAX_POINTS),
                cloud_label="dexterity",
            ),
        ),
    ]
    _io.write_run(args.out, jobs, force=args.force, force_name="--force")
    lo, hi = ws.bounds if ws.bounds is not None else (np.zeros(3), np.zeros(3))
    print(f"{arm!r}")
    print(
        f"workspace at {ws.resolution} m: {ws.reached_voxels} voxels, volume {ws.volume:.4f} m^3, "
        f"from {ws.samples} samples"
    )
    print(f"bounds: {np.round(lo, 4).tolist()} .. {np.round(hi, 4).tolist()} m")
    if path is not None:
        bad = [i for i, ok in enumerate(r.ok) if not ok]
        print(f"path: {len(path.positions) - len(bad)} of {len(path.positions)} nodes reachable")
        for i in bad[:10]:
            print(f"  node {i}: {r.reason[i]['message']}")
    print(f"written to {args.out}/: workspace.hws, slices.png, workspace.html")
    return 0
