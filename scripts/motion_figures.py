"""Prints the measured figures of docs/motion.md: the time to plan the paper
scenario's motion at 1 kHz from Python (median of repeats) beside toppra on
the same joint path and limits, and the largest deviation from the arc
between the nodes of the resampled node angles and of the planned motion."""

from __future__ import annotations

import statistics
import time

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint

import hyperarm as ha
from hyperarm.paths import PAPER_ARC


def median_time(fn, repeats: int = 15) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def circle_distance(arm, theta) -> float:
    """Largest distance of the end points from the circle of the arc (closest point)."""
    a = PAPER_ARC
    c, n, r = (np.asarray(a[k], dtype=float) for k in ("centre", "normal", "radius"))
    n = n / np.linalg.norm(n)
    d = np.array([arm.fk_joints(th)[:3, 3] for th in theta]) - c
    h = d @ n
    radial = np.linalg.norm(d - np.outer(h, n), axis=1)
    return float(np.hypot(h, radial - np.linalg.norm(r)).max())


def toppra_plan(nodes: np.ndarray, v: float, a: float, per: int = 4):
    ss = np.arange(len(nodes), dtype=float) * 0.01
    path = toppra.SplineInterpolator(ss, nodes)
    dof = nodes.shape[1]
    cons = [
        toppra.constraint.JointVelocityConstraint(np.tile([-v, v], (dof, 1))),
        toppra.constraint.JointAccelerationConstraint(np.tile([-a, a], (dof, 1))),
    ]
    grid = np.linspace(0, ss[-1], per * (len(ss) - 1) + 1)
    traj = toppra.algorithm.TOPPRA(
        cons, path, gridpoints=grid, solver_wrapper="seidel"
    ).compute_trajectory(0, 0)
    t = np.arange(0.0, traj.duration, 1e-3)
    traj(t)
    return traj


def print_ruckig(r, opt, v: float, a: float) -> None:
    """The approach against ruckig (no jerk limit, phase-synchronised)."""
    import ruckig

    start = opt.theta[0].reshape(-1)
    target = np.asarray(r.theta[0]).reshape(-1)
    dof = len(start)

    def plan():
        inp = ruckig.InputParameter(dof)
        inp.current_position = start.tolist()
        inp.target_position = target.tolist()
        inp.max_velocity = [v] * dof
        inp.max_acceleration = [a] * dof
        inp.max_jerk = [float("inf")] * dof
        inp.synchronization = ruckig.Synchronization.Phase
        traj = ruckig.Trajectory(dof)
        ruckig.Ruckig(dof).calculate(inp, traj)
        return traj

    took = median_time(plan, 9)
    traj = plan()
    states = [traj.at_time(t) for t in np.arange(0.0, traj.duration, 1e-3)]
    vel, acc = (np.array([s[i] for s in states]) for i in (1, 2))
    ap = opt.phase == 0
    jerk = np.abs(np.diff(opt.theta_ddot[ap], axis=0)).max() * 1e3
    print(
        f"approach: hyperarm {opt.report['approach_duration']:.4f} s, max |v| "
        f"{np.abs(opt.theta_dot[ap]).max():.6f}, max |a| {np.abs(opt.theta_ddot[ap]).max():.6f}, "
        f"largest jerk {jerk:.3f} rad/s^3; ruckig {traj.duration:.4f} s "
        f"(hyperarm / ruckig {opt.report['approach_duration'] / traj.duration:.4f}), "
        f"max |v| {np.abs(vel).max():.6f}, max |a| {np.abs(acc).max():.6f}, "
        f"plan {took * 1e6:.0f} us"
    )


def main() -> None:
    r = ha.track()
    m = r.motion(rate=1000.0)
    plans = []

    def planned():
        plans.append(r.motion(rate=1000.0))
        return plans[-1]

    fixed = median_time(planned, 31)
    core = statistics.median(p.plan_time for p in plans)
    arrays = median_time(lambda: r.motion(rate=1000.0).samples, 31)
    print(
        f"fixed 0.1 s per node at 1 kHz: planned (every sample checked) in a median "
        f"{fixed * 1e3:.2f} ms (core plan {core * 1e3:.2f} ms); with every array of its "
        f"{len(m.t)} samples {arrays * 1e3:.2f} ms; {m.report['inserted_knots']} knots inserted"
    )
    for rate, profile in ((100.0, "linear"), (100.0, "quintic"), (1000.0, "quintic")):
        t, th, _ = r.resample(rate, profile)
        dev = circle_distance(r.arm, th)
        print(f"resample {profile} {rate:g} Hz: max distance from the arc {dev * 1e3:.4f} mm")
    print(
        f"motion 1 kHz: max deviation {m.max_deviation[0] * 1e3:.6f} mm, "
        f"{np.degrees(m.max_deviation[1]):.3e} deg; "
        f"node errors {m.report['node_pos_err'] * 1e3:.6f} mm; max distance from the arc "
        f"{circle_distance(r.arm, m.theta[m.phase == 1]) * 1e3:.6f} mm"
    )
    v, a = 0.05, 0.05

    def optimal():
        return r.motion(rate=1000.0, timing="optimal", max_joint_speed=v, max_joint_accel=a)

    opt = optimal()
    ours = median_time(optimal, 9)
    nodes = np.asarray(r.theta).reshape(len(r.theta), -1)
    path_phase = opt.report["duration"] - opt.report["approach_duration"]
    path = opt.phase == 1
    print(
        f"time-optimal (v = {v}, a = {a}): hyperarm median {ours * 1e3:.2f} ms "
        f"(core {opt.plan_time * 1e3:.2f} ms), path phase {path_phase:.4f} s, "
        f"approach {opt.report['approach_duration']:.4f} s, "
        f"max |v| {np.abs(opt.theta_dot).max():.6f}, max |a| {np.abs(opt.theta_ddot).max():.6f} "
        f"(path phase {np.abs(opt.theta_ddot[path]).max():.6f}), "
        f"largest jerk {np.abs(np.diff(opt.theta_ddot, axis=0)).max() * 1e3:.3f} rad/s^3"
    )
    print_ruckig(r, opt, v, a)
    for per in (4, 16):
        theirs = median_time(lambda per=per: toppra_plan(nodes, v, a, per), 9)
        traj = toppra_plan(nodes, v, a, per)
        t = np.arange(0.0, traj.duration, 1e-3)
        print(
            f"toppra, {per} grid points per node interval: median {theirs * 1e3:.2f} ms, "
            f"{traj.duration:.4f} s (hyperarm / toppra {path_phase / traj.duration:.4f}), "
            f"max |v| at 1 kHz {np.abs(traj(t, 1)).max():.6f}, "
            f"max |a| {np.abs(traj(t, 2)).max():.6f}"
        )


if __name__ == "__main__":
    main()
