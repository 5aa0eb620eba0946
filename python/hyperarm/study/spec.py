"""Study files: a design space and a task (docs/studies.md#the-study-file).

A study file is TOML::

    [design]                      # the design space
    segments = [3, 4, 5]          # a list: these values
    subsegments = {min = 4, max = 8, step = 2}       # a range with a step
    link_length = {min = 0.08, max = 0.12, count = 3}  # m, count values
    joint_limit_deg = 15.0        # one value: fixed
    routing_radius = [0.015, 0.02]  # m, the cable holes' radius

    [path]        # a path to track (the [path] table of a task file)
    [[target]]    # targets to reach: position (m), optionally direction
    [region]      # a box to cover: min, max (m), resolution (m)
    [[obstacle]]  # optional obstacles, [avoidance], [objectives], [solver]
    [arm]         # settings every design shares: base, cables
    [study]       # seed, sampling, samples, chunk, best, best_count, pareto

:func:`study` takes the same tables as keyword arguments. Every key and
value is checked before any design runs: an error is a
:class:`~hyperarm.ConfigError` that names the file, the key and the value.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import pathlib
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from .._io import read_text
from ..config import (
    build_path,
    read_toml,
    redundancy_options,
    solver_options,
    task_from_tables,
)
from ..errors import ConfigError
from ..paths import Path
from . import checks
from .checks import REGION_RESOLUTION
from .columns import HEAD, PARAMETERS, TAIL, measured

__all__ = ["StudySpec", "Design", "load_study", "parse_study", "study_from_tables", "TABLES"]

#: The tables of a study file.
TABLES = (
    "design",
    "path",
    "target",
    "region",
    "obstacle",
    "avoidance",
    "objectives",
    "solver",
    "arm",
    "study",
)


#: [study] keys that change no row of the table (so not the fingerprint).
_NO_ROWS = ("chunk", "best", "best_count", "pareto")


@dataclass(frozen=True)
class Design:
    """One design of a study: its index, its seed and its parameter values."""

    index: int
    seed: int
    params: dict[str, Any]

    def arm_kwargs(self, fixed: dict[str, Any]) -> dict[str, Any]:
        """The keyword arguments of :class:`~hyperarm.Arm` for this design."""
        p = self.params
        kw = {k: v for k, v in fixed.items() if k != "cables"}
        cables = dict(fixed.get("cables", {}))
        for key in ("segments", "subsegments", "joint_limit_deg"):
            if key in p:
                kw[key] = p[key]
        if "link_length" in p:
            ll = p["link_length"]
            kw["link_length"] = list(ll) if isinstance(ll, tuple) else ll
        if "arm_length" in p:
            from ..arm import Arm

            default = Arm()  # the core's defaults where the design gives none
            n = p.get("segments", default.segments) * p.get("subsegments", default.subsegments[0])
            kw["link_length"] = p["arm_length"] / n
        if "routing_radius" in p:
            cables["hole_radius"] = p["routing_radius"]
        if cables:
            kw["cables"] = cables
        return kw


@dataclass
class StudySpec:
    """A checked study: the design space, the task and the settings.

    ``axes`` maps each varied parameter to its values (grid) or range
    (``{"min", "max"}``, random sampling); ``path`` is a
    :class:`~hyperarm.paths.Path` or None, ``targets`` a list of
    ``(position, direction or None)``, ``region`` ``{"min", "max",
    "resolution"}`` or None; ``track`` the options of :func:`~hyperarm.track`
    and ``redundancy`` its ``objectives`` / ``obstacles`` / ``avoidance``.
    """

    source: str
    axes: dict[str, Any]
    sampling: str = "grid"
    samples: Optional[int] = None
    seed: int = 0
    arm: dict[str, Any] = field(default_factory=dict)
    path: Any = None
    targets: list[Any] = field(default_factory=list)
    region: Optional[dict[str, Any]] = None
    track: dict[str, Any] = field(default_factory=dict)
    redundancy: dict[str, Any] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)
    tables: dict[str, Any] = field(default_factory=dict)

    @property
    def parameters(self) -> list[str]:
        """The parameter columns of the table, in table order."""
        return [k for k in PARAMETERS if k in self.axes]

    @property
    def metrics(self) -> list[str]:
        """The metric columns this task measures, in table order."""
        obstacles = bool(self.redundancy.get("obstacles"))
        return measured(self.path is not None, obstacles, bool(self.targets), bool(self.region))

    @property
    def columns(self) -> list[str]:
        """Every column of the results table, in order."""
        return [*HEAD, *self.parameters, *self.metrics, *TAIL]

    def __len__(self) -> int:
        if self.sampling == "random":
            return int(self.samples or 0)
        return math.prod(len(v) for v in self.axes.values())

    def designs(self) -> list[Design]:
        """Every design, in index order (deterministic: the same study gives the
        same designs and seeds)."""
        names = self.parameters
        out = []
        if self.sampling == "grid":
            combos = itertools.product(*(self.axes[k] for k in names))
            for i, values in enumerate(combos):
                out.append(Design(i, design_seed(self.seed, i), dict(zip(names, values))))
            return out
        for i in range(len(self)):
            seed = design_seed(self.seed, i)
            rng = np.random.default_rng(seed)
            out.append(Design(i, seed, {k: _draw(rng, self.axes[k]) for k in names}))
        return out

    def fingerprint(self) -> str:
        """A hash of everything that decides the table: two specs with the same
        fingerprint give the same rows."""
        tables = dict(self.tables)
        if "study" in tables:  # how the work is cut and ranked does not change a row
            tables["study"] = {k: v for k, v in tables["study"].items() if k not in _NO_ROWS}
        h = hashlib.sha256(json.dumps(_plain(tables), sort_keys=True).encode())
        if self.path is not None:
            h.update(np.ascontiguousarray(self.path.positions).tobytes())
            h.update(np.ascontiguousarray(self.path.directions).tobytes())
        return h.hexdigest()[:16]

    def run(self, out=None, **options: Any):
        """Runs the study: see :func:`hyperarm.study.run` for ``out`` and the options."""
        from .runner import run

        return run(self, out, **options)

    def describe(self) -> dict[str, Any]:
        """The study's settings (JSON-friendly) for study.json."""
        return {"source": self.source, "designs": len(self), **_plain(self.tables)}


def design_seed(seed: int, index: int) -> int:
    """The seed of design ``index`` of a study with ``seed``: the same on every
    machine and backend, independent of how designs are grouped into tasks."""
    return int(np.random.SeedSequence([seed, index]).generate_state(1, np.uint32)[0])


def _draw(rng: np.random.Generator, axis: Any) -> Any:
    if isinstance(axis, dict):
        lo, hi = axis["min"], axis["max"]
        if axis["integer"]:
            return int(rng.integers(lo, hi + 1))
        return float(rng.uniform(lo, hi))
    return axis[int(rng.integers(len(axis)))]


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return obj


# ---- reading ---------------------------------------------------------------


def load_study(path) -> StudySpec:
    """Reads and checks a study file (errors name the file, the key and the value)."""
    p = pathlib.Path(path)
    return parse_study(read_text(p, "study file"), source=str(p), base_dir=p.parent)


def parse_study(
    text: str, source: str = "<string>", base_dir: Optional[pathlib.Path] = None
) -> StudySpec:
    """Parses the text of a study file; see :func:`load_study`."""
    return study_from_tables(read_toml(text, source), source, base_dir)


def study_from_tables(
    raw: dict[str, Any],
    source: str = "<study>",
    base_dir: Optional[pathlib.Path] = None,
    path: Any = None,
) -> StudySpec:
    """Checks the tables of a study (as read from TOML) and returns the spec;
    ``path``, a :class:`~hyperarm.paths.Path`, replaces a ``[path]`` table."""
    for top in raw:
        if top not in TABLES:
            raise ConfigError(
                f"{source}: {top} is not a known table; expected one of {list(TABLES)}"
            )
    if "design" not in raw:
        raise ConfigError(f"{source}: design is required: the table of design parameters")
    settings = checks.study_settings(source, raw.get("study", {}))
    axes = checks.design_axes(source, raw["design"], settings["sampling"])
    arm = checks.fixed_arm(source, raw.get("arm", {}), axes)
    spec = StudySpec(
        source=source,
        axes=axes,
        sampling=settings.pop("sampling"),
        samples=settings.pop("samples", None),
        seed=settings.pop("seed"),
        arm=arm,
        settings=settings,
        tables={k: raw[k] for k in TABLES if k in raw},
    )
    _task(spec, raw, base_dir, path)
    checks.consistent(spec)
    return spec


def _task(spec: StudySpec, raw: dict[str, Any], base_dir: Optional[pathlib.Path], path) -> None:
    """Reads the task tables into ``spec`` (the path and solver through the
    task-file checks, so their messages are the same)."""
    src = spec.source
    task_tables = {
        k: raw[k] for k in ("path", "solver", "obstacle", "avoidance", "objectives") if k in raw
    }
    task = task_from_tables(task_tables, src, base_dir)
    spec.track = solver_options(task)
    spec.redundancy = redundancy_options(task)
    if "path" in raw:
        spec.path = build_path(task)
    if path is not None:
        if not isinstance(path, Path) or "path" in raw:
            raise ConfigError(f"{src}: path must be a hyperarm.paths.Path or a [path] table")
        spec.path = path
    spec.targets = checks.targets(src, raw.get("target", []))
    spec.region = checks.region(src, raw["region"], REGION_RESOLUTION) if "region" in raw else None
    if spec.path is None and not spec.targets and spec.region is None:
        raise ConfigError(
            f"{src}: the task has nothing to evaluate: give a [path], [[target]] or [region]"
        )
    if spec.redundancy.get("obstacles") and spec.path is None:
        raise ConfigError(f"{src}: obstacle needs a [path]: clearance is measured along the path")
