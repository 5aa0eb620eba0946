"""The columns of a study's results table (docs/studies.md#the-results-table).

The design parameters, the metrics (with their units and whether smaller or
larger is better) and the bookkeeping columns.
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Metric", "METRICS", "PARAMETERS", "HEAD", "TAIL", "VOLATILE", "measured"]


class Metric(NamedTuple):
    """A metric of a design: its unit, ``"min"`` or ``"max"`` (which is
    better) and what it measures."""

    unit: str
    better: str
    text: str


#: Every metric a study measures, in table order.
METRICS: dict[str, Metric] = {
    "path_reached": Metric("share", "max", "share of the path's nodes reached (full chain)"),
    "max_error": Metric("m", "min", "largest full-chain position error over the path"),
    "max_dir_error": Metric("rad", "min", "largest full-chain direction error over the path"),
    "min_clearance": Metric("m", "max", "smallest link-obstacle clearance over the path"),
    "max_joint_speed": Metric("rad/s", "min", "largest joint speed of the path's motion"),
    "max_cable_speed": Metric("m/s", "min", "largest cable speed of the path's motion"),
    "targets_reached": Metric("share", "max", "share of the targets reached (full chain)"),
    "region_coverage": Metric("share", "max", "share of the region inside the workspace"),
    "workspace_volume": Metric("m^3", "max", "workspace volume inside the region"),
    "dexterity": Metric("share", "max", "mean share of directions reachable in the region"),
    "time": Metric("s", "min", "wall-clock time the design took"),
}

#: The design parameters a study can vary, in table order, with their units.
PARAMETERS: dict[str, str] = {
    "segments": "",
    "subsegments": "",
    "link_length": "m",
    "arm_length": "m",
    "joint_limit_deg": "deg",
    "routing_radius": "m",
}

#: The first columns of every row.
HEAD = ("design", "seed", "status")
#: The last columns of every row.
TAIL = ("reason",)
#: Columns that differ between two runs of the same study (wall-clock times).
VOLATILE = ("time",)


def measured(path: bool, obstacles: bool, targets: bool, region: bool) -> list[str]:
    """The metrics a task measures: the path's with a path (the clearance with
    obstacles), the targets' with targets, the region's with a region, and
    the time."""
    out = []
    if path:
        out += ["path_reached", "max_error", "max_dir_error"]
        out += ["min_clearance"] if obstacles else []
        out += ["max_joint_speed", "max_cable_speed"]
    if targets:
        out.append("targets_reached")
    if region:
        out += ["region_coverage", "workspace_volume", "dexterity"]
    return [*out, "time"]
