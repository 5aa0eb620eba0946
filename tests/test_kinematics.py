"""The core kinematics through the Python API: reference vectors, the
equivalence of the two models, round trips, Jacobians, array handling."""

from __future__ import annotations

import numpy as np
import pytest

import hyperarm as ha
from conftest import random_q


def _arm(case):
    return ha.Arm(
        segments=case["segments"], subsegments=case["subsegments"], link_length=case["link_length"]
    )


def test_reference_vectors_real_chain(reference):
    cases = reference["real_chain"]
    assert len(cases) >= 5
    for case in cases:
        arm = _arm(case)
        theta = np.array(case["theta"])
        np.testing.assert_allclose(arm.fk_joints(theta), case["end_pose"], atol=1e-12, rtol=0)
        np.testing.assert_allclose(
            arm.fk_chain(arm.expand(theta)), case["end_pose"], atol=1e-12, rtol=0
        )
        np.testing.assert_allclose(
            arm.fk_chain_dh(arm.expand(theta)), case["end_pose"], atol=1e-12, rtol=0
        )
        frames = arm.real_segment_frames(theta)
        np.testing.assert_allclose(frames[1:, :3, 3], case["segment_end_positions"], atol=1e-12)
        np.testing.assert_allclose(frames[1:, :3, 2], case["segment_end_z_axes"], atol=1e-12)


def test_reference_vectors_equivalent(reference):
    cases = reference["equivalent"]
    assert len(cases) >= 5
    for case in cases:
        arm = _arm(case)
        np.testing.assert_allclose(arm.fk(case["q"]), case["end_pose"], atol=1e-12, rtol=0)


@pytest.mark.parametrize("segments", [1, 2, 5, 8])
@pytest.mark.parametrize("subsegments", [1, 2, 3, 6, 7, 10])
def test_mapped_real_arm_equals_equivalent_arm(segments, subsegments, rng):
    arm = ha.Arm(segments=segments, subsegments=subsegments, link_length=0.1)
    for q in random_q(rng, segments, k=60):
        theta = arm.joint_angles(q)
        eq = arm.segment_frames(q)
        real = arm.real_segment_frames(theta)
        np.testing.assert_allclose(real[:, :3, 3], eq[:, :3, 3], atol=1e-12, rtol=0)
        a, b = real[:, :3, 2], eq[:, :3, 2]
        angle = np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))
        assert np.all(angle < 1e-10), angle.max()
        np.testing.assert_allclose(real[:, :3, 2], eq[:, :3, 2], atol=1e-12, rtol=0)


def test_naive_mapping_misses_by_metres(arm, rng):
    """Eq. 24 applied to each segment with its raw beta, without the roll correction
    (docs/kinematics.md#the-mapping-section-ivc-eqs-20-24-and-the-roll-correction)."""
    worst = 0.0
    for q in random_q(rng, 5, k=50):
        b, a = q[0::2], q[1::2]
        naive = np.stack(
            [np.arctan2(np.sin(b) * np.sin(a), np.cos(a)), np.arcsin(np.cos(b) * np.sin(a))], axis=1
        )
        worst = max(worst, np.linalg.norm(arm.fk_joints(naive)[:3, 3] - arm.fk(q)[:3, 3]))
    assert worst > 1.0


def test_round_trips(arm, rng):
    lim = np.radians(15)
    theta = rng.uniform(-lim, lim, size=(500, 5, 2))
    np.testing.assert_allclose(arm.joint_angles(arm.equivalent(theta)), theta, atol=1e-12)
    q = random_q(rng, 5, k=500)
    q2 = arm.equivalent(arm.joint_angles(q))
    d = np.angle(np.exp(1j * (q2 - q)))
    assert np.max(np.abs(d)) < 1e-11


def test_batches_equal_single_calls(arm, rng):
    q = random_q(rng, 5, k=300)  # above the parallel threshold
    fk = arm.fk(q)
    jac = arm.jacobian(q)
    th = arm.joint_angles(q)
    assert fk.shape == (300, 4, 4) and jac.shape == (300, 6, 10) and th.shape == (300, 5, 2)
    for i in (0, 137, 299):
        np.testing.assert_array_equal(fk[i], arm.fk(q[i]))
        np.testing.assert_array_equal(jac[i], arm.jacobian(q[i]))
        np.testing.assert_array_equal(th[i], arm.joint_angles(q[i]))
    np.testing.assert_array_equal(arm.fk_joints(th)[5], arm.fk_joints(th[5]))
    np.testing.assert_array_equal(arm.joint_jacobian(th)[7], arm.joint_jacobian(th[7]))
    np.testing.assert_array_equal(arm.equivalent(th)[9], arm.equivalent(th[9]))
    assert arm.fk(np.zeros((0, 10))).shape == (0, 4, 4)


def _pose_diff(a, b):
    dp = a[:3, 3] - b[:3, 3]
    dr = a[:3, :3] @ b[:3, :3].T
    w = 0.5 * np.array([dr[2, 1] - dr[1, 2], dr[0, 2] - dr[2, 0], dr[1, 0] - dr[0, 1]])
    return np.concatenate([dp, w])


def test_jacobians_against_central_differences(arm, rng):
    h = 1e-6
    for q in [np.zeros(10), *random_q(rng, 5, k=5)]:
        j = arm.jacobian(q)
        fd = np.array(
            [_pose_diff(arm.fk(q + h * e), arm.fk(q - h * e)) / (2 * h) for e in np.eye(10)]
        ).T
        np.testing.assert_allclose(j, fd, atol=1e-7)
    lim = np.radians(15)
    for theta in [np.zeros((5, 2)), *rng.uniform(-lim, lim, size=(5, 5, 2))]:
        j = arm.joint_jacobian(theta)
        cols = []
        for e in np.eye(10):
            d = e.reshape(5, 2) * h
            cols.append(_pose_diff(arm.fk_joints(theta + d), arm.fk_joints(theta - d)) / (2 * h))
        np.testing.assert_allclose(j, np.array(cols).T, atol=1e-7)


def test_straight_pose(arm):
    t = arm.fk(np.zeros(10))
    np.testing.assert_allclose(t, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 3.0], [0, 0, 0, 1]])
    # the beta columns of the position Jacobian vanish at the straight pose
    # (docs/kinematics.md#jacobian-eqs-7-12), the joint Jacobian does not
    j = arm.jacobian(np.zeros(10))
    assert np.allclose(j[:3, 0::2], 0)
    jt = arm.joint_jacobian(np.zeros((5, 2)))
    assert np.linalg.matrix_rank(jt[:3]) == 2 and np.linalg.matrix_rank(jt[[0, 1, 3, 4]]) == 4


def test_dh_table(arm):
    t = arm.dh_table()
    assert t.shape == (60,) and t.dtype == ha.DH_DTYPE
    assert set(t["kind"]) == {"pitch", "yaw"}
    assert np.all(t["d"] == 0) and np.all(t["theta_offset"] == 0)
    np.testing.assert_allclose(np.sort(np.unique(np.degrees(t["alpha"]))), [-90, 0, 90])
    # eq. 1: the table's active index reproduces expand()
    theta = np.array([[0.1, -0.2], [0.05, 0.07], [-0.1, 0.2], [0.0, 0.1], [0.2, -0.15]])
    np.testing.assert_array_equal(arm.expand(theta), theta[t["segment"], t["active"]])


def test_array_layouts_give_correct_results(arm, rng):
    q = random_q(rng, 5, k=8)
    want = arm.fk(q)
    f = np.asfortranarray(q)
    np.testing.assert_array_equal(arm.fk(f), want)
    big = np.zeros((8, 20))
    big[:, ::2] = q
    np.testing.assert_array_equal(arm.fk(big[:, ::2]), want)  # non-contiguous
    ro = q.copy()
    ro.setflags(write=False)
    np.testing.assert_array_equal(arm.fk(ro), want)
    np.testing.assert_array_equal(arm.fk(q.tolist()), want)
    np.testing.assert_array_equal(
        arm.fk(q.astype(np.float32).astype(np.float64)), arm.fk(q.astype(np.float32))
    )
    theta = arm.joint_angles(q)
    np.testing.assert_array_equal(arm.fk_joints(np.asfortranarray(theta)), arm.fk_joints(theta))
    np.testing.assert_array_equal(arm.fk(np.zeros(10, dtype=np.int64)), arm.fk(np.zeros(10)))


@pytest.mark.parametrize("segments", [5, 40])  # 2N = 10 or 80 values (past the stack buffer)
def test_single_configurations_in_every_layout(segments, rng):
    """One configuration goes through a read without allocation when it is a
    C-contiguous float64 array of the exact shape, else through the general
    read: every layout gives the batch's values bit for bit, in a fresh
    C-contiguous float64 array that the caller owns."""
    arm = ha.Arm(segments=segments, subsegments=3)
    q = random_q(rng, segments, k=3)
    theta = arm.joint_angles(q)
    angles = np.repeat(theta, 3, axis=1).reshape(3, -1)  # DH order: each pair n times
    calls = [
        (arm.fk, q),
        (arm.jacobian, q),
        (arm.joint_angles, q),
        (arm.fk_joints, theta),
        (arm.joint_jacobian, theta),
        (arm.equivalent, theta),
        (arm.fk_chain, angles),
    ]
    for f, batch in calls:
        want = f(batch)
        one = batch[1]
        strided = np.zeros(one.shape + (2,))
        strided[..., 0] = one
        readonly = one.copy()
        readonly.setflags(write=False)
        layouts = [one, np.ascontiguousarray(one), strided[..., 0], readonly, one.tolist()]
        if one.ndim == 2:
            layouts.append(np.asfortranarray(one))
        for x in layouts:
            got = f(x)
            np.testing.assert_array_equal(got, want[1], err_msg=f.__name__)
            assert got.dtype == np.float64 and got.flags.c_contiguous and got.flags.writeable
        a, b = f(one), f(one)
        a[...] = 7.0  # two calls never share a buffer
        np.testing.assert_array_equal(b, want[1])
        bad = one.copy()
        bad.flat[-1] = np.nan
        with pytest.raises(ha.NonFiniteError, match=r"\[" + str(bad.shape[-1] - 1) + r"\] must be"):
            f(bad)


@pytest.mark.parametrize(
    "call, cls, fragment",
    [
        (lambda a: a.fk(np.zeros(9)), ha.ShapeError, "q: expected shape (10,) or (k, 10)"),
        (lambda a: a.fk(np.zeros((2, 3, 10))), ha.ShapeError, "got (2, 3, 10)"),
        (lambda a: a.fk(np.zeros(0)), ha.ShapeError, "got (0,)"),
        (
            lambda a: a.fk([0.0] * 4 + [np.nan] + [0.0] * 5),
            ha.NonFiniteError,
            "q[4] must be finite",
        ),
        (
            lambda a: a.fk(np.full((3, 10), np.inf)),
            ha.NonFiniteError,
            "q[0][0] must be finite, got inf",
        ),
        (lambda a: a.fk(np.zeros(10, dtype=complex)), ha.DTypeError, "dtype complex128"),
        (lambda a: a.fk(["a"] * 10), ha.DTypeError, "q: expected"),
        (lambda a: a.fk_joints(np.zeros((4, 2))), ha.ShapeError, "theta: expected shape (5, 2)"),
        (lambda a: a.fk_chain(np.zeros(59)), ha.ShapeError, "angles: expected shape (60,)"),
        (lambda a: a.jacobian(np.zeros(11)), ha.ShapeError, "got (11,)"),
        (lambda a: a.joint_jacobian(np.zeros(10)), ha.ShapeError, "got (10,)"),
        (lambda a: a.segment_frames(np.zeros((2, 10))), ha.ShapeError, "one configuration"),
        (
            lambda a: a.check_limits(np.full((5, 2), 0.3)),
            ha.JointLimitError,
            "theta[0][0] = 0.3 rad is outside the joint limit",
        ),
    ],
)
def test_bad_inputs(arm, call, cls, fragment):
    with pytest.raises(cls) as e:
        call(arm)
    assert fragment in str(e.value)
    assert isinstance(e.value, ValueError) and isinstance(e.value, ha.HyperarmError)


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        ({"segments": 0}, "segments must be >= 1, got 0"),
        ({"segments": 100000}, "segments must be <= 256, got 100000"),
        ({"subsegments": 0}, "subsegments must be >= 1, got 0"),
        ({"subsegments": 100000}, "subsegments must be <= 256, got 100000"),
        ({"segments": 2, "subsegments": [6, 0]}, "subsegments[1] must be >= 1, got 0"),
        ({"segments": 2, "subsegments": [6]}, "subsegments: expected 2 values"),
        ({"link_length": 0.0}, "link_length must be finite, > 0 and <= 1000 m, got 0"),
        ({"link_length": -1.0}, "got -1"),
        ({"link_length": float("nan")}, "got NaN"),
        ({"link_length": float("inf")}, "got inf"),
        ({"joint_limit_deg": -1.0}, "joint_limit_deg must be in [0, 90) deg, got -1"),
        ({"joint_limit_deg": 90.0}, "joint_limit_deg must be in [0, 90) deg, got 90"),
        ({"joint_limit_deg": float("nan")}, "joint_limit_deg must be in [0, 90) deg, got NaN"),
        (
            {"segments": 1, "joint_limits": [[[0.2, 0.1], [-0.1, 0.1]]]},
            "joint_limits[0][0][0] must be <= the upper limit 0.1, got 0.2",
        ),
        (
            {"segments": 1, "joint_limits": [[[np.nan, 0.1], [-0.1, 0.1]]]},
            "must be finite, got NaN",
        ),
        (
            {"segments": 2, "joint_limits": np.zeros((3, 2, 2))},
            "joint_limits: expected shape (2, 2, 2)",
        ),
        ({"base": np.eye(3)}, "base: expected shape (4, 4)"),
        ({"base": np.diag([2.0, 2.0, 2.0, 1.0])}, "base rotation must be a proper rotation"),
        ({"base": 2 * np.eye(4)}, "base last row must be [0, 0, 0, 1]"),
        ({"base": np.diag([1.0, 1.0, -1.0, 1.0])}, "det = -1"),
    ],
)
def test_model_validation(kwargs, fragment):
    with pytest.raises(ha.HyperarmError) as e:
        ha.Arm(**kwargs)
    assert fragment in str(e.value)
    assert isinstance(e.value, ValueError)


def test_model_properties():
    arm = ha.Arm(segments=3, subsegments=[2, 3, 4], link_length=[0.1, 0.2, 0.3])
    assert arm.segments == 3 and arm.subsegments == [2, 3, 4]
    assert arm.dof == 6 and arm.axis_count == 18
    assert arm.reach == pytest.approx(0.2 + 0.6 + 1.2)
    assert arm.joint_limits.shape == (3, 2, 2)
    np.testing.assert_allclose(arm.fk(np.zeros(6))[2, 3], 2.0)
    base = np.eye(4)
    base[:3, 3] = [1, 2, 3]
    b = ha.Arm(segments=1, base=base)
    np.testing.assert_allclose(b.fk([0.0, 0.0])[:3, 3], [1, 2, 3.6])
    assert isinstance(ha.Arm.paper(), ha.Arm)
