"""``hyperarm bench``: time hyperarm (and Pinocchio, if installed) on this machine."""

from __future__ import annotations

import argparse
import json
import math


def register(sub) -> None:
    p = sub.add_parser(
        "bench",
        help="benchmark the kinematics and the tracking on this machine",
        description="Time, on the paper's 5 x 6 arm, the equivalent FK against the full chain "
        "(the traditional 2*N*n DH products and the fastest full chain), both Jacobians, the "
        "mapping, one tracking step and the paper scenario, in Rust and from Python; batch "
        "throughput on one and on all cores; and, when Pinocchio is installed (pip install "
        ".[bench]), the same arm in Pinocchio from hyperarm's URDF; then the inverse-kinematics "
        "benchmark (random reachable targets, cold start, three arms, against a Pinocchio loop). "
        "Prints a table of medians and the ratios between them (see docs/performance.md).",
    )
    p.add_argument("--quick", action="store_true", help="fewer and shorter repetitions (tests, CI)")
    p.add_argument("--json", metavar="FILE", default=None, help="also write the results as JSON")
    p.add_argument(
        "--force",
        action="store_true",
        help="replace an existing --json that hyperarm did not write",
    )
    p.add_argument(
        "--no-pinocchio", action="store_true", help="leave Pinocchio out even if installed"
    )
    p.add_argument("--no-batch", action="store_true", help="leave the batch throughput out")
    p.add_argument(
        "--no-ik", action="store_true", help="leave the inverse-kinematics benchmark out"
    )
    p.set_defaults(func=run)


def _finite(obj):
    """The results with non-finite floats as None (strict JSON)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def run(args: argparse.Namespace) -> int:
    from .. import bench
    from .._io import SIGNATURE, check_output, write_output

    if args.json:  # refused before the minutes of measuring, not after
        check_output(args.json, force=args.force, force_name="--force")
    result = bench.run(quick=args.quick, pinocchio=not args.no_pinocchio, batch=not args.no_batch)
    print(bench.format_report(result))
    if not args.no_ik:
        from .. import bench_ik

        result["ik"] = bench_ik.run(quick=args.quick, pinocchio=not args.no_pinocchio)
        print(bench_ik.format_report(result["ik"]))
    if args.json:
        text = json.dumps({"about": f"{SIGNATURE.decode()} bench", **_finite(result)}, indent=2)
        w = write_output(args.json, text + "\n", force=args.force, force_name="--force")
        print(f"results written to {w.describe()}")
    return 0
