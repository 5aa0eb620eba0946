"""Atomic output helpers (hyperarm._io): nothing lost, nothing half-written."""

from __future__ import annotations

import os

import pytest

import hyperarm as ha
from hyperarm import _io
from hyperarm.cli import EXIT_IO, exit_code

IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


def _leftovers(folder):
    return [n for n in os.listdir(folder) if n.startswith(".tmp")]


def test_write_text_and_bytes(tmp_path):
    p = tmp_path / "a.txt"
    _io.write_text_atomic(p, "x\ny\r\nz\u00e9")
    assert p.read_bytes() == "x\ny\r\nz\u00e9".encode()  # no newline translation
    _io.write_text_atomic(str(p), "second")
    assert p.read_text() == "second"
    b = tmp_path / "b.bin"
    for data in (b"\x00\x01", bytearray(b"\x02"), memoryview(b"\x03\x04")):
        _io.write_bytes_atomic(b, data)
        assert b.read_bytes() == bytes(data)
    _io.write_bytes_atomic(b, b"")
    assert b.read_bytes() == b""
    assert _leftovers(tmp_path) == []


def test_same_input_same_bytes(tmp_path):
    _io.write_text_atomic(tmp_path / "1", "same\n")
    _io.write_text_atomic(tmp_path / "2", "same\n")
    assert (tmp_path / "1").read_bytes() == (tmp_path / "2").read_bytes()


def test_new_file_permissions_follow_umask(tmp_path):
    old = os.umask(0o027)
    try:
        _io.write_text_atomic(tmp_path / "m", "x")
    finally:
        os.umask(old)
    assert (tmp_path / "m").stat().st_mode & 0o777 == 0o640


def test_missing_folder_is_an_output_error(tmp_path):
    target = tmp_path / "nope" / "f.txt"
    with pytest.raises(ha.OutputError) as e:
        _io.write_text_atomic(target, "x")
    assert str(target) in str(e.value) and "does not exist" in str(e.value)
    assert exit_code(e.value) == EXIT_IO == 4
    assert isinstance(e.value, OSError) and isinstance(e.value, ha.HyperarmError)


def test_target_is_a_folder(tmp_path):
    (tmp_path / "d").mkdir()
    with pytest.raises(ha.OutputError, match="is a folder"):
        _io.write_text_atomic(tmp_path / "d", "x")
    assert _leftovers(tmp_path) == []


@pytest.mark.parametrize("where", ["fsync", "replace", "write"])
def test_failure_keeps_the_old_file_and_removes_the_temporary(tmp_path, monkeypatch, where):
    p = tmp_path / "keep.txt"
    p.write_text("old complete content")

    def boom(*a, **k):
        raise OSError(28, "No space left on device")

    if where == "fsync":
        monkeypatch.setattr(_io.os, "fsync", boom)
    elif where == "replace":
        monkeypatch.setattr(_io.os, "replace", boom)
    else:
        real_fdopen = os.fdopen

        class Failing:
            def __init__(self, fh):
                self.fh = fh

            def __enter__(self):
                return self

            def __exit__(self, *exc):
                self.fh.close()

            def write(self, data):
                self.fh.write(data[: len(data) // 2])  # half written, then the disk fills
                raise OSError(28, "No space left on device")

        monkeypatch.setattr(_io.os, "fdopen", lambda fd, mode: Failing(real_fdopen(fd, mode)))
    with pytest.raises(ha.OutputError) as e:
        _io.write_text_atomic(p, "new content that is never seen half-written")
    assert str(p) in str(e.value) and "No space left on device" in str(e.value)
    monkeypatch.undo()
    assert p.read_text() == "old complete content"
    assert _leftovers(tmp_path) == []


def test_interrupt_removes_the_temporary(tmp_path, monkeypatch):
    p = tmp_path / "keep.txt"
    p.write_text("old")

    def interrupt(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(_io.os, "fsync", interrupt)
    with pytest.raises(KeyboardInterrupt):
        _io.write_text_atomic(p, "new")
    monkeypatch.undo()
    assert p.read_text() == "old"
    assert _leftovers(tmp_path) == []


def test_rejects_wrong_types(tmp_path):
    with pytest.raises(TypeError):
        _io.write_text_atomic(tmp_path / "x", b"bytes")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        _io.write_bytes_atomic(tmp_path / "x", "text")  # type: ignore[arg-type]


# ---------------------------------------------------------------- output folder


def _job(text):
    return lambda p: _io.write_text_atomic(p, text)


def test_write_run_creates_nested_folder_with_marker(tmp_path):
    out = tmp_path / "a" / "b" / "run"
    assert _io.write_run(out, [("x.csv", _job("1"))]) == ["x.csv"]
    assert (out / _io.MARKER).read_text() == _io.MARKER_TEXT + "files:\nx.csv\n"
    assert sorted(os.listdir(out)) == [_io.MARKER, "x.csv"]
    assert sorted(os.listdir(tmp_path / "a" / "b")) == ["run"]  # nothing staged left


def test_write_run_replaces_an_earlier_run_whole(tmp_path):
    out = tmp_path / "empty"
    out.mkdir()
    _io.write_run(out, [("old.csv", _job("old")), ("summary.json", _job("{}"))])
    _io.write_run(str(out), [("summary.json", _job("[]"))])
    assert sorted(os.listdir(out)) == [_io.MARKER, "summary.json"]
    assert (out / "summary.json").read_text() == "[]"


def test_write_run_refuses_a_foreign_folder_unless_forced(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    with pytest.raises(ha.OutputError) as e:
        _io.write_run(out, [("x.csv", _job("1"))])
    msg = str(e.value)
    assert str(out) in msg and "not written by hyperarm" in msg and "force=True" in msg
    assert exit_code(e.value) == 4
    assert not (out / _io.MARKER).exists()
    _io.write_run(out, [("x.csv", _job("1"))], force=True, force_name="--force")
    assert (out / "thesis.tex").read_text() == "precious"  # --force never deletes
    with pytest.raises(ha.OutputError, match="holds files hyperarm did not write"):
        _io.write_run(out, [("x.csv", _job("2"))])  # still someone else's file in it
    with pytest.raises(ha.OutputError, match="thesis.tex was not written by hyperarm"):
        _io.write_run(out, [("thesis.tex", _job("2"))], force=True)


def test_write_run_ignores_leftover_temporaries(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / ".tmp-hyperarm-0123456789ab").write_text("from a killed run")
    _io.write_run(out, [("x.csv", _job("1"))])


def test_write_run_path_is_a_file(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ha.OutputError, match="exists and is not a folder"):
        _io.write_run(f, [])
    with pytest.raises(ha.OutputError) as e:
        _io.write_run(f / "sub", [])
    assert str(f / "sub") in str(e.value) and "cannot create output folder" in str(e.value)


def test_write_run_unwritable_folder(tmp_path):
    if os.path.isdir("/proc/self"):
        with pytest.raises(ha.OutputError) as e:
            _io.write_run("/proc/self/hyperarm-out", [("x", _job("1"))])
        assert "/proc/self/hyperarm-out" in str(e.value)
    if not IS_ROOT:  # root writes anywhere, so only a non-root run can test the mode
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        try:
            with pytest.raises(ha.OutputError, match="cannot"):
                _io.write_run(ro / "out", [("x", _job("1"))])
        finally:
            ro.chmod(0o700)


def test_write_run_unwritable_by_a_failing_write(tmp_path, monkeypatch):
    def denied(*a, **k):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(_io.os, "fdopen", denied)
    with pytest.raises(ha.OutputError) as e:
        _io.write_run(tmp_path / "x", [("x", _job("1"))])
    assert f"output folder {tmp_path / 'x'} is not writable" in str(e.value)
    assert "Permission denied" in str(e.value)
    assert sorted(os.listdir(tmp_path)) == []


def test_read_text(tmp_path):
    p = tmp_path / "t.toml"
    p.write_bytes("a = 1\r\nb = '\u00e9'\n".encode())
    assert _io.read_text(p, "task file") == "a = 1\nb = '\u00e9'\n"
    with pytest.raises(ha.InputFileNotFoundError, match="missing.toml: task file not found"):
        _io.read_text(tmp_path / "missing.toml", "task file")
    with pytest.raises(ha.InputFileNotFoundError, match="is a folder, expected a waypoint file"):
        _io.read_text(tmp_path, "waypoint file")  # a folder
    (tmp_path / "bad").write_bytes(b"\xff\xfe x")
    with pytest.raises(ha.ConfigError, match="cannot read the waypoint file"):
        _io.read_text(tmp_path / "bad", "waypoint file")


def test_every_output_of_a_run_goes_through_the_atomic_writer(tmp_path, monkeypatch):
    """The tables and summary.json are flushed to disk like every other output."""
    written = []
    real = _io.write_bytes_atomic

    def recording(path, data):
        written.append(os.path.basename(os.fspath(path)))
        real(path, data)

    monkeypatch.setattr(_io, "write_bytes_atomic", recording)
    r = ha.track(
        ha.Arm(segments=2, subsegments=2), ha.paths.line([0.05, 0, 0.35], [0.1, 0, 0.35], 3)
    )
    names = r.write(tmp_path / "out", plots=False)
    assert sorted(written) == sorted([_io.MARKER, *names])


@pytest.mark.parametrize(
    "err", [PermissionError(13, "Permission denied"), OSError(5, "Input/output error")]
)
def test_an_unreadable_input_is_an_io_error(tmp_path, monkeypatch, err):
    p = tmp_path / "t.toml"
    p.write_text("a = 1\n")

    def fail(*a, **k):
        raise err

    monkeypatch.setattr(_io.pathlib.Path, "read_text", fail)
    with pytest.raises(ha.InputError) as e:
        _io.read_text(p, "task file")
    assert str(e.value) == f"{p}: cannot read the task file: {err.strerror}"
    assert exit_code(e.value) == EXIT_IO
