"""Deprecated: the URDF reader is :mod:`hyperarm.interop.urdf_import`; this
module re-exports it, with :func:`arm_from_urdf` building a
:class:`hyperarm.Arm` when no class is given."""

import warnings

from .arm import Arm
from .interop import urdf_import as _urdf_import
from .interop.urdf_import import TOL, urdf_arm_parameters

__all__ = ["arm_from_urdf", "urdf_arm_parameters", "TOL"]


def arm_from_urdf(path, cls=None):
    """The :class:`hyperarm.Arm` (or ``cls``) a URDF file describes: use
    :meth:`hyperarm.Arm.from_urdf`."""
    return _urdf_import.arm_from_urdf(path, Arm if cls is None else cls)


warnings.warn(
    "hyperarm.urdf_import is deprecated; use hyperarm.interop.urdf_import "
    "(or hyperarm.Arm.from_urdf)",
    DeprecationWarning,
    stacklevel=2,
)
