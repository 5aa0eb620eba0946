"""Reading input files and writing output files: nothing lost, nothing
half-written, no user file replaced unasked
(docs/errors.md#nothing-lost-nothing-half-written).

Writing one file (:func:`write_bytes_atomic`): the bytes go to a temporary
file beside the target, are flushed to disk (``fsync``) and renamed over the
target, so a reader, or a run that fails or is interrupted, sees the
complete previous file or the complete new one, never a part. The file gets
the mode of a new file (``0o666`` less the umask). A symbolic link is written
through (its target is replaced, the link stays); a special file (a FIFO, a
terminal, ``/dev/stdout``) is written directly, as it cannot be renamed over.

The write policy (:func:`check_output`, :func:`write_run`), one for every
command and function that writes:

- an existing file that hyperarm did not write is replaced only with
  ``force`` (``--force`` on the command line);
- a file read as an input of the same run (:func:`run_inputs`) is never
  written over, ``force`` or not;
- a folder is never taken for a file, nor a file for a folder;
- ``force`` never deletes a file hyperarm did not write.

An output folder holds one run, whole (:func:`write_run`): the run is written
into a staging folder beside it and swapped in as one unit, so the folder
holds the complete previous run or the complete new one, with no file of an
older run left among the new ones. Output folders carry the file
:data:`MARKER`, which lists the files hyperarm wrote there; other files make
the folder someone else's.

The files hold exactly the bytes given (no newline translation, no
timestamps), so the same input gives byte-identical files across runs.

:func:`read_text` reads an input file (a task file, a waypoint file) as
UTF-8 text, with errors that name the file and what it is.
"""

from __future__ import annotations

import contextlib
import contextvars
import csv
import io
import json
import os
import pathlib
import re
import shutil
import signal
import stat
import threading
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Optional, Sequence, Union

from .errors import ConfigError, InputError, InputFileNotFoundError, OutputError

__all__ = [
    "MARKER",
    "MARKER_TEXT",
    "SIGNATURE",
    "Written",
    "write_bytes_atomic",
    "write_text_atomic",
    "sync_folder",
    "run_inputs",
    "check_output",
    "write_output",
    "write_output_by",
    "check_run",
    "write_run",
    "open_folder",
    "add_files",
    "not_a_file",
    "read_text",
    "read_csv_rows",
    "read_json",
]

PathLike = Union[str, "os.PathLike[str]"]

#: Name of the marker file hyperarm writes into every output folder it makes.
MARKER = ".hyperarm-output"
#: Contents of the marker file, before the list of the files hyperarm wrote
#: (fixed, so that output folders are byte-identical).
MARKER_TEXT = (
    "This folder was written by hyperarm. hyperarm may replace the files listed\n"
    "below; delete this file to protect the folder from that.\n"
)
_FILES = "files:\n"

#: The mark by which hyperarm knows a file it wrote, and may replace without
#: ``force``: every output format that can carry text holds it in its first
#: kilobyte (a comment of a URDF or MJCF, the generator of a page, a key of
#: ``bench --json``). Pictures carry no text: hyperarm knows them by the list
#: of the output folder they are in.
SIGNATURE = b"written by hyperarm"

_TMP_PREFIX = ".tmp-hyperarm-"
#: Leftovers of an interrupted write inside an output folder (never a user's).
_LEFTOVER = re.compile(r"\.tmp-hyperarm-[0-9a-f]+|\.staging-.*")

#: Names of a process's open files.
_OPEN_FILE = re.compile(r"/dev/(?:stdout|stderr|fd/\d+)|/proc/(?:self|\d+)/fd/\d+")

#: A file to write: its name and the function that writes it to a given path.
Job = tuple[str, Callable[[pathlib.Path], None]]


def _reason(e: OSError) -> str:
    return e.strerror or str(e) or type(e).__name__


def sync_folder(folder: PathLike) -> None:
    """Flushes a folder's entries (the renames into it) to disk; best effort."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@dataclass(frozen=True)
class Written:
    """Where an output went: ``path`` as given, ``real`` the file written
    (``path`` with its links followed), ``special`` for a FIFO or a device
    written directly."""

    path: str
    real: str
    special: bool = False

    def describe(self) -> str:
        """``path``, and how it was written when that is not the plain way."""
        if self.special:
            return f"{self.path} (a special file: written directly, not atomically)"
        if os.path.abspath(self.path) != self.real:
            return f"{self.path} (through the link, to {self.real})"
        return self.path


def _stat(path: str) -> Optional[os.stat_result]:
    try:
        return os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None


def _direct(path: str, st: Optional[os.stat_result]) -> bool:
    """Whether ``path`` is written directly: a special file (FIFO, device,
    socket), or a name of an open file (``/dev/stdout``, ``/dev/fd/3``: the
    file or pipe the output was sent to, which must not be replaced)."""
    if _OPEN_FILE.fullmatch(os.path.abspath(path)):
        return True
    return st is not None and not stat.S_ISREG(st.st_mode) and not stat.S_ISDIR(st.st_mode)


def _write_special(path: str, real: str, data) -> Written:
    """Writes ``data`` to the special file ``path`` in place (appended, so
    that ``/dev/stdout`` sent to a file keeps what was printed before)."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND)
        with os.fdopen(fd, "wb", buffering=0) as fh:
            view = memoryview(data)
            while view:
                view = view[fh.write(view) :]
    except OSError as e:
        raise OutputError(f"cannot write {path}: {_reason(e)}") from e
    return Written(path, real, special=True)


def write_bytes_atomic(path: PathLike, data: Union[bytes, bytearray, memoryview]) -> Written:
    """Writes ``data`` to ``path`` atomically (temporary file, fsync, rename)
    and returns where it went (:class:`Written`).

    The file gets the permissions of a newly created file (``0o666`` less the
    umask). A link is written through to its target; a special file is
    written directly. Raises :class:`OutputError` naming ``path`` when the
    folder does not exist, ``path`` is a folder or the file cannot be
    written; the temporary file is removed on any failure (also on
    ``KeyboardInterrupt``) and an existing file at ``path`` is left as it was.
    This is the mechanism only: the write policy is :func:`check_output`.
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise TypeError(f"data must be bytes, got {type(data).__name__}")
    path = os.fspath(path)
    real = os.path.realpath(path)
    st = _stat(real)
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise OutputError(f"cannot write {path}: it is a folder")
    if _direct(path, st):
        return _write_special(path, real, data)
    folder = os.path.dirname(real)
    if not os.path.isdir(folder):
        raise OutputError(
            f"cannot write {path}: folder {os.path.dirname(path) or '.'} does not exist"
        )
    tmp = None
    try:
        for _ in range(100):
            name = os.path.join(folder, f"{_TMP_PREFIX}{os.urandom(6).hex()}")
            try:
                fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
            except FileExistsError:
                continue
            tmp = name
            break
        else:  # pragma: no cover - 100 collisions of 48 random bits
            raise OutputError(f"cannot write {path}: no free temporary name in {folder}")
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, real)
        tmp = None
        sync_folder(folder)
    except OSError as e:
        if isinstance(e, OutputError):
            raise
        raise OutputError(f"cannot write {path}: {_reason(e)}") from e
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return Written(path, real)


def write_text_atomic(path: PathLike, text: str, encoding: str = "utf-8") -> Written:
    """Writes ``text`` to ``path`` atomically, encoded as ``encoding``, with no
    newline translation (see :func:`write_bytes_atomic`)."""
    if not isinstance(text, str):
        raise TypeError(f"text must be str, got {type(text).__name__}")
    return write_bytes_atomic(path, text.encode(encoding))


# ---------------------------------------------------------------- inputs of a run

_INPUTS: contextvars.ContextVar[Optional[dict]] = contextvars.ContextVar("inputs", default=None)


@contextlib.contextmanager
def run_inputs() -> Iterator[dict]:
    """Within this block, every file read through this module is an input of
    the run, which no output of the run may write over (the command line
    runs each command in one)."""
    token = _INPUTS.set({})
    try:
        yield _INPUTS.get()
    finally:
        _INPUTS.reset(token)


def _note_input(p: pathlib.Path, what: str) -> None:
    found = _INPUTS.get()
    if found is None:
        return
    try:
        st = os.stat(p)
    except OSError:
        return
    found[(st.st_dev, st.st_ino)] = f"the {what} {p}"


def _input_named(st: os.stat_result) -> Optional[str]:
    found = _INPUTS.get() or {}
    return found.get((st.st_dev, st.st_ino))


# ---------------------------------------------------------------- the marker


def _marker_text(names: Sequence[str]) -> str:
    return MARKER_TEXT + _FILES + "".join(f"{n}\n" for n in sorted(set(names)))


def _listed(folder: str) -> Optional[set]:
    """The files the marker of ``folder`` lists; None when there is no
    marker; every entry for a marker that lists none (older hyperarm)."""
    try:
        with open(os.path.join(folder, MARKER), encoding="utf-8") as fh:
            text = fh.read(1 << 20)
    except (OSError, UnicodeDecodeError):
        return None
    if _FILES not in text:
        return set(_entries(folder))
    return {n for n in text.split(_FILES, 1)[1].splitlines() if n}


def _entries(folder: str) -> list[str]:
    return [e for e in os.listdir(folder) if e != MARKER and not _LEFTOVER.fullmatch(e)]


def _ours(real: str, own: Optional[bytes]) -> bool:
    """Whether hyperarm wrote the file ``real``: listed by the marker of its
    folder, or holding the signature ``own`` (None: no signature counts) in
    its first kilobyte."""
    listed = _listed(os.path.dirname(real)) or set()
    if os.path.basename(real) in listed:
        return True
    if not own:
        return False
    try:
        with open(real, "rb") as fh:
            return own in fh.read(1024)
    except OSError:
        return False


def _refuse_input(shown: str, st: os.stat_result) -> None:
    what = _input_named(st)
    if what is not None:
        raise OutputError(f"cannot write {shown}: it is {what} of this run; choose another output")


def check_output(
    path: PathLike,
    *,
    force: bool = False,
    own: Optional[bytes] = SIGNATURE,
    force_name: str = "force=True",
) -> None:
    """Refuses, by the write policy, to write the file ``path``: a folder; an
    input of the run; an existing file hyperarm did not write (listed by the
    marker of its folder, or holding the signature ``own``) unless ``force``.
    A missing file, a special file (FIFO, device) and a link to any of these
    pass. :class:`OutputError` names the path and ``force_name``."""
    shown = os.fspath(path)
    real = os.path.realpath(shown)
    st = _stat(real)
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise OutputError(f"cannot write {shown}: it is a folder; give a file name")
    if _direct(shown, st):
        return
    if st is None:
        parent = os.path.dirname(real)
        if not os.path.isdir(parent):
            raise OutputError(
                f"cannot write {shown}: folder {os.path.dirname(shown) or '.'} does not exist"
            )
        return
    _refuse_input(shown, st)
    if not force and not _ours(real, own):
        raise OutputError(
            f"{shown} exists and was not written by hyperarm; use {force_name} to replace it"
        )


def _note_in_marker(real: str) -> None:
    """Adds the file ``real`` to the list of the marker of its folder, if the
    folder has one: it belongs to the run there."""
    folder, name = os.path.split(real)
    listed = _listed(folder)
    if listed is not None and name not in listed:
        write_text_atomic(os.path.join(folder, MARKER), _marker_text([*listed, name]))


def write_output(
    path: PathLike,
    data: Union[bytes, str],
    *,
    force: bool = False,
    own: Optional[bytes] = SIGNATURE,
    force_name: str = "force=True",
) -> Written:
    """Writes one output file by the policy of :func:`check_output` and the
    mechanism of :func:`write_bytes_atomic`; ``str`` is written as UTF-8.
    A file written into an output folder joins its run."""
    check_output(path, force=force, own=own, force_name=force_name)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    w = write_bytes_atomic(path, raw)
    if not w.special:
        _note_in_marker(w.real)
    return w


def write_output_by(
    path: PathLike,
    job: Callable[[pathlib.Path], Any],
    *,
    force: bool = False,
    own: Optional[bytes] = SIGNATURE,
    force_name: str = "force=True",
) -> Written:
    """:func:`write_output` for a writer ``job(path)`` that writes the file
    itself through this module (a picture, a page, an animation)."""
    check_output(path, force=force, own=own, force_name=force_name)
    shown = os.fspath(path)
    real = os.path.realpath(shown)
    special = _direct(shown, _stat(real))
    job(pathlib.Path(shown))
    if not special:
        _note_in_marker(real)
    return Written(shown, real, special)


# ---------------------------------------------------------------- one run per folder


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Holds SIGINT and SIGTERM back (they arrive at the end of the block),
    so that the few renames that commit a run are not cut in two."""
    sigs = {signal.SIGINT, signal.SIGTERM}
    if threading.current_thread() is not threading.main_thread() or not hasattr(
        signal, "pthread_sigmask"
    ):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _exchange(a: str, b: str) -> bool:
    """Swaps the folders ``a`` and ``b`` in one step (Linux ``renameat2``);
    False where the system cannot."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (22, 38, 95):  # EINVAL, ENOSYS, EOPNOTSUPP: not on this file system
        return False
    raise OSError(err, os.strerror(err), b)


def _new_folder(parent: str, prefix: str) -> str:
    """A new empty folder in ``parent`` (mode ``0o777`` less the umask)."""
    for _ in range(100):
        name = os.path.join(parent, f"{prefix}{os.getpid()}-{os.urandom(4).hex()}")
        try:
            os.mkdir(name, 0o777)
            return name
        except FileExistsError:
            continue
    raise OutputError(f"no free temporary name in {parent}")  # pragma: no cover


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def _remove_stale(parent: str, pattern: re.Pattern) -> None:
    """Removes the staging folders in ``parent`` (named by ``pattern``, the
    process id its first group) that killed runs left."""
    try:
        entries = os.listdir(parent)
    except OSError:
        return
    for e in entries:
        m = pattern.fullmatch(e)
        full = os.path.join(parent, e)
        if m and not _alive(int(m.group(1))) and os.path.isfile(os.path.join(full, MARKER)):
            shutil.rmtree(full, ignore_errors=True)


@dataclass
class _Folder:
    """What an output folder holds: ``real`` its path with links followed;
    ``listed`` the files hyperarm wrote there (None: no marker); ``foreign``
    the other entries and the inputs of the run in it."""

    shown: str
    real: str
    exists: bool
    listed: Optional[set]
    foreign: list


def _survey(folder: PathLike) -> _Folder:
    shown = os.fspath(folder)
    real = os.path.realpath(shown)
    st = _stat(real)
    if st is None:
        return _Folder(shown, real, False, None, [])
    if not stat.S_ISDIR(st.st_mode):
        raise OutputError(f"output folder {shown} exists and is not a folder")
    try:
        entries = _entries(real)
    except OSError as e:
        raise OutputError(f"cannot read output folder {shown}: {_reason(e)}") from e
    listed = _listed(real)
    foreign = sorted(e for e in entries if listed is None or e not in listed)
    for e in entries:
        est = _stat(os.path.join(real, e))
        if e not in foreign and est is not None and _input_named(est):
            foreign.append(e)  # an input of this run: kept as a user's file
    return _Folder(shown, real, True, listed, foreign)


def _run_jobs(where: str, jobs: Sequence[Job], progress) -> None:
    if progress is not None:
        progress.total = len(jobs)
    for name, job in jobs:
        job(pathlib.Path(where) / name)
        if progress is not None:
            progress.update()


def check_run(folder: PathLike, *, force: bool = False, force_name: str = "force=True") -> _Folder:
    """Refuses, by the policy of :func:`write_run`, to write a run into
    ``folder``: a file; a folder holding files hyperarm did not write,
    unless ``force``. Call it before the work, so that the refusal comes
    before the minutes of a run; :func:`write_run` checks again. A missing
    folder must be creatable: its nearest existing parent a writable folder."""
    f = _survey(folder)
    if not f.exists:
        parent = os.path.dirname(f.real)
        while parent and not os.path.exists(parent) and parent != os.path.dirname(parent):
            parent = os.path.dirname(parent)
        if not os.path.isdir(parent):
            raise OutputError(f"cannot create output folder {f.shown}: {parent} is not a folder")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise OutputError(f"cannot create output folder {f.shown}: {parent} is not writable")
    if f.foreign and not force:
        shown = ", ".join(f.foreign[:3]) + (", ..." if len(f.foreign) > 3 else "")
        why = "is not empty and was not written by hyperarm" if f.listed is None else "holds"
        what = f"({shown})" if f.listed is None else f"files hyperarm did not write ({shown})"
        raise OutputError(
            f"output folder {f.shown} {why} {what}; use {force_name} to write beside them"
        )
    return f


def open_folder(
    folder: PathLike, *, force: bool = False, force_name: str = "force=True"
) -> pathlib.Path:
    """A folder a long job fills over time and may resume (a design study):
    refused like :func:`check_run`, created if missing, and marked as
    hyperarm's whole (every file in it is the job's); returns it."""
    f = check_run(folder, force=force, force_name=force_name)
    try:
        os.makedirs(f.real, exist_ok=True)
        marker = os.path.join(f.real, MARKER)
        if not os.path.exists(marker):
            write_text_atomic(marker, MARKER_TEXT)
    except OSError as e:
        raise OutputError(f"cannot create output folder {f.shown}: {_reason(e)}") from e
    return pathlib.Path(os.fspath(folder))


def write_run(
    folder: PathLike,
    jobs: Sequence[Job],
    *,
    force: bool = False,
    force_name: str = "force=True",
    progress=None,
) -> list[str]:
    """Writes the files of one run (``jobs``: name and writer pairs) as the
    whole content of ``folder`` (followed through a link); returns the names.

    - a missing or empty folder, or one that holds only an earlier run of
      hyperarm, receives the run as one unit: it is written in full beside
      the folder and swapped in (on Linux in one step), so the folder holds
      the earlier run or this one, never parts of both;
    - a folder that holds other files (or an input of the run) is refused
      unless ``force``; with it the files are written beside those, the
      earlier run's files are removed, and no file of another is replaced
      (a name that is taken is refused);
    - an interrupt (``KeyboardInterrupt``, SIGTERM on the command line)
      leaves the earlier run and no staging folder.

    Every refusal and failure raises :class:`OutputError` naming the path
    (exit code 4 on the command line).
    """
    f = check_run(folder, force=force, force_name=force_name)
    names = [n for n, _ in jobs]
    taken = sorted(set(names) & set(f.foreign))
    if taken:
        raise OutputError(
            f"{os.path.join(f.shown, taken[0])} was not written by hyperarm and is not "
            f"replaced ({force_name} never deletes a user's file); move it or write elsewhere"
        )
    parent, base = os.path.split(f.real)
    try:
        os.makedirs(parent, exist_ok=True)
    except OSError as e:
        raise OutputError(f"cannot create output folder {f.shown}: {_reason(e)}") from e
    # a folder that is a mount point or the working folder is kept, not swapped
    fixed = f.exists and (os.path.ismount(f.real) or f.real == os.path.realpath(os.getcwd()))
    if not f.foreign and not fixed:
        try:
            _remove_stale(parent, re.compile(rf"\.{re.escape(base)}\.(?:staging|old)-(\d+)-\w+"))
            staging = _new_folder(parent, f".{base}.staging-")
        except OSError:
            staging = None  # the parent is not writable: write inside the folder
        if staging is not None:
            _swap_in(f, staging, jobs, progress)
            return names
    _beside(f, jobs, progress)
    return names


def _swap_in(f: _Folder, staging: str, jobs: Sequence[Job], progress) -> None:
    """Writes the run into ``staging`` and swaps it with the folder."""
    parent = os.path.dirname(f.real)
    old = None
    try:
        try:
            write_text_atomic(os.path.join(staging, MARKER), _marker_text([n for n, _ in jobs]))
        except OutputError as e:
            raise OutputError(f"output folder {f.shown} is not writable: {e}") from e
        _run_jobs(staging, jobs, progress)
        sync_folder(staging)
        with _signals_held():
            if not f.exists:
                os.rename(staging, f.real)
            elif _exchange(staging, f.real):
                old = staging
            else:
                base = os.path.basename(f.real)
                old = os.path.join(parent, f".{base}.old-{os.getpid()}-{os.urandom(4).hex()}")
                os.rename(f.real, old)
                try:
                    os.rename(staging, f.real)
                except OSError:
                    os.rename(old, f.real)
                    old = None
                    raise
            staging = None
            sync_folder(parent)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
    except OSError as e:
        if isinstance(e, OutputError):
            raise
        raise OutputError(f"cannot write the output folder {f.shown}: {_reason(e)}") from e
    finally:
        if staging is not None:
            shutil.rmtree(staging, ignore_errors=True)


def _beside(f: _Folder, jobs: Sequence[Job], progress) -> None:
    """Writes the run into a folder that holds other files: staged inside
    it, renamed into place, the earlier run's other files removed."""
    try:
        os.makedirs(f.real, exist_ok=True)
        _remove_stale(f.real, re.compile(r"\.staging-(\d+)-\w+"))
        staging = _new_folder(f.real, ".staging-")
    except OSError as e:
        raise OutputError(f"cannot write the output folder {f.shown}: {_reason(e)}") from e
    try:
        _run_jobs(staging, jobs, progress)
        names = [n for n, _ in jobs]
        with _signals_held():
            for name in names:
                os.replace(os.path.join(staging, name), os.path.join(f.real, name))
            for stale in sorted((f.listed or set()) - set(names) - set(f.foreign)):
                with contextlib.suppress(FileNotFoundError, IsADirectoryError):
                    os.unlink(os.path.join(f.real, stale))
            write_text_atomic(os.path.join(f.real, MARKER), _marker_text(names))
            sync_folder(f.real)
    except OSError as e:
        if isinstance(e, OutputError):
            raise
        raise OutputError(f"cannot write the output folder {f.shown}: {_reason(e)}") from e
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def add_files(
    folder: PathLike, jobs: Sequence[Job], *, force: bool = False, force_name: str = "force=True"
) -> list[str]:
    """Writes the files ``jobs`` into ``folder`` (made if missing) beside what
    it holds, each by the policy of :func:`check_output`; in an output folder
    they join its run. Returns the names."""
    p = pathlib.Path(os.fspath(folder))
    if p.exists() and not p.is_dir():
        raise OutputError(f"output folder {p} exists and is not a folder")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(f"cannot create output folder {p}: {_reason(e)}") from e
    for name, _ in jobs:
        check_output(p / name, force=force, force_name=force_name)
    for name, job in jobs:
        job(p / name)
        _note_in_marker(os.path.realpath(p / name))
    return [n for n, _ in jobs]


# ---------------------------------------------------------------- reading


def not_a_file(path: PathLike, what: str) -> InputFileNotFoundError:
    """The error for an input ``path`` that is not a regular file: a folder
    says it is a folder, anything else that it is not found or not a file
    (``what`` names the file: ``"task file"``)."""
    p = pathlib.Path(os.fspath(path))
    if p.is_dir():
        return InputFileNotFoundError(f"{p}: is a folder, expected a {what}")
    if p.exists():
        return InputFileNotFoundError(f"{p}: not a regular file, expected a {what}")
    return InputFileNotFoundError(f"{p}: {what} not found")


def read_text(path: PathLike, what: str) -> str:
    """The text of the UTF-8 file ``path``; ``what`` names the file in errors
    (``"task file"``): :class:`InputFileNotFoundError` when there is no such
    file or ``path`` is a folder, :class:`InputError` when it cannot be read,
    :class:`ConfigError` when it is not UTF-8. Within :func:`run_inputs` the
    file becomes an input of the run."""
    p = pathlib.Path(os.fspath(path))
    if not p.is_file():
        raise not_a_file(p, what)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise InputError(f"{p}: cannot read the {what}: {_reason(e)}") from e
    except UnicodeDecodeError as e:
        raise ConfigError(f"{p}: cannot read the {what} ({e})") from e
    _note_input(p, what)
    return text


def read_csv_rows(path: PathLike, what: str) -> list[tuple[int, list[str]]]:
    """The rows of the CSV file ``path`` as ``(line number, cells)`` pairs,
    blank lines left out; ``what`` names the file in errors (as for
    :func:`read_text`). Malformed CSV (a field over the ``csv`` module's
    limit of 131072 characters, a stray quote) is a :class:`ConfigError`
    naming the file and the line."""
    p = pathlib.Path(os.fspath(path))
    reader = csv.reader(io.StringIO(read_text(p, what), newline=""))
    rows = []
    try:
        for row in reader:
            if any(c.strip() for c in row):
                rows.append((reader.line_num, row))
    except csv.Error as e:
        reason = str(e)
        if "field larger than field limit" in reason:
            reason = f"a field is longer than {csv.field_size_limit()} characters"
        raise ConfigError(f"{p}: line {reader.line_num}: not valid CSV: {reason}") from None
    return rows


def read_json(path: PathLike, what: str) -> Any:
    """The contents of the JSON file ``path``; ``what`` names the file in
    errors (as for :func:`read_text`). Malformed JSON, or JSON nested too
    deeply for the parser, is a :class:`ConfigError` naming the file."""
    p = pathlib.Path(os.fspath(path))
    text = read_text(p, what)
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise ConfigError(f"{p}: not valid JSON ({e})") from None
    except RecursionError:
        raise ConfigError(f"{p}: not valid JSON (nested too deeply)") from None
