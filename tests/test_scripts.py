"""The shell scripts a new user runs first: scripts/setup.sh says what it does
while it builds, scripts/paper.sh fails loudly on a broken install, and
scripts/test.sh says what it installs outside the project and keeps the
screen short.

setup.sh and paper.sh run for real, in a copy of the scripts folder with a
stand-in ``.venv`` whose ``python`` and ``hyperarm`` record their arguments
and do what each test asks (no network, no build).
"""

from __future__ import annotations

import os
import pathlib
import shutil
import stat
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
BASH = shutil.which("bash")

pytestmark = pytest.mark.skipif(BASH is None, reason="the scripts are bash scripts")


def _exe(path: pathlib.Path, body: str) -> None:
    path.write_text("#!/usr/bin/env bash\n" + body)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)


def _project(tmp_path, python_body: str, hyperarm_body: str) -> pathlib.Path:
    """A folder with scripts/ and a stand-in .venv; calls go to calls.log."""
    proj = tmp_path / "proj"
    (proj / "scripts").mkdir(parents=True)
    for name in ("setup.sh", "paper.sh"):
        shutil.copy(ROOT / "scripts" / name, proj / "scripts" / name)
    venv = proj / ".venv" / "bin"
    venv.mkdir(parents=True)
    (venv / "activate").write_text(f'export PATH="{venv}:$PATH"\n')
    log = proj / "calls.log"
    _exe(venv / "python", f'echo "python $*" >> "{log}"\n{python_body}')
    _exe(venv / "hyperarm", f'echo "hyperarm $*" >> "{log}"\n{hyperarm_body}')
    return proj


def _run(proj, script, *args, **env):
    return subprocess.run(
        [BASH, str(proj / "scripts" / script), *args],
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        timeout=60,
    )


def test_setup_says_what_it_builds_while_it_builds(tmp_path):
    proj = _project(tmp_path, "sleep 2.5\n", "exit 0\n")
    r = _run(proj, "setup.sh", "test", HYPERARM_HEARTBEAT="1")
    assert r.returncode == 0, r.stderr
    assert "building and installing hyperarm with [test]" in r.stdout
    assert "still working" in r.stdout  # a line while the build runs
    assert "python -m pip install" in (proj / "calls.log").read_text()


def test_setup_shows_the_end_of_the_log_when_the_install_fails(tmp_path):
    proj = _project(tmp_path, 'echo "error: linker cc not found"; exit 1\n', "exit 0\n")
    r = _run(proj, "setup.sh")
    assert r.returncode != 0
    assert "FAILED" in r.stderr and "linker cc not found" in r.stderr
    assert "install.log" in r.stderr


def test_paper_runs_the_paper_simulation(tmp_path):
    proj = _project(tmp_path, "exit 0\n", 'echo "hyperarm 0.1.0"\n')
    r = _run(proj, "paper.sh", "--out", "x")
    assert r.returncode == 0, r.stderr
    calls = (proj / "calls.log").read_text().splitlines()
    assert calls[-1] == "hyperarm track --out x"


@pytest.mark.parametrize(
    "broken",
    [
        'echo "ModuleNotFoundError: No module named hyperarm._core" >&2; exit 1\n',
        '[ "$1" = track ] && { echo "hyperarm: error: invalid choice: track" >&2; exit 2; }\n'
        'echo "hyperarm 0.1.0"\n',
    ],
    ids=["import-fails", "track-missing"],
)
def test_paper_fails_loudly_on_a_broken_install(tmp_path, broken):
    proj = _project(tmp_path, "exit 0\n", broken)
    r = _run(proj, "paper.sh")
    assert r.returncode != 0
    assert "hyperarm" in r.stderr and ("error" in r.stderr or "not working" in r.stderr)
    calls = (proj / "calls.log").read_text()
    assert "dh-table" not in calls and "hyperarm fk" not in calls  # no stand-in job


def test_test_script_says_what_it_installs_and_keeps_logs_in_files():
    text = (ROOT / "scripts" / "test.sh").read_text()
    header = text.split("set -euo pipefail")[0]
    for what in ("cargo-fuzz", "chromium", "outside the project", "HYPERARM_NO_SYSTEM_INSTALL"):
        assert what in header, what
    # every command's output goes to a log file through step(), not the screen
    for cmd in ("cargo test -p hyperarm", "cargo fuzz run", "ruff check", "scripts/setup.sh"):
        lines = [ln for ln in text.splitlines() if cmd in ln and not ln.lstrip().startswith("#")]
        assert lines and all("step " in ln or "bash -c" in ln for ln in lines), cmd
    assert "python -m pytest -q >" in text


def test_test_script_step_prints_one_line_and_logs_the_rest(tmp_path):
    """step() from test.sh, run on its own: one line on screen, output in the log."""
    text = (ROOT / "scripts" / "test.sh").read_text()
    start = text.index("step() {")
    end = text.index("\n}\n", start) + 3
    script = (
        f'set -euo pipefail\nLOG_DIR="{tmp_path}"\nSTEP=0\n'
        + text[start:end]
        + 'noisy() { for i in $(seq 500); do echo "progress $i"; done; }\n'
        + "step noisy noisy\nstep failing bash -c 'echo boom; exit 3'\n"
    )
    r = subprocess.run([BASH, "-c", script], capture_output=True, text=True, timeout=60)
    assert r.returncode == 3
    out = r.stdout.splitlines()
    assert out[0].startswith("noisy") and "ok" in out[0]
    assert "progress" not in r.stdout
    assert "FAILED (exit 3" in r.stdout and "boom" in r.stdout
    assert "progress 500" in (tmp_path / "01-noisy.log").read_text()


def test_test_script_runs_every_step_with_a_short_screen(tmp_path):
    """test.sh end to end with stand-in tools: one line per step on screen,
    the tools' chatter in the logs only, and what it installs said first."""
    proj = tmp_path / "proj"
    (proj / "scripts").mkdir(parents=True)
    (proj / "fuzz").mkdir()
    (proj / "crates" / "hyperarm-examples" / "examples").mkdir(parents=True)
    (proj / "crates" / "hyperarm-examples" / "examples" / "01_x.rs").write_text("")
    shutil.copy(ROOT / "scripts" / "test.sh", proj / "scripts" / "test.sh")
    tools = tmp_path / "bin"
    tools.mkdir()
    log = tmp_path / "calls.log"
    chatter = 'for i in $(seq 300); do echo "#$i NEW cov: $i ft: $i"; done\n'
    _exe(
        tools / "cargo",
        f'echo "cargo $*" >> "{log}"\n'
        'if [ "$1 $2" = "fuzz --version" ]; then exit 1; fi\n'
        'if [ "$1 $2" = "fuzz list" ]; then echo target_a; exit 0; fi\n'
        'if [ "$1" = test ]; then echo "test result: ok. 12 passed"; fi\n'
        'if [ "$1 $2" = "fuzz run" ]; then ' + chatter.strip() + '; echo "Done 4242 runs"; fi\n'
        "exit 0\n",
    )
    for name in ("ruff", "python"):
        _exe(tools / name, f'echo "{name} $*" >> "{log}"\necho "5 passed in 0.1s"\n')
    _exe(proj / "scripts" / "setup.sh", "exit 0\n")
    _exe(proj / "scripts" / "install-chromium.sh", 'echo "chromium: found /usr/bin/chromium"\n')
    venv = proj / ".venv" / "bin"
    venv.mkdir(parents=True)
    (venv / "activate").write_text("true\n")
    env = {**os.environ, "PATH": f"{tools}:{os.environ['PATH']}"}
    r = subprocess.run(
        [BASH, str(proj / "scripts" / "test.sh")], capture_output=True, text=True, env=env,
        timeout=120,
    )  # fmt: skip
    assert r.returncode == 0, r.stdout + r.stderr
    out = r.stdout
    assert "installing cargo-fuzz" in out and "outside the project" in out
    assert "cargo install cargo-fuzz" in log.read_text()
    for name in ("cargo-test", "rust-examples", "fuzz-target_a", "ruff-check", "pytest"):
        assert any(ln.startswith(name) and "ok (" in ln for ln in out.splitlines()), out
    assert "test result: ok. 12 passed" in out and "Done 4242 runs" in out  # summaries
    assert "NEW cov" not in out and len(out.splitlines()) < 40
    logs = proj / "target" / "test-logs"
    assert "#300 NEW cov" in next(logs.glob("*-fuzz-target_a.log")).read_text()
