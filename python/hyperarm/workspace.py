"""The arm's workspace as a voxel map (docs/reach.md#workspace).

:func:`workspace` finds the reachable voxels by a flood fill over the
voxel grid (each new voxel reached by a damped least-squares step of a
neighbour's joint angles within the joint limits of eq. 28, confirmed on
the full chain), on all cores, the GIL released, Ctrl-C stops it. Every
voxel the map holds is reachable. A voxel's *dexterity* is the share of
``direction_bins`` directions spread over the sphere that the end axis
reaches in its dexterity cell (a cube of voxels sized to the samples),
from ``samples`` configurations drawn uniformly in the joint box: it
converges from below with the samples, and the cell shrinks with them.

>>> import hyperarm as ha
>>> w = ha.workspace(ha.Arm(segments=2, subsegments=3), resolution=0.05, samples=1 << 16)
>>> bool(w.contains([0.0, 0.0, 0.55])), bool(w.contains([0.0, 0.0, -0.5]))
(True, False)
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Optional, Union

import numpy as np

from . import _core, _io
from .errors import OutputError

__all__ = ["workspace", "Workspace", "Slice"]


@dataclass(frozen=True)
class Slice:
    """A plane of the map through the base axis at ``azimuth`` (rad about the
    base z-axis): ``dexterity[j, i]`` is the cell at ``origin + (i h, j h)``
    along (``radial``, ``axis``) from the base ``centre`` (m)."""

    azimuth: float
    resolution: float
    centre: np.ndarray
    radial: np.ndarray
    axis: np.ndarray
    origin: np.ndarray
    dexterity: np.ndarray

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(s_min, s_max, t_min, t_max) of the cell edges (m), for imshow."""
        h = self.resolution
        rows, cols = self.dexterity.shape
        s0, t0 = self.origin - 0.5 * h
        return (s0, s0 + cols * h, t0, t0 + rows * h)


class Workspace:
    """A workspace map (built by :func:`workspace` or read by :meth:`load`)."""

    def __init__(self, core_map: _core.Workspace):
        self._map = core_map

    resolution = property(lambda self: self._map.resolution, doc="Voxel side (m).")
    origin = property(
        lambda self: np.array(self._map.origin), doc="Low corner of voxel (0, 0, 0) (m)."
    )
    dims = property(lambda self: tuple(self._map.dims), doc="Voxels along x, y, z.")
    samples = property(lambda self: self._map.samples, doc="Configurations sampled.")
    direction_bins = property(lambda self: self._map.direction_bins, doc="Direction bins.")
    reached_voxels = property(lambda self: self._map.reached_voxels, doc="Reached voxels.")
    volume = property(lambda self: self._map.volume, doc="Volume of the reached voxels (m^3).")
    reach = property(lambda self: self._map.reach, doc="Reach of the map's arm (m).")

    @property
    def bounds(self) -> Optional[tuple[np.ndarray, np.ndarray]]:
        """Low and high corners (m) of the reached voxels' box, or None."""
        b = self._map.bounds
        return None if b is None else (np.array(b[0]), np.array(b[1]))

    def matches(self, arm: _core.Arm) -> bool:
        """Whether the map was built for ``arm`` (segments, limits, base)."""
        return self._map.matches(arm)

    def contains(self, points: Any) -> Any:
        """Whether the voxel of each point (3,) or (k, 3) (m) is reached."""
        return self._map.contains(points)

    def dexterity(self, points: Any) -> Any:
        """The dexterity in [0, 1] at each point (3,) or (k, 3) (0: not reached)."""
        return self._map.dexterity(points)

    def voxels(self, max_points: Optional[int] = None) -> tuple[np.ndarray, np.ndarray]:
        """The reached voxels' centres (m, 3) (m) and dexterities (m,); with
        ``max_points``, at most that many: every ``ceil(voxels / max_points)``-th
        one in the map's order (x fastest, then y, then z)."""
        return self._map.voxels(max_points)

    def slice(self, azimuth: float = 0.0) -> Slice:
        """The plane through the base axis at ``azimuth`` (rad)."""
        d = self._map.slice(azimuth)
        return Slice(
            azimuth=d["azimuth"],
            resolution=d["resolution"],
            centre=np.array(d["centre"]),
            radial=np.array(d["radial"]),
            axis=np.array(d["axis"]),
            origin=np.array(d["origin"]),
            dexterity=d["dexterity"],
        )

    def to_bytes(self) -> bytes:
        """The map in the workspace file format (docs/reach.md#file)."""
        return self._map.to_bytes()

    @classmethod
    def from_bytes(cls, data: bytes) -> Workspace:
        """A map from :meth:`to_bytes`; ``InvalidParameterError`` naming the
        field of a damaged file."""
        return cls(_core.Workspace.from_bytes(bytes(data)))

    def save(self, path: Union[str, os.PathLike[str]], *, force: bool = False) -> None:
        """Writes the map to ``path`` atomically; an existing file only with
        ``force`` (``OutputError`` otherwise)."""
        if os.path.exists(path) and not force:
            raise OutputError(f"{os.fspath(path)}: exists; pass force=True to overwrite it")
        _io.write_bytes_atomic(path, self.to_bytes())

    @classmethod
    def load(cls, path: Union[str, os.PathLike[str]]) -> Workspace:
        """Reads a map written by :meth:`save`."""
        try:
            with open(path, "rb") as f:
                data = f.read()
        except FileNotFoundError:
            from .errors import InputFileNotFoundError

            raise InputFileNotFoundError(f"{os.fspath(path)}: no such workspace file") from None
        return cls(_core.Workspace.from_bytes(data))

    def __repr__(self) -> str:
        return (
            f"Workspace(resolution={self.resolution} m, volume={self.volume:.4g} m^3, "
            f"voxels={self.reached_voxels}, samples={self.samples})"
        )


def workspace(
    arm: _core.Arm,
    resolution: float = 0.01,
    *,
    samples: Optional[int] = None,
    direction_bins: Optional[int] = None,
    seed: Optional[int] = None,
    max_memory: Optional[int] = None,
) -> Workspace:
    """The workspace map of ``arm`` at ``resolution`` (m, the voxel side).

    ``samples``: configurations to draw for the dexterity (rounded up to
    whole batches of 65 536; the core's default when None; the voxels
    reached do not depend on it); ``direction_bins`` in 1..=32;
    ``seed`` of the generators (the same map every run for the same inputs);
    ``max_memory`` (bytes) the build may take. A ``resolution`` that would
    need more is refused before any work with the finest one that fits (and
    a ``max_memory`` too small for the coarsest map, with what it needs).
    """
    return Workspace(
        _core.Workspace.build(arm, resolution, samples, direction_bins, seed, max_memory)
    )
