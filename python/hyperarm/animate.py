"""An animation of the arm following its path, as an animated GIF (or MP4).

:func:`animate` draws the real arm (links, joints, segment boundaries, end
effector), the target path, the end-effector trail and the current target
with matplotlib (Agg canvas, no display) and writes the frames with
``matplotlib.animation.PillowWriter`` for ``.gif``, or ``FFMpegWriter`` for
``.mp4`` when ``ffmpeg`` is on PATH. Long trajectories are subsampled to at
most ``max_frames`` frames (first and last node included); a progress bar
shows on a terminal.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import tempfile
from typing import Optional, Sequence, Union

import numpy as np

from ._io import write_bytes_atomic
from .errors import ConfigError, OutputError, ShapeError
from .plots import (
    _draw_obstacles,
    _equal_limits,
    _legend_proxies,
    _new_figure,
    _points3,
    _style,
    _thetas,
    arm_points,
    obstacle_lines,
    segment_starts,
)
from .progress import progress

__all__ = ["animate", "frame_nodes", "ANIMATION_SIZE"]

PathLike = Union[str, os.PathLike]

#: (width, height) in inches of each frame; frames are this times ``dpi`` pixels.
ANIMATION_SIZE = (6.4, 5.6)


def frame_nodes(nodes: int, max_frames: int = 60) -> np.ndarray:
    """The node indices drawn: all of them, or ``max_frames`` evenly spaced ones."""
    if max_frames < 1:
        raise ConfigError(f"max_frames must be >= 1, got {max_frames}")
    if nodes <= max_frames:
        return np.arange(nodes)
    if max_frames == 1:
        return np.array([0])
    return np.unique(np.round(np.linspace(0, nodes - 1, max_frames)).astype(int))


def _writer(path: pathlib.Path, fps: float):
    from matplotlib import animation

    fmt = path.suffix.lower()
    if fmt == ".gif":
        return animation.PillowWriter(fps=fps)
    if fmt == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise ConfigError(f"{path}: writing MP4 needs ffmpeg on PATH (not found); use .gif")
        return animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    raise ConfigError(
        f"{path}: unsupported animation format {fmt or '(none)'!r} (use .gif or .mp4)"
    )


def animate(
    arm,
    thetas,
    target_points,
    path: PathLike,
    fps: float = 10.0,
    obstacles: Optional[Sequence[dict]] = None,
    *,
    max_frames: int = 60,
    title: Optional[str] = None,
    t=None,
    pos_err=None,
    node_ids=None,
    dpi: int = 80,
    elev: float = 22.0,
    azim: float = -58.0,
    show_progress: Optional[bool] = None,
) -> pathlib.Path:
    """Writes an animation of the arm over the nodes; returns the path written.

    ``thetas`` (nodes, N, 2): the real active angles in rad; ``target_points``
    (nodes, 3) in m; ``obstacles``: dicts as in :mod:`hyperarm.plots`. The
    format follows the suffix of ``path``: ``.gif`` (always) or ``.mp4`` (needs
    ffmpeg). At most ``max_frames`` frames (see :func:`frame_nodes`), shown at
    ``fps`` frames per second, each :data:`ANIMATION_SIZE` times ``dpi``
    pixels. ``t`` (s), ``pos_err`` (m) and ``node_ids``, each (nodes,), go into
    the caption of each frame when given. ``show_progress`` defaults to whether
    standard error is a terminal. Written atomically.
    """
    path = pathlib.Path(path)
    th = _thetas(arm, thetas)
    nodes = th.shape[0]
    targets = _points3("target_points", target_points, nodes)
    if not (isinstance(fps, (int, float)) and 0 < fps <= 100):
        raise ConfigError(f"fps must be a number in (0, 100], got {fps!r}")
    extras = {}
    for name, v in (("t", t), ("pos_err", pos_err), ("node_ids", node_ids)):
        if v is not None:
            a = np.asarray(v).ravel()
            if a.shape != (nodes,):
                raise ShapeError(f"{name}: expected shape ({nodes},), got {np.shape(v)}")
            extras[name] = a
    writer = _writer(path, fps)
    folder = path.absolute().parent
    if not folder.is_dir():
        raise OutputError(f"cannot write {path}: folder {folder} does not exist")
    idx = frame_nodes(nodes, max_frames)
    pts_all = arm_points(arm, th)
    ee = pts_all[:, -1]
    starts = segment_starts(arm)
    obs = obstacle_lines(obstacles)
    base = np.asarray(arm.base)[:3, 3]
    ids = extras.get("node_ids", np.arange(nodes))

    # the writer needs a file name: render into a private folder, then write the bytes
    # atomically next to the target
    with tempfile.TemporaryDirectory(prefix="hyperarm-animate-") as work:
        tmp = os.path.join(work, "frames" + path.suffix.lower())
        with _style():
            import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3d projection)
            from matplotlib.ticker import MaxNLocator

            fig = _new_figure(ANIMATION_SIZE)
            ax = fig.add_axes((0.0, 0.02, 1.0, 0.86), projection="3d")
            ax.plot(*targets.T, "k--", linewidth=1.0)
            ax.plot(*base, marker="^", markersize=9, color="black", linestyle="none")
            _draw_obstacles(ax, obs)
            _equal_limits(ax, np.concatenate([pts_all.reshape(-1, 3), targets, base[None]] + obs))
            ax.view_init(elev=elev, azim=azim)
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # fewer tick labels: faster frames
                axis.set_major_locator(MaxNLocator(5))
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            ax.set_zlabel("z (m)")
            ax.legend(
                handles=_legend_proxies(),
                loc="upper left",
                fontsize=7,
                frameon=False,
                bbox_to_anchor=(0.0, 1.02),
            )
            (trail,) = ax.plot([], [], [], color="tab:purple", linewidth=1.2, alpha=0.8)
            colors = [f"C{i % 10}" for i in range(arm.segments)]
            links = [ax.plot([], [], [], color=c, linewidth=2.2)[0] for c in colors]
            joints = [ax.plot([], [], [], "o", color=c, markersize=3)[0] for c in colors]
            (bounds,) = ax.plot(
                [], [], [], "s", markersize=6, markerfacecolor="white",
                markeredgecolor="0.2", markeredgewidth=1.5,
            )  # fmt: skip
            (tip,) = ax.plot([], [], [], "*", color="black", markersize=10)
            (tgt,) = ax.plot([], [], [], "x", color="tab:red", markersize=9, markeredgewidth=2)
            fig.suptitle(title or f"{arm!r} following the path", fontsize=11)
            caption = fig.text(0.5, 0.905, "", ha="center", fontsize=9, family="monospace")

            with (
                writer.saving(fig, tmp, dpi),
                progress(len(idx), f"animate {path.name}", enabled=show_progress) as bar,
            ):
                for i in idx:
                    p = pts_all[i]
                    b = p[starts[1:-1]]
                    trail.set_data_3d(*ee[: i + 1].T)
                    for k in range(arm.segments):
                        seg = p[starts[k] : starts[k + 1] + 1]
                        links[k].set_data_3d(*seg.T)
                        joints[k].set_data_3d(*seg[:-1].T)
                    bounds.set_data_3d(*b.T)
                    tip.set_data_3d(*p[-1:].T)
                    tgt.set_data_3d(*targets[i : i + 1].T)
                    text = f"node {int(ids[i])} ({i + 1}/{nodes})"
                    if "t" in extras:
                        text += f"   t = {float(extras['t'][i]):.2f} s"
                    if "pos_err" in extras:
                        text += f"   position error {float(extras['pos_err'][i]) * 1e3:.2e} mm"
                    caption.set_text(text)
                    writer.grab_frame()
                    bar.update()
        try:
            with open(tmp, "rb") as fh:
                data = fh.read()
        except OSError as e:
            raise OutputError(f"cannot write {path}: {e.strerror or e}") from e
    write_bytes_atomic(path, data)
    return path
