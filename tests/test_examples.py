"""Every example script in examples/ runs and passes its own check.

Each script runs with this interpreter in a subprocess, from an empty
temporary folder, and must exit with code 0 and write nothing there. The
Rust twins in crates/hyperarm-examples/examples/ are run by scripts/test.sh.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
RUST_EXAMPLES = sorted((ROOT / "crates" / "hyperarm-examples" / "examples").glob("*.rs"))


def test_examples_exist():
    assert len(EXAMPLES) >= 4


def test_rust_examples_build_light():
    """The Rust examples live in a package that depends on hyperarm alone, so
    building one does not compile the core's test and bench dependencies."""
    assert len(RUST_EXAMPLES) >= 3
    assert not (ROOT / "crates" / "hyperarm" / "examples").exists()
    manifest = tomllib.loads((ROOT / "crates" / "hyperarm-examples" / "Cargo.toml").read_text())
    assert list(manifest["dependencies"]) == ["hyperarm"]
    assert "dev-dependencies" not in manifest
    workspace = tomllib.loads((ROOT / "Cargo.toml").read_text())
    assert "crates/hyperarm-examples" in workspace["workspace"]["members"]


def test_every_rust_example_has_a_python_twin():
    python = {p.stem for p in EXAMPLES}
    missing = [p.name for p in RUST_EXAMPLES if p.stem not in python]
    assert not missing, f"Rust examples without a Python twin in examples/: {missing}"


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(script, tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    r = subprocess.run(
        [sys.executable, str(script)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert r.returncode == 0, f"{script.name} exited {r.returncode}\n{r.stdout}\n{r.stderr}"
    assert r.stdout.rstrip().splitlines()[-1].startswith("ok"), r.stdout
    assert not list(tmp_path.iterdir()), f"{script.name} wrote into its working folder"
