"""Deprecated: the pictures are :mod:`hyperarm.viz.plots`, the geometry they
draw :mod:`hyperarm.viz.geometry` and the trajectory reader
:mod:`hyperarm.results`; this module re-exports them."""

import warnings

from .results import Trajectory, arm_from_summary, arm_settings_from_summary, read_trajectory
from .viz.figure import DPI, draw_arm_3d
from .viz.geometry import arm_points, obstacle_lines, segment_starts
from .viz.plots import *  # noqa: F403
from .viz.plots import __all__ as _plots_all

__all__ = [
    *_plots_all,
    "DPI",
    "draw_arm_3d",
    "arm_points",
    "segment_starts",
    "obstacle_lines",
    "Trajectory",
    "read_trajectory",
    "arm_from_summary",
    "arm_settings_from_summary",
]

warnings.warn(
    "hyperarm.plots is deprecated; use hyperarm.viz.plots (pictures), hyperarm.viz.geometry "
    "(arm_points, segment_starts, obstacle_lines) and hyperarm.results (read_trajectory, "
    "arm_from_summary)",
    DeprecationWarning,
    stacklevel=2,
)
