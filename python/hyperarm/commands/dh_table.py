"""``hyperarm dh-table``: print the arm's standard DH table."""

from __future__ import annotations

import argparse
import math

from ._arm_args import add_arm_options, arm_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "dh-table",
        help="print the DH table of the real arm",
        description="Print the standard DH table (eq. 3) of the real arm: one row per "
        "revolute axis, T = base * prod DH(a, alpha, d, theta + offset) * tool.",
    )
    add_arm_options(p)
    p.add_argument("--csv", action="store_true", help="comma-separated output (SI units)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    rows = arm.dh_table()
    if args.csv:
        print("axis,segment,joint,k,kind,driven_by,a_m,alpha_rad,d_m,theta_offset_rad")
        for i, r in enumerate(rows):
            print(
                f"{i},{r['segment'] + 1},{r['joint'] + 1},{r['axis'] + 1},{r['kind']},"
                f"theta_{r['segment'] + 1}_{r['driven_by'] + 1},{r['a']!r},{r['alpha']!r},"
                f"{r['d']!r},{r['theta_offset']!r}"
            )
        return 0
    print(
        f"DH table of {arm!r}: {arm.axis_count} revolute axes, "
        f"{arm.dof} active angles (eq. 1 couples the rest)"
    )
    print("T_E = dh_base * prod_k Rz(theta_k + offset_k) Tz(d_k) Tx(a_k) Rx(alpha_k) * dh_tool")
    print(
        f"{'axis':>5} {'seg':>4} {'joint':>5} {'k':>2} {'kind':>6} {'driven by':>11}"
        f" {'a (m)':>8} {'alpha (deg)':>12} {'d (m)':>6} {'offset':>7}"
    )
    for i, r in enumerate(rows):
        driver = f"theta_{r['segment'] + 1}_{r['driven_by'] + 1}"
        print(
            f"{i:>5} {r['segment'] + 1:>4} {r['joint'] + 1:>5} {r['axis'] + 1:>2} "
            f"{r['kind']:>6} {driver:>11} "
            f"{r['a']:>8.4f} {math.degrees(r['alpha']):>12.1f} {r['d']:>6.3f} "
            f"{r['theta_offset']:>7.3f}"
        )
    b = arm.dh_base()
    print("dh_base rotation (columns: DH z along the base y, DH x along the arm):")
    for row in b[:3, :3]:
        print("   " + " ".join(f"{v:5.1f}" for v in row))
    print("dh_tool = inverse of that rotation")
    return 0
