"""``hyperarm study``: sweep arm designs over a task (docs/studies.md).

``hyperarm study --config study.toml --out DIR`` runs every design of the
study file on all cores (``--backend ray --address HOST:PORT`` on a Ray
cluster), keeps each finished design in DIR as it comes back, and writes the
table, the best designs, the Pareto front and the pictures. Run it again
with the same DIR to resume an interrupted study.
"""

from __future__ import annotations

import argparse
import pathlib
import sys


def _workers(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return n


def register(sub) -> None:
    p = sub.add_parser(
        "study",
        help="sweep arm designs over a task, on all cores or on a Ray cluster",
        description="Evaluate every design of a study file (segments, subsegments, link "
        "lengths, joint limits, routing radius) on its task (a path, targets, a region, "
        "obstacles) and write the table (results.csv), the best designs, the Pareto front and "
        "the pictures. A run in the same --out folder resumes an interrupted study.",
    )
    p.add_argument("--config", metavar="TOML", required=True, help="study file (docs/studies.md)")
    p.add_argument("--out", metavar="DIR", required=True, help="output folder")
    p.add_argument("--backend", choices=["local", "ray"], default="local", help="default: local")
    p.add_argument(
        "--address",
        metavar="HOST:PORT|auto",
        default=None,
        help="Ray head to connect to (--backend ray; default: start Ray on this machine)",
    )
    p.add_argument(
        "--workers", type=_workers, default=None, help="processes (--backend local; default: cores)"
    )
    p.add_argument(
        "--force", action="store_true", help="write into an existing folder that holds other files"
    )
    p.add_argument(
        "--restart",
        action="store_true",
        help="drop the finished designs of another study in --out instead of refusing",
    )
    p.add_argument("--no-plots", action="store_true", help="leave the pictures out")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..errors import InvalidParameterError
    from ..study import load

    if args.address is not None and args.backend != "ray":
        raise InvalidParameterError("address applies to --backend ray only")
    if args.workers is not None and args.backend != "local":
        raise InvalidParameterError("workers applies to --backend local only")
    spec = load(args.config)
    try:
        result = spec.run(
            args.out,
            backend=args.backend,
            address=args.address,
            workers=args.workers,
            force=args.force,
            restart=args.restart,
            progress=True,
            plots=not args.no_plots,
        )
    except KeyboardInterrupt:
        if (pathlib.Path(args.out) / "designs").is_dir():
            print(
                f"hyperarm study: the finished designs are kept in {args.out}; "
                "run the same command again to resume",
                file=sys.stderr,
            )
        raise
    s = spec.settings
    best = result.best(s["best"], 1)
    print(
        f"{len(result)} designs, {result.failed} failed; results in {args.out}/results.csv"
        + (
            f"; best by {s['best']}: design {best[0]['design']} ({best[0][s['best']]:.6g})"
            if best
            else ""
        )
    )
    return 0
