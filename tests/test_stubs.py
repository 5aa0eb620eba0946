"""The type stubs of the compiled module match what it exports."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import hyperarm


def test_stubtest_core_module():
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "hyperarm._core", "--ignore-missing-stub"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0, r.stdout + r.stderr


def test_package_is_typed():
    assert (pathlib.Path(hyperarm.__file__).parent / "py.typed").exists()
    assert (pathlib.Path(hyperarm.__file__).parent / "_core.pyi").exists()
