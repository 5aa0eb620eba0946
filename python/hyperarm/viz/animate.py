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

from .. import _check
from .._io import write_bytes_atomic
from ..errors import ConfigError, OutputError, ShapeError
from ..progress import progress
from .figure import draw_obstacles, equal_limits, legend_proxies, new_figure, style
from .geometry import (
    arm_points,
    checked_points3,
    checked_thetas,
    obstacle_lines,
    segment_starts,
)

__all__ = ["animate", "frame_nodes", "ANIMATION_SIZE"]

PathLike = Union[str, os.PathLike]

#: (width, height) in inches of each frame; frames are this times ``dpi`` pixels.
ANIMATION_SIZE = (6.4, 5.6)


def frame_nodes(nodes: int, max_frames: int = 60) -> np.ndarray:
    """The node indices drawn: all of them, or ``max_frames`` evenly spaced ones."""
    nodes = _check.integer("nodes", nodes, 0)
    max_frames = _check.integer("max_frames", max_frames, 1)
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
    (nodes, 3) in m; ``obstacles``: dicts as in :mod:`hyperarm.viz.geometry`. The
    format follows the suffix of ``path``: ``.gif`` (always) or ``.mp4`` (needs
    ffmpeg). At most ``max_frames`` frames (see :func:`frame_nodes`), shown at
    ``fps`` frames per second, each :data:`ANIMATION_SIZE` times ``dpi``
    pixels. ``t`` (s), ``pos_err`` (m) and ``node_ids``, each (nodes,), go into
    the caption of each frame when given. ``show_progress`` defaults to whether
    standard error is a terminal. Written atomically.
    """
    path = pathlib.Path(path)
    th = checked_thetas(arm, thetas)
    nodes = th.shape[0]
    targets = checked_points3("target_points", target_points, nodes)
    fps = _check.real("fps", fps, 0.0, 100.0, lo_open=True)
    dpi = _check.integer("dpi", dpi, 10, 400)
    captions = _Captions(nodes, t=t, pos_err=pos_err, node_ids=node_ids)
    writer = _writer(path, fps)
    folder = path.absolute().parent
    if not folder.is_dir():
        raise OutputError(f"cannot write {path}: folder {folder} does not exist")
    idx = frame_nodes(nodes, max_frames)
    points = arm_points(arm, th)
    obs = obstacle_lines(obstacles)

    # the writer needs a file name: render into a private folder, then write the bytes
    # atomically next to the target
    with tempfile.TemporaryDirectory(prefix="hyperarm-animate-") as work:
        tmp = os.path.join(work, "frames" + path.suffix.lower())
        with style():
            scene = _Scene(arm, points, targets, obs, title, elev, azim)
            with (
                writer.saving(scene.fig, tmp, dpi),
                progress(len(idx), f"animate {path.name}", enabled=show_progress) as bar,
            ):
                for i in idx:
                    scene.show(i, captions.text(i))
                    writer.grab_frame()
                    bar.update()
        data = _read_frames(tmp, path)
    write_bytes_atomic(path, data)
    return path


class _Captions:
    """The caption of each frame: the node, and its time and error when given."""

    def __init__(self, nodes: int, **columns) -> None:
        self.nodes = nodes
        self.extras = {}
        for name, v in columns.items():
            if v is not None:
                a = np.asarray(v).ravel()
                if a.shape != (nodes,):
                    raise ShapeError(f"{name}: expected shape ({nodes},), got {np.shape(v)}")
                self.extras[name] = a
        self.ids = self.extras.get("node_ids", np.arange(nodes))

    def text(self, i: int) -> str:
        text = f"node {int(self.ids[i])} ({i + 1}/{self.nodes})"
        if "t" in self.extras:
            text += f"   t = {float(self.extras['t'][i]):.2f} s"
        if "pos_err" in self.extras:
            text += f"   position error {float(self.extras['pos_err'][i]) * 1e3:.2e} mm"
        return text


class _Scene:
    """The figure of the animation: what stays (target path, base, obstacles,
    axes, legend) drawn once, and the artists :meth:`show` moves to each node."""

    def __init__(self, arm, points, targets, obs, title, elev: float, azim: float) -> None:
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3d projection)
        from matplotlib.ticker import MaxNLocator

        self.arm, self.points, self.targets = arm, points, targets
        self.ee = points[:, -1]
        self.starts = segment_starts(arm)
        base = np.asarray(arm.base)[:3, 3]
        fig = self.fig = new_figure(ANIMATION_SIZE)
        ax = fig.add_axes((0.0, 0.02, 1.0, 0.86), projection="3d")
        ax.plot(*targets.T, "k--", linewidth=1.0)
        ax.plot(*base, marker="^", markersize=9, color="black", linestyle="none")
        draw_obstacles(ax, obs)
        equal_limits(ax, np.concatenate([points.reshape(-1, 3), targets, base[None]] + obs))
        ax.view_init(elev=elev, azim=azim)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # fewer tick labels: faster frames
            axis.set_major_locator(MaxNLocator(5))
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.legend(
            handles=legend_proxies(),
            loc="upper left",
            fontsize=7,
            frameon=False,
            bbox_to_anchor=(0.0, 1.02),
        )
        (self.trail,) = ax.plot([], [], [], color="tab:purple", linewidth=1.2, alpha=0.8)
        colors = [f"C{i % 10}" for i in range(arm.segments)]
        self.links = [ax.plot([], [], [], color=c, linewidth=2.2)[0] for c in colors]
        self.joints = [ax.plot([], [], [], "o", color=c, markersize=3)[0] for c in colors]
        (self.bounds,) = ax.plot(
            [], [], [], "s", markersize=6, markerfacecolor="white",
            markeredgecolor="0.2", markeredgewidth=1.5,
        )  # fmt: skip
        (self.tip,) = ax.plot([], [], [], "*", color="black", markersize=10)
        (self.tgt,) = ax.plot([], [], [], "x", color="tab:red", markersize=9, markeredgewidth=2)
        fig.suptitle(title or f"{arm!r} following the path", fontsize=11)
        self.caption = fig.text(0.5, 0.905, "", ha="center", fontsize=9, family="monospace")

    def show(self, i: int, caption: str) -> None:
        """Moves the arm, the trail and the target to node ``i``."""
        p, starts = self.points[i], self.starts
        b = p[starts[1:-1]]
        self.trail.set_data_3d(*self.ee[: i + 1].T)
        for k in range(self.arm.segments):
            seg = p[starts[k] : starts[k + 1] + 1]
            self.links[k].set_data_3d(*seg.T)
            self.joints[k].set_data_3d(*seg[:-1].T)
        self.bounds.set_data_3d(*b.T)
        self.tip.set_data_3d(*p[-1:].T)
        self.tgt.set_data_3d(*self.targets[i : i + 1].T)
        self.caption.set_text(caption)


def _read_frames(tmp: str, path: pathlib.Path) -> bytes:
    """The bytes the writer rendered into ``tmp``; an error names ``path``."""
    try:
        with open(tmp, "rb") as fh:
            return fh.read()
    except OSError as e:
        raise OutputError(f"cannot write {path}: {e.strerror or e}") from e
