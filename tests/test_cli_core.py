"""The core sub-commands of the ``hyperarm`` command line."""

from __future__ import annotations

import subprocess
import sys

from hyperarm.cli import main


def test_dh_table_lists_every_axis(capsys):
    assert main(["dh-table", "--csv"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[0].startswith("axis,segment,joint")
    assert len(out) == 61
    assert main(["dh-table", "--segments", "2", "--subsegments", "3"]) == 0
    assert "12 revolute axes" in capsys.readouterr().out


def test_fk_command_shows_both_models_agree(capsys):
    assert main(["fk"]) == 0
    out = capsys.readouterr().out
    assert "end position difference" in out
    diff = float(out.split("end position difference")[1].split()[0])
    assert diff < 1e-12


def test_errors_are_one_line_with_exit_code(capsys):
    assert main(["dh-table", "--segments", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["hyperarm: error: --segments must be >= 1, got 0"]
    assert main(["no-such-command"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("hyperarm: error:")
    assert main(["fk", "--q", "1,2,x"]) == 2
    assert "--q: expected comma-separated numbers" in capsys.readouterr().err


def test_console_script_runs():
    r = subprocess.run(
        [sys.executable, "-m", "hyperarm.cli", "dh-table", "--link-length", "-1"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2
    assert r.stderr.strip() == (
        "hyperarm: error: --link-length must be finite, > 0 and <= 1000 m, got -1"
    )
    assert "Traceback" not in r.stderr
