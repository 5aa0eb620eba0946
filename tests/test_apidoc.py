"""docs/api.md is what ``python scripts/apidoc.py`` writes from the docstrings,
and every public name it lists has a docstring."""

from __future__ import annotations

import difflib
import importlib.util
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
API_MD = ROOT / "docs" / "api.md"
SCRIPT = ROOT / "scripts" / "apidoc.py"

_spec = importlib.util.spec_from_file_location("apidoc", SCRIPT)
_apidoc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_apidoc)


def test_api_reference_is_up_to_date(tmp_path):
    r = subprocess.run(
        [sys.executable, str(SCRIPT)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0, r.stderr
    have = API_MD.read_text(encoding="utf-8") if API_MD.exists() else ""
    if have != r.stdout:
        diff = difflib.unified_diff(
            have.splitlines(), r.stdout.splitlines(), "docs/api.md", "generated", lineterm=""
        )
        shown = "\n".join(list(diff)[:40])
        raise AssertionError(
            f"docs/api.md is out of date with the docstrings: rerun `{_apidoc.COMMAND}` "
            f"(after `pip install .` if the Rust doc comments changed)\n{shown}"
        )


def test_every_public_name_has_a_docstring():
    _, missing = _apidoc.generate()
    assert not missing, f"public names without a docstring: {missing}"


def test_reference_covers_the_public_api():
    text, _ = _apidoc.generate()
    for name in (
        "hyperarm.Arm",
        "Arm.fk",
        "Arm.joint_angles",
        "Arm.fk_joints",
        "Arm.cable_jacobian",
        "hyperarm.track",
        "hyperarm.TrackResult",
        "hyperarm.paths.arc",
        "hyperarm.paths.read_waypoints",
        "hyperarm.interop.export.to_urdf",
        "hyperarm.interop.urdf_import.arm_from_urdf",
        "hyperarm.config.load_task",
        "hyperarm.ConfigError",
    ):
        assert f"`{name}" in text, name
    # reST roles and double backquotes converted to Markdown
    assert ":class:" not in text and not re.search(r"(?<!`)``(?!`)", text)
