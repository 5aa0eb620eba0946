"""Pictures of a trajectory: errors (the paper's Fig. 6), configurations in 3D
(Fig. 7) and cable displacements, as PNG files; and the reader of the
``trajectory.csv`` / ``summary.json`` that ``hyperarm track`` writes.

Every function takes plain arrays in SI units (m, rad) and draws in the units
people read (mm, deg, m). Figures are made with matplotlib's Agg canvas, without
pyplot, so no display is needed and the caller's matplotlib state is left
alone. Output is deterministic: fixed size and resolution, matplotlib's default
style whatever the user's matplotlibrc says, and no timestamp or version in
the file, so the same input gives a byte-identical file. Files are written
atomically (a temporary file in the same folder, then a rename).

>>> import numpy as np, hyperarm as ha
>>> from hyperarm import plots
>>> arm = ha.Arm.paper()
>>> thetas = np.linspace(0, 0.2, 11)[:, None, None] * np.ones((1, 5, 2))
>>> targets = np.array([arm.fk_joints(th)[:3, 3] for th in thetas])
>>> plots.plot_configurations(arm, thetas, targets, "configurations.png")  # doctest: +SKIP

Obstacles, where accepted, are a list of dicts (lengths in m):

- ``{"shape": "sphere", "center": [x, y, z], "radius": r}``
- ``{"shape": "capsule", "a": [x, y, z], "b": [x, y, z], "radius": r}``
  (``p0``/``p1`` or ``start``/``end`` are accepted for ``a``/``b``)
- ``{"shape": "box", "center": [x, y, z], "size": [sx, sy, sz]}`` with full edge
  lengths (or ``half_extents``, or ``min`` and ``max`` corners instead), and an
  optional ``rotation`` (3 x 3 matrix, box frame to world).
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import pathlib
from typing import Optional, Sequence, Union

import numpy as np

from ._io import write_bytes_atomic
from .errors import ConfigError, ShapeError
from .results import Trajectory, arm_from_summary, arm_settings_from_summary, read_trajectory

__all__ = [
    "ERRORS_SIZE",
    "CONFIGURATIONS_SIZE",
    "cables_size",
    "Trajectory",
    "arm_points",
    "segment_starts",
    "obstacle_lines",
    "plot_errors",
    "plot_configurations",
    "plot_cables",
    "read_trajectory",
    "arm_from_summary",
    "arm_settings_from_summary",
]

PathLike = Union[str, os.PathLike]

DPI = 100
#: (width, height) in inches of errors.png; the file is this times DPI pixels.
ERRORS_SIZE = (8.0, 6.0)
#: (width, height) in inches of configurations.png.
CONFIGURATIONS_SIZE = (9.0, 7.0)


def cables_size(segments: int) -> tuple:
    """(width, height) in inches of cables.png for an arm of ``segments`` segments."""
    return (8.0, 1.2 + 1.6 * segments)


# ---------------------------------------------------------------------------
# files


def _write_bytes_atomic(path: PathLike, data: bytes) -> pathlib.Path:
    """Writes data to path atomically (:func:`hyperarm._io.write_bytes_atomic`)."""
    write_bytes_atomic(path, data)
    return pathlib.Path(path)


@contextlib.contextmanager
def _style():
    """matplotlib's default style and a fixed SVG hash salt, whatever the user's rc says."""
    import matplotlib
    import matplotlib.style

    with matplotlib.rc_context():
        matplotlib.style.use("default")
        matplotlib.rcParams["svg.hashsalt"] = "hyperarm"
        yield


def _new_figure(size):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


_METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
}


def _save(fig, path: PathLike) -> pathlib.Path:
    """Saves the figure (format from the suffix: png, svg or pdf) without metadata."""
    fmt = pathlib.Path(path).suffix.lower().lstrip(".") or "png"
    if fmt not in _METADATA:
        raise ConfigError(f"{path}: unsupported picture format {fmt!r} (use .png, .svg or .pdf)")
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=DPI, metadata=_METADATA[fmt])
    return _write_bytes_atomic(path, buf.getvalue())


# ---------------------------------------------------------------------------
# geometry


def _thetas(arm, thetas) -> np.ndarray:
    th = np.asarray(thetas, dtype=np.float64)
    if th.ndim == 2:
        th = th[None]
    n = arm.segments
    if th.ndim != 3 or th.shape[1:] != (n, 2) or th.shape[0] < 1:
        raise ShapeError(f"thetas: expected shape (nodes, {n}, 2), got {np.shape(thetas)}")
    return th


def _points3(name: str, a, nodes: Optional[int] = None) -> np.ndarray:
    p = np.asarray(a, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or (nodes is not None and p.shape[0] != nodes):
        want = f"({nodes}, 3)" if nodes is not None else "(k, 3)"
        raise ShapeError(f"{name}: expected shape {want}, got {np.shape(a)}")
    return p


def arm_points(arm, thetas) -> np.ndarray:
    """Joint centres and end point of the real arm per node, shape (nodes, 1 + sum(n), 3).

    Point 0 is the base (the centre of the first universal joint), point j the
    end of link j (the centre of the next joint), the last point the end
    effector. ``thetas`` is (nodes, N, 2) or one (N, 2) configuration, in rad.
    """
    th = _thetas(arm, thetas)
    return np.stack([arm.joint_frames(t)[:, :3, 3] for t in th])


def segment_starts(arm) -> np.ndarray:
    """Indices into :func:`arm_points` of the segment boundaries, shape (N + 1,).

    Entry i is the active (first) joint of segment i + 1; the last is the end effector.
    """
    return np.concatenate([[0], np.cumsum(arm.subsegments)]).astype(int)


def _vec(ob: dict, where: str, *keys: str) -> np.ndarray:
    for k in keys:
        if k in ob:
            v = np.asarray(ob[k], dtype=np.float64)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ConfigError(f"{where}.{k}: expected 3 finite numbers, got {ob[k]!r}")
            return v
    raise ConfigError(f"{where}: missing key {keys[0]!r}")


def _radius(ob: dict, where: str) -> float:
    r = ob.get("radius")
    if not isinstance(r, (int, float)) or not math.isfinite(r) or r <= 0:
        raise ConfigError(f"{where}.radius: must be a finite number > 0 m, got {r!r}")
    return float(r)


def _circle(c, u, v, r, a0=0.0, a1=2 * math.pi, k=33) -> np.ndarray:
    a = np.linspace(a0, a1, k)
    return c + r * (np.cos(a)[:, None] * u + np.sin(a)[:, None] * v)


def _perp(axis: np.ndarray):
    u = axis / np.linalg.norm(axis)
    h = np.array([1.0, 0, 0]) if abs(u[0]) < 0.9 else np.array([0, 1.0, 0])
    v = np.cross(u, h)
    v /= np.linalg.norm(v)
    return u, v, np.cross(u, v)


def obstacle_lines(obstacles: Optional[Sequence[dict]]) -> list:
    """Wireframe polylines, a list of (k, 3) arrays in m, of every obstacle.

    See the module docstring for the accepted dicts; a malformed one raises
    :class:`ConfigError` naming ``obstacles[i]`` and the key.
    """
    out = []
    ex, ey, ez = np.eye(3)
    for i, ob in enumerate(obstacles or []):
        where = f"obstacles[{i}]"
        if not isinstance(ob, dict):
            raise ConfigError(f"{where}: expected a dict with a 'shape' key, got {ob!r}")
        shape = ob.get("shape")
        if shape == "sphere":
            c, r = _vec(ob, where, "center", "centre"), _radius(ob, where)
            for z in (-0.5, 0.0, 0.5):
                out.append(_circle(c + z * r * ez, ex, ey, r * math.sqrt(1 - z * z)))
            for a in np.linspace(0, math.pi, 4, endpoint=False):
                out.append(_circle(c, math.cos(a) * ex + math.sin(a) * ey, ez, r))
        elif shape == "capsule":
            a = _vec(ob, where, "a", "p0", "start")
            b = _vec(ob, where, "b", "p1", "end")
            r = _radius(ob, where)
            if np.linalg.norm(b - a) < 1e-12:
                u, v, w = ex, ey, ez
            else:
                u, v, w = _perp(b - a)
            for c in (a, b):
                out.append(_circle(c, v, w, r))
            for ang in np.linspace(0, 2 * math.pi, 4, endpoint=False):
                d = math.cos(ang) * v + math.sin(ang) * w
                out.append(np.array([a + r * d, b + r * d]))
            for ang in np.linspace(0, math.pi, 2, endpoint=False):
                d = math.cos(ang) * v + math.sin(ang) * w
                out.append(_circle(b, d, u, r, 0, math.pi, 17))
                out.append(_circle(a, d, -u, r, 0, math.pi, 17))
        elif shape == "box":
            if "min" in ob and "max" in ob:
                lo, hi = _vec(ob, where, "min"), _vec(ob, where, "max")
                c, h = (lo + hi) / 2, np.abs(hi - lo) / 2
            else:
                c = _vec(ob, where, "center", "centre")
                if "half_extents" in ob:
                    h = _vec(ob, where, "half_extents")
                else:
                    h = _vec(ob, where, "size") / 2
            rot = np.asarray(ob.get("rotation", np.eye(3)), dtype=np.float64)
            if rot.shape != (3, 3) or not np.all(np.isfinite(rot)):
                raise ConfigError(f"{where}.rotation: expected a 3 x 3 matrix")
            s = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
            corners = c + (s * h) @ rot.T
            for p in range(8):
                for q in range(p + 1, 8):
                    if np.sum(s[p] != s[q]) == 1:
                        out.append(corners[[p, q]])
        else:
            raise ConfigError(
                f"{where}.shape: unknown shape {shape!r} (expected 'sphere', 'capsule' or 'box')"
            )
    return out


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
) -> pathlib.Path:
    """Writes the position and direction error per node, like the paper's Fig. 6.

    ``t_or_nodes`` (nodes,): node indices (integers) or times in s; ``pos_err``
    (nodes,) in m and ``dir_err`` (nodes,) in rad, drawn in mm and deg;
    ``tolerance_pos`` (m) and ``tolerance_dir`` (rad) are drawn as lines. The
    y axes are logarithmic when every value is > 0 and they span a decade or
    more (``log`` forces it on or off). Returns the path written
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
    with _style():
        fig = _new_figure(ERRORS_SIZE)
        axes = fig.subplots(2, 1, sharex=True)
        panels = [
            (pe * 1e3, tolerance_pos, 1e3, "position error (mm)", "tab:blue", "mm"),
            (np.degrees(de), tolerance_dir, math.degrees(1), "direction error (deg)", "tab:orange",
             "deg"),
        ]  # fmt: skip
        for ax, (y, tol, scale, label, color, unit) in zip(axes, panels):
            tol_u = None if tol is None else float(tol) * scale
            finite = y[np.isfinite(y)]
            peak = _fmt(float(finite.max())) if finite.size else "n/a"
            ax.plot(
                x,
                y,
                color=color,
                marker="o",
                markersize=2.5,
                linewidth=1.2,
                label=f"{label.split(' (')[0]} (max {peak} {unit})",
            )
            if tol_u is not None:
                ax.axhline(
                    tol_u,
                    color="tab:red",
                    linestyle="--",
                    linewidth=1.2,
                    label=f"tolerance {_fmt(tol_u)} {unit}",
                )
            if log if log is not None else _use_log(y, tol_u):
                ax.set_yscale("log")
            else:
                ax.set_ylim(bottom=0)
            ax.set_ylabel(label)
            ax.grid(True, which="major", alpha=0.4)
            ax.grid(True, which="minor", alpha=0.15)
            ax.legend(loc="upper right", fontsize=9)
        axes[-1].set_xlabel(xlabel)
        axes[-1].set_xlim(float(np.nanmin(x)), float(np.nanmax(x)) if x.size > 1 else None)
        fig.suptitle(title or "End-effector position and direction error along the path")
        fig.subplots_adjust(left=0.11, right=0.975, bottom=0.09, top=0.92, hspace=0.1)
        return _save(fig, path)


# ---------------------------------------------------------------------------
# configurations (Fig. 7)


def default_nodes(nodes: int, count: int = 6) -> list:
    """``count`` evenly spaced node indices from 0 to nodes - 1 (all if fewer)."""
    if nodes <= count:
        return list(range(nodes))
    return sorted({int(round(v)) for v in np.linspace(0, nodes - 1, count)})


def _node_colors(k: int):
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(v) for v in (np.linspace(0.0, 0.85, k) if k > 1 else [0.0])]


def _equal_limits(ax, pts: np.ndarray, margin: float = 0.06) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c = (lo + hi) / 2
    half = max(float(np.max(hi - lo)) / 2 * (1 + margin), 1e-3)
    ax.set_xlim(c[0] - half, c[0] + half)
    ax.set_ylim(c[1] - half, c[1] + half)
    ax.set_zlim(c[2] - half, c[2] + half)
    ax.set_box_aspect((1, 1, 1))


def draw_arm_3d(ax, arm, points: np.ndarray, color, label=None, boundaries=True) -> list:
    """Draws one configuration (points from :func:`arm_points`) on a 3D axes; returns the
    artists (links, joints, segment boundaries, end effector)."""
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


def _legend_proxies():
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


def _draw_obstacles(ax, lines) -> None:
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


def plot_configurations(
    arm,
    thetas,
    target_points,
    path: PathLike,
    nodes_to_draw: Optional[Sequence[int]] = None,
    obstacles: Optional[Sequence[dict]] = None,
    *,
    title: Optional[str] = None,
    elev: float = 22.0,
    azim: float = -58.0,
) -> pathlib.Path:
    """Writes the arm in 3D at several nodes with the target path, like the paper's Fig. 7.

    ``thetas`` (nodes, N, 2): the real active angles in rad; ``target_points``
    (nodes, 3) in m; ``nodes_to_draw``: node indices (default: 6 evenly spaced,
    first and last included). Links are lines, joints dots, segment boundaries
    squares, the end effector a star, one colour per node; the base is a
    triangle; axes are in m with equal scales. Returns the path written
    (:data:`CONFIGURATIONS_SIZE` times 100 dpi).
    """
    th = _thetas(arm, thetas)
    nodes = th.shape[0]
    targets = _points3("target_points", target_points, nodes)
    idx = default_nodes(nodes) if nodes_to_draw is None else [int(i) for i in nodes_to_draw]
    bad = [i for i in idx if not 0 <= i < nodes]
    if bad or not idx:
        raise ShapeError(f"nodes_to_draw: expected indices in 0..{nodes - 1}, got {bad or idx}")
    pts = arm_points(arm, th[idx])
    obs = obstacle_lines(obstacles)
    with _style():
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3d projection)

        fig = _new_figure(CONFIGURATIONS_SIZE)
        ax = fig.add_axes((0.0, 0.0, 0.72, 0.94), projection="3d")
        ax.plot(
            targets[:, 0], targets[:, 1], targets[:, 2], "k--", linewidth=1.2, label="target path"
        )
        colors = _node_colors(len(idx))
        for k, (i, p) in enumerate(zip(idx, pts)):
            draw_arm_3d(ax, arm, p, colors[k], label=f"node {i}")
            ax.plot(*targets[i], marker="x", markersize=8, color=colors[k], linestyle="none")
        base = np.asarray(arm.base)[:3, 3]
        ax.plot(*base, marker="^", markersize=10, color="black", linestyle="none")
        _draw_obstacles(ax, obs)
        every = [pts.reshape(-1, 3), targets, base[None]] + obs
        _equal_limits(ax, np.concatenate(every))
        ax.view_init(elev=elev, azim=azim)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        handles, _ = ax.get_legend_handles_labels()
        handles = [h for h in handles if h.get_label() != "target path"]
        ax.legend(
            handles=_legend_proxies() + handles,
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
        return _save(fig, path)


# ---------------------------------------------------------------------------
# cables


def plot_cables(t, displacements, path: PathLike, *, title: Optional[str] = None) -> pathlib.Path:
    """Writes the cable displacements per node, one panel per segment.

    ``t`` (nodes,): node indices (integers) or times in s; ``displacements``
    (nodes, N, k) in m, e.g. ``arm.cable_displacements(theta)`` per node, drawn
    in mm (positive = paid out, as :meth:`Arm.cable_displacements` defines it).
    The figure is :func:`cables_size` (N) inches at 100 dpi.
    """
    d = np.asarray(displacements, dtype=np.float64)
    if d.ndim != 3 or d.shape[0] < 1:
        raise ShapeError(f"displacements: expected shape (nodes, N, k), got {d.shape}")
    nodes, nseg, k = d.shape
    x, xlabel = _xaxis(t, nodes)
    with _style():
        fig = _new_figure(cables_size(nseg))
        axes = np.atleast_1d(fig.subplots(nseg, 1, sharex=True, squeeze=False)[:, 0])
        colors = [f"C{j % 10}" for j in range(k)]
        for i, ax in enumerate(axes):
            for j in range(k):
                ax.plot(x, d[:, i, j] * 1e3, color=colors[j], linewidth=1.3, label=f"cable {j + 1}")
            ax.axhline(0.0, color="0.5", linewidth=0.6)
            ax.set_ylabel(f"segment {i + 1}\n(mm)")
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
        return _save(fig, path)
