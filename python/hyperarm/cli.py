"""The ``hyperarm`` command line.

Each sub-command lives in ``hyperarm.commands.<name>`` and exposes
``register(subparsers)``. Errors are printed as one line
``hyperarm: error: ...`` on stderr with a documented exit code
(``--debug`` shows the traceback):

====  ===================================================
code  meaning
====  ===================================================
0     success
1     internal error (a bug: please report it)
2     usage or input error (bad option, value, file content)
3     planning failure (a node not reached, a target out of reach)
4     I/O error (a file cannot be read or written, or would replace one
      hyperarm did not write)
130   interrupted (Ctrl-C); 143: terminated (SIGTERM)
====  ===================================================
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import signal
import sys
import threading
import traceback
from typing import Optional, Sequence

from .errors import (
    HyperarmError,
    InputError,
    InputFileNotFoundError,
    InternalError,
    OutputError,
    PlanningError,
)

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2
EXIT_PLANNING = 3
EXIT_IO = 4

#: Sub-command modules, in the order ``--help`` lists them.
COMMANDS = [
    "track",
    "dh_table",
    "fk",
    "ik",
    "workspace",
    "urdf",
    "mjcf",
    "view",
    "animate",
    "bench",
    "study",
]


class UsageError(HyperarmError, ValueError):
    """A command-line usage error."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that a run stops the same way: the
    long call returns, the outputs are left as they were, nothing staged
    is left behind."""


def _terminate(signum, frame):
    raise Terminated()


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """Within the block SIGTERM raises :class:`Terminated` (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGTERM, _terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


#: The exit codes, as ``--help`` lists them (the module docstring explains them).
EXIT_CODES_HELP = (
    "exit codes:\n"
    f"  {EXIT_OK}  success\n"
    f"  {EXIT_INTERNAL}  internal error (a bug: please report it)\n"
    f"  {EXIT_USAGE}  usage or input error (bad option, value, file content)\n"
    f"  {EXIT_PLANNING}  planning failure (a node not reached, a target out of reach, "
    "over the time limit)\n"
    f"  {EXIT_IO}  I/O error (a file cannot be read or written)\n"
    "  130  interrupted (Ctrl-C)\n"
    "  143  terminated (SIGTERM)"
)


class _Formatter(argparse.HelpFormatter):
    """argparse's formatter, but a text that holds line breaks (the exit-code
    table) is printed as written."""

    def _fill_text(self, text, width, indent):
        if "\n" in text:
            return "".join(indent + line for line in text.splitlines(keepends=True))
        return super()._fill_text(text, width, indent)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _Formatter)
        kwargs.setdefault("epilog", EXIT_CODES_HELP)
        super().__init__(*args, **kwargs)

    def error(self, message: str):  # one line, no usage dump
        where = self.prog[len("hyperarm") :].strip()
        raise UsageError(f"{where}: {message}" if where else message)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available sub-command."""
    parser = _Parser(
        prog="hyperarm",
        description="Kinematics and trajectory planning of cable-driven segmented "
        "hyper-redundant arms by kinematic equivalence.",
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"hyperarm.commands.{name}")
        except ModuleNotFoundError as e:
            if e.name == f"hyperarm.commands.{name}":
                continue  # command not part of this build
            raise
        mod.register(sub)
    return parser


def exit_code(exc: BaseException) -> int:
    """The documented exit code of an exception."""
    if isinstance(exc, InternalError):
        return EXIT_INTERNAL
    if isinstance(exc, PlanningError):
        return EXIT_PLANNING
    if isinstance(exc, (InputFileNotFoundError, InputError, OutputError)):
        return EXIT_IO
    if isinstance(exc, (HyperarmError, argparse.ArgumentError, argparse.ArgumentTypeError)):
        return EXIT_USAGE
    if isinstance(exc, OSError):
        return EXIT_IO
    return EXIT_INTERNAL


def name_the_flag(msg: str, parser: argparse.ArgumentParser, argv: Sequence[str]) -> str:
    """``msg`` with a leading keyword (``gain must be ...``) replaced by the
    flag the user typed for it (``--gain must be ...``), and the advice to
    pass a switch keyword (``pass force=True``) by the switch (``use
    --force``), so that a message from the API names what is typed on the
    command line."""
    command = next((a for a in argv if not a.startswith("-")), None)
    sub = next(
        (a.choices.get(command) for a in parser._actions if isinstance(a.choices, dict)),
        None,
    )
    if sub is None:
        return msg
    for action in sub._actions:
        if action.option_strings and isinstance(action, argparse._StoreTrueAction):
            # advice for a Python caller ("pass force=True") names the switch
            msg = msg.replace(f"pass {action.dest}=True", f"use {action.option_strings[-1]}")
    for action in sub._actions:
        for flag in action.option_strings:
            typed = any(a == flag or a.startswith(flag + "=") for a in argv)
            if typed and (msg.startswith(action.dest + " ") or msg.startswith(action.dest + "[")):
                return flag + msg[len(action.dest) :]
    return msg


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``hyperarm`` command."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    parser = None
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.version:
            from . import __version__

            print(f"hyperarm {__version__}")
            return EXIT_OK
        if not getattr(args, "func", None):
            parser.print_help()
            return EXIT_USAGE
        from ._io import run_inputs

        with _sigterm_as_interrupt(), run_inputs():
            return int(args.func(args) or 0)
    except KeyboardInterrupt as e:
        if isinstance(e, Terminated):
            print("hyperarm: error: terminated (SIGTERM)", file=sys.stderr)
            return 128 + signal.SIGTERM
        print("hyperarm: error: interrupted", file=sys.stderr)
        return 130
    except BaseException as exc:  # noqa: BLE001 - every failure becomes one line
        if isinstance(exc, SystemExit):
            return int(exc.code or 0) if isinstance(exc.code, int) else EXIT_USAGE
        if debug:
            traceback.print_exc()
        code = exit_code(exc)
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if isinstance(exc, HyperarmError) and not isinstance(exc, PlanningError) and parser:
            msg = name_the_flag(msg, parser, argv)
        if code == EXIT_INTERNAL and not isinstance(exc, InternalError):
            msg = f"internal error ({type(exc).__name__}: {msg}); please report this as a bug"
        elif isinstance(exc, OSError) and not isinstance(exc, HyperarmError):
            msg = f"{exc.strerror or msg}: {exc.filename}" if exc.filename else msg
        print(f"hyperarm: error: {msg}", file=sys.stderr)
        return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
