"""The checks of the scalar arguments the Python layer itself uses.

An argument passed on to the Rust core is checked there, by the bindings'
strict conversions (``crates/hyperarm-py/src/args.rs``) and the core's
bounds, and not here a second time. These helpers check what Python code
consumes itself (flags of the writers, a model name put into XML, the frames
and resolution of an animation), by the same rules and with the same kind of
message: an :class:`~hyperarm.InvalidParameterError` that names the
argument, shows the value and states the rule (docs/errors.md)::

    plots must be True or False, got 'no'
    name must be 1 to 64 ASCII letters, ..., got 'r\x00bot'
    fps must be in (0, 100], got NaN

The rules:

- a flag is a real ``bool`` (``numpy.bool_`` too); ``1``, ``"yes"`` or
  ``"no"`` are refused, not read as truthy;
- an integer is an ``int`` (or a numpy integer), never a ``bool``, a float
  (``2.0`` too) or a string; huge ones are checked against the range
  before anything converts them;
- a number is an ``int`` or a ``float`` (numpy scalars too), never a
  ``bool`` or a string, and finite unless the check allows infinities;
- a choice is one of the listed strings;
- values in messages are short: :func:`short` (``1e-300``, ``1e30``, not
  300 digits), :func:`shown` for anything else.
"""

from __future__ import annotations

import math
import numbers
import re
from typing import Any, Optional, Sequence

import numpy as np

from .errors import InvalidParameterError

__all__ = [
    "short",
    "shown",
    "boolean",
    "integer",
    "number",
    "real",
    "choice",
    "name",
    "NAME_RULE",
]


def short(v: Any) -> str:
    """A number as short text, the form the Rust core uses: ``NaN``, ``inf``,
    ``2000``, ``0.1``, ``1e-300``, ``1.7e308``, ``1e30`` (for an integer of
    31 digits)."""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, numbers.Integral):
        i = int(v)
        digits = str(abs(i))
        if len(digits) <= 16:
            return str(i)
        mant = digits[0] + ("." + digits[1:4].rstrip("0") if digits[1:4].rstrip("0") else "")
        return f"{'-' if i < 0 else ''}{mant}e{len(digits) - 1}"
    f = float(v)
    if math.isnan(f):
        return "NaN"
    if math.isinf(f):
        return "inf" if f > 0 else "-inf"
    a = abs(f)
    if a != 0.0 and not 1e-6 <= a < 1e16:
        m, _, e = repr(f).partition("e")
        if not e:  # repr gave positional digits: take the exponent form
            m, _, e = f"{f:.16e}".partition("e")
            m = m.rstrip("0").rstrip(".")
        return f"{m.removesuffix('.0')}e{int(e)}"
    text = np.format_float_positional(f, trim="-")
    return text


def shown(v: Any, limit: int = 40) -> str:
    """Any value as short text for a message: numbers by :func:`short`, text
    quoted and cut at ``limit`` characters, other objects by their type."""
    if isinstance(v, (numbers.Number, np.bool_)) and not isinstance(v, complex):
        return short(v)
    if isinstance(v, (str, bytes)):
        text = repr(v)
        return text if len(text) <= limit else text[: limit - 4] + "...'"
    if v is None:
        return "None"
    text = repr(v)
    if len(text) <= limit and "\n" not in text:
        return text
    return f"a {type(v).__name__}"


def _fail(name: str, rule: str, value: Any) -> InvalidParameterError:
    return InvalidParameterError(f"{name} must be {rule}, got {shown(value)}")


def boolean(name: str, value: Any) -> bool:
    """``value`` if it is ``True`` or ``False`` (a numpy bool too)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise _fail(name, "True or False", value)


def integer(name: str, value: Any, lo: Optional[int] = None, hi: Optional[int] = None) -> int:
    """``value`` as an ``int`` if it is an integer (not a bool, float or string)
    within ``lo`` and ``hi`` (both included, None for no bound)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        if isinstance(value, float) and math.isfinite(value) and abs(value) < 1e16:
            # repr keeps the float's look (5.0), which says why it is refused
            raise InvalidParameterError(f"{name} must be an integer, got {value!r}")
        raise _fail(name, "an integer", value)
    i = int(value)
    if lo is not None and i < lo:
        raise _fail(name, f">= {lo}", i)
    if hi is not None and i > hi:
        raise _fail(name, f"<= {hi}", i)
    return i


def _bounds(lo, hi, lo_open: bool, hi_open: bool) -> str:
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{short(lo)}, {short(hi)}{')' if hi_open else ']'}"
    if lo is not None:
        return f"{'>' if lo_open else '>='} {short(lo)}"
    return f"{'<' if hi_open else '<='} {short(hi)}"


def number(name: str, value: Any) -> float:
    """``value`` as a ``float`` if it is a real number (not a bool or a string);
    NaN and infinities pass, for a check that reports them with its own rule."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise _fail(name, "a number", value)
    try:
        return float(value)
    except OverflowError:  # an int beyond the double range
        return math.inf if value > 0 else -math.inf


def real(
    name: str,
    value: Any,
    lo: Optional[float] = None,
    hi: Optional[float] = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> float:
    """``value`` as a ``float`` if it is a finite real number (not a bool or a
    string) within the bounds: ``lo`` / ``hi`` included unless ``lo_open`` /
    ``hi_open``. ``unit`` is named in the message (``"deg"``, ``"Hz"``)."""
    f = number(name, value)
    units = f" {unit}" if unit else ""
    finite = math.isfinite(f)
    outside = finite and (
        (lo is not None and (f < lo or (lo_open and f == lo)))
        or (hi is not None and (f > hi or (hi_open and f == hi)))
    )
    if not finite or outside:
        rule = "finite" if lo is None and hi is None else _bounds(lo, hi, lo_open, hi_open)
        if not finite and rule != "finite":
            rule = f"finite and {rule}"
        raise InvalidParameterError(f"{name} must be {rule}{units}, got {shown(value)}")
    return f


def choice(name: str, value: Any, choices: Sequence[str]) -> str:
    """``value`` if it is one of the strings ``choices``."""
    if isinstance(value, str) and value in choices:
        return value
    listed = ", ".join(repr(c) for c in choices)
    raise _fail(name, f"one of {listed}", value)


#: What a model name (URDF robot, MJCF model) may hold: a letter or ``_``
#: first, then letters, digits, ``_``, ``-`` and ``.``; 1 to 64 characters
#: (ASCII). Such a name needs no escaping in XML, ROS or a file name.
NAME_RULE = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]{0,63}")


def name(arg: str, value: Any) -> str:
    """``value`` if it is a name by :data:`NAME_RULE`."""
    if isinstance(value, str) and NAME_RULE.fullmatch(value):
        return value
    raise _fail(
        arg,
        "1 to 64 ASCII letters, digits, '_', '-' or '.', starting with a letter or '_'",
        value,
    )
