"""Design studies: arm designs swept over a task, locally or on Ray.

See docs/studies.md.

>>> import hyperarm as ha
>>> s = ha.study(
...     design={"segments": [2, 3], "joint_limit_deg": [10.0, 20.0]},
...     region={"min": [-0.3, -0.3, 0.0], "max": [0.3, 0.3, 0.6], "resolution": 0.1},
...     workspace_samples=65536,
... )
>>> len(s), s.parameters
(4, ['segments', 'joint_limit_deg'])
>>> r = s.run(workers=1)
>>> r.best("workspace_volume", 1)[0]["segments"]
3

``ha.study(...)`` (this module is callable) takes the tables of a study file
as keyword arguments; :func:`load` reads a study file. Either gives a
:class:`StudySpec` whose ``run(out=None, backend="local", ...)`` returns a
:class:`StudyResult`.
"""

from __future__ import annotations

import sys
import types
from typing import Any, Optional

from . import columns
from .runner import run
from .spec import Design, StudySpec, load_study, parse_study, study_from_tables
from .table import StudyResult

__all__ = [
    "study",
    "load",
    "run",
    "StudySpec",
    "StudyResult",
    "Design",
    "METRICS",
    "PARAMETERS",
    "parse_study",
]

#: Reads and checks a study file: :func:`hyperarm.study.spec.load_study`.
load = load_study
#: Every metric a study measures: name -> (unit, "min" or "max" is better, what it is).
METRICS = columns.METRICS
#: The design parameters a study can vary: name -> unit.
PARAMETERS = columns.PARAMETERS


def _targets(targets: Any) -> list[dict[str, Any]]:
    """``targets`` as [[target]] tables: dicts, or (position[, direction]) pairs."""
    out = []
    for t in targets:
        if isinstance(t, dict):
            out.append(dict(t))
        else:
            t = list(t)
            d = {"position": [float(x) for x in t[0]]}
            if len(t) > 1 and t[1] is not None:
                d["direction"] = [float(x) for x in t[1]]
            out.append(d)
    return out


def study(
    design: dict[str, Any],
    *,
    path: Any = None,
    targets: Any = None,
    region: Optional[dict[str, Any]] = None,
    obstacles: Optional[list[dict[str, Any]]] = None,
    avoidance: Optional[dict[str, Any]] = None,
    objectives: Optional[dict[str, Any]] = None,
    solver: Optional[dict[str, Any]] = None,
    arm: Optional[dict[str, Any]] = None,
    **settings: Any,
) -> StudySpec:
    """A study from the tables of a study file given as arguments: ``design``
    (the design space), ``path`` (a :class:`~hyperarm.paths.Path` or a
    ``[path]`` table), ``targets`` (dicts with ``position`` and optionally
    ``direction``, or such pairs), ``region``, ``obstacles``, ``avoidance``,
    ``objectives``, ``solver`` (a ``[solver]`` table), ``arm`` (settings all
    designs share) and the ``[study]`` settings (``seed``, ``sampling``,
    ``samples``, ``chunk``, ``best``, ``best_count``, ``pareto``,
    ``workspace_samples``). Raises :class:`~hyperarm.ConfigError` naming the
    key and the value for anything invalid."""
    raw: dict[str, Any] = {"design": design}
    given_path = None
    if isinstance(path, dict):
        raw["path"] = path
    elif path is not None:
        given_path = path
    for key, value in (
        ("target", _targets(targets) if targets is not None else None),
        ("region", region),
        ("obstacle", obstacles),
        ("avoidance", avoidance),
        ("objectives", objectives),
        ("solver", solver),
        ("arm", arm),
        ("study", settings or None),
    ):
        if value is not None:
            raw[key] = value
    return study_from_tables(raw, "study", path=given_path)


class _CallableModule(types.ModuleType):
    """``hyperarm.study(...)`` is :func:`study`; the module keeps its functions."""

    def __call__(self, *args: Any, **kwargs: Any) -> StudySpec:
        return study(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
