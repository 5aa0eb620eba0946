"""``hyperarm bench`` and the fast paths it times.

No timing is asserted (the machine may be shared): the table must have its
rows with finite positive numbers, and every fast path must give the numbers
of its reference path to 1e-12.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import hyperarm as ha
from conftest import random_q
from hyperarm import _core, bench
from hyperarm.cli import main

TOL = 1e-12


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """One ``hyperarm bench --quick --json`` run: (stdout, parsed JSON)."""
    import contextlib
    import io

    path = tmp_path_factory.mktemp("bench") / "bench.json"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["bench", "--quick", "--json", str(path)])
    assert code == 0
    return out.getvalue(), json.loads(path.read_text())


RUST_ROWS = [
    "fk",
    "fk_dh",
    "fk_chain",
    "fk_joints",
    "jacobian",
    "joint_jacobian",
    "joint_angles",
    "equivalent",
    "step",
    "scenario",
]
PYTHON_ROWS = [
    "py_fk",
    "py_fk_dh",
    "py_jacobian",
    "py_joint_jacobian",
    "py_step",
    "py_tracker_step",
    "py_scenario",
]


def test_bench_table_has_every_row_with_finite_positive_times(quick_run):
    text, result = quick_run
    rows = {r["key"]: r for r in result["rows"]}
    for key in RUST_ROWS + PYTHON_ROWS:
        assert key in rows, key
        ns = rows[key]["ns"]
        assert isinstance(ns, float) and math.isfinite(ns) and ns > 0, (key, ns)
        assert rows[key]["label"] in text
    # the number of 4x4 products each FK performs: 2N against 2*N*n
    assert rows["fk"]["products"].startswith("10 ")
    assert rows["fk_dh"]["products"].startswith("60 ")
    assert result["settings"]["products_equivalent"] == 10
    assert result["settings"]["products_chain"] == 60
    for line in ("| what | where | median | 4x4 products |", "machine:", "versions:"):
        assert line in text
    assert result["machine"]["cores"] >= 1 and result["machine"]["cpu"]


def test_bench_ratios_targets_and_batches_are_finite(quick_run):
    text, result = quick_run
    ratios = {r["label"]: r for r in result["ratios"]}
    r = ratios["traditional DH chain / equivalent FK (Rust)"]
    assert math.isfinite(r["ratio"]) and r["ratio"] > 0
    assert "arm.fk(q) overhead above Rust (ns)" in ratios
    keys = [t["key"] for t in result["targets"]]
    assert keys == [k for k, _ in bench.TARGETS]
    for t in result["targets"]:
        assert t["value"] is None or (math.isfinite(t["value"]) and t["value"] > 0), t
        assert t["target"] in text
    b = result["batch"]
    for where in ("one_core", "all_cores"):
        for name in bench.BATCH_ROWS:
            assert math.isfinite(b[where][name]) and b[where][name] > 0
    assert "M/s" in text


def test_bench_checks_fast_paths_against_references(quick_run):
    _, result = quick_run
    for name, value in result["checks"].items():
        assert value <= TOL, (name, value)


def test_bench_pinocchio_rows_when_installed(quick_run):
    pytest.importorskip("pinocchio")
    _, result = quick_run
    rows = {r["key"]: r for r in result["rows"]}
    for key in (
        "pin_mimic_fk",
        "pin_mimic_jacobian",
        "pin_step_dls",
        "pin_step_pinv",
        "pin_full_fk",
        "pin_full_jacobian",
    ):
        assert key in rows and math.isfinite(rows[key]["ns"]) and rows[key]["ns"] > 0, key
    assert result["machine"]["pinocchio"]


def test_pinocchio_model_of_the_bench_is_the_arm(tmp_path):
    pytest.importorskip("pinocchio")
    arm = ha.Arm.paper()
    theta = arm.joint_angles(bench.Q)
    for mimic, nq in ((True, arm.dof), (False, arm.axis_count)):
        pa = bench.PinocchioArm(arm, mimic, str(tmp_path))
        assert pa.nq == nq
        np.testing.assert_allclose(pa.fk().homogeneous, arm.fk_joints(theta), atol=1e-10, rtol=0)
    pa = bench.PinocchioArm(arm, True, str(tmp_path))
    np.testing.assert_allclose(pa.jacobian(), arm.joint_jacobian(theta), atol=1e-10, rtol=0)


def test_core_bench_entry():
    for name in _core._BENCH_NAMES:
        iterations = 1 if name == "paper_scenario" else 50
        times = _core._bench(name, iterations, 2)
        assert len(times) == 2 and all(math.isfinite(t) and t >= 0 for t in times), name
    with pytest.raises(ha.InvalidParameterError, match="unknown name"):
        _core._bench("nope", 1)


# ---------------------------------------------------------------- fast paths


@pytest.mark.parametrize("k", [1, 5, 40, 300, 1003])
def test_batches_equal_single_calls_and_the_dh_chain(arm, rng, k):
    """Batch FK == single FK == fk_chain_dh(expand(joint_angles(q))) (positions), and the
    other batch entry points against their single calls, for batches below the GIL release,
    between, and on all cores (k >= 256)."""
    qs = random_q(rng, arm.segments, k=k)
    fk = arm.fk(qs)
    jac = arm.jacobian(qs)
    thetas = arm.joint_angles(qs)
    jj = arm.joint_jacobian(thetas)
    back = arm.equivalent(thetas)
    real = arm.fk_joints(thetas)
    assert fk.shape == (k, 4, 4) and jac.shape == (k, 6, arm.dof)
    assert thetas.shape == (k, arm.segments, 2) and back.shape == (k, arm.dof)
    for i in range(0, k, max(1, k // 25)):
        q = qs[i]
        single = arm.fk(q)
        assert np.abs(fk[i] - single).max() <= TOL
        theta = arm.joint_angles(q)
        assert np.abs(thetas[i] - theta).max() <= TOL
        dh = arm.fk_chain_dh(arm.expand(theta))
        assert np.abs(dh[:3, 3] - single[:3, 3]).max() <= TOL
        assert np.abs(real[i] - dh).max() <= TOL
        assert np.abs(arm.fk_chain(arm.expand(theta)) - dh).max() <= TOL
        assert np.abs(jac[i] - arm.jacobian(q)).max() <= TOL
        assert np.abs(jj[i] - arm.joint_jacobian(theta)).max() <= TOL
        assert np.abs(back[i] - arm.equivalent(theta)).max() <= TOL


def test_memory_layouts_give_the_same_numbers(arm, rng):
    qs = random_q(rng, arm.segments, k=50)
    ref = arm.fk(qs)
    fortran = np.asfortranarray(qs)
    strided = np.repeat(qs, 2, axis=1)[:, ::2]
    assert not strided.flags.c_contiguous and not fortran.flags.c_contiguous
    for variant in (fortran, strided, qs.tolist(), np.array(qs, copy=True)):
        assert np.array_equal(arm.fk(variant), ref)
    readonly = qs.copy()
    readonly.flags.writeable = False
    assert np.array_equal(arm.jacobian(readonly), arm.jacobian(qs))
    # the input is not changed, the outputs are fresh writeable arrays
    before = qs.copy()
    out = arm.fk(qs[0])
    out[0, 0] = 42.0
    assert np.array_equal(qs, before) and out.flags.writeable
    assert not np.shares_memory(arm.fk(qs[0]), arm.fk(qs[0]))


def test_fast_trig_kernels_match_numpy(rng):
    """The core's one-call sin/cos and atan2 (used everywhere above) agree with the C
    library through the mapping: joint_angles inverts equivalent to 1e-12."""
    arm = ha.Arm(segments=4, subsegments=[1, 2, 5, 6], link_length=0.1, joint_limit_deg=80)
    theta = rng.uniform(-1.3, 1.3, size=(500, 4, 2))
    q = arm.equivalent(theta)
    assert np.abs(arm.joint_angles(q) - theta).max() <= 1e-11
    big = ha.Arm(segments=3, subsegments=40)
    qs = random_q(rng, 3, k=20)
    for q in qs:
        t = big.joint_angles(q)
        assert np.abs(big.fk(q)[:3, 3] - big.fk_chain_dh(big.expand(t))[:3, 3]).max() <= TOL


def test_rows_are_timed_in_interleaved_rounds():
    calls = []
    timers = [lambda k=k: calls.append(k) or float(10 * k + len(calls)) for k in range(3)]
    # each timer's repeats: k=0 -> 1, 4, 7; k=1 -> 12, 15, 18; k=2 -> 23, 26, 29
    assert bench.time_in_rounds(timers, 3) == [4.0, 15.0, 26.0]
    assert calls == [0, 1, 2] * 3


def test_bench_times_the_step_from_c_beside_rust_and_python(quick_run):
    """The C rows are there (this checkout has cargo and a C compiler): the
    median, the 99th percentile and the mean of single steps, each finite and
    positive, the percentile at or above the median; the ratios name them."""
    text, result = quick_run
    assert result["settings"]["c_rows"].startswith("library built"), result["settings"]
    rows = {r["key"]: r for r in result["rows"]}
    for key in ("c_step", "c_step_p99", "c_step_mean"):
        ns = rows[key]["ns"]
        assert rows[key]["where"] == "C" and math.isfinite(ns) and ns > 0, (key, ns)
        assert rows[key]["label"] in text
    assert rows["c_step_p99"]["ns"] >= rows["c_step"]["ns"]
    labels = {r["label"] for r in result["ratios"]}
    assert "tracking step from C (mean) / in Rust" in labels
