"""Old module paths still work: each warns, naming the new path, and gives the
very objects of the new modules."""

from __future__ import annotations

import importlib
import sys

import pytest

# old path -> (new path in the warning, the modules whose public names it re-exports)
ALIASES = {
    "hyperarm.plots": (
        "hyperarm.viz.plots",
        ["hyperarm.viz.plots", "hyperarm.viz.geometry", "hyperarm.viz.figure", "hyperarm.results"],
    ),
    "hyperarm.viewer": ("hyperarm.viz.viewer", ["hyperarm.viz.viewer"]),
    "hyperarm.animate": ("hyperarm.viz.animate", ["hyperarm.viz.animate"]),
}


def _fresh_import(name: str):
    """Imports ``name`` anew (its warning is given once per import)."""
    sys.modules.pop(name, None)
    parent, _, leaf = name.rpartition(".")
    if hasattr(sys.modules[parent], leaf):
        delattr(sys.modules[parent], leaf)
    return importlib.import_module(name)


@pytest.mark.parametrize("old", sorted(ALIASES))
def test_old_path_warns_and_gives_the_same_objects(old):
    new, sources = ALIASES[old]
    with pytest.warns(DeprecationWarning, match=rf"{old} is deprecated; use {new}\b"):
        alias = _fresh_import(old)
    homes = [importlib.import_module(m) for m in sources]
    assert set(homes[0].__all__) <= set(alias.__all__)
    for name in alias.__all__:
        home = next(m for m in homes if name in getattr(m, "__all__", ()) or hasattr(m, name))
        assert getattr(alias, name) is getattr(home, name), f"{old}.{name}"


def test_old_plots_path_keeps_every_name_it_had():
    with pytest.warns(DeprecationWarning):
        plots = _fresh_import("hyperarm.plots")
    for name in (
        "ERRORS_SIZE",
        "CONFIGURATIONS_SIZE",
        "DPI",
        "cables_size",
        "default_nodes",
        "draw_arm_3d",
        "Trajectory",
        "arm_points",
        "segment_starts",
        "obstacle_lines",
        "plot_errors",
        "plot_configurations",
        "plot_cables",
        "read_trajectory",
        "arm_from_summary",
        "arm_settings_from_summary",
    ):
        assert hasattr(plots, name), name
