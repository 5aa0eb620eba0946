"""Deprecated: the viewer is :mod:`hyperarm.viz.viewer`; this module re-exports it."""

import warnings

from .viz.viewer import *  # noqa: F403
from .viz.viewer import __all__  # noqa: F401

warnings.warn(
    "hyperarm.viewer is deprecated; use hyperarm.viz.viewer", DeprecationWarning, stacklevel=2
)
