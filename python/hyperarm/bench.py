"""Benchmarks of hyperarm on the current machine (``hyperarm bench``).

One run measures, on the paper's 5 x 6 arm (60 revolute axes, 10 active
angles):

- in Rust (``_core._bench``: the core loop timed in Rust, no Python in the
  loop): the equivalent forward kinematics (eqs. 5-6, 2N = 10 products), the
  full chain the traditional way (one 4x4 DH product per axis, 2*N*n = 60) and
  the full chain as fast as it goes (elementary column turns, shared angles),
  both Jacobians, the mapping both ways, one resolved-rate tracking step and
  the whole paper scenario (approach + 101 nodes);
- from Python: single calls of ``Arm.fk`` etc. (the call overhead above the
  Rust time), the paper scenario through :func:`hyperarm.tracking.track`,
  batch throughput of ``Arm.fk`` / ``Arm.jacobian`` / ``Arm.joint_jacobian``
  on one core and on all cores (configurations per second), and one
  resolved-rate step written in Python with hyperarm + numpy;
- when Pinocchio is importable: the same arm loaded from hyperarm's own URDF
  (:func:`hyperarm.interop.export.to_urdf`) with its mimic joints (nq = 10) and
  without (nq = 60): forward kinematics + frame placement, the frame
  Jacobian, and one resolved-rate step in Python with Pinocchio + numpy
  (pseudo-inverse and damped least squares).

Every number is the median of repeated runs (``repeats`` x ``number`` calls),
timed in interleaved rounds (each round runs every row once); every ratio is
between numbers of the same run. Nothing here asserts a time:
the machine may be shared and noisy (see docs/performance.md).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Any, Callable, Optional

import numpy as np

from . import _core, bench_c
from .arm import Arm
from .bench_machine import _pinocchio, machine, machine_cores
from .bench_motion import motion_rows
from .interop.export import joint_names, to_urdf
from .paths import paper_arc
from .tracking import Tracker, track

#: The configuration every timing uses (rad): inside the eq. 29 cone of every segment.
Q = np.array([0.3, 0.2, -1.0, 0.1, 0.5, 0.15, 2.0, 0.05, -0.4, 0.2])

#: Gain (1/s), step (s) and damping of the resolved-rate steps written in Python.
STEP_GAIN = 100.0
STEP_DT = 1e-3
STEP_DAMPING = 1e-4

#: The performance targets a run is checked against (docs/performance.md#the-targets):
#: (key, description).
TARGETS: list[tuple[str, str]] = [
    ("fk_vs_dh", "equivalent FK >= 10x faster than the traditional 2*N*n DH product"),
    ("fk_vs_best_chain", "equivalent FK faster than the best full-chain FK"),
    ("step_rust", "one tracking step < 1 us in Rust"),
    ("scenario_python", "the paper scenario < 5 ms from Python"),
    ("fk_overhead", "a single arm.fk(q) call < 1 us of overhead above Rust"),
    (
        "step_vs_pinocchio",
        "one resolved-rate step from Python >= 20x faster than Pinocchio + numpy",
    ),
    ("batch_fk", "batch FK >= 10 M configurations/s on all cores"),
    ("motion_python", "the paper scenario's motion planned at 1 kHz < 10 ms from Python"),
    ("tensions_rust", "the cable tensions of one pose < 5 us in Rust"),
    (
        "gravity_vs_pinocchio",
        "gravity torques on the 60 axes at least as fast as Pinocchio's"
        " computeGeneralizedGravity (both from Python)",
    ),
]


# ---------------------------------------------------------------- timing


def python_timer(fn: Callable[[], Any], number: int) -> Callable[[], float]:
    """One repeat: the mean time of ``number`` calls of ``fn`` from Python (ns)."""

    def once() -> float:
        t0 = time.perf_counter_ns()
        for _ in range(number):
            fn()
        return (time.perf_counter_ns() - t0) / number

    return once


def rust_timer(name: str, number: int) -> Callable[[], float]:
    """One repeat: :func:`_core._bench`, the core loop ``name`` timed in Rust (ns per call)."""
    return lambda: float(_core._bench(name, number, 1)[0])


def time_in_rounds(timers: list[Callable[[], float]], repeats: int) -> list[float]:
    """The median of ``repeats`` repeats of each timer, run in interleaved
    rounds (every timer once per round): a change of the machine's load during
    the run then reaches every row alike, and the ratios between rows stay
    those of the same moments."""
    runs: list[list[float]] = [[] for _ in timers]
    for _ in range(repeats):
        for timer, r in zip(timers, runs):
            r.append(timer())
    return [float(statistics.median(r)) for r in runs]


def _deviation(a_e: np.ndarray, a_t: np.ndarray) -> np.ndarray:
    """Eqs. 15-16: the rotation vector turning a_e onto a_t."""
    c = np.cross(a_e, a_t)
    s = float(np.linalg.norm(c))
    if s < 1e-15:
        return np.zeros(3)
    return c / s * np.arctan2(s, float(a_e @ a_t))


def _dls(jac: np.ndarray, e: np.ndarray) -> np.ndarray:
    return jac.T @ np.linalg.solve(jac @ jac.T + STEP_DAMPING**2 * np.eye(6), e)


def _pinv(jac: np.ndarray, e: np.ndarray) -> np.ndarray:
    return np.linalg.pinv(jac) @ e


def target_node(arm: Arm) -> tuple[np.ndarray, np.ndarray]:
    """A reachable target near the configuration Q: its FK position moved 1 cm, a_t = its axis
    turned by 0.01 rad."""
    t = arm.fk(Q)
    p_t = t[:3, 3] + np.array([0.01, -0.005, 0.0])
    a = t[:3, 2] + np.array([0.0, 0.01, 0.0])
    return p_t, a / np.linalg.norm(a)


def hyperarm_python_step(arm: Arm, solve: Callable = _dls) -> Callable[[], None]:
    """One resolved-rate step written in Python with hyperarm + numpy: real-arm FK and joint
    Jacobian, the 6-row task of eq. 17, ``solve``, the Euler update (eq. 19)."""
    p_t, a_t = target_node(arm)
    theta = arm.joint_angles(Q)

    def step() -> None:
        nonlocal theta
        t = arm.fk_joints(theta)
        jac = arm.joint_jacobian(theta)
        e = STEP_GAIN * np.concatenate((p_t - t[:3, 3], _deviation(t[:3, 2], a_t)))
        theta = theta + (solve(jac, e) * STEP_DT).reshape(theta.shape)

    return step


def hyperarm_tracker_step(arm: Arm) -> Callable[[], None]:
    """One step of the paper's loop from Python, :meth:`hyperarm.Tracker.step`:
    100 steps towards each node of the paper arc in turn after the approach
    to the first, as the Rust row ``tracking_step`` times it."""
    arc = paper_arc()
    nodes = list(zip(arc.positions, arc.directions))
    tracker = Tracker(arm)
    x, _, _ = tracker.approach(tracker.initial_state(), *nodes[0])
    i = 0

    def step() -> None:
        nonlocal x, i
        x = tracker.step(x, *nodes[(i // 100) % len(nodes)])
        i += 1

    return step


class PinocchioArm:
    """The arm in Pinocchio, from hyperarm's own URDF (mimic joints kept or not)."""

    def __init__(self, arm: Arm, mimic: bool, folder: str):
        import pinocchio as pin  # noqa: PLC0415

        path = os.path.join(folder, "hyperarm.urdf")
        to_urdf(arm, path)
        self.pin = pin
        self.arm = arm
        self.model = (
            pin.buildModelFromUrdf(path, mimic=True) if mimic else pin.buildModelFromUrdf(path)
        )
        self.data = self.model.createData()
        self.fid = self.model.getFrameId("end_effector")
        theta = arm.joint_angles(Q)
        q = pin.neutral(self.model)
        if mimic:
            ids = [
                self.model.getJointId(f"s{i}_j1_{kind}")
                for i in range(1, arm.segments + 1)
                for kind in ("pitch", "yaw")
            ]
            for jid, v in zip(ids, np.asarray(theta).ravel()):
                q[self.model.joints[jid].idx_q] = v
        else:
            for name, v in zip(joint_names(arm), arm.expand(theta)):
                q[self.model.joints[self.model.getJointId(name)].idx_q] = v
        self.q = q

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    def fk(self, q: Optional[np.ndarray] = None) -> Any:
        q = self.q if q is None else q
        self.pin.forwardKinematics(self.model, self.data, q)
        self.pin.updateFramePlacement(self.model, self.data, self.fid)
        return self.data.oMf[self.fid]

    def gravity(self, q: Optional[np.ndarray] = None) -> np.ndarray:
        q = self.q if q is None else q
        return self.pin.computeGeneralizedGravity(self.model, self.data, q)

    def jacobian(self, q: Optional[np.ndarray] = None) -> np.ndarray:
        q = self.q if q is None else q
        return self.pin.computeFrameJacobian(
            self.model, self.data, q, self.fid, self.pin.LOCAL_WORLD_ALIGNED
        )

    def step(self, solve: Callable = _dls) -> Callable[[], None]:
        """One resolved-rate step in Python: FK + frame placement, frame Jacobian, the
        6-row task of eq. 17, ``solve``, the Euler update."""
        p_t, a_t = target_node(self.arm)
        pin, model, data, fid = self.pin, self.model, self.data, self.fid
        q = self.q.copy()

        def step() -> None:
            nonlocal q
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacement(model, data, fid)
            m = data.oMf[fid]
            jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
            e = STEP_GAIN * np.concatenate((p_t - m.translation, _deviation(m.rotation[:, 2], a_t)))
            q = q + solve(jac, e) * STEP_DT

        return step


# ---------------------------------------------------------------- batches


# the batch entry points timed by _batch_worker, with their table labels
BATCH_ROWS = {
    "fk": "arm.fk(q), q (k, 2N)",
    "jacobian": "arm.jacobian(q), q (k, 2N)",
    "joint_jacobian": "arm.joint_jacobian(theta), theta (k, N, 2)",
}


def _batch_worker(k: int, repeats: int) -> dict[str, float]:
    """Configurations per second of the batch entry points of :data:`BATCH_ROWS`."""
    arm = Arm.paper()
    rng = np.random.default_rng(7)
    qs = np.tile(Q, (k, 1)) + rng.uniform(-0.05, 0.05, size=(k, Q.size))
    thetas = arm.joint_angles(qs)
    out = {}
    for name, fn, x in (
        ("fk", arm.fk, qs),
        ("jacobian", arm.jacobian, qs),
        ("joint_jacobian", arm.joint_jacobian, thetas),
    ):
        # one call of the full size first: it starts the thread pool and
        # maps the memory of the input copy and of the output, whose first
        # page faults are not what the batch costs
        fn(x)
        runs = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn(x)
            runs.append(time.perf_counter() - t0)
        out[name] = k / float(statistics.median(runs))
    return out


def batch_throughput(threads: int, k: int, repeats: int) -> dict[str, float]:
    """:func:`_batch_worker` in a fresh interpreter with ``RAYON_NUM_THREADS=threads``
    (rayon sizes its pool once per process)."""
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    code = (
        "import json, sys; from hyperarm.bench import _batch_worker; "
        f"print(json.dumps(_batch_worker({k}, {repeats})))"
    )
    r = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return {key: float(v) for key, v in json.loads(r.stdout.strip().splitlines()[-1]).items()}


# ---------------------------------------------------------------- checks


def checks(arm: Arm) -> dict[str, float]:
    """Largest differences between fast paths and reference paths (all should be <= 1e-12)."""
    rng = np.random.default_rng(11)
    amax = np.arccos(np.cos(np.radians(15)) ** 2)
    qs = np.empty((300, arm.dof))
    qs[:, 0::2] = rng.uniform(-np.pi, np.pi, size=(300, arm.segments))
    qs[:, 1::2] = rng.uniform(0, amax, size=(300, arm.segments))
    batch = arm.fk(qs)
    thetas = arm.joint_angles(qs)
    jb = arm.jacobian(qs)
    jjb = arm.joint_jacobian(thetas)
    d_fk = d_chain = d_jac = d_jjac = d_real = 0.0
    for i, q in enumerate(qs):
        single = arm.fk(q)
        d_fk = max(d_fk, float(np.abs(batch[i] - single).max()))
        theta = arm.joint_angles(q)
        dh = arm.fk_chain_dh(arm.expand(theta))
        d_chain = max(d_chain, float(np.abs(dh[:3, 3] - single[:3, 3]).max()))
        d_real = max(d_real, float(np.abs(arm.fk_joints(theta) - dh).max()))
        d_jac = max(d_jac, float(np.abs(jb[i] - arm.jacobian(q)).max()))
        d_jjac = max(d_jjac, float(np.abs(jjb[i] - arm.joint_jacobian(theta)).max()))
    return {
        "batch_fk_vs_single_fk": d_fk,
        "fk_vs_dh_chain_of_joint_angles_position": d_chain,
        "fk_joints_vs_dh_chain": d_real,
        "batch_jacobian_vs_single": d_jac,
        "batch_joint_jacobian_vs_single": d_jjac,
    }


# ---------------------------------------------------------------- the run


def run(quick: bool = False, pinocchio: bool = True, batch: bool = True) -> dict[str, Any]:
    """Measures everything; returns ``{"machine", "settings", "rows", "ratios", "targets",
    "batch", "checks"}`` (times in ns, throughputs in configurations/s)."""
    repeats = 3 if quick else 5
    arm = Arm.paper()
    table = _Table(scale=0.05 if quick else 1.0)
    _rust_rows(table, arm)
    _python_rows(table, arm)
    if pinocchio and _pinocchio() is not None:
        _pinocchio_rows(table, arm)
    c_rows = bench_c.add_rows(table.row, table.calls(50_000), quick)
    by = table.time(repeats)
    if callable(c_rows):
        c_rows(table.rows)
        by = {r["key"]: r["ns"] for r in table.rows}
    batches = _batches(20_000 if quick else 200_000, repeats) if batch else {}
    ratios = compute_ratios(by, batches)
    return {
        "machine": machine(),
        "settings": {
            "arm": repr(arm),
            "axes": arm.axis_count,
            "active_angles": arm.dof,
            "products_equivalent": 2 * arm.segments,
            "products_chain": 2 * arm.segments * arm.subsegments[0],
            "repeats": repeats,
            "quick": quick,
            "q": Q.tolist(),
            "c_rows": "library built in the "
            + ("test" if quick else "release")
            + " profile, each step timed alone"
            if callable(c_rows)
            else f"not measured: {c_rows}",
        },
        "rows": table.rows,
        "batch": batches,
        "ratios": ratios,
        "targets": evaluate_targets(by, ratios, batches),
        "checks": checks(arm),
    }


class _Table:
    """The rows of the report and their timers, timed together in interleaved rounds."""

    def __init__(self, scale: float) -> None:
        self.scale = scale
        self.rows: list[dict[str, Any]] = []
        self.timers: list[Callable[[], float]] = []

    def calls(self, count: int) -> int:
        """The number of calls per repeat: ``count`` scaled down for a quick run."""
        return max(1, int(count * self.scale))

    def row(self, key, label, where, timer, products=None) -> None:
        self.rows.append(
            {"key": key, "label": label, "where": where, "ns": None, "products": products}
        )
        self.timers.append(timer)

    def time(self, repeats: int) -> dict[str, float]:
        """Times every row (:func:`time_in_rounds`); returns ns per call by key."""
        for r, ns in zip(self.rows, time_in_rounds(self.timers, repeats)):
            r["ns"] = ns
        return {r["key"]: r["ns"] for r in self.rows}


def _products(arm: Arm) -> tuple[str, str]:
    """The 4x4 products of the equivalent FK and of the full chain, as the report shows them."""
    big_n, sub_n = arm.segments, arm.subsegments[0]
    return f"{2 * big_n} (2N)", f"{2 * big_n * sub_n} (2Nn)"


def _rust_rows(table: _Table, arm: Arm) -> None:
    """The core loops timed in Rust (:func:`_core._bench`)."""
    eq_products, chain_products = _products(arm)
    # Rust: (key, label, name in _core._bench, calls, 4x4 products)
    rust_rows = [
        ("sin_cos_std", "sin/cos pair, standard library", "sin_cos_std", 200_000, None),
        ("sin_cos", "sin/cos pair, hyperarm's one-call kernel", "sin_cos", 200_000, None),
        ("fk", "equivalent FK (eqs. 5-6)", "equivalent_fk", 100_000, eq_products),
        (
            "fk_many",
            "equivalent FK in a batch (Arm::fk_many, SIMD lanes), per configuration",
            "equivalent_fk_many",
            200_000,
            eq_products,
        ),
        (
            "fk_dh",
            "full-chain FK, traditional: one 4x4 DH product per axis",
            "chain_fk_dh",
            20_000,
            chain_products,
        ),
        (
            "fk_chain",
            "full-chain FK from all axis angles, column turns",
            "chain_fk",
            50_000,
            chain_products + " rotations",
        ),
        (
            "fk_joints",
            "full-chain FK from the active pairs (shared angles)",
            "fk_joints",
            50_000,
            chain_products + " rotations",
        ),
        ("jacobian", "equivalent Jacobian 6 x 2N (eqs. 7-12)", "jacobian", 100_000, None),
        (
            "jacobian_many",
            "equivalent Jacobian in a batch (Arm::jacobian_many, SIMD lanes), per configuration",
            "jacobian_many",
            100_000,
            None,
        ),
        ("joint_jacobian", "real-arm joint Jacobian 6 x 2N", "joint_jacobian", 50_000, None),
        (
            "joint_jacobian_many",
            "real-arm joint Jacobian in a batch (Arm::joint_jacobian_many, SIMD lanes), "
            "per configuration",
            "joint_jacobian_many",
            50_000,
            None,
        ),
        ("joint_angles", "mapping q -> theta (eq. 24 + roll)", "joint_angles", 100_000, None),
        ("equivalent", "mapping theta -> q", "equivalent", 100_000, None),
        (
            "step",
            "one tracking step (FK + Jacobian + DLS + update)",
            "tracking_step",
            50_000,
            None,
        ),
        ("scenario", "paper scenario: approach + 101 nodes", "paper_scenario", 20, None),
        ("gravity", "gravity torques (N, 2)", "gravity_torques", 50_000, None),
        ("axis_gravity", "gravity torques, every axis", "axis_gravity_torques", 50_000, None),
        ("tensions", "cable tensions of one pose (+ gravity, J_c)", "cable_tensions", 50_000, None),
    ]
    for key, label, name, count, products in rust_rows:
        table.row(key, label, "Rust", rust_timer(name, table.calls(count)), products)


def _python_rows(table: _Table, arm: Arm) -> None:
    """Single calls from Python, the resolved-rate steps and the paper scenario."""
    eq_products, chain_products = _products(arm)
    theta = arm.joint_angles(Q)
    angles = arm.expand(theta)
    paper = track()
    # (key, label, call, calls, 4x4 products)
    python_rows = [
        ("py_fk", "arm.fk(q)", lambda: arm.fk(Q), 50_000, eq_products),
        (
            "py_floor_getter",
            "floor: a property of the compiled Arm (arm.reach)",
            lambda: arm.reach,
            50_000,
            None,
        ),
        (
            "py_floor_numpy",
            "floor: np.empty((4, 4)), numpy's own array creation",
            lambda: np.empty((4, 4)),
            50_000,
            None,
        ),
        (
            "py_fk_dh",
            "arm.fk_chain_dh(angles)",
            lambda: arm.fk_chain_dh(angles),
            10_000,
            chain_products,
        ),
        ("py_fk_joints", "arm.fk_joints(theta)", lambda: arm.fk_joints(theta), 30_000, None),
        ("py_jacobian", "arm.jacobian(q)", lambda: arm.jacobian(Q), 30_000, None),
        (
            "py_joint_jacobian",
            "arm.joint_jacobian(theta)",
            lambda: arm.joint_jacobian(theta),
            30_000,
            None,
        ),
        ("py_joint_angles", "arm.joint_angles(q)", lambda: arm.joint_angles(Q), 30_000, None),
        (
            "py_axis_gravity",
            "arm.axis_gravity_torques",
            lambda: arm.axis_gravity_torques(theta),
            30_000,
            None,
        ),
        ("py_tensions", "arm.cable_tensions", lambda: arm.cable_tensions(theta), 20_000, None),
        (
            "py_step",
            "resolved-rate step in Python, hyperarm + numpy DLS",
            hyperarm_python_step(arm),
            10_000,
            None,
        ),
        (
            "py_tracker_step",
            "one tracking step from Python: hyperarm.Tracker.step",
            hyperarm_tracker_step(arm),
            50_000,
            None,
        ),
        ("py_scenario", "paper scenario: hyperarm.tracking.track()", track, 10, None),
    ]
    python_rows += motion_rows(paper)
    for key, label, fn, count, products in python_rows:
        table.row(key, label, "Python", python_timer(fn, table.calls(count)), products)


def _pinocchio_rows(table: _Table, arm: Arm) -> None:
    """The same arm in Pinocchio, loaded before the rounds (the URDF files are read at
    load time)."""
    n = table.calls
    with tempfile.TemporaryDirectory() as folder:
        for mimic, tag in ((True, "mimic"), (False, "full")):
            pa = PinocchioArm(arm, mimic, folder)
            what = f"Pinocchio, nq = {pa.nq}"
            timed = [
                (f"pin_{tag}_gravity", "computeGeneralizedGravity", pa.gravity, 30_000),
                (f"pin_{tag}_fk", "FK + frame placement", pa.fk, 30_000),
                (f"pin_{tag}_jacobian", "computeFrameJacobian", pa.jacobian, 30_000),
            ]
            if mimic:
                timed += [
                    ("pin_step_dls", "resolved-rate step + numpy DLS", pa.step(_dls), 10_000),
                    ("pin_step_pinv", "resolved-rate step + numpy pinv", pa.step(_pinv), 5_000),
                ]
            for key, label, fn, count in timed:
                table.row(key, f"{what}: {label}", "Python", python_timer(fn, n(count)))


def _batches(k: int, repeats: int) -> dict[str, Any]:
    """Batch throughput on one core and on all usable cores (:func:`batch_throughput`)."""
    cores = machine_cores()
    return {
        "k": k,
        "threads_all": cores,
        "one_core": batch_throughput(1, k, repeats),
        "all_cores": batch_throughput(cores, k, repeats),
    }


def compute_ratios(by: dict[str, float], batches: dict[str, Any]) -> list[dict[str, Any]]:
    """The ratios between numbers of the same run (``a / b``: how many times b is faster)."""
    pairs = [
        ("fk_dh", "fk", "traditional DH chain / equivalent FK (Rust)"),
        ("fk", "fk_many", "equivalent FK one by one / in a batch (Rust)"),
        ("fk_joints", "fk", "best full chain (shared angles) / equivalent FK (Rust)"),
        ("fk_chain", "fk", "full chain from all angles / equivalent FK (Rust)"),
        ("joint_jacobian", "jacobian", "joint Jacobian / equivalent Jacobian (Rust)"),
        ("jacobian", "jacobian_many", "equivalent Jacobian one by one / in a batch (Rust)"),
        (
            "joint_jacobian",
            "joint_jacobian_many",
            "joint Jacobian one by one / in a batch (Rust)",
        ),
        ("py_fk_dh", "py_fk", "arm.fk_chain_dh / arm.fk (Python)"),
        ("pin_mimic_fk", "py_fk", "Pinocchio FK nq=10 / arm.fk (Python)"),
        ("pin_full_fk", "py_fk", "Pinocchio FK nq=60 / arm.fk (Python)"),
        ("pin_mimic_fk", "fk", "Pinocchio FK nq=10 (Python) / equivalent FK (Rust)"),
        (
            "pin_mimic_jacobian",
            "py_joint_jacobian",
            "Pinocchio Jacobian nq=10 / arm.joint_jacobian",
        ),
        ("pin_full_jacobian", "py_joint_jacobian", "Pinocchio Jacobian nq=60 / arm.joint_jacobian"),
        ("pin_step_dls", "step", "Pinocchio+numpy DLS step / hyperarm tracking step (Rust)"),
        ("pin_step_pinv", "step", "Pinocchio+numpy pinv step / hyperarm tracking step (Rust)"),
        ("pin_step_dls", "py_step", "Pinocchio+numpy DLS step / hyperarm+numpy DLS step"),
        (
            "pin_step_dls",
            "py_tracker_step",
            "Pinocchio+numpy DLS step / hyperarm.Tracker.step (Python)",
        ),
        ("py_tracker_step", "step", "hyperarm.Tracker.step (Python) / tracking step (Rust)"),
        ("c_step_mean", "step", "tracking step from C (mean) / in Rust"),
        (
            "py_tracker_step",
            "c_step_mean",
            "hyperarm.Tracker.step (Python) / tracking step from C (mean)",
        ),
        ("py_scenario", "scenario", "paper scenario from Python / in Rust"),
        ("pin_full_gravity", "axis_gravity", "Pinocchio gravity nq=60 (Python) / Rust"),
        ("pin_mimic_gravity", "gravity", "Pinocchio gravity nq=10 (Python) / Rust"),
        (
            "pin_full_gravity",
            "py_axis_gravity",
            "Pinocchio gravity nq=60 / arm.axis_gravity_torques",
        ),
        ("py_motion", "py_scenario", "motion plan at 1 kHz / tracking of the paper scenario"),
        (
            "py_motion_optimal",
            "toppra_path",
            "time-optimal motion, both phases and samples / toppra, path phase only",
        ),
    ]
    out = [
        {"label": label, "num": a, "den": b, "ratio": by[a] / by[b]}
        for a, b, label in pairs
        if a in by and b in by and by[b] > 0
    ]
    if "py_fk" in by and "fk" in by:
        out.append(
            {
                "label": "arm.fk(q) overhead above Rust (ns)",
                "num": "py_fk",
                "den": "fk",
                "difference_ns": by["py_fk"] - by["fk"],
            }
        )
    if batches:
        for name in BATCH_ROWS:
            out.append(
                {
                    "label": f"batch {name}: all cores / one core",
                    "num": "all_cores",
                    "den": "one_core",
                    "ratio": batches["all_cores"][name] / batches["one_core"][name],
                }
            )
    return out


def evaluate_targets(
    by: dict[str, float], ratios: list[dict[str, Any]], batches: dict[str, Any]
) -> list[dict[str, Any]]:
    """Each of :data:`TARGETS` with the measured number and whether this run meets it."""
    meas: dict[str, tuple[Optional[float], str, Optional[bool]]] = {}

    def ratio(a, b):
        return by[a] / by[b] if a in by and b in by else None

    r = ratio("fk_dh", "fk")
    meas["fk_vs_dh"] = (r, "x", None if r is None else r >= 10)
    r = ratio("fk_joints", "fk")
    r2 = ratio("fk_chain", "fk")
    best = None if r is None or r2 is None else min(r, r2)
    meas["fk_vs_best_chain"] = (best, "x", None if best is None else best > 1)
    v = by.get("step")
    meas["step_rust"] = (None if v is None else v / 1e3, "us", None if v is None else v < 1e3)
    v = by.get("py_scenario")
    meas["scenario_python"] = (None if v is None else v / 1e6, "ms", None if v is None else v < 5e6)
    v = by["py_fk"] - by["fk"] if "py_fk" in by and "fk" in by else None
    meas["fk_overhead"] = (None if v is None else v / 1e3, "us", None if v is None else v < 1e3)
    # from Python: hyperarm.Tracker.step against the same kind of step
    # written with Pinocchio + numpy (DLS, and the pseudo-inverse)
    r = ratio("pin_step_dls", "py_tracker_step")
    r2 = ratio("pin_step_pinv", "py_tracker_step")
    rust = ratio("pin_step_dls", "step")
    meas["step_vs_pinocchio"] = (
        r,
        "x (DLS; pinv: "
        + ("n/a" if r2 is None else f"{r2:.1f}x")
        + "; the step in Rust: "
        + ("n/a" if rust is None else f"{rust:.1f}x")
        + ")",
        None if r is None else r >= 20,
    )
    v = by.get("py_motion")
    meas["motion_python"] = (None if v is None else v / 1e6, "ms", None if v is None else v < 1e7)
    v = batches["all_cores"]["fk"] if batches else None
    meas["batch_fk"] = (None if v is None else v / 1e6, "M/s", None if v is None else v >= 1e7)
    v = by.get("tensions")
    meas["tensions_rust"] = (None if v is None else v / 1e3, "us", None if v is None else v < 5e3)
    r = ratio("pin_full_gravity", "py_axis_gravity")
    meas["gravity_vs_pinocchio"] = (r, "x", None if r is None else r >= 1)
    return [
        {
            "key": key,
            "target": text,
            "value": meas[key][0],
            "unit": meas[key][1],
            "met": meas[key][2],
        }
        for key, text in TARGETS
    ]


# ---------------------------------------------------------------- report


def _fmt_ns(ns: float) -> str:
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} us"
    return f"{ns:.1f} ns"


def format_report(result: dict[str, Any]) -> str:
    """The human-readable table of :func:`run`'s result (Markdown-compatible)."""
    m, s = result["machine"], result["settings"]
    load = m.get("load_average_1min")
    lines = [
        f"hyperarm bench: {s['arm']}, {s['axes']} axes, {s['active_angles']} active angles",
        f"machine: {m['cpu']}, {m['cores']} cores ({m['usable_cores']} usable)"
        + ("" if load is None else f", load average {load:.2f}"),
        f"versions: hyperarm {m['hyperarm']}, Python {m['python']}, numpy {m['numpy']}, "
        f"pinocchio {m['pinocchio'] or 'not installed'}; {m['platform']}",
        f"medians of {s['repeats']} runs of N calls each{' (--quick)' if s['quick'] else ''}, "
        "in interleaved rounds; ratios from this run",
        f"C rows: {s.get('c_rows', 'not measured')}",
        "",
        "| what | where | median | 4x4 products |",
        "|---|---|---:|---|",
    ]
    for r in result["rows"]:
        lines.append(
            f"| {r['label']} | {r['where']} | {_fmt_ns(r['ns'])} | {r['products'] or ''} |"
        )
    b = result["batch"]
    if b:
        lines += [
            "",
            f"batch throughput, k = {b['k']} configurations per call (from Python):",
            "",
            "| batch | 1 core | all cores (" + str(b["threads_all"]) + ") |",
            "|---|---:|---:|",
        ]
        for name, call in BATCH_ROWS.items():
            lines.append(
                f"| {call} | {b['one_core'][name] / 1e6:.2f} M/s "
                f"| {b['all_cores'][name] / 1e6:.2f} M/s |"
            )
    lines += ["", "| ratio | value |", "|---|---:|"]
    for r in result["ratios"]:
        if "ratio" in r:
            lines.append(f"| {r['label']} | {r['ratio']:.1f}x |")
        else:
            lines.append(f"| {r['label']} | {r['difference_ns']:.0f} ns |")
    lines += ["", "| target | measured | met |", "|---|---:|---|"]
    for t in result["targets"]:
        v = "n/a" if t["value"] is None else f"{t['value']:.2f} {t['unit']}"
        met = "n/a" if t["met"] is None else ("yes" if t["met"] else "NO")
        lines.append(f"| {t['target']} | {v} | {met} |")
    lines += ["", "checks (fast path vs reference, max abs difference):"]
    for k, v in result["checks"].items():
        lines.append(f"  {k}: {v:.1e}")
    return "\n".join(lines)
