"""What the bindings guard at the boundary, for every batch method: memory
(a tiny array viewed as a huge one), strict types (a bool is not a number),
interrupts (Ctrl-C stops a long call), and the cable model's bounds."""

import os
import signal
import threading

import numpy as np
import pytest

import hyperarm as ha

ARM = ha.Arm.paper()
N, K = ARM.segments, ARM.cables_per_segment

#: every batch method of Arm, with the shape of one configuration
BATCH = [
    ("fk", (2 * N,)),
    ("jacobian", (2 * N,)),
    ("joint_angles", (2 * N,)),
    ("segment_frames", (2 * N,)),
    ("equivalent", (N, 2)),
    ("fk_joints", (N, 2)),
    ("joint_jacobian", (N, 2)),
    ("expand", (N, 2)),
    ("within_limits", (N, 2)),
    ("joint_frames", (N, 2)),
    ("real_segment_frames", (N, 2)),
    ("fk_chain", (N, 2)),
    ("cable_lengths", (N, 2)),
    ("cable_displacements", (N, 2)),
    ("cable_jacobian", (N, 2)),
    ("motor_angles", (N, 2)),
]


@pytest.mark.parametrize("method, shape", BATCH, ids=[m for m, _ in BATCH])
def test_a_huge_zero_stride_batch_is_a_memory_error_not_an_abort(method, shape):
    # 80 bytes of data seen as 10**9 configurations: refused before any copy
    huge = np.broadcast_to(np.zeros(shape), (10**9, *shape))
    with pytest.raises(MemoryError, match="needs .* GB of memory"):
        getattr(ARM, method)(huge)


@pytest.mark.parametrize("method, shape", BATCH, ids=[m for m, _ in BATCH])
def test_bools_are_not_angles(method, shape):
    with pytest.raises(ha.DTypeError, match="got dtype bool|True/False"):
        getattr(ARM, method)(np.zeros(shape, dtype=bool))


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: ha.Arm(subsegments=[True] * 5), "subsegments[0] must be an integer, got True"),
        (lambda: ha.Arm(segments=True), "segments must be an integer, got True"),
        (lambda: ha.Arm(segments=2.0), "segments must be an integer, got 2.0"),
        (lambda: ha.Arm(link_length=True), "link_length must be a number, got True"),
        (lambda: ha.Arm(link_length="0.1"), "link_length must be a number, got '0.1'"),
        (lambda: ha.track(ARM, ha.paths.paper_arc(), gain=True), "gain must be a number"),
        (lambda: ha.track(ARM, ha.paths.paper_arc(), time_limit=True), "time_limit must be"),
        (
            lambda: ha.track(ARM, ha.paths.paper_arc(), stop_at_tolerance=1),
            "stop_at_tolerance must be True or False, got 1",
        ),
        (
            lambda: ARM.joint_angles_from_cables(ARM.cable_rest_lengths(), return_residual="no"),
            "return_residual must be True or False, got 'no'",
        ),
    ],
)
def test_scalars_are_read_strictly(call, name):
    with pytest.raises(ha.InvalidParameterError) as e:
        call()
    assert name in str(e.value)


def _interrupt_soon(seconds=0.3):
    t = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_stops_a_tracking_run():
    # a path that would take minutes: a long line, dense, every node slow
    path = ha.paths.line([0.3, 0.0, 2.5], [0.3, 0.5, 2.5], 20000, direction=[1, 0, 0])
    timer = _interrupt_soon()
    try:
        with pytest.raises(KeyboardInterrupt):
            ha.track(ARM, path)
    finally:
        timer.cancel()


def test_ctrl_c_stops_a_long_batch():
    q = np.broadcast_to(np.full((N, 2), 0.05), (3_000_000, N, 2))
    timer = _interrupt_soon(0.2)
    try:
        with pytest.raises(KeyboardInterrupt):
            ARM.fk_joints(q)
    finally:
        timer.cancel()


def test_the_routing_is_bounded_and_named_as_typed():
    with pytest.raises(ha.InvalidParameterError) as e:
        ha.Arm(cables={"hole_radius": 1e-300})
    assert str(e.value).startswith("cables.hole_radius must be >= 1e-4 m")
    assert str(e.value).endswith("got 1e-300")
    with pytest.raises(ha.InvalidParameterError) as e:
        ha.Arm(cables={"hole_radius": [0.01, 0.01, 1e-9, 0.01, 0.01]})
    assert str(e.value).startswith("cables.hole_radius[2] must be >= 1e-4 m")


def test_a_cable_fit_beyond_the_joint_limits_is_flagged():
    theta = np.full((N, 2), 0.1)
    theta[3] = [0.5, 0.1]  # 28.6 deg, beyond +-15 deg
    lengths = ARM.cable_lengths(theta)
    with pytest.raises(ha.JointLimitError, match=r"best fit: theta\[3\]\[0\]"):
        ARM.joint_angles_from_cables(lengths)
    fit = ARM.joint_angles_from_cables(lengths, check_limits=False)
    assert np.allclose(fit, theta, atol=1e-9)
    inside = ARM.joint_angles_from_cables(ARM.cable_lengths(np.full((N, 2), 0.1)))
    assert np.allclose(inside, 0.1, atol=1e-9)
