"""hyperarm.Tracker, the resolved-rate loop one step at a time: a Python loop
of its steps is track() bit for bit, its errors name the argument, and it
never changes the caller's arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import paths
from hyperarm.redundancy import link_clearances


def _loop(tracker, path, steps_per_node):
    """track()'s schedule written with the step API: the approach without
    objectives, then each node's steps with the objectives on for the first
    half (hyperarm.tracking's OBJECTIVE_FRACTION) and the motion objective's
    reference at the node's start."""
    p, a = path.positions, path.directions
    x = tracker.initial_state()
    tracker.set_motion_reference(x)
    tracker.objectives_active = False
    x, steps, converged = tracker.approach(x, p[0], a[0])
    theta = []
    for i in range(len(p)):
        tracker.set_motion_reference(x)
        for k in range(steps_per_node):
            tracker.objectives_active = k < math.ceil(0.5 * steps_per_node)
            x = tracker.step(x, p[i], a[i])
        theta.append(tracker.theta(x))
    return np.array(theta), steps, converged


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"coordinates": "equivalent"},
        {"coordinates": "equivalent", "limits": "eq29"},
        {"task": "full", "solver": "pinv"},
        {"objectives": {"joint_limits": 1.0, "motion": 0.5}},
    ],
)
def test_a_loop_of_steps_is_track_bit_for_bit(options):
    arm, path = ha.Arm.paper(), paths.paper_arc()
    want = ha.track(arm, path, **options)
    got, steps, converged = _loop(ha.Tracker(arm, **options), path, want.steps_per_node)
    assert steps == want.approach_iterations and converged == want.approach_converged
    np.testing.assert_array_equal(got, want.theta)


def test_state_conversions_errors_and_properties():
    arm = ha.Arm.paper()
    tr = ha.Tracker(arm)
    assert tr.arm is arm and tr.coordinates == "joint" and tr.dt == 1e-3
    assert repr(tr) == f"Tracker({arm!r}, coordinates='joint', dt=0.001)"
    assert tr.last_errors is None and tr.objectives_active
    x = tr.initial_state()
    np.testing.assert_array_equal(x, np.zeros(10))  # the straight arm
    p, a = paths.paper_arc().positions[0], paths.paper_arc().directions[0]
    before = tr.measure(x, p, a)
    x_in = x.copy()
    x1 = tr.step(x, p, a)
    np.testing.assert_array_equal(x, x_in)  # the caller's state is not written
    assert x1 is not x and x1.shape == (10,) and x1.dtype == np.float64
    assert tr.last_errors == before and before[0] > 0.1
    # the state is theta flattened; q is its equivalent
    np.testing.assert_array_equal(tr.theta(x1), x1.reshape(5, 2))
    np.testing.assert_allclose(tr.q(x1), arm.equivalent(x1.reshape(5, 2)), atol=1e-15)
    eq = ha.Tracker(arm, coordinates="equivalent", start=x1.reshape(5, 2))
    np.testing.assert_allclose(eq.initial_state(), arm.equivalent(x1.reshape(5, 2)), atol=1e-15)
    np.testing.assert_allclose(eq.theta(eq.initial_state()), x1.reshape(5, 2), atol=1e-12)
    # the direction is normalised; lists work as arrays do
    np.testing.assert_array_equal(tr.step(x1, p, 3.0 * a), tr.step(x1.tolist(), list(p), a))


@pytest.mark.parametrize(
    "call, cls, fragment",
    [
        (lambda t, x, p, a: t.step(x[:9], p, a), ha.ShapeError, "x: expected shape (10,)"),
        (
            lambda t, x, p, a: t.step(np.where(np.arange(10) == 3, np.nan, x), p, a),
            ha.NonFiniteError,
            "x[3] must be finite",
        ),
        (lambda t, x, p, a: t.step(x, p[:2], a), ha.ShapeError, "position: expected shape (3,)"),
        (lambda t, x, p, a: t.step(x, [0.0, np.inf, 0.0], a), ha.NonFiniteError, "position[1]"),
        (lambda t, x, p, a: t.step(x, p, np.zeros(3)), ha.InvalidParameterError, "direction"),
        (lambda t, x, p, a: t.approach(x, p, "up"), ha.DTypeError, "direction"),
        (lambda t, x, p, a: t.measure(np.zeros((2, 10)), p, a), ha.ShapeError, "one configuration"),
        (lambda t, x, p, a: ha.Tracker(t.arm, gain=-1.0), ha.InvalidParameterError, "gain"),
        (lambda t, x, p, a: ha.Tracker(t.arm, gian=1.0), ha.InvalidParameterError, "gian"),
        (lambda t, x, p, a: ha.Tracker("arm"), ha.InvalidParameterError, "arm must be"),
        (
            lambda t, x, p, a: ha.Tracker(
                t.arm, coordinates="equivalent", objectives={"posture": 1.0}
            ),
            ha.InvalidParameterError,
            "joint",
        ),
    ],
)
def test_bad_input_is_a_typed_error_naming_the_argument(call, cls, fragment):
    tr = ha.Tracker(ha.Arm.paper())
    x = tr.initial_state()
    p, a = paths.paper_arc().positions[0], paths.paper_arc().directions[0]
    with pytest.raises(cls) as e:
        call(tr, x, p, a)
    assert fragment in str(e.value)


def test_obstacles_are_avoided_step_by_step():
    """A sphere the unobstructed run's links cut into at node 50: the loop of
    steps keeps off it, as track() does, bit for bit."""
    arm, path = ha.Arm.paper(), paths.paper_arc()
    free = ha.track(arm, path)
    f = arm.segment_frames(free.q[50])[3]
    sphere = [{"shape": "sphere", "center": (f[:3, 3] + 0.07 * f[:3, 0]).tolist(), "radius": 0.05}]
    clearance = lambda theta: min(link_clearances(arm, t, sphere)[0].min() for t in theta)  # noqa: E731
    assert clearance(free.theta) < -0.01
    want = ha.track(arm, path, obstacles=sphere)
    got, _, _ = _loop(ha.Tracker(arm, obstacles=sphere), path, want.steps_per_node)
    np.testing.assert_array_equal(got, want.theta)
    assert clearance(got) > 0.01


def test_one_tracker_used_from_several_threads_takes_turns():
    """Threads share one Tracker: no error (no 'Already borrowed'), and every
    thread's loop gives what it gives alone (each call is whole)."""
    import threading

    path = paths.line([0.05, 0.0, 0.35], [0.1, 0.0, 0.35], 4)
    arm = ha.Arm(segments=2, subsegments=2)
    alone = ha.Tracker(arm)
    want, _, _ = _loop(alone, path, 20)
    shared = ha.Tracker(arm)
    got, errors = {}, []

    def worker(k):
        try:
            p, a = path.positions, path.directions
            x = shared.initial_state()
            x, _, _ = shared.approach(x, p[0], a[0])
            theta = []
            for i in range(len(p)):
                for _ in range(20):
                    x = shared.step(x, p[i], a[i])
                    shared.objectives_active = True  # a setter between the steps
                    shared.measure(x, p[i], a[i])
                theta.append(shared.theta(x))
            got[k] = np.array(theta)
        except Exception as e:  # noqa: BLE001 - the test reports any
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert len(got) == 4
    for theta in got.values():  # no objectives: the schedule does not matter
        np.testing.assert_array_equal(theta, want)


@pytest.mark.parametrize("bad", ["yes", "no", 1, 0, None, 1.0, [True]])
def test_objectives_active_is_a_real_bool(bad):
    tr = ha.Tracker(ha.Arm(segments=2, subsegments=2))
    with pytest.raises(ha.InvalidParameterError, match="objectives_active must be True or False"):
        tr.objectives_active = bad
    assert tr.objectives_active is True
