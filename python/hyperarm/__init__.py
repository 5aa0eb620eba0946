"""hyperarm: kinematics and trajectory planning of hybrid active and passive
cable-driven segmented hyper-redundant manipulators by kinematic equivalence.

>>> import hyperarm as ha
>>> arm = ha.Arm.paper()               # 5 segments x 6 subsegments, 0.1 m, +-15 deg
>>> T = arm.fk([0.0] * 10)             # straight arm: end at z = 3 m
>>> float(T[2, 3])
3.0
"""

from ._core import MAX_SEGMENTS, MAX_SUBSEGMENTS, __version__
from .arm import DH_DTYPE, Arm
from .errors import *  # noqa: F403
from .errors import __all__ as _errors_all

__all__ = ["Arm", "DH_DTYPE", "MAX_SEGMENTS", "MAX_SUBSEGMENTS", "__version__", *_errors_all]
