"""Reading input files and writing output files: nothing lost, nothing
half-written (docs/errors.md#nothing-lost-nothing-half-written).

Every output file is written to a temporary file in the same folder, flushed
to disk (``fsync``) and renamed over the target with :func:`os.replace`, so
a reader, or a run that fails or is interrupted, sees either the complete
previous file or the complete new one, never a part. A failed write removes
its temporary file and raises :class:`~hyperarm.errors.OutputError` naming
the path (exit code 4 on the command line).

:func:`prepare_output_dir` makes the output folder of a run. It marks the
folders it makes with the file :data:`MARKER`; a folder that is not empty and
has no marker belongs to someone else and is refused unless ``force``.

The files hold exactly the bytes given (no newline translation, no
timestamps), so the same input gives byte-identical files across runs.

:func:`read_text` reads an input file (a task file, a waypoint file) as
UTF-8 text, with errors that name the file and what it is.
"""

from __future__ import annotations

import os
import pathlib
from typing import Union

from .errors import ConfigError, InputFileNotFoundError, OutputError

__all__ = [
    "MARKER",
    "MARKER_TEXT",
    "write_bytes_atomic",
    "write_text_atomic",
    "sync_folder",
    "prepare_output_dir",
    "check_output_dir",
    "read_text",
    "not_a_file",
]

PathLike = Union[str, "os.PathLike[str]"]

#: Name of the marker file hyperarm writes into every output folder it makes.
MARKER = ".hyperarm-output"
#: Contents of the marker file (fixed, so that output folders are byte-identical).
MARKER_TEXT = (
    "This folder was written by hyperarm. hyperarm may overwrite the files in it;\n"
    "delete this file to protect the folder from that.\n"
)

_TMP_PREFIX = ".tmp-hyperarm-"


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


def write_bytes_atomic(path: PathLike, data: Union[bytes, bytearray, memoryview]) -> None:
    """Writes ``data`` to ``path`` atomically (temporary file, fsync, rename).

    The file gets the permissions of a newly created file (``0o666`` less the
    umask). Raises :class:`OutputError` naming ``path`` when the folder does
    not exist or the file cannot be written; the temporary file is removed on
    any failure (also on ``KeyboardInterrupt``) and an existing file at
    ``path`` is left as it was.
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise TypeError(f"data must be bytes, got {type(data).__name__}")
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise OutputError(f"cannot write {path}: folder {folder} does not exist")
    if os.path.isdir(path):
        raise OutputError(f"cannot write {path}: it is a folder")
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
        os.replace(tmp, path)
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


def write_text_atomic(path: PathLike, text: str, encoding: str = "utf-8") -> None:
    """Writes ``text`` to ``path`` atomically, encoded as ``encoding``, with no
    newline translation (see :func:`write_bytes_atomic`)."""
    if not isinstance(text, str):
        raise TypeError(f"text must be str, got {type(text).__name__}")
    write_bytes_atomic(path, text.encode(encoding))


def check_output_dir(
    path: PathLike, force: bool = False, allow_previous: bool = True
) -> pathlib.Path:
    """The refusals of :func:`prepare_output_dir`, without making or writing
    anything (to check an output folder before a long run); returns ``path``."""
    p = pathlib.Path(os.fspath(path))
    shown = os.fspath(path)
    if p.exists() and not p.is_dir():
        raise OutputError(f"output folder {shown} exists and is not a folder")
    if not p.exists():
        parent = p.absolute().parent
        while not parent.exists() and parent != parent.parent:
            parent = parent.parent
        if not parent.is_dir():
            raise OutputError(f"cannot create output folder {shown}: {parent} is not a folder")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise OutputError(f"cannot create output folder {shown}: {parent} is not writable")
    else:
        try:
            entries = [e.name for e in os.scandir(p) if not e.name.startswith(_TMP_PREFIX)]
        except OSError as e:
            raise OutputError(f"cannot read output folder {shown}: {_reason(e)}") from e
        ours = MARKER in entries
        if entries and not force and not (ours and allow_previous):
            if ours:
                why = "holds the output of an earlier run"
            else:
                why = f"is not empty and was not written by hyperarm (no {MARKER} file)"
            raise OutputError(
                f"output folder {shown} {why}; pass force=True to write into it anyway"
            )
    return p


def prepare_output_dir(
    path: PathLike, force: bool = False, allow_previous: bool = True
) -> pathlib.Path:
    """Makes ``path`` ready to receive a run's output and returns it as a Path.

    - a missing folder is created (with its parents);
    - an empty folder, or one hyperarm wrote before (it holds :data:`MARKER`;
      unless ``allow_previous`` is false), is used as it is;
    - a folder that is not empty and was not written by hyperarm is refused
      unless ``force`` (its other files are then left as they are);
    - the folder must be writable: hyperarm writes :data:`MARKER` into it.

    Every refusal and failure raises :class:`OutputError` naming the path
    (exit code 4 on the command line).
    """
    p = check_output_dir(path, force, allow_previous)
    shown = os.fspath(path)
    if not p.exists():
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise OutputError(f"cannot create output folder {shown}: {_reason(e)}") from e
    try:
        write_text_atomic(p / MARKER, MARKER_TEXT)
    except OutputError as e:
        cause = e.__cause__
        reason = _reason(cause) if isinstance(cause, OSError) else str(e)
        raise OutputError(f"output folder {shown} is not writable: {reason}") from e
    return p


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
    file, :class:`ConfigError` when it cannot be read or is not UTF-8."""
    p = pathlib.Path(os.fspath(path))
    if not p.is_file():
        raise not_a_file(p, what)
    try:
        return p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"{p}: cannot read the {what} ({e})") from e
