"""Checks the workspace map of the paper arm against the solver, as
docs/reach.md reports: ``python scripts/workspace_check.py [RESOLUTION]``
(m, default 0.01) builds the map (timed, beside the 1-minute load average),
draws ``POINTS`` points uniform in the box of its reached voxels (a fixed
seed), solves each one by ``ik_many`` (position only, no diagnosis) and
counts the points the solver reaches that the map misses (false negatives:
the map should have none) and the points the map holds that the solver does
not reach; those are solved again with ``RETRY_RESTARTS`` restarts and
their distances to the nearest point the solver found are printed (under a
voxel's diagonal: voxels the workspace boundary cuts, reachable in part)."""

from __future__ import annotations

import os
import sys
import time

import numpy as np

import hyperarm as ha

POINTS = 4000
RETRY_RESTARTS = 2000


def main() -> None:
    resolution = float(sys.argv[1]) if len(sys.argv) > 1 else 0.01
    arm = ha.Arm.paper()
    load = os.getloadavg()[0]
    t = time.perf_counter()
    ws = ha.workspace(arm, resolution)
    build = time.perf_counter() - t
    print(
        f"{resolution * 100:g} cm map: {ws.reached_voxels} voxels, {ws.volume:.2f} m^3, "
        f"built in {build:.1f} s (load average {load:.2f})"
    )
    lo, hi = ws.bounds
    p = np.random.default_rng(20240611).uniform(lo, hi, size=(POINTS, 3))
    solved = np.asarray(ha.ik_many(arm, p, diagnose=False).ok, dtype=bool)
    held = np.asarray(ws.contains(p), dtype=bool)
    missed = int(np.sum(solved & ~held))
    extra = np.flatnonzero(held & ~solved)
    print(
        f"{POINTS} points: {int(solved.sum())} reached by the solver, {int(held.sum())} held "
        f"by the map, {missed} reached but missing from the map"
    )
    if len(extra):
        again = ha.ik_many(arm, p[extra], diagnose=False, max_restarts=RETRY_RESTARTS)
        ok = np.asarray(again.ok, dtype=bool)
        err = np.sort(np.asarray(again.pos_err)[~ok]) * 1000
        print(
            f"{len(extra)} held but not reached; with {RETRY_RESTARTS} restarts {int(ok.sum())} "
            f"reached; the others are this far from the nearest point the solver reaches "
            f"(mm): {' '.join(f'{e:.1f}' for e in err)}"
        )


if __name__ == "__main__":
    main()
