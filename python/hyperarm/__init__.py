"""hyperarm: kinematics and trajectory planning of hybrid active and passive
cable-driven segmented hyper-redundant manipulators by kinematic equivalence.

>>> import hyperarm as ha
>>> arm = ha.Arm.paper()               # 5 segments x 6 subsegments, 0.1 m, +-15 deg
>>> T = arm.fk([0.0] * 10)             # straight arm: end at z = 3 m
>>> round(float(T[2, 3]), 12)
3.0
>>> r = ha.track(arm, ha.paths.paper_arc())   # the paper's simulation (section V)
>>> bool(r.ok), r.theta.shape
(True, (101, 5, 2))
"""

from . import paths, study
from ._core import MAX_SEGMENTS, MAX_SUBSEGMENTS, __version__
from .arm import DEFAULT_MIN_TENSION, DH_DTYPE, Arm
from .errors import *  # noqa: F403
from .errors import __all__ as _errors_all
from .motion import Motion
from .reach import IKResult, ik, ik_many
from .tracking import Tracker, TrackResult, track
from .workspace import Workspace, workspace

__all__ = [
    "Arm",
    "DEFAULT_MIN_TENSION",
    "DH_DTYPE",
    "IKResult",
    "MAX_SEGMENTS",
    "MAX_SUBSEGMENTS",
    "Motion",
    "TrackResult",
    "Tracker",
    "Workspace",
    "__version__",
    "ik",
    "ik_many",
    "paths",
    "study",
    "track",
    "workspace",
    *_errors_all,
]
