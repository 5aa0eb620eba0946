"""Task files: a TOML description of the arm, the path, the solver and the
outputs of a tracking run (``hyperarm track --config task.toml``).

Every table and key is checked: an unknown key, a wrong type or a bad value
is a :class:`~hyperarm.ConfigError` that names the file, the key and the
problem ("path.nodes must be >= 2, got 0"). Relative file names inside a
task file are relative to the task file. See ``examples/*.toml``.
"""

from __future__ import annotations

import math
import pathlib
import re
import sys
import warnings
from dataclasses import dataclass, field
from typing import Any, Optional

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from . import _core
from ._io import read_text
from .errors import ConfigError, HyperarmError, InputFileNotFoundError

__all__ = ["TaskFile", "load_task", "parse_task", "task_from_tables", "SCHEMA"]

_NUM = (int, float)
_VEC = "vector3"
_LIST_OR_NUM = "number or list of numbers"

#: Allowed keys per table, with their types.
#: The Python kind of each kind of track option the core exports.
_OPTION_KINDS = {
    "number": _NUM,
    "number or None": _NUM,
    "integer": int,
    "flag": bool,
    "choice": str,
    "theta": list,
}


def toml_key(option: str) -> str:
    """The task-file key of a :func:`~hyperarm.track` option: ``solver.<option>``,
    ``solver.method`` for ``solver``, ``solver.approach.<x>`` for ``approach_<x>``."""
    if option == "solver":
        return "solver.method"
    if option.startswith("approach_"):
        return "solver.approach." + option[len("approach_") :]
    return "solver." + option


def _solver_tables() -> tuple[dict, dict]:
    """The [solver] and [solver.approach] schemas, from the core's option list."""
    solver: dict[str, Any] = {"tol_dir_deg": _NUM, "approach": dict}
    approach: dict[str, Any] = {}
    for option, kind in _core.TRACK_OPTION_KINDS.items():
        *table, key = toml_key(option).split(".")
        (approach if len(table) == 2 else solver)[key] = _OPTION_KINDS[kind]
    return solver, approach


_SOLVER, _APPROACH = _solver_tables()

SCHEMA: dict[str, dict[str, Any]] = {
    "arm": {
        "segments": int,
        "subsegments": "int or list of ints",
        "link_length": _LIST_OR_NUM,
        "joint_limit_deg": _NUM,
        "joint_limits": list,
        "base": list,
        "cables": dict,
        "link_mass": _LIST_OR_NUM,
        "link_com": list,
        "link_inertia": list,
        "gravity": _VEC,
    },
    "arm.cables": {
        "count": int,
        "hole_radius": _LIST_OR_NUM,
        "offset": _LIST_OR_NUM,
        "h1": _LIST_OR_NUM,
        "h2": _LIST_OR_NUM,
        "drum_radius": _LIST_OR_NUM,
    },
    "path": {
        "kind": str,
        "centre": _VEC,
        "normal": _VEC,
        "radius": _VEC,
        "eta_start_deg": _NUM,
        "eta_end_deg": _NUM,
        "eta_start": _NUM,
        "eta_end": _NUM,
        "start": _VEC,
        "end": _VEC,
        "file": str,
        "nodes": int,
        "direction": '"tangent" or vector3',
        "allow_unreachable": bool,
    },
    "solver": _SOLVER,
    "solver.approach": _APPROACH,
    "output": {
        "dir": str,
        "plots": bool,
        "cables": bool,
        "rate": _NUM,
        "profile": str,
        "timing": str,
        "all_axes": bool,
        "max_joint_speed": _LIST_OR_NUM,
        "max_joint_accel": _LIST_OR_NUM,
        "max_cable_speed": _LIST_OR_NUM,
        "max_motor_speed": _LIST_OR_NUM,
        "max_motor_accel": _LIST_OR_NUM,
        "approach_time": _NUM,
        "fail_on_limit": bool,
        "animate": bool,
        "html": bool,
    },
}

PATH_KINDS = ("paper-arc", "arc", "line", "waypoints")


@dataclass
class TaskFile:
    """A parsed task file: keyword arguments for :class:`~hyperarm.Arm`, the
    path specification, :func:`~hyperarm.track` options and output settings.
    (``hyperarm.config.Task``, its former name, is a deprecated alias.)"""

    source: str = "<defaults>"
    arm: dict[str, Any] = field(default_factory=dict)
    path: dict[str, Any] = field(default_factory=dict)
    solver: dict[str, Any] = field(default_factory=dict)
    output: dict[str, Any] = field(default_factory=dict)
    base_dir: pathlib.Path = field(default_factory=pathlib.Path.cwd)
    extra: dict[str, Any] = field(default_factory=dict)
    #: The keys whose value was typed on the command line, and the flag that set
    #: each (``{"solver.gain": "--gain"}``): their errors name the flag, not the
    #: file (:meth:`error`).
    flags: dict[str, str] = field(default_factory=dict)

    def where(self, key: str) -> str:
        """What the user typed to set ``key`` (``"solver.gain"``): its flag, or
        the task file and the key (``"task.toml: solver.gain"``)."""
        if key in self.flags:
            return self.flags[key]
        return key if self.source == "command line" else f"{self.source}: {key}"

    def error(self, key: str, problem: str) -> ConfigError:
        """A :class:`ConfigError` about ``key``, named as the user typed it."""
        return ConfigError(f"{self.where(key)} {problem}")

    def renamed(self, table: str, e: HyperarmError, keys: dict[str, str]) -> Optional[ConfigError]:
        """``e``, an error of the API whose message starts with a keyword of
        ``keys`` (API keyword -> key of ``table``), with that keyword named as
        the user typed it (:meth:`where`); None if it starts with none."""
        msg = _first_line(e)
        m = re.match(r"[A-Za-z_][A-Za-z0-9_.]*", msg)
        word = m.group(0) if m else ""
        for kw, key in sorted(keys.items(), key=lambda kv: -len(kv[0])):
            if word == kw or word.startswith(kw + ".") or msg.startswith(kw + "["):
                return ConfigError(self.where(f"{table}.{key}") + msg[len(kw) :])
        return None

    def in_table(self, table: str, e: HyperarmError) -> HyperarmError:
        """``e`` about the task's ``table``: as it is for the command line, else
        naming the task file and the table."""
        if self.source == "command line":
            return e
        return ConfigError(f"{self.source}: {table}: {_first_line(e)}")


def _first_line(e: BaseException) -> str:
    return str(e).splitlines()[0] if str(e) else type(e).__name__


def __getattr__(name: str) -> Any:
    if name == "Task":  # the former name of TaskFile, not the core's task rows
        warnings.warn(
            "hyperarm.config.Task is deprecated; use hyperarm.config.TaskFile",
            DeprecationWarning,
            stacklevel=2,
        )
        return TaskFile
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _err(src: str, key: str, problem: str) -> ConfigError:
    return ConfigError(f"{src}: {key} {problem}")


def _type_ok(value: Any, kind: Any) -> bool:
    if kind is bool:
        return isinstance(value, bool)
    if kind is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == _NUM:
        return isinstance(value, _NUM) and not isinstance(value, bool)
    if kind == _VEC:
        return (
            isinstance(value, list)
            and len(value) == 3
            and all(isinstance(v, _NUM) and not isinstance(v, bool) for v in value)
        )
    if kind == _LIST_OR_NUM:
        return _type_ok(value, _NUM) or (
            isinstance(value, list) and all(_type_ok(v, _NUM) for v in value)
        )
    if kind == "int or list of ints":
        return _type_ok(value, int) or (
            isinstance(value, list) and all(_type_ok(v, int) for v in value)
        )
    if kind == '"tangent" or vector3':
        return value == "tangent" or _type_ok(value, _VEC)
    return isinstance(value, kind)


def _kind_name(kind: Any) -> str:
    if isinstance(kind, str):
        return "a 3-vector of numbers" if kind == _VEC else f"a {kind}"
    if kind == _NUM:
        return "a number"
    return {
        bool: "true or false",
        int: "an integer",
        str: "a string",
        list: "a list",
        dict: "a table",
    }[kind]


def _check_table(src: str, name: str, table: Any, extra_tables: dict[str, Any]) -> dict:
    if not isinstance(table, dict):
        raise _err(src, name, "must be a table")
    schema = SCHEMA[name]
    for key, value in table.items():
        full = f"{name}.{key}"
        if key not in schema:
            raise _err(src, full, f"is not a known key; expected one of {sorted(schema)}")
        if not _type_ok(value, schema[key]):
            raise _err(src, full, f"must be {_kind_name(schema[key])}, got {value!r}")
        if isinstance(value, float) and not math.isfinite(value):
            raise _err(src, full, f"must be finite, got {value}")
    return table


#: Extra top-level tables other modules may register: name -> validator(src, value).
EXTRA_TABLES: dict[str, Any] = {}


def _register_redundancy_tables() -> None:
    # [objectives], [[obstacle]], [avoidance]: docs/redundancy.md
    from .redundancy import TABLES

    EXTRA_TABLES.update(TABLES)
    from .statics import TABLES as STATICS_TABLES

    EXTRA_TABLES.update(STATICS_TABLES)


_register_redundancy_tables()


def parse_task(
    text: str, source: str = "<string>", base_dir: Optional[pathlib.Path] = None
) -> TaskFile:
    """Parses the text of a task file; see :func:`load_task`."""
    return task_from_tables(read_toml(text, source), source, base_dir)


def read_toml(text: str, source: str) -> dict[str, Any]:
    """The tables of the TOML ``text``; a :class:`ConfigError` naming
    ``source`` when it is malformed or nested too deeply."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{source}: malformed TOML: {e}") from e
    except RecursionError:
        raise ConfigError(f"{source}: malformed TOML: nested too deeply") from None


def task_from_tables(
    raw: dict[str, Any], source: str = "<string>", base_dir: Optional[pathlib.Path] = None
) -> TaskFile:
    """Checks the tables of a task file already read (``{"arm": {...}, "path":
    {...}, ...}``, as :func:`parse_task` reads them from TOML)."""
    task = TaskFile(source=source, base_dir=base_dir or pathlib.Path.cwd())
    for top, value in raw.items():
        if top in EXTRA_TABLES:
            task.extra[top] = EXTRA_TABLES[top](source, value)
            continue
        if top not in ("arm", "path", "solver", "output"):
            raise _err(
                source,
                top,
                f"is not a known table; expected one of "
                f"{sorted(['arm', 'path', 'solver', 'output', *EXTRA_TABLES])}",
            )
        table = dict(_check_table(source, top, value, EXTRA_TABLES))
        if top == "arm" and "cables" in table:
            table["cables"] = dict(_check_table(source, "arm.cables", table["cables"], {}))
        if top == "solver" and "approach" in table:
            table["approach"] = dict(_check_table(source, "solver.approach", table["approach"], {}))
        setattr(task, top, table)
    _check_values(task)
    return task


def _check_values(task: TaskFile) -> None:
    p = task.path
    kind = p.get("kind", "paper-arc" if not p else None)
    if kind is None:
        raise task.error(
            "path.kind", f"is required when [path] is given; one of {list(PATH_KINDS)}"
        )
    if kind not in PATH_KINDS:
        raise task.error("path.kind", f"must be one of {list(PATH_KINDS)}, got {kind!r}")
    if p:
        p["kind"] = kind  # no [path] stays no path: the default, the paper's arc
    need = {"arc": ["centre", "normal", "radius"], "line": ["start", "end"], "waypoints": ["file"]}
    allowed = {
        "paper-arc": {"kind", "direction", "nodes"},
        "arc": {
            "kind",
            "centre",
            "normal",
            "radius",
            "eta_start_deg",
            "eta_end_deg",
            "eta_start",
            "eta_end",
            "nodes",
            "direction",
        },
        "line": {"kind", "start", "end", "nodes", "direction"},
        "waypoints": {"kind", "file", "direction"},
    }[kind]
    for key in need.get(kind, []):
        if key not in p:
            raise task.error(f"path.{key}", f"is required for path.kind = {kind!r}")
    for key in p:
        if key not in allowed and key != "allow_unreachable":  # any kind's nodes are checked
            raise task.error(f"path.{key}", f"does not apply to path.kind = {kind!r}")
    for a, b in (("eta_start", "eta_start_deg"), ("eta_end", "eta_end_deg")):
        if a in p and b in p:
            raise task.error(f"path.{a}", f"and path.{b} are both given; keep one")
    if "nodes" in p and p["nodes"] < 2:
        raise task.error("path.nodes", f"must be >= 2, got {p['nodes']}")
    s = task.solver
    if "tol_dir" in s and "tol_dir_deg" in s:
        raise task.error("solver.tol_dir", "and solver.tol_dir_deg are both given; keep one")
    if "tol_dir_deg" in s and not (math.isfinite(s["tol_dir_deg"]) and s["tol_dir_deg"] > 0):
        raise task.error(
            "solver.tol_dir_deg", f"must be finite and > 0 deg, got {s['tol_dir_deg']}"
        )
    approach = s.get("approach", {})
    for option, choices in _core.TRACK_CHOICES.items():
        table, key = (approach, option[9:]) if option.startswith("approach_") else (s, option)
        key = "method" if option == "solver" else key
        if key in table and table[key] not in choices:
            raise task.error(toml_key(option), f"must be one of {choices}, got {table[key]!r}")
    o = task.output
    profiles = ["smooth", *_core.RESAMPLE_PROFILES]
    if "profile" in o and o["profile"] not in profiles:
        raise task.error("output.profile", f"must be one of {profiles}, got {o['profile']!r}")
    # output.rate, output.timing and the limits are the core's to check, by
    # `hyperarm track` before it tracks (commands/track.py: _check_motion)
    a = task.arm
    if "joint_limit_deg" in a and "joint_limits" in a:
        raise task.error("arm.joint_limits", "and arm.joint_limit_deg are both given; keep one")


def load_task(path) -> TaskFile:
    """Reads and checks a task file."""
    p = pathlib.Path(path)
    return parse_task(read_text(p, "task file"), source=str(p), base_dir=p.parent)


def build_arm(task: TaskFile):
    """The :class:`~hyperarm.Arm` of a task (errors name the file and the key)."""
    from .arm import Arm

    try:
        return Arm(**task.arm)
    except HyperarmError as e:
        raise task.renamed("arm", e, {k: k for k in SCHEMA["arm"]}) or task.in_table(
            "arm", e
        ) from e


def build_path(task: TaskFile):
    """The :class:`~hyperarm.paths.Path` of a task."""
    from . import paths

    p = dict(task.path)
    kind = p.pop("kind", "paper-arc")
    direction = p.pop("direction", None)
    try:
        if kind == "paper-arc":
            base = paths.paper_arc() if "nodes" not in p else None
            if base is not None and direction is None:
                return base
            a = paths.PAPER_ARC
            return paths.arc(
                a["centre"],
                a["normal"],
                a["radius"],
                a["eta_start"],
                a["eta_end"],
                p.get("nodes", a["nodes"]),
                direction=paths.PAPER_DIRECTION if direction is None else direction,
            )
        if kind == "arc":
            _check_eta_deg(task, p)
            start = p["eta_start"] if "eta_start" in p else math.radians(p.get("eta_start_deg", 0))
            end = p["eta_end"] if "eta_end" in p else math.radians(p.get("eta_end_deg", 90))
            return paths.arc(
                p["centre"],
                p["normal"],
                p["radius"],
                start,
                end,
                p.get("nodes", 101),
                direction=direction or "tangent",
            )
        if kind == "line":
            return paths.line(
                p["start"], p["end"], p.get("nodes", 21), direction=direction or "tangent"
            )
        f = pathlib.Path(p["file"])
        if not f.is_absolute():
            f = task.base_dir / f
        return paths.read_waypoints(f, direction=direction or "tangent")
    except InputFileNotFoundError as e:
        raise InputFileNotFoundError(f"{task.where('path.file')}: {e}") from e
    except ConfigError:
        raise
    except HyperarmError as e:
        # the core names a line's ends line.start / line.end, an arc's arc.normal
        keys = {k: k for k in task.path}
        keys.update({f"{kind}.{k}": k for k in task.path})
        raise task.renamed("path", e, keys) or task.in_table("path", e) from e


def _check_eta_deg(task: TaskFile, p: dict) -> None:
    """The arc's central angles typed in degrees, checked in degrees (the core
    checks them again in rad, and would report them so)."""
    for key in ("eta_start_deg", "eta_end_deg"):
        if key in p and not math.isfinite(p[key]):
            raise task.error(f"path.{key}", f"must be finite (deg), got {p[key]}")
    if "eta_start_deg" in p and "eta_end_deg" in p and p["eta_start_deg"] == p["eta_end_deg"]:
        raise task.error(
            "path.eta_end_deg",
            f"must be different from the start, {p['eta_start_deg']:g} deg, got "
            f"{p['eta_end_deg']:g} deg",
        )


def solver_options(task: TaskFile) -> dict[str, Any]:
    """The :func:`~hyperarm.track` options of a task's [solver] table."""
    s = dict(task.solver)
    out: dict[str, Any] = {}
    approach = s.pop("approach", {})
    if "method" in s:
        out["solver"] = s.pop("method")
    if "tol_dir_deg" in s:
        out["tol_dir"] = math.radians(s.pop("tol_dir_deg"))
    out.update(s)
    for k, v in approach.items():
        out[f"approach_{k}"] = v
    return out


def redundancy_options(task: TaskFile) -> dict[str, Any]:
    """The ``objectives``, ``obstacles`` and ``avoidance`` arguments of
    :func:`~hyperarm.track` from a task's ``[objectives]``, ``[[obstacle]]``
    and ``[avoidance]`` tables (only those given)."""
    out: dict[str, Any] = {}
    for table, key in (
        ("objectives", "objectives"),
        ("obstacle", "obstacles"),
        ("avoidance", "avoidance"),
    ):
        if table in task.extra:
            out[key] = task.extra[table]
    if "tensions" in out.get("objectives", {}):
        # the tensions kept in tracking are those of [statics] (docs/statics.md)
        from .statics import payload_of  # noqa: PLC0415

        statics = task.extra.get("statics") or {}
        objectives = dict(out["objectives"])
        for k in ("min_tension", "max_tension"):
            if k in statics:
                objectives[k] = statics[k]
        objectives["payload"] = payload_of(statics)
        out["objectives"] = objectives
    return out
