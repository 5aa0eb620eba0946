"""The exception classes of hyperarm.

Every error raised by hyperarm derives from :class:`HyperarmError`. Errors
about the input also derive from :class:`ValueError` (or
:class:`FileNotFoundError` for a missing file, :class:`TimeoutError` for a
run over its time limit), so code that already catches those keeps working.
Each class maps one-to-one to a variant of the Rust core's ``Error`` enum, or
to a check made by the Python layer.
"""

from __future__ import annotations

__all__ = [
    "HyperarmError",
    "InvalidParameterError",
    "ShapeError",
    "DTypeError",
    "NonFiniteError",
    "JointLimitError",
    "ConfigError",
    "InputFileNotFoundError",
    "InputError",
    "OutputError",
    "PlanningError",
    "UnreachableError",
    "NotConvergedError",
    "TimeLimitError",
    "ClusterError",
    "InternalError",
    "CableTensionError",
]


class HyperarmError(Exception):
    """Base class of every hyperarm error."""


class InvalidParameterError(HyperarmError, ValueError):
    """A parameter breaks a rule; the message names the field, the value and the rule."""


class ShapeError(HyperarmError, ValueError):
    """An array has the wrong shape or number of entries."""


class DTypeError(HyperarmError, ValueError):
    """An array is not made of real numbers."""


class NonFiniteError(HyperarmError, ValueError):
    """An input holds NaN or an infinity."""


class JointLimitError(HyperarmError, ValueError):
    """A joint angle lies outside its limit (eq. 28 of the paper)."""


class ConfigError(HyperarmError, ValueError):
    """A task file or CSV file is malformed; the message names the file and the key."""


class InputFileNotFoundError(HyperarmError, FileNotFoundError):
    """An input file does not exist."""


class InputError(HyperarmError, OSError):
    """An input file exists but cannot be read (no permission, an I/O error)."""


class OutputError(HyperarmError, OSError):
    """An output file or folder cannot be written."""


class PlanningError(HyperarmError):
    """Planning failed: a node was not reached or a target is out of reach."""


class UnreachableError(PlanningError):
    """A target lies beyond what the arm can reach within its limits."""


class NotConvergedError(PlanningError):
    """An iterative solver stopped before meeting its tolerance."""


class TimeLimitError(PlanningError, TimeoutError):
    """A tracking run exceeded its wall-clock budget (the ``time_limit``
    option, s); the message gives the limit, the time spent and the nodes done."""


class ClusterError(HyperarmError, ConnectionError):
    """A compute cluster (a study's Ray backend) cannot be reached or used; the
    message names the address given and why."""


class InternalError(HyperarmError):
    """A bug in hyperarm; please report it with the message."""


class CableTensionError(HyperarmError, ValueError):
    """No cable tensions within ``min_tension`` and ``max_tension`` hold a pose;
    the message names the cable and segment, the tension it would need and the
    bound it would cross."""
