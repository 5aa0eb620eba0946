"""The checks of a study file's tables (docs/studies.md#the-study-file).

Each error names the file, the key, the value the user typed and the rule.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._core import MAX_SEGMENTS, MAX_SUBSEGMENTS
from ..config import SCHEMA
from ..errors import ConfigError, HyperarmError
from .columns import METRICS, PARAMETERS

__all__ = ["design_axes", "study_settings", "fixed_arm", "targets", "region", "consistent"]

#: Largest number of grid cells in a [region].
MAX_REGION_CELLS = 1_000_000
INTEGER_PARAMETERS = ("segments", "subsegments")
#: [arm] keys a study may fix for every design (the others are design parameters).
FIXED_ARM_KEYS = ("base", "cables")
#: Spacing of the region's grid when [region] gives no resolution (m).
REGION_RESOLUTION = 0.05
#: Configurations sampled for each design's workspace map: one batch of the
#: map's builder (it rounds up to whole batches of 65 536).
WORKSPACE_SAMPLES = 65536
BEST_COUNT = 10
#: The control rate (Hz) each design's motion is planned and sampled at for
#: its joint and cable speeds: their maxima within a few per cent of those
#: at 1 kHz at a fifth of the cost or less (docs/studies.md#the-metrics).
MOTION_RATE = 100.0
#: Keys of [study] and what they hold.
STUDY_KEYS = {
    "seed": "an integer >= 0 (default 0)",
    "sampling": '"grid" (default) or "random"',
    "samples": "an integer >= 1 (random sampling)",
    "chunk": "an integer >= 1: designs per task (default: chosen from the study's size)",
    "best": "a metric name",
    "best_count": f"an integer >= 1 (default {BEST_COUNT})",
    "pareto": "two metric names",
    "workspace_samples": f"an integer >= 1 (default {WORKSPACE_SAMPLES})",
    "motion_rate": f"a number > 0 (Hz, default {MOTION_RATE:g}): "
    "the rate the path's motion is sampled at",
}
#: The metric ``study.best`` defaults to: the first of these the task measures.
DEFAULT_BEST = ("max_error", "targets_reached", "workspace_volume")


def check_metric(src: str, key: str, name: Any) -> str:
    """``name`` if it is a metric, else a ConfigError naming ``key``."""
    if name not in METRICS:
        raise ConfigError(f"{src}: {key} must be one of {list(METRICS)}, got {name!r}")
    return name


def arm_error(src: str, params: dict, e: HyperarmError) -> ConfigError:
    """The error of a design whose arm cannot be built, naming its parameters."""
    shown = ", ".join(f"design.{k} = {v!r}" for k, v in params.items())
    return ConfigError(f"{src}: {shown}: {e}")


def _err(src: str, key: str, problem: str) -> ConfigError:
    return ConfigError(f"{src}: {key} {problem}")


def _is_num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _rule(src: str, key: str, v: Any) -> Any:
    """One value of design parameter ``key``, checked against its bounds."""
    if key in INTEGER_PARAMETERS:
        top = MAX_SEGMENTS if key == "segments" else MAX_SUBSEGMENTS
        if not _is_int(v):
            raise _err(src, f"design.{key}", f"must be an integer, got {v!r}")
        if not 1 <= v <= top:
            raise _err(src, f"design.{key}", f"must be in 1..{top}, got {v}")
        return v
    if key == "link_length" and isinstance(v, list):
        if not v or not all(_is_num(x) for x in v):
            raise _err(src, "design.link_length", f"per segment must be numbers (m), got {v!r}")
        return tuple(_rule(src, key, float(x)) for x in v)
    if not _is_num(v):
        raise _err(src, f"design.{key}", f"must be a number, got {v!r}")
    v = float(v)
    if key == "joint_limit_deg":
        if not (math.isfinite(v) and 0 < v < 90):
            raise _err(src, "design.joint_limit_deg", f"must be in (0, 90) deg, got {v:g}")
        return v
    if not (math.isfinite(v) and v > 0):
        raise _err(src, f"design.{key}", f"must be finite and > 0 m, got {v:g}")
    return v


def _range(src: str, key: str, t: dict[str, Any], sampling: str) -> Any:
    """A range table ``{min, max, count | step}``: its values (grid) or the
    range itself (random sampling)."""
    name = f"design.{key}"
    for k in t:
        if k not in ("min", "max", "count", "step"):
            raise _err(src, f"{name}.{k}", "is not a known key; expected min, max, count or step")
    for k in ("min", "max"):
        if k not in t:
            raise _err(src, f"{name}.{k}", "is required in a range")
        _rule(src, key, t[k])
    lo, hi = t["min"], t["max"]
    if not lo <= hi:
        raise _err(src, f"{name}.min", f"must be <= {name}.max = {hi!r}, got {lo!r}")
    integer = key in INTEGER_PARAMETERS
    if sampling == "random" and "count" not in t and "step" not in t:
        return {"min": lo, "max": hi, "integer": integer}
    if ("count" in t) == ("step" in t):
        raise _err(src, name, "needs exactly one of count or step for a grid")
    if "count" in t:
        n = t["count"]
        if integer:
            raise _err(src, f"{name}.count", "does not apply to integers; use step")
        if not (_is_int(n) and n >= 1):
            raise _err(src, f"{name}.count", f"must be an integer >= 1, got {n!r}")
        return [float(x) for x in np.linspace(lo, hi, n)] if n > 1 else [float(lo)]
    step = t["step"]
    ok = _is_int(step) if integer else _is_num(step)
    if not (ok and math.isfinite(step) and step > 0):
        kind = "an integer" if integer else "a number"
        raise _err(src, f"{name}.step", f"must be {kind} > 0, got {step!r}")
    n = int(math.floor((hi - lo) / step * (1 + 1e-12) + 1e-9)) + 1
    return [lo + i * step if integer else round(lo + i * step, 12) for i in range(n)]


def design_axes(src: str, table: Any, sampling: str) -> dict[str, Any]:
    """The [design] table: each parameter a value, a list of values or a range."""
    if not isinstance(table, dict):
        raise _err(src, "design", "must be a table of design parameters")
    if not table:
        raise _err(src, "design", f"is empty: give at least one of {list(PARAMETERS)}")
    if "link_length" in table and "arm_length" in table:
        raise _err(src, "design.link_length", "and design.arm_length are both given; keep one")
    axes: dict[str, Any] = {}
    for key in PARAMETERS:
        if key not in table:
            continue
        v = table[key]
        if isinstance(v, dict):
            axes[key] = _range(src, key, v, sampling)
        elif isinstance(v, list) and not (key == "link_length" and v and _is_num(v[0])):
            if not v:
                raise _err(src, f"design.{key}", "is empty: give at least one value")
            axes[key] = [_rule(src, key, x) for x in v]
        elif isinstance(v, list):  # link_length = [a, b]: two values of the overall length
            axes[key] = [_rule(src, key, x) for x in v]
        else:
            axes[key] = [_rule(src, key, v)]
    for key in table:
        if key not in PARAMETERS:
            raise _err(
                src, f"design.{key}", f"is not a design parameter; expected {list(PARAMETERS)}"
            )
    return axes


def study_settings(src: str, table: Any) -> dict[str, Any]:
    """The [study] table with its defaults filled in."""
    if not isinstance(table, dict):
        raise _err(src, "study", "must be a table")
    for key in table:
        if key not in STUDY_KEYS:
            raise _err(
                src, f"study.{key}", f"is not a known key; expected one of {list(STUDY_KEYS)}"
            )
    out: dict[str, Any] = {
        "seed": 0,
        "sampling": "grid",
        "best_count": BEST_COUNT,
        "workspace_samples": WORKSPACE_SAMPLES,
        "motion_rate": MOTION_RATE,
    }
    minimum = {"seed": 0, "samples": 1, "chunk": 1, "best_count": 1, "workspace_samples": 1}
    for key, low in minimum.items():
        if key in table:
            v = table[key]
            if not (_is_int(v) and v >= low):
                raise _err(src, f"study.{key}", f"must be an integer >= {low}, got {v!r}")
            out[key] = v
    if "motion_rate" in table:
        v = table["motion_rate"]
        if not _is_num(v):
            raise _err(src, "study.motion_rate", f"must be a number (Hz), got {v!r}")
        out["motion_rate"] = float(v)  # its bounds: the core's, in consistent()
    if "sampling" in table:
        if table["sampling"] not in ("grid", "random"):
            raise _err(
                src, "study.sampling", f"must be 'grid' or 'random', got {table['sampling']!r}"
            )
        out["sampling"] = table["sampling"]
    if out["sampling"] == "random" and "samples" not in out:
        raise _err(src, "study.samples", "is required with study.sampling = 'random'")
    if out["sampling"] == "grid" and "samples" in out:
        raise _err(src, "study.samples", "applies to study.sampling = 'random' only")
    if "best" in table:
        out["best"] = check_metric(src, "study.best", table["best"])
    if "pareto" in table:
        p = table["pareto"]
        if not (isinstance(p, list) and len(p) == 2 and p[0] != p[1]):
            raise _err(src, "study.pareto", f"must be two different metric names, got {p!r}")
        out["pareto"] = [check_metric(src, f"study.pareto[{i}]", m) for i, m in enumerate(p)]
    return out


def fixed_arm(src: str, table: Any, axes: dict[str, Any]) -> dict[str, Any]:
    """The [arm] table: what every design shares (base, cables)."""
    if not isinstance(table, dict):
        raise _err(src, "arm", "must be a table")
    for key, v in table.items():
        if key in SCHEMA["arm"] and key not in FIXED_ARM_KEYS:
            raise _err(
                src,
                f"arm.{key}",
                "belongs in [design] (a fixed value is a design parameter with one value)",
            )
        if key not in FIXED_ARM_KEYS:
            raise _err(
                src, f"arm.{key}", f"is not a known key; expected one of {list(FIXED_ARM_KEYS)}"
            )
        if key == "cables":
            if not isinstance(v, dict):
                raise _err(src, "arm.cables", "must be a table")
            for k in v:
                if k not in SCHEMA["arm.cables"]:
                    raise _err(
                        src,
                        f"arm.cables.{k}",
                        f"is not a known key; expected {sorted(SCHEMA['arm.cables'])}",
                    )
            if "hole_radius" in v and "routing_radius" in axes:
                raise _err(
                    src,
                    "arm.cables.hole_radius",
                    "and design.routing_radius are both given; keep one",
                )
    return dict(table)


def _vec(src: str, key: str, v: Any) -> np.ndarray:
    if not (isinstance(v, list) and len(v) == 3 and all(_is_num(x) for x in v)):
        raise _err(src, key, f"must be a 3-vector of numbers, got {v!r}")
    a = np.array(v, dtype=float)
    if not np.all(np.isfinite(a)):
        raise _err(src, key, f"must be finite, got {v!r}")
    return a


def targets(src: str, value: Any) -> list[tuple[np.ndarray, Any]]:
    """The [[target]] tables: ``position`` (m) and optionally ``direction``."""
    if isinstance(value, dict):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise _err(src, "target", "must be an array of tables ([[target]])")
    out = []
    for i, t in enumerate(value):
        for k in t:
            if k not in ("position", "direction"):
                raise _err(
                    src, f"target[{i}].{k}", "is not a known key; expected position, direction"
                )
        if "position" not in t:
            raise _err(src, f"target[{i}].position", "is required (m)")
        p = _vec(src, f"target[{i}].position", t["position"])
        d = None
        if "direction" in t:
            d = _vec(src, f"target[{i}].direction", t["direction"])
            n = float(np.linalg.norm(d))
            if not n > 0:
                raise _err(
                    src, f"target[{i}].direction", f"must not be zero, got {t['direction']!r}"
                )
            d = d / n
        out.append((p, d))
    return out


def region(src: str, t: Any, default_resolution: float) -> dict[str, Any]:
    """The [region] table: a box ``min``..``max`` (m) and the ``resolution`` (m)
    of the grid its coverage is measured on."""
    if not isinstance(t, dict):
        raise _err(src, "region", "must be a table")
    for k in t:
        if k not in ("min", "max", "resolution"):
            raise _err(src, f"region.{k}", "is not a known key; expected min, max, resolution")
    for k in ("min", "max"):
        if k not in t:
            raise _err(src, f"region.{k}", "is required (m)")
    lo, hi = _vec(src, "region.min", t["min"]), _vec(src, "region.max", t["max"])
    for k in range(3):
        if not lo[k] < hi[k]:
            raise _err(
                src, f"region.min[{k}]", f"must be < region.max[{k}] = {hi[k]:g}, got {lo[k]:g}"
            )
    res = t.get("resolution", default_resolution)
    if not (_is_num(res) and math.isfinite(res) and res > 0):
        raise _err(src, "region.resolution", f"must be a number > 0 m, got {res!r}")
    cells = int(np.prod(np.maximum(np.ceil((hi - lo) / res), 1)))
    if cells > MAX_REGION_CELLS:
        raise _err(
            src,
            "region.resolution",
            f"= {res:g} m makes {cells} cells; at most {MAX_REGION_CELLS}: raise it",
        )
    return {"min": lo, "max": hi, "resolution": float(res)}


def consistent(spec) -> None:
    """Checks what spans tables: every design's arm can be built, a per-segment
    link length has one value per segment, the tracking options are valid, and
    ``study.best`` / ``study.pareto`` name metrics this task measures."""
    from ..arm import Arm

    src = spec.source
    if len(spec) == 0:
        raise _err(src, "design", "is empty: it holds no design")
    first = None
    for d in spec.designs():
        ll = d.params.get("link_length")
        if isinstance(ll, tuple) and len(ll) != d.params.get("segments", len(ll)):
            raise _err(
                src,
                "design.link_length",
                f"{list(ll)!r} has {len(ll)} values but design.segments = {d.params['segments']}",
            )
        try:
            arm = Arm(**d.arm_kwargs(spec.arm))
        except HyperarmError as e:
            raise arm_error(src, d.params, e) from e
        first = first or arm
    if spec.path is not None:
        from ..tracking import Tracker

        try:
            Tracker(first, **spec.track, **spec.redundancy)
        except HyperarmError as e:
            raise _err(src, "solver", f"cannot be used: {e}") from e
        _check_motion(spec, first)
    _metrics_measured(spec)


def _check_motion(spec, arm) -> None:
    """The motion each design's speeds come from, checked by the core for
    the path and ``study.motion_rate`` before any design runs."""
    from ..motion import check

    try:
        check(arm, len(spec.path), spec.settings["motion_rate"], spec.track.get("node_time"))
    except HyperarmError as e:
        msg = str(e).splitlines()[0]
        if msg.startswith("rate"):
            raise _err(spec.source, "study.motion_rate", msg[len("rate") :].lstrip()) from e
        raise _err(spec.source, "path", f"has no motion to measure: {msg}") from e


def _metrics_measured(spec) -> None:
    src, have = spec.source, spec.metrics
    s = spec.settings
    named = [("study.best", s["best"])] if "best" in s else []
    named += [(f"study.pareto[{i}]", m) for i, m in enumerate(s.get("pareto", []))]
    for key, m in named:
        if m not in have:
            raise _err(src, key, f"= {m!r} is not measured by this task; it measures {have}")
    s.setdefault("best", next(m for m in (*DEFAULT_BEST, have[0]) if m in have))
    if "pareto" not in s and len(have) > 2:
        s["pareto"] = [have[1] if have[0] == "path_reached" else have[0], have[-2]]
