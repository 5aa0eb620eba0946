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
    "hyperarm.export": ("hyperarm.interop.export", ["hyperarm.interop.export"]),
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


def test_old_urdf_import_path_warns_and_builds_an_arm(tmp_path):
    import hyperarm as ha
    from hyperarm.interop import urdf_import

    with pytest.warns(
        DeprecationWarning,
        match="hyperarm.urdf_import is deprecated; use hyperarm.interop.urdf_import",
    ):
        old = _fresh_import("hyperarm.urdf_import")
    assert old.urdf_arm_parameters is urdf_import.urdf_arm_parameters
    assert old.TOL == urdf_import.TOL
    path = tmp_path / "arm.urdf"
    ha.Arm.paper().to_urdf(path)
    arm = old.arm_from_urdf(path)  # the class defaults to hyperarm.Arm, as it did
    assert type(arm) is ha.Arm and repr(arm) == repr(ha.Arm.paper())

    class Mine(ha.Arm):
        __slots__ = ()

    assert type(old.arm_from_urdf(path, Mine)) is Mine


def test_old_export_path_keeps_the_rotation_helpers():
    from hyperarm.interop import export

    with pytest.warns(DeprecationWarning):
        old = _fresh_import("hyperarm.export")
    for name in ("rotation_to_rpy", "rpy_to_rotation", "rotation_to_quat"):
        assert getattr(old, name) is getattr(export, name)


def test_old_task_class_name_warns():
    from hyperarm import config

    with pytest.warns(
        DeprecationWarning, match="hyperarm.config.Task is deprecated; use hyperarm.config.TaskFile"
    ):
        old = config.Task
    assert old is config.TaskFile
    with pytest.warns(DeprecationWarning):
        from hyperarm.config import Task  # noqa: F401
    with pytest.raises(AttributeError, match="no attribute 'Tusk'"):
        config.Tusk  # noqa: B018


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
