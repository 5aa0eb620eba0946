"""The inverse-kinematics benchmark of ``hyperarm bench`` (docs/performance.md).

TRAC-IK's protocol: targets from uniformly random joint angles within the
limits (so every one is reachable), a cold start for each, on the paper's
5 x 6 arm, a short 3 x 4 and a long 10 x 6 arm, pointing task (5 rows):
solve rate, median, mean and 99th percentile time per solve. hyperarm's
times are measured in Rust around each solve (one solver, one core, the
seed table built once); the same targets are solved by a damped
least-squares loop written with Pinocchio on hyperarm's URDF with mimic
joints (nq = 2N), as a user would write it: from the neutral
configuration, clamped to the limits, restarted from random configurations
until solved or out of restarts. Two kinds of unreachable targets (beyond
the reach; a reachable position with a sideways direction at the tip) are
counted as wrong when they come back ``ok``.

The workspace map of the paper arm is timed at two resolutions (2 and 1 cm;
5 and 3 cm quick): the wall time of a build (the median of ``repeats``),
its voxels, and the ratio of the two times beside that of their voxels.
"""

from __future__ import annotations

import os
import tempfile
import time
from typing import Any

import numpy as np

from .arm import Arm
from .reach import ik_many
from .workspace import workspace

#: Pinocchio loop: iterations per attempt, attempts, damping, tolerances.
PIN_ITERATIONS = 200
PIN_ATTEMPTS = 5
PIN_DAMPING = 1e-3
TOL_POS = 1e-6
TOL_DIR = np.radians(1e-4)


def arms() -> dict[str, Arm]:
    """The arms of the benchmark by name."""
    return {
        "paper 5 x 6": Arm.paper(),
        "short 3 x 4": Arm(segments=3, subsegments=4),
        "long 10 x 6": Arm(segments=10, subsegments=6, link_length=0.05),
    }


def targets(arm: Arm, k: int, seed: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """k pointing targets from uniform joint angles within the limits."""
    rng = np.random.default_rng(seed)
    lim = np.asarray(arm.joint_limits)  # (N, 2, 2): lower, upper per axis
    theta = rng.uniform(lim[:, :, 0], lim[:, :, 1], size=(k, arm.segments, 2))
    frames = np.array([arm.fk_joints(t) for t in theta])
    return frames[:, :3, 3], frames[:, :3, 2]


def _stats(times: np.ndarray, ok: np.ndarray) -> dict[str, float]:
    return {
        "solved": float(np.mean(ok)),
        "median_us": float(np.median(times) * 1e6),
        "mean_us": float(np.mean(times) * 1e6),
        "p99_us": float(np.percentile(times, 99) * 1e6),
    }


def hyperarm_rows(arm: Arm, p: np.ndarray, a: np.ndarray) -> dict[str, float]:
    """hyperarm's rows: each solve timed in Rust (``IKResult.time``)."""
    r = ik_many(arm, p, a)
    return _stats(np.asarray(r.time), np.asarray(r.ok))


def _deviation(a_e: np.ndarray, a_t: np.ndarray) -> np.ndarray:
    c = np.cross(a_e, a_t)
    s = float(np.linalg.norm(c))
    if s < 1e-15:
        return np.zeros(3)
    return c / s * np.arctan2(s, float(a_e @ a_t))


def pinocchio_rows(arm: Arm, p: np.ndarray, a: np.ndarray) -> dict[str, float] | None:
    """The same targets by a damped least-squares loop in Pinocchio."""
    try:
        import pinocchio as pin  # noqa: PLC0415
    except ImportError:
        return None
    from .interop.export import to_urdf  # noqa: PLC0415

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "arm.urdf")
        to_urdf(arm, path)
        model = pin.buildModelFromUrdf(path, mimic=True)
    data = model.createData()
    fid = model.getFrameId("end_effector")
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    rng = np.random.default_rng(5)
    times, ok = [], []
    for pt, at in zip(p, a):
        t0 = time.perf_counter()
        solved = False
        for attempt in range(PIN_ATTEMPTS):
            q = pin.neutral(model) if attempt == 0 else rng.uniform(lo, hi)
            for _ in range(PIN_ITERATIONS):
                pin.forwardKinematics(model, data, q)
                pin.updateFramePlacement(model, data, fid)
                m = data.oMf[fid]
                e = np.concatenate((pt - m.translation, _deviation(m.rotation[:, 2], at)))
                if np.linalg.norm(e[:3]) <= TOL_POS and np.linalg.norm(e[3:]) <= TOL_DIR:
                    solved = True
                    break
                j = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
                dq = j.T @ np.linalg.solve(j @ j.T + PIN_DAMPING**2 * np.eye(6), e)
                q = np.clip(q + dq, lo, hi)
            if solved:
                break
        times.append(time.perf_counter() - t0)
        ok.append(solved)
    return _stats(np.array(times), np.array(ok))


def unreachable_rows(arm: Arm) -> dict[str, Any]:
    """Unreachable targets: how many come back ok (must be 0) and with the
    right reason."""
    reach = arm.reach
    rng = np.random.default_rng(9)
    u = rng.normal(size=(50, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    far = u * reach * rng.uniform(1.05, 1.5, size=(50, 1))
    r1 = ik_many(arm, far)
    tip = np.tile([0.0, 0.0, 0.999 * reach], (10, 1))
    side = np.column_stack([np.cos(np.arange(10)), np.sin(np.arange(10)), np.zeros(10)])
    r2 = ik_many(arm, tip, side)
    return {
        "beyond_reach": {
            "targets": 50,
            "wrong_ok": int(np.sum(r1.ok)),
            "right_reason": int(sum(k == "beyond_reach" for k in r1.kind)),
        },
        "direction_unreachable": {
            "targets": 10,
            "wrong_ok": int(np.sum(r2.ok)),
            "right_reason": int(sum(k == "direction_unreachable" for k in r2.kind)),
        },
    }


#: The workspace builds timed: (resolution in m, repeats), coarse first.
WORKSPACE_BUILDS = [(0.02, 3), (0.01, 1)]
WORKSPACE_BUILDS_QUICK = [(0.05, 3), (0.03, 3)]


def workspace_rows(builds: list[tuple[float, int]]) -> list[dict[str, float]]:
    """The paper arm's workspace map built at each resolution: the median wall
    time (s) of its repeats and the voxels reached."""
    arm = Arm.paper()
    rows = []
    for h, repeats in builds:
        times = []
        for _ in range(repeats):
            t = time.perf_counter()
            w = workspace(arm, h)
            times.append(time.perf_counter() - t)
        rows.append(
            {"resolution": h, "seconds": float(np.median(times)), "voxels": w.reached_voxels}
        )
    return rows


def run(quick: bool = False, pinocchio: bool = True) -> dict[str, Any]:
    """The benchmark: per arm, hyperarm's and (when importable) Pinocchio's
    rows, and the unreachable targets of the paper arm."""
    k = 100 if quick else 1000
    k_pin = 10 if quick else 100
    out: dict[str, Any] = {"targets": k, "pinocchio_targets": k_pin, "arms": {}}
    for name, arm in arms().items():
        p, a = targets(arm, k)
        row: dict[str, Any] = {"hyperarm": hyperarm_rows(arm, p, a)}
        if pinocchio:
            pin_row = pinocchio_rows(arm, p[:k_pin], a[:k_pin])
            if pin_row is not None:
                row["pinocchio"] = pin_row
                row["speedup_median"] = pin_row["median_us"] / row["hyperarm"]["median_us"]
                row["speedup_mean"] = pin_row["mean_us"] / row["hyperarm"]["mean_us"]
        out["arms"][name] = row
    out["unreachable"] = unreachable_rows(Arm.paper())
    out["workspace"] = workspace_rows(WORKSPACE_BUILDS_QUICK if quick else WORKSPACE_BUILDS)
    return out


def format_report(result: dict[str, Any]) -> str:
    """The benchmark as a table."""
    lines = [
        f"inverse kinematics, pointing task, {result['targets']} targets from random joint "
        f"angles within the limits (Pinocchio: the first {result['pinocchio_targets']}):",
        f"  {'arm':<13} {'solver':<10} {'solved':>8} {'median':>10} {'mean':>10} {'p99':>10}",
    ]
    for name, row in result["arms"].items():
        for solver in ("hyperarm", "pinocchio"):
            if solver in row:
                s = row[solver]
                lines.append(
                    f"  {name:<13} {solver:<10} {100 * s['solved']:7.1f}% "
                    f"{s['median_us']:8.1f}us {s['mean_us']:8.1f}us {s['p99_us']:8.1f}us"
                )
        if "speedup_median" in row:
            lines.append(
                f"  {'':<13} ratio Pinocchio / hyperarm: median {row['speedup_median']:.0f}x, "
                f"mean (time per solve) {row['speedup_mean']:.0f}x"
            )
    for kind, u in result["unreachable"].items():
        lines.append(
            f"  unreachable ({kind}): {u['targets']} targets, {u['wrong_ok']} wrongly ok, "
            f"{u['right_reason']} with the right reason"
        )
    rows = result.get("workspace", [])
    if rows:
        lines.append("workspace map of the paper arm (wall time, all cores):")
        for r in rows:
            per = r["seconds"] / max(r["voxels"], 1) * 1e9
            lines.append(
                f"  {100 * r['resolution']:g} cm: {r['seconds']:.2f} s, {r['voxels']:,} voxels "
                f"({per:.0f} ns per voxel)"
            )
        if len(rows) == 2 and rows[0]["seconds"] > 0:
            a, b = rows
            lines.append(
                f"  {100 * b['resolution']:g} cm / {100 * a['resolution']:g} cm: "
                f"{b['seconds'] / a['seconds']:.1f}x the time for "
                f"{b['voxels'] / max(a['voxels'], 1):.1f}x the voxels"
            )
    return "\n".join(lines)
