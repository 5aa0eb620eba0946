"""The figure toolkit of the pictures and the animation: matplotlib figures
that come out the same whatever the user's settings, and the drawing of the
arm and of obstacles in 3D.

Figures are made with matplotlib's Agg canvas, without pyplot, so no display
is needed and the caller's matplotlib state is left alone. :func:`style` is
matplotlib's default style whatever the user's matplotlibrc says, and
:func:`save` writes no timestamp or version into the file, so the same input
gives a byte-identical file, written atomically (:mod:`hyperarm._io`).
"""

from __future__ import annotations

import contextlib
import io
import os
import pathlib
from typing import Union

import numpy as np

from .._io import write_bytes_atomic
from ..errors import ConfigError
from .geometry import segment_starts

__all__ = [
    "DPI",
    "METADATA",
    "style",
    "new_figure",
    "save",
    "equal_limits",
    "draw_arm_3d",
    "legend_proxies",
    "draw_obstacles",
]

PathLike = Union[str, os.PathLike]

#: Resolution of every picture (dots per inch): w x h inches make w*DPI x h*DPI pixels.
DPI = 100


@contextlib.contextmanager
def style():
    """matplotlib's default style and a fixed SVG hash salt, whatever the user's rc says."""
    import matplotlib
    import matplotlib.style

    with matplotlib.rc_context():
        matplotlib.style.use("default")
        matplotlib.rcParams["svg.hashsalt"] = "hyperarm"
        yield


def new_figure(size):
    """A matplotlib figure of ``size`` (width, height) in inches at :data:`DPI`, on an
    Agg canvas (no pyplot, no display)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


#: The metadata matplotlib would write per format, set to nothing: no date, no version.
METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
}


def save(fig, path: PathLike) -> pathlib.Path:
    """Saves the figure (format from the suffix: png, svg or pdf) without metadata."""
    fmt = pathlib.Path(path).suffix.lower().lstrip(".") or "png"
    if fmt not in METADATA:
        raise ConfigError(f"{path}: unsupported picture format {fmt!r} (use .png, .svg or .pdf)")
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=DPI, metadata=METADATA[fmt])
    write_bytes_atomic(path, buf.getvalue())
    return pathlib.Path(path)


def equal_limits(ax, pts: np.ndarray, margin: float = 0.06) -> None:
    """Equal scales on the three axes of a 3D axes, around the points (k, 3) in m
    with ``margin`` (a fraction of the largest extent) on each side."""
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c = (lo + hi) / 2
    half = max(float(np.max(hi - lo)) / 2 * (1 + margin), 1e-3)
    ax.set_xlim(c[0] - half, c[0] + half)
    ax.set_ylim(c[1] - half, c[1] + half)
    ax.set_zlim(c[2] - half, c[2] + half)
    ax.set_box_aspect((1, 1, 1))


def draw_arm_3d(ax, arm, points: np.ndarray, color, label=None, boundaries=True) -> list:
    """Draws one configuration (points from :func:`~hyperarm.viz.geometry.arm_points`)
    on a 3D axes; returns the artists (links, joints, segment boundaries, end effector)."""
    starts = segment_starts(arm)
    p = points
    arts = ax.plot(p[:, 0], p[:, 1], p[:, 2], color=color, linewidth=2.0, label=label)
    arts += ax.plot(
        p[:-1, 0], p[:-1, 1], p[:-1, 2], linestyle="none", marker="o", markersize=3, color=color
    )
    if boundaries:
        b = p[starts[1:-1]]
        arts += ax.plot(
            b[:, 0],
            b[:, 1],
            b[:, 2],
            linestyle="none",
            marker="s",
            markersize=6,
            markerfacecolor="white",
            markeredgecolor=color,
            markeredgewidth=1.5,
        )
    arts += ax.plot(
        p[-1:, 0], p[-1:, 1], p[-1:, 2], linestyle="none", marker="*", markersize=10, color=color
    )
    return arts


def legend_proxies():
    """Legend entries of the markers :func:`draw_arm_3d` uses (and of the target path
    and the base)."""
    from matplotlib.lines import Line2D

    grey = "0.35"
    return [
        Line2D([], [], color="black", linestyle="--", linewidth=1.2, label="target path"),
        Line2D([], [], color="black", marker="^", markersize=9, linestyle="none", label="base"),
        Line2D([], [], color=grey, marker="o", markersize=4, linestyle="none",
               label="universal joint"),
        Line2D([], [], color=grey, marker="s", markersize=6, markerfacecolor="white",
               markeredgewidth=1.5, linestyle="none", label="segment boundary (active joint)"),
        Line2D([], [], color=grey, marker="*", markersize=10, linestyle="none",
               label="end effector"),
    ]  # fmt: skip


def draw_obstacles(ax, lines) -> None:
    """Draws obstacle wireframes (:func:`~hyperarm.viz.geometry.obstacle_lines`) on a
    3D axes, labelled ``obstacle`` once."""
    for j, ln in enumerate(lines):
        ax.plot(
            ln[:, 0],
            ln[:, 1],
            ln[:, 2],
            color="tab:red",
            linewidth=0.8,
            alpha=0.6,
            label="obstacle" if j == 0 else None,
        )
