"""Deprecated: the export is :mod:`hyperarm.interop.export`; this module re-exports it."""

import warnings

from .interop.export import *  # noqa: F403
from .interop.export import __all__ as _export_all
from .interop.export import rotation_to_quat, rotation_to_rpy, rpy_to_rotation

__all__ = [*_export_all, "rotation_to_rpy", "rpy_to_rotation", "rotation_to_quat"]

warnings.warn(
    "hyperarm.export is deprecated; use hyperarm.interop.export", DeprecationWarning, stacklevel=2
)
