"""What ``hyperarm urdf`` and ``hyperarm mjcf`` share: the arm from the
``[arm]`` table of a task file (``--config``) under the arm options of the
command line, ``--name``, ``--out``, and the writing of the model."""

from __future__ import annotations

import argparse
import sys

from ..arm import Arm
from ._arm_args import add_arm_options, apply_arm_options, arm_from_args


def add_export_options(p: argparse.ArgumentParser, what: str) -> None:
    """Adds --config, the arm options, --name and --out."""
    p.add_argument(
        "--config",
        metavar="TOML",
        help="task file whose [arm] table describes the arm (see examples/); "
        "the other tables are not used, the arm options below override it",
    )
    add_arm_options(p)
    p.add_argument("--name", default="hyperarm", help=f"{what} name (default: hyperarm)")
    p.add_argument(
        "--out", default=None, metavar="FILE", help="output file (default: standard output)"
    )
    p.add_argument(
        "--force", action="store_true", help="replace an existing --out that hyperarm did not write"
    )


def export_arm(args: argparse.Namespace) -> Arm:
    """The arm to export: the task file's [arm] table (if ``--config``) under the
    command-line arm options. Errors name the file and the key."""
    if not getattr(args, "config", None):
        return arm_from_args(args)
    from .. import config

    task = config.load_task(args.config)
    apply_arm_options(args, task.arm)
    return config.build_arm(task)


def register_export(
    sub, command: str, *, help: str, description: str, what: str, method: str, joints: str
) -> None:
    """Adds the export command ``command``: the arm of :func:`export_arm`
    written by ``Arm.<method>(out, name=...)`` to ``--out`` or standard
    output; ``what`` names the model (``--name``), ``joints`` its joints in
    the line that reports the file written."""
    p = sub.add_parser(command, help=help, description=description)
    add_export_options(p, what)
    p.set_defaults(func=lambda args: run_export(args, method, joints))


def run_export(args: argparse.Namespace, method: str, joints: str) -> int:
    """Writes the arm of :func:`export_arm` by ``Arm.<method>``."""
    from .._io import check_output, write_output

    arm = export_arm(args)  # first: it reads the inputs the output must not replace
    if args.out is not None:  # refused before the work, not after
        check_output(args.out, force=args.force, force_name="--force")
    text = getattr(arm, method)(name=args.name)
    if args.out is None:
        sys.stdout.write(text)
        return 0
    w = write_output(args.out, text, force=args.force, force_name="--force")
    print(f"wrote {w.describe()}: {arm!r}, {arm.axis_count} {joints}", file=sys.stderr)
    return 0
