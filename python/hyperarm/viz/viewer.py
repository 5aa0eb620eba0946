"""A self-contained interactive 3D viewer of a trajectory, as one HTML file.

:func:`write_html` computes, in Python, the joint centres of the real arm at
every node and embeds them as JSON in one HTML file together with a small
JavaScript renderer that draws line segments and points on a ``<canvas>``.
The file needs no network, no CDN and no plug-in: open it in any browser.

In the page: drag to rotate, wheel (or pinch) to zoom, shift-drag to pan,
double-click to reset the view; the slider, the play button and the arrow
keys move over the nodes (space plays or pauses). The address may end with
``#node=K`` to open at node index K, or ``#play`` to start playing.

The page records script errors in ``<div id="errors">`` (shown in red) and
counts the frames drawn in ``document.body.dataset.rendered``, which is what
the tests read back from headless Chromium.

The page is package data, ``hyperarm/viz/assets/``: ``viewer.html`` (the page,
with the script that runs first and records every script error),
``viewer.css`` and ``viewer.js`` (the renderer). :func:`html_document` fills
the page's ``@TITLE@``, ``@CSS@``, ``@JS@`` and ``@DATA@`` with the title,
the two files and the data.
"""

from __future__ import annotations

import functools
import html
import importlib.resources
import inspect
import json
import os
import pathlib
from typing import Optional, Sequence, Union

import numpy as np

from .._io import write_text_atomic
from ..errors import ShapeError
from .geometry import arm_points, checked_points3, checked_thetas, obstacle_lines, segment_starts

__all__ = ["write_html", "html_document", "CLOUD_MAX_POINTS"]

PathLike = Union[str, os.PathLike]

_DECIMALS = 6  # positions rounded to 1 micrometre in the file
_CLOUD_DECIMALS = 4  # cloud points rounded to 0.1 mm, their values to 0.001

#: The most points of a cloud the page holds (``cloud=``): about 30 bytes
#: each, so the page stays under about 300 kB of cloud.
CLOUD_MAX_POINTS = 10_000


@functools.cache
def _asset(name: str) -> str:
    """The text of the viewer's file ``name`` (``viewer.html``, ``viewer.css``,
    ``viewer.js``) from the package data."""
    return (importlib.resources.files(__package__) / "assets" / name).read_text(encoding="utf-8")


def _flat(a) -> list:
    """A float array as a flat list rounded to the file's precision (NaN as null)."""
    out = []
    for v in np.asarray(a, dtype=np.float64).ravel():
        out.append(round(float(v), _DECIMALS) if np.isfinite(v) else None)
    return out


def _optional(name: str, a, nodes: int):
    if a is None:
        return None
    v = np.asarray(a, dtype=np.float64).ravel()
    if v.shape != (nodes,):
        raise ShapeError(f"{name}: expected shape ({nodes},), got {np.shape(a)}")
    return [float(x) if np.isfinite(x) else None for x in v]


def _cloud(cloud, label: str) -> dict:
    """The page's fields of a point cloud (``cloud``, ``cloud_values``,
    ``cloud_label``), checked."""
    if cloud is None:
        return {"cloud": [], "cloud_values": [], "cloud_label": str(label)}
    points, values = cloud
    pts = np.asarray(points, dtype=np.float64)
    val = np.asarray(values, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1:] != (3,) or val.shape != (pts.shape[0],):
        raise ShapeError(
            f"cloud: expected points (k, 3) and values (k,), got {pts.shape} and {val.shape}"
        )
    if len(pts) > CLOUD_MAX_POINTS:
        raise ShapeError(f"cloud: at most {CLOUD_MAX_POINTS} points, got {len(pts)}")
    if not (np.isfinite(pts).all() and np.isfinite(val).all()):
        raise ShapeError("cloud: points and values must be finite")
    return {
        "cloud": np.round(pts, _CLOUD_DECIMALS).ravel().tolist(),
        "cloud_values": np.round(np.clip(val, 0.0, 1.0), 3).tolist(),
        "cloud_label": str(label),
    }


def html_document(
    arm,
    thetas,
    target_points,
    title: str = "hyperarm trajectory",
    obstacles: Optional[Sequence[dict]] = None,
    *,
    pos_err=None,
    dir_err=None,
    t=None,
    node_ids=None,
    lines=None,
    cloud=None,
    cloud_label: str = "value",
) -> str:
    """The text of the viewer page: one self-contained HTML document showing the
    arm in 3D over the nodes.

    ``thetas`` (nodes, N, 2): the real active angles in rad; ``target_points``
    (nodes, 3) in m; ``obstacles``: dicts as in :mod:`hyperarm.viz.geometry`;
    ``pos_err`` (m) and ``dir_err`` (rad), ``t`` (s) and ``node_ids``, each
    (nodes,), are shown in the readout when given; ``lines``: more polylines
    ((k, 3) arrays, m) drawn as the obstacles are (a workspace's outlines);
    ``cloud``: ``(points (k, 3) m, values (k,) in [0, 1])``, drawn as dots
    coloured by value (viridis, ``cloud_label`` names it in the legend),
    at most :data:`CLOUD_MAX_POINTS` (more is a ``ShapeError``: subsample
    first). The document holds every joint position per node, rounded to 1
    micrometre.
    """
    th = checked_thetas(arm, thetas)
    nodes = th.shape[0]
    targets = checked_points3("target_points", target_points, nodes)
    pts = arm_points(arm, th)
    ids = list(range(nodes)) if node_ids is None else [int(i) for i in np.ravel(node_ids)]
    if len(ids) != nodes:
        raise ShapeError(f"node_ids: expected {nodes} entries, got {len(ids)}")
    data = {
        "title": str(title),
        "arm": repr(arm),
        "segments": int(arm.segments),
        "nodes": nodes,
        "npoints": int(pts.shape[1]),
        "starts": [int(i) for i in segment_starts(arm)],
        "points": _flat(pts),
        "targets": _flat(targets),
        "base": _flat(np.asarray(arm.base)[:3, 3]),
        "node_ids": ids,
        "t": _optional("t", t, nodes),
        "pos_err": _optional("pos_err", pos_err, nodes),
        "dir_err": _optional("dir_err", dir_err, nodes),
        "obstacles": [_flat(ln) for ln in [*obstacle_lines(obstacles), *(lines or [])]],
        **_cloud(cloud, cloud_label),
    }
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False)
    payload = payload.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    return (
        _asset("viewer.html")
        .replace("@TITLE@", html.escape(str(title)))
        .replace("@CSS@", _asset("viewer.css"))
        .replace("@JS@", _asset("viewer.js"))
        .replace("@DATA@", payload)
    )


def write_html(arm, thetas, target_points, path: PathLike, *args, **kwargs) -> pathlib.Path:
    """Writes :func:`html_document` ``(arm, thetas, target_points, *args, **kwargs)``
    to ``path``, one self-contained HTML file; returns the path.

    The other arguments are those of :func:`html_document`: ``title``,
    ``obstacles``, and the readout's ``pos_err``, ``dir_err``, ``t`` and
    ``node_ids``. Written atomically.
    """
    text = html_document(arm, thetas, target_points, *args, **kwargs)
    write_text_atomic(path, text)
    return pathlib.Path(path)


def _signature_with_path() -> inspect.Signature:
    """:func:`html_document`'s parameters with ``path`` after the first three, so that
    ``help(write_html)`` and editors show what it takes."""
    sig = inspect.signature(html_document)
    params = list(sig.parameters.values())
    path = inspect.Parameter("path", inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation="PathLike")
    return sig.replace(
        parameters=[*params[:3], path, *params[3:]], return_annotation="pathlib.Path"
    )


write_html.__signature__ = _signature_with_path()  # type: ignore[attr-defined]
