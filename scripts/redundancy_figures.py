"""The figures and figures-in-text of docs/redundancy.md.

    python scripts/redundancy_figures.py [docs/img]

Writes redundancy_slot.png (examples/slot.toml: the paper's loop and the
obstacle-aware loop, side view and clearance per node) and
redundancy_objectives.png (the paper's arc with and without secondary
objectives), and prints the measured figures.
"""

from __future__ import annotations

import math
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hyperarm as ha  # noqa: E402
from hyperarm import config  # noqa: E402
from hyperarm.redundancy import link_clearances  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent


def clearance(arm, theta, obstacles, link_radius):
    return np.array([link_clearances(arm, t, obstacles, link_radius)[0].min() for t in theta])


def slot_figure(out: pathlib.Path) -> None:
    task = config.load_task(ROOT / "examples" / "slot.toml")
    arm, path = config.build_arm(task), config.build_path(task)
    red = config.redundancy_options(task)
    obstacles, av = red["obstacles"], red["avoidance"]
    t0 = time.perf_counter()
    plain = ha.track(arm, path)
    t1 = time.perf_counter()
    aware = ha.track(arm, path, **red)
    t2 = time.perf_counter()
    cp = clearance(arm, plain.theta, obstacles, av["link_radius"])
    ca = aware.min_clearance
    print(
        f"slot: plain ok={plain.ok} max pos err {plain.max_pos_err * 1e3:.2e} mm, "
        f"min clearance {cp.min() * 1e3:.1f} mm, {int(np.sum(cp < av['clearance']))} of "
        f"{len(cp)} nodes below {av['clearance'] * 1e3:.0f} mm, {int(np.sum(cp < 0))} in contact, "
        f"{t1 - t0:.3f} s"
    )
    print(
        f"slot: aware ok={aware.ok} max pos err {aware.max_pos_err * 1e3:.2e} mm, max dir err "
        f"{math.degrees(aware.max_dir_err):.1e} deg, min clearance {ca.min() * 1e3:.2f} mm "
        f"(link {aware.clearance_link[np.argmin(ca)]}), {t2 - t1:.3f} s"
    )
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1.2, 1]})
    mid = len(path) // 2
    for r, colour, label in (
        (plain, "tab:red", "paper's loop"),
        (aware, "tab:blue", "with obstacles"),
    ):
        for i, alpha in ((0, 0.35), (mid, 1.0), (len(path) - 1, 0.35)):
            p = arm.joint_frames(r.theta[i])[:, :3, 3]
            ax.plot(p[:, 0], p[:, 2], color=colour, alpha=alpha, lw=2.2 if i == mid else 1.2,
                    label=f"{label}, node {i}" if i == mid else None)  # fmt: skip
    for o in obstacles:
        lo, hi = o["min"], o["max"]
        ax.add_patch(plt.Rectangle((lo[0], lo[2]), hi[0] - lo[0], hi[2] - lo[2], color="0.4"))
    ax.plot(path.positions[:, 0], path.positions[:, 2], "k*", ms=6, label="targets")
    ax.set(xlim=(-0.9, 0.8), ylim=(0.0, 1.9), xlabel="x (m)", ylabel="z (m)", aspect="equal",
           title="side view: the wall and its slot (grey), links' axes")  # fmt: skip
    ax.legend(loc="lower right", fontsize=8)
    # zoom on the slot
    ins = ax.inset_axes([0.03, 0.55, 0.36, 0.42])
    for r, colour in ((plain, "tab:red"), (aware, "tab:blue")):
        p = arm.joint_frames(r.theta[mid])[:, :3, 3]
        ins.plot(p[:, 0], p[:, 2], color=colour, lw=1.5)
        # the capsules' outline: +- link radius in z
        ins.plot(p[:, 0], p[:, 2] + av["link_radius"], color=colour, lw=0.6, ls=":")
        ins.plot(p[:, 0], p[:, 2] - av["link_radius"], color=colour, lw=0.6, ls=":")
    for o in obstacles:
        lo, hi = o["min"], o["max"]
        ins.add_patch(plt.Rectangle((lo[0], lo[2]), hi[0] - lo[0], hi[2] - lo[2], color="0.4"))
    ins.set(xlim=(0.15, 0.45), ylim=(1.05, 1.35), xticks=[], yticks=[], aspect="equal")
    ins.set_title(f"the slot, node {mid}", fontsize=8)
    bx.plot(plain.t, cp * 1e3, "o-", color="tab:red", ms=3, label="paper's loop")
    bx.plot(aware.t, ca * 1e3, "o-", color="tab:blue", ms=3, label="with obstacles")
    bx.axhline(av["clearance"] * 1e3, color="k", ls="--", lw=1, label="requested clearance")
    bx.axhline(0, color="0.5", lw=0.8)
    bx.set(xlabel="t (s)", ylabel="smallest link-wall distance (mm)",
           title="clearance per node (full chain)")  # fmt: skip
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "redundancy_slot.png", dpi=110)
    plt.close(fig)


def objectives_figure(out: pathlib.Path) -> None:
    arm, path = ha.Arm.paper(), ha.paths.paper_arc()
    runs = {"paper's loop": {}}
    runs["joint_limits = 1"] = {"joint_limits": 1.0}
    runs["posture = 2 (straight arm)"] = {"posture": 2.0}
    runs["manipulability = 0.5"] = {"manipulability": 0.5}
    runs["joint_limits = 1, motion = 5"] = {"joint_limits": 1.0, "motion": 5.0}
    res = {}
    for name, obj in runs.items():
        t0 = time.perf_counter()
        r = ha.track(arm, path, objectives=obj or None)
        dt = time.perf_counter() - t0
        res[name] = r
        v = {k: float(np.mean(a)) for k, a in r.objectives.items()}
        print(
            f"objectives {name}: ok={r.ok} max pos err {r.max_pos_err * 1e3:.2e} mm, max dir "
            f"err {math.degrees(r.max_dir_err):.1e} deg, max |theta| "
            f"{math.degrees(np.max(np.abs(r.theta))):.2f} deg, "
            f"joint_limits {v['joint_limits']:.4f}, "
            f"posture {v['posture']:.4f} rad, manipulability {v['manipulability']:.0f}, motion "
            f"{float(np.mean(r.objectives['motion'][1:])) * 1e3:.3f} mrad/node, {dt:.2f} s"
        )
    fig, axs = plt.subplots(1, 4, figsize=(14, 3.6))
    keys = [
        ("joint_limits", "joint-limit value (0 centred, 1 at limits)", 1.0),
        ("manipulability", "manipulability w", 1.0),
        ("posture", "rms offset from the straight arm (deg)", 180 / math.pi),
        ("motion", "joint motion per node (mrad)", 1e3),
    ]
    for ax, (key, label, scale) in zip(axs, keys):
        for name, r in res.items():
            y = r.objectives[key] * scale
            if key == "motion":
                ax.plot(r.t[1:], y[1:], label=name, lw=1.2)
            else:
                ax.plot(r.t, y, label=name, lw=1.2)
        ax.set(xlabel="t (s)", title=label)
        ax.title.set_fontsize(9)
    axs[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "redundancy_objectives.png", dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "img"
    out.mkdir(parents=True, exist_ok=True)
    slot_figure(out)
    objectives_figure(out)
