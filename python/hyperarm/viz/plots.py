"""Pictures of a trajectory as PNG (or SVG, PDF) files: errors (the paper's
Fig. 6), configurations in 3D (Fig. 7) and cable displacements.

Every function takes plain arrays in SI units (m, rad) and draws in the units
people read (mm, deg, m). Output is deterministic: fixed size and resolution,
matplotlib's default style and no timestamp or version in the file
(:mod:`hyperarm.viz.figure`), so the same input gives a byte-identical file.
Files are written atomically (a temporary file in the same folder, then a
rename). Obstacles are dicts as in :mod:`hyperarm.viz.geometry`.

>>> import numpy as np, hyperarm as ha
>>> from hyperarm.viz import plots
>>> arm = ha.Arm.paper()
>>> thetas = np.linspace(0, 0.2, 11)[:, None, None] * np.ones((1, 5, 2))
>>> targets = np.array([arm.fk_joints(th)[:3, 3] for th in thetas])
>>> plots.plot_configurations(arm, thetas, targets, "configurations.png")  # doctest: +SKIP
"""

from __future__ import annotations

import math
import os
import pathlib
from typing import Optional, Sequence, Union

import numpy as np

from ..errors import ShapeError
from .figure import (
    draw_arm_3d,
    draw_obstacles,
    equal_limits,
    legend_proxies,
    new_figure,
    save,
    style,
)
from .geometry import arm_points, checked_points3, checked_thetas, obstacle_lines

__all__ = [
    "ERRORS_SIZE",
    "CONFIGURATIONS_SIZE",
    "cables_size",
    "default_nodes",
    "PAPER_POS_ERR",
    "PAPER_DIR_ERR",
    "AT_LIMIT",
    "limit_events",
    "view_angles",
    "plot_errors",
    "plot_configurations",
    "plot_cables",
]

PathLike = Union[str, os.PathLike]

#: (width, height) in inches of errors.png; the file is this times DPI pixels.
ERRORS_SIZE = (8.0, 6.5)
#: The accuracy the paper claims for its simulation (section V): every node
#: within 0.01 mm (in m) and 0.001 deg (in rad); errors.png draws both next
#: to the run's own tolerances.
PAPER_POS_ERR = 1e-5
PAPER_DIR_ERR = math.radians(1e-3)
#: An angle within this of its limit (rad) is at the limit, for the marks of
#: :func:`plot_errors`.
AT_LIMIT = 1e-9
#: (width, height) in inches of configurations.png.
CONFIGURATIONS_SIZE = (9.0, 7.0)


def cables_size(segments: int) -> tuple:
    """(width, height) in inches of cables.png for an arm of ``segments`` segments."""
    return (8.0, 1.2 + 1.6 * segments)


# ---------------------------------------------------------------------------
# errors (Fig. 6)


def _xaxis(t_or_nodes, nodes: int):
    x = np.asarray(t_or_nodes)
    if x.shape != (nodes,):
        raise ShapeError(f"t_or_nodes: expected shape ({nodes},), got {x.shape}")
    is_int = np.issubdtype(x.dtype, np.integer)
    return x.astype(np.float64), ("node" if is_int else "time t (s)")


def _use_log(values: np.ndarray, tol: Optional[float]) -> bool:
    v = values[np.isfinite(values)]
    if v.size == 0 or np.any(v <= 0):
        return False
    lo, hi = float(v.min()), float(v.max())
    if tol is not None and tol > 0:
        lo, hi = min(lo, tol), max(hi, tol)
    return hi / lo >= 10.0


def _fmt(v: float) -> str:
    return f"{v:.3g}"


def limit_events(thetas, limits) -> list:
    """The nodes where an active angle reaches its limit: ``[(node, name), ...]``
    with names like ``theta_4_1``, for each angle that is at its lower or upper
    limit (within :data:`AT_LIMIT`) at that node and was not at the node before.
    ``thetas`` (nodes, N, 2) and ``limits`` (N, 2, 2) in rad."""
    th = np.asarray(thetas, dtype=np.float64)
    lim = np.asarray(limits, dtype=np.float64)
    at = (th <= lim[None, :, :, 0] + AT_LIMIT) | (th >= lim[None, :, :, 1] - AT_LIMIT)
    new = at.copy()
    new[1:] &= ~at[:-1]
    return [(int(n), f"theta_{i + 1}_{k + 1}") for n, i, k in zip(*np.nonzero(new))]


def _mark_limits(axes, x, events) -> None:
    """Dotted vertical lines at the nodes of ``events`` (:func:`limit_events`),
    labelled once on the first panel."""
    by_node: dict = {}
    for node, name in events:
        by_node.setdefault(node, []).append(name)
    for j, (node, names) in enumerate(sorted(by_node.items())):
        shown = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
        for ax in axes:
            ax.axvline(
                x[node],
                color="0.35",
                linestyle=":",
                linewidth=1.2,
                label=(f"{shown} reaches its limit" if j < 3 else None) if ax is axes[0] else None,
            )


def _error_panel(ax, x, y, lines, label: str, color: str, unit: str, log) -> None:
    """One panel of :func:`plot_errors`: the errors ``y``, the horizontal
    ``lines`` (value, colour, style, label), the scale and the legend above."""
    finite = y[np.isfinite(y)]
    peak = _fmt(float(finite.max())) if finite.size else "n/a"
    name = label.split(" (")[0]
    ax.plot(
        x, y, color=color, marker="o", markersize=2.5, linewidth=1.2,
        label=f"{name} (max {peak} {unit})",
    )  # fmt: skip
    for value, line_color, dash, text in lines:
        ax.axhline(value, color=line_color, linestyle=dash, linewidth=1.2, label=text)
    bounds = [v for v, *_ in lines]
    if log if log is not None else _use_log(y, min(bounds) if bounds else None):
        ax.set_yscale("log")
        if bounds and finite.size:  # room for the lines above the data
            ax.set_ylim(top=max([*bounds, float(finite.max())]) * 3)
    else:
        ax.set_ylim(bottom=0)
    ax.set_ylabel(label)
    ax.grid(True, which="major", alpha=0.4)
    ax.grid(True, which="minor", alpha=0.15)
    pairs = list(zip(*ax.get_legend_handles_labels()))
    pairs.sort(key=lambda hl: "reaches its limit" in hl[1])  # the marks last
    ax.legend(
        [h for h, _ in pairs],
        [lb for _, lb in pairs],
        loc="lower left",
        bbox_to_anchor=(0.0, 1.01),
        ncol=2,
        fontsize=8,
        frameon=False,
        borderaxespad=0.0,
    )


def plot_errors(
    t_or_nodes,
    pos_err,
    dir_err,
    path: PathLike,
    tolerance_pos: Optional[float] = None,
    tolerance_dir: Optional[float] = None,
    *,
    title: Optional[str] = None,
    log: Optional[bool] = None,
    paper: bool = False,
    limit_events: Optional[Sequence[tuple]] = None,
) -> pathlib.Path:
    """Writes the position and direction error per node, like the paper's Fig. 6.

    ``t_or_nodes`` (nodes,): node indices (integers) or times in s; ``pos_err``
    (nodes,) in m and ``dir_err`` (nodes,) in rad, drawn in mm and deg;
    ``tolerance_pos`` (m) and ``tolerance_dir`` (rad), the run's tolerances,
    are drawn as dashed lines; with ``paper``, the paper's claim
    (:data:`PAPER_POS_ERR`, :data:`PAPER_DIR_ERR`) as dash-dotted lines, each
    labelled. ``limit_events`` (``[(node index, name), ...]``, e.g.
    :func:`limit_events`) marks the nodes where a joint reaches its limit. The
    legends sit above their panels, clear of the data. The y axes are
    logarithmic when every value is > 0 and they span a decade or more
    (``log`` forces it on or off). Returns the path written
    (:data:`ERRORS_SIZE` times 100 dpi).
    """
    pe = np.asarray(pos_err, dtype=np.float64).ravel()
    de = np.asarray(dir_err, dtype=np.float64).ravel()
    if pe.shape != de.shape or pe.size < 1:
        raise ShapeError(
            f"pos_err and dir_err: expected two (nodes,) arrays, got {np.shape(pos_err)} "
            f"and {np.shape(dir_err)}"
        )
    x, xlabel = _xaxis(t_or_nodes, pe.size)
    with style():
        fig = new_figure(ERRORS_SIZE)
        axes = fig.subplots(2, 1, sharex=True)
        panels = [
            (pe * 1e3, tolerance_pos, PAPER_POS_ERR, 1e3, "position error (mm)", "tab:blue", "mm"),
            (np.degrees(de), tolerance_dir, PAPER_DIR_ERR, math.degrees(1),
             "direction error (deg)", "tab:orange", "deg"),
        ]  # fmt: skip
        if limit_events:
            _mark_limits(axes, x, limit_events)
        for ax, (y, tol, claim, scale, label, color, unit) in zip(axes, panels):
            lines = []  # (value in the panel's unit, colour, style, label)
            if tol is not None:
                v = float(tol) * scale
                lines.append((v, "tab:red", "--", f"run's tolerance {_fmt(v)} {unit}"))
            if paper:
                v = claim * scale
                lines.append((v, "tab:purple", "-.", f"paper's claim < {_fmt(v)} {unit}"))
            _error_panel(ax, x, y, lines, label, color, unit, log)
        axes[-1].set_xlabel(xlabel)
        axes[-1].set_xlim(float(np.nanmin(x)), float(np.nanmax(x)) if x.size > 1 else None)
        fig.suptitle(title or "End-effector position and direction error along the path")
        fig.subplots_adjust(left=0.11, right=0.975, bottom=0.08, top=0.86, hspace=0.42)
        return save(fig, path)


# ---------------------------------------------------------------------------
# configurations (Fig. 7)


def _spread_axes(points: np.ndarray) -> np.ndarray:
    """The principal directions (rows) along which ``points`` spread: the first,
    and the second when the points are not nearly on a line."""
    if len(points) < 2:
        return np.zeros((0, 3))
    _, sv, vt = np.linalg.svd(points - points.mean(axis=0), full_matrices=False)
    if sv[0] <= 0:
        return np.zeros((0, 3))
    return vt[:2] if len(sv) > 1 and sv[1] > 0.05 * sv[0] else vt[:1]


def _seen(cam: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """How much of the worst-seen of ``axes`` a view along ``cam`` shows (1: all of it)."""
    if len(axes) == 0:
        return np.ones(cam.shape[:-1])
    return np.min(np.sqrt(np.clip(1 - (cam @ axes.T) ** 2, 0, 1)), axis=-1)


def view_angles(arm_points, target_points, base=None) -> tuple:
    """(elev, azim) in deg for a 3D view that shows both the target path and the arm.

    Each is seen across the directions it spreads along (the chord and the
    bulge of an arc, which is then seen opened up rather than edge-on like
    the paper's horizontal arc from a low view; the length and the bend of
    the arm). Of a grid of views (elev 10..70 deg, azim every 3 deg) the one
    whose worse-seen of the two is best is taken, the camera on the path's
    side of the base on ties: a deterministic choice, so the same input gives
    the same figure.
    """
    arm_p = np.asarray(arm_points, dtype=np.float64).reshape(-1, 3)
    tgt = np.asarray(target_points, dtype=np.float64).reshape(-1, 3)
    base = arm_p[0] if base is None else np.asarray(base, dtype=np.float64)
    elev = np.radians(np.arange(10.0, 70.1, 2.0))[:, None]
    azim = np.radians(np.arange(-180.0, 180.0, 3.0))[None, :]
    cam = np.stack(
        [np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev) + 0 * azim], -1
    )
    side = tgt.mean(axis=0) - base
    side[2] = 0.0
    n = np.linalg.norm(side)
    toward = cam @ (side / n) if n > 0 else np.zeros(cam.shape[:2])
    score = np.minimum(_seen(cam, _spread_axes(tgt)), _seen(cam, _spread_axes(arm_p)))
    score = score + 0.02 * toward
    i, j = np.unravel_index(int(np.argmax(score)), score.shape)
    return float(np.degrees(elev[i, 0])), float(np.degrees(azim[0, j]))


def default_nodes(nodes: int, count: int = 6) -> list:
    """``count`` evenly spaced node indices from 0 to nodes - 1 (all if fewer)."""
    if nodes <= count:
        return list(range(nodes))
    return sorted({int(round(v)) for v in np.linspace(0, nodes - 1, count)})


def _node_colors(k: int):
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(v) for v in (np.linspace(0.0, 0.85, k) if k > 1 else [0.0])]


def plot_configurations(
    arm,
    thetas,
    target_points,
    path: PathLike,
    nodes_to_draw: Optional[Sequence[int]] = None,
    obstacles: Optional[Sequence[dict]] = None,
    *,
    title: Optional[str] = None,
    elev: Optional[float] = None,
    azim: Optional[float] = None,
) -> pathlib.Path:
    """Writes the arm in 3D at several nodes with the target path, like the paper's Fig. 7.

    ``thetas`` (nodes, N, 2): the real active angles in rad; ``target_points``
    (nodes, 3) in m; ``nodes_to_draw``: node indices (default: 6 evenly spaced,
    first and last included). Links are lines, joints dots, segment boundaries
    squares, the end effector a star, one colour per node; the base is a
    triangle; axes are in m with equal scales. The view (``elev``, ``azim``
    in deg, as matplotlib takes them) is by default :func:`view_angles`: one
    that shows both the arm and the path opened up, not edge-on. Returns the
    path written (:data:`CONFIGURATIONS_SIZE` times 100 dpi).
    """
    th = checked_thetas(arm, thetas)
    nodes = th.shape[0]
    targets = checked_points3("target_points", target_points, nodes)
    idx = default_nodes(nodes) if nodes_to_draw is None else [int(i) for i in nodes_to_draw]
    bad = [i for i in idx if not 0 <= i < nodes]
    if bad or not idx:
        raise ShapeError(f"nodes_to_draw: expected indices in 0..{nodes - 1}, got {bad or idx}")
    pts = arm_points(arm, th[idx])
    obs = obstacle_lines(obstacles)
    with style():
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3d projection)

        fig = new_figure(CONFIGURATIONS_SIZE)
        ax = fig.add_axes((0.0, 0.0, 0.72, 0.94), projection="3d")
        ax.plot(
            targets[:, 0], targets[:, 1], targets[:, 2], "k--", linewidth=1.6, label="target path"
        )
        colors = _node_colors(len(idx))
        for k, (i, p) in enumerate(zip(idx, pts)):
            draw_arm_3d(ax, arm, p, colors[k], label=f"node {i}")
            ax.plot(*targets[i], marker="x", markersize=8, color=colors[k], linestyle="none")
        base = np.asarray(arm.base)[:3, 3]
        ax.plot(*base, marker="^", markersize=10, color="black", linestyle="none")
        draw_obstacles(ax, obs)
        every = [pts.reshape(-1, 3), targets, base[None]] + obs
        equal_limits(ax, np.concatenate(every))
        auto = view_angles(pts.reshape(-1, 3), targets, base)
        ax.view_init(elev=auto[0] if elev is None else elev, azim=auto[1] if azim is None else azim)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        handles, _ = ax.get_legend_handles_labels()
        handles = [h for h in handles if h.get_label() != "target path"]
        ax.legend(
            handles=legend_proxies() + handles,
            loc="center left",
            fontsize=8,
            bbox_to_anchor=(1.0, 0.5),
            frameon=False,
        )
        fig.suptitle(
            title
            or f"Configurations of the arm ({arm.segments} segments, "
            f"{sum(arm.subsegments)} universal joints) along the path"
        )
        return save(fig, path)


# ---------------------------------------------------------------------------
# cables


def plot_cables(
    t,
    displacements,
    path: PathLike,
    *,
    title: Optional[str] = None,
    scale: float = 1e3,
    unit: str = "mm",
) -> pathlib.Path:
    """Writes the cable displacements per node, one panel per segment.

    ``t`` (nodes,): node indices (integers) or times in s; ``displacements``
    (nodes, N, k) in m, e.g. ``arm.cable_displacements(theta)`` per node, drawn
    in mm (positive = paid out, as :meth:`Arm.cable_displacements` defines it).
    The figure is :func:`cables_size` (N) inches at 100 dpi. Any other
    per-cable quantity can be drawn with its ``scale`` (values times it) and
    ``unit`` (e.g. tensions: ``scale=1.0, unit="N"``).
    """
    d = np.asarray(displacements, dtype=np.float64)
    if d.ndim != 3 or d.shape[0] < 1:
        raise ShapeError(f"displacements: expected shape (nodes, N, k), got {d.shape}")
    nodes, nseg, k = d.shape
    x, xlabel = _xaxis(t, nodes)
    with style():
        fig = new_figure(cables_size(nseg))
        axes = np.atleast_1d(fig.subplots(nseg, 1, sharex=True, squeeze=False)[:, 0])
        colors = [f"C{j % 10}" for j in range(k)]
        for i, ax in enumerate(axes):
            for j in range(k):
                ax.plot(
                    x, d[:, i, j] * scale, color=colors[j], linewidth=1.3, label=f"cable {j + 1}"
                )
            ax.axhline(0.0, color="0.5", linewidth=0.6)
            ax.set_ylabel(f"segment {i + 1}\n({unit})")
            ax.grid(True, alpha=0.4)
        h_in = fig.get_figheight()
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(
            handles,
            labels,
            loc="upper center",
            bbox_to_anchor=(0.5, 1 - 0.4 / h_in),
            fontsize=9,
            ncol=min(k, 6),
            frameon=False,
        )
        axes[-1].set_xlabel(xlabel)
        if nodes > 1:
            axes[-1].set_xlim(float(x.min()), float(x.max()))
        fig.suptitle(title or "Cable displacement from the straight arm (positive = paid out)")
        fig.subplots_adjust(
            left=0.11, right=0.975, bottom=0.6 / h_in, top=1 - 0.75 / h_in, hspace=0.12
        )
        return save(fig, path)
