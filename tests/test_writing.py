"""The one write policy of every command and function that writes.

For every writer, by class of what is already at the output path: a file
hyperarm did not write (refused unless --force), one it wrote (replaced), an
input of the same run (never replaced), a folder, a link (written through),
a special file (written directly), nothing (created with the umask's mode).
For the output folder of a run: one run, whole, never mixed with an older
one, never a user's file replaced or deleted, nothing staged left behind
after an interrupt or SIGTERM.
"""

from __future__ import annotations

import os
import pathlib
import signal
import stat
import subprocess
import sys
import threading
import time

import pytest

import hyperarm as ha
from hyperarm import _io
from hyperarm.cli import EXIT_IO, main
from hyperarm.outputs import write_outputs

SMALL = ["--path", "paper-arc", "--nodes", "3", "--node-time", "1", "--quiet"]


def _track(out, *extra) -> int:
    return main(["track", *SMALL, "--no-plots", "--out", str(out), *extra])


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "out"
    assert _track(out) == 0
    return out


@pytest.fixture(scope="module")
def result():
    path = ha.paths.paper_arc()
    return ha.track(ha.Arm.paper(), ha.paths.waypoints(path.positions[:3], path.directions[:3]))


def _snapshot(folder: pathlib.Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _leftovers(folder: pathlib.Path) -> list:
    """Staging folders and temporary files beside or inside ``folder``."""
    found = [p.name for p in folder.parent.iterdir() if ".staging-" in p.name or ".old-" in p.name]
    if folder.is_dir():
        found += [p.name for p in folder.iterdir() if p.name.startswith((".staging", ".tmp-"))]
    return found


# ---------------------------------------------------------------- single-file writers

#: (id, argv writing to OUT, the file it reads, or None)
WRITERS = [
    ("urdf", ["urdf", "--segments", "2", "--subsegments", "2", "--out", "{out}"]),
    ("mjcf", ["mjcf", "--segments", "2", "--subsegments", "2", "--out", "{out}"]),
    ("view", ["view", "--trajectory", "{run}", "--out", "{out}"]),
    (
        "animate",
        ["animate", "--trajectory", "{run}", "--max-frames", "2", "--dpi", "20", "--out", "{out}"],
    ),
]


def _argv(argv, out, run_dir):
    return [a.format(out=out, run=run_dir) for a in argv]


def _name(argv, stem):
    """An output name the writer takes (an animation's format is its suffix)."""
    return stem + (".gif" if "animate" in argv else ".txt")


@pytest.mark.parametrize("argv", [w[1] for w in WRITERS], ids=[w[0] for w in WRITERS])
def test_a_foreign_file_is_replaced_only_with_force(argv, run_dir, tmp_path, capsys):
    out = tmp_path / _name(argv, "out")
    out.write_text("a user's file")
    assert main(_argv(argv, out, run_dir)) == EXIT_IO
    err = capsys.readouterr().err
    assert str(out) in err and "--force" in err and len(err.strip().splitlines()) == 1
    assert out.read_text() == "a user's file"
    assert main(_argv(argv, out, run_dir) + ["--force"]) == 0
    assert out.read_bytes() != b"a user's file"
    # what hyperarm wrote it replaces without --force (for a file with no mark of
    # its own, a GIF, the run folder's list says so: see the next tests)
    if "animate" not in argv:
        assert main(_argv(argv, out, run_dir)) == 0


@pytest.mark.parametrize("argv", [w[1] for w in WRITERS], ids=[w[0] for w in WRITERS])
def test_a_file_in_a_run_folder_joins_the_run(argv, tmp_path, capsys):
    run = tmp_path / "run"
    assert _track(run) == 0
    out = run / _name(argv, "extra")
    for _ in range(2):  # the second time it is the run's own file
        assert main(_argv(argv, out, run)) == 0
    assert out.name in (run / _io.MARKER).read_text()
    assert _track(run) == 0  # a new run: the folder holds that run only
    assert not out.exists()


@pytest.mark.parametrize("argv", [w[1] for w in WRITERS], ids=[w[0] for w in WRITERS])
def test_links_are_written_through(argv, run_dir, tmp_path, capsys):
    target = tmp_path / "real" / _name(argv, "model")
    target.parent.mkdir()
    link = tmp_path / _name(argv, "link")
    link.symlink_to(target)  # dangling: the file is created at the target
    assert main(_argv(argv, link, run_dir)) == 0
    assert link.is_symlink() and os.readlink(link) == str(target) and target.stat().st_size > 0
    assert f"through the link, to {target}" in capsys.readouterr().err
    target.write_text("a user's file")  # a link to a foreign file: refused
    assert main(_argv(argv, link, run_dir)) == EXIT_IO
    assert link.is_symlink() and target.read_text() == "a user's file"


@pytest.mark.parametrize("argv", [w[1] for w in WRITERS], ids=[w[0] for w in WRITERS])
def test_fifos_are_written_directly(argv, run_dir, tmp_path, capsys):
    fifo = tmp_path / _name(argv, "fifo")
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    try:
        assert main(_argv(argv, fifo, run_dir)) == 0
    finally:
        if reader.is_alive():  # unblock the reader if the command never opened the FIFO
            with open(fifo, "wb"):
                pass
        reader.join()
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and len(got[0]) > 100
    assert "special file: written directly" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [w[1] for w in WRITERS], ids=[w[0] for w in WRITERS])
def test_a_folder_is_not_a_file(argv, run_dir, tmp_path, capsys):
    (tmp_path / "d").mkdir()
    assert main(_argv(argv, tmp_path / "d", run_dir) + ["--force"]) == EXIT_IO
    assert "is a folder" in capsys.readouterr().err


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
@pytest.mark.parametrize("argv", [w[1] for w in WRITERS], ids=[w[0] for w in WRITERS])
def test_new_files_follow_the_umask(argv, umask, run_dir, tmp_path):
    out = tmp_path / _name(argv, "new")
    old = os.umask(umask)
    try:
        assert main(_argv(argv, out, run_dir)) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~umask


def test_inputs_of_the_run_are_never_written_over(run_dir, tmp_path, capsys):
    task = tmp_path / "task.toml"
    task.write_text("[arm]\nsegments = 2\nsubsegments = 2\n")
    cases = [
        ["urdf", "--config", str(task), "--out", str(task)],
        ["mjcf", "--config", str(task), "--out", str(task)],
        ["view", "--trajectory", str(run_dir), "--out", str(run_dir / "trajectory.csv")],
        ["view", "--trajectory", str(run_dir), "--out", str(run_dir / "summary.json")],
    ]
    before = _snapshot(run_dir)
    for argv in cases:
        for force in ([], ["--force"]):
            assert main(argv + force) == EXIT_IO, argv
            assert "is the " in capsys.readouterr().err
    assert task.read_text().startswith("[arm]") and _snapshot(run_dir) == before


def test_bench_json_is_refused_before_measuring(tmp_path, capsys):
    out = tmp_path / "bench.json"
    out.write_text("{}")
    argv = ["bench", "--quick", "--no-pinocchio", "--no-batch", "--json", str(out)]
    assert main(argv) == EXIT_IO
    captured = capsys.readouterr()
    assert captured.out == "" and "--force" in captured.err and out.read_text() == "{}"


def test_python_export_follows_the_same_policy(tmp_path):
    arm = ha.Arm(segments=2, subsegments=2)
    out = tmp_path / "arm.urdf"
    out.write_text("a user's file")
    with pytest.raises(ha.OutputError, match=r"force=True"):
        arm.to_urdf(out)
    arm.to_urdf(out, force=True)
    arm.to_mjcf(tmp_path / "arm.xml")
    arm.to_mjcf(tmp_path / "arm.xml")  # its own file: replaced
    assert ha.Arm.from_urdf(out).segments == 2


# ---------------------------------------------------------------- the output folder


def test_a_run_never_leaves_files_of_an_older_one(tmp_path):
    out = tmp_path / "out"
    assert _track(out, "--rate", "50", "--html") == 0
    assert {"samples.csv", "view.html"} <= set(os.listdir(out))
    assert _track(out) == 0
    names = set(os.listdir(out))
    assert "samples.csv" not in names and "view.html" not in names
    assert names == {
        _io.MARKER,
        "trajectory.csv",
        "joints.csv",
        "cables.csv",
        "tensions.csv",
        "summary.json",
    }
    assert not _leftovers(out)


def test_force_never_replaces_or_deletes_a_users_file(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert _track(out) == EXIT_IO  # someone else's folder
    assert "notes.txt" in capsys.readouterr().err
    for _ in range(2):
        assert _track(out, "--force") == 0
        assert (out / "notes.txt").read_text() == "mine" and (out / "summary.json").exists()
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    (theirs / "summary.json").write_text("my summary")
    capsys.readouterr()
    assert _track(theirs, "--force") == EXIT_IO
    assert "summary.json was not written by hyperarm" in capsys.readouterr().err
    assert os.listdir(theirs) == ["summary.json"]
    assert (theirs / "summary.json").read_text() == "my summary"


def test_a_users_file_added_to_a_run_folder_is_kept(tmp_path, capsys):
    out = tmp_path / "out"
    assert _track(out) == 0
    (out / "notes.txt").write_text("mine")
    assert _track(out) == EXIT_IO
    assert _track(out, "--force") == 0 and (out / "notes.txt").read_text() == "mine"


@pytest.mark.parametrize("at", [0, 2, 4])
def test_an_interrupt_leaves_the_previous_run_whole(result, tmp_path, at):
    out = tmp_path / "out"
    write_outputs(result, out, plots=False)
    before = _snapshot(out)

    def stop(p):
        raise KeyboardInterrupt

    extra = [("a.txt", lambda p: _io.write_text_atomic(p, "a"))] * at + [("b.txt", stop)]
    with pytest.raises(KeyboardInterrupt):
        write_outputs(
            result, out, plots=False, extra=[(f"{i}-{n}", j) for i, (n, j) in enumerate(extra)]
        )
    assert _snapshot(out) == before and not _leftovers(out)


def test_staging_of_a_killed_run_is_removed_by_the_next(result, tmp_path):
    out = tmp_path / "out"
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    )
    pid = int(dead.stdout)
    stale = tmp_path / f".out.staging-{pid}-00000000"
    stale.mkdir()
    (stale / _io.MARKER).write_text(_io.MARKER_TEXT)
    live = tmp_path / f".out.staging-{os.getpid()}-11111111"  # a run still going
    live.mkdir()
    (live / _io.MARKER).write_text(_io.MARKER_TEXT)
    write_outputs(result, out, plots=False)
    assert not stale.exists() and live.exists()


def test_a_folder_through_a_link_and_its_mode(result, tmp_path):
    real = tmp_path / "real"
    link = tmp_path / "link"
    link.symlink_to(real)
    old = os.umask(0o027)
    try:
        write_outputs(result, link, plots=False)
        write_outputs(result, link, plots=False)
    finally:
        os.umask(old)
    assert link.is_symlink() and (real / "summary.json").is_file()
    assert stat.S_IMODE(real.stat().st_mode) == 0o750
    assert stat.S_IMODE((real / "summary.json").stat().st_mode) == 0o640


def test_a_file_given_as_the_output_folder(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert _track(f) == EXIT_IO
    assert "exists and is not a folder" in capsys.readouterr().err and f.read_text() == "x"


@pytest.mark.parametrize(
    "argv",
    [
        ["track", "--config", "{d}"],
        ["track", "--path", "waypoints", "--waypoints", "{d}"],
        ["view", "--trajectory", "{run}", "--obstacles", "{d}", "--out", "{d}/v.html"],
        ["urdf", "--config", "{d}"],
    ],
    ids=["task", "waypoints", "obstacles", "urdf-config"],
)
def test_a_folder_given_as_an_input_file_says_so(argv, run_dir, tmp_path, capsys):
    argv = [a.format(d=tmp_path, run=run_dir) for a in argv]
    assert main(argv) == EXIT_IO
    err = capsys.readouterr().err
    assert f"{tmp_path}: is a folder" in err and len(err.strip().splitlines()) == 1


# ---------------------------------------------------------------- signals


def _slow_track(out) -> subprocess.Popen:
    argv = [sys.executable, "-c", "import sys; from hyperarm.cli import main; sys.exit(main())"]
    argv += ["track", "--node-time", "100", "--no-plots"]
    return subprocess.Popen(
        [*argv, "--quiet", "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_stops_a_run_and_leaves_the_previous_output(tmp_path, sig, code):
    out = tmp_path / "out"
    assert _track(out) == 0
    before = _snapshot(out)
    proc = _slow_track(out)
    time.sleep(3.0)  # into the tracking (not a timing assertion: the run takes minutes)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert _snapshot(out) == before and not _leftovers(out)


@pytest.mark.parametrize("to", ["file", "pipe"])
@pytest.mark.parametrize("name", ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"])
def test_the_standard_output_is_written_in_place(name, to, tmp_path):
    """--out /dev/stdout sent to a file or a pipe: the file or pipe gets the
    model; the file is not replaced (nor refused as someone else's)."""
    argv = [sys.executable, "-c", "import sys; from hyperarm.cli import main; sys.exit(main())"]
    argv += ["urdf", "--segments", "1", "--subsegments", "2", "--out", name]
    if to == "file":
        out = tmp_path / "sent.urdf"
        with open(out, "wb") as fh:
            r = subprocess.run(argv, stdout=fh, stderr=subprocess.PIPE, check=False)
        data = out.read_bytes()
    else:
        r = subprocess.run(argv, capture_output=True, check=False)
        data = r.stdout
    assert r.returncode == 0, r.stderr
    assert (
        data.startswith(b"<?xml") and ha.Arm(segments=1, subsegments=2).to_urdf() == data.decode()
    )
    assert b"special file: written directly" in r.stderr
