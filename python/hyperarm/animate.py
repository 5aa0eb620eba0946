"""Deprecated: the animation is :mod:`hyperarm.viz.animate`; this module re-exports it."""

import warnings

from .viz.animate import *  # noqa: F403
from .viz.animate import __all__  # noqa: F401

warnings.warn(
    "hyperarm.animate is deprecated; use hyperarm.viz.animate", DeprecationWarning, stacklevel=2
)
