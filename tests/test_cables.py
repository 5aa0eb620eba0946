"""Cable space through the Python API (the Rust suite checks the model in depth)."""

from __future__ import annotations

import numpy as np
import pytest

import hyperarm as ha


def test_shapes_and_rest_lengths(arm):
    assert arm.cables_per_segment == 3
    rest = arm.cable_rest_lengths()
    assert rest.shape == (5, 3)
    np.testing.assert_allclose(arm.cable_lengths(np.zeros((5, 2))), rest, atol=1e-15)
    np.testing.assert_allclose(arm.cable_displacements(np.zeros((5, 2))), 0, atol=1e-15)
    assert arm.cable_jacobian(np.zeros((5, 2))).shape == (15, 10)
    assert arm.cable_hole_angles().shape == (5, 3)
    assert arm.cable_lengths(np.zeros((7, 5, 2))).shape == (7, 5, 3)


def test_single_axis_bend_closed_form():
    """One joint, bend about x by t: the hole on +y gives 2 (h cos(t/2) + r sin(t/2))."""
    r, h = 0.02, 0.01
    arm = ha.Arm(
        segments=1,
        subsegments=1,
        cables={"count": 4, "hole_radius": r, "h1": h, "h2": h, "offset": 0.0},
    )
    ang = arm.cable_hole_angles()[0]
    for t in np.linspace(-0.25, 0.25, 11):
        got = arm.cable_lengths(np.array([[0.0, t]]))[0]
        base = arm.cable_rest_lengths()[0] - 2 * h
        pieces = got - base
        # hole m at angle phi: its lever arm about x is r sin(phi)
        for m, phi in enumerate(ang):
            lever = r * np.sin(phi)
            want = 2 * np.sqrt(h**2 + lever**2) * np.cos(t / 2 - np.arctan2(lever, h))
            assert pieces[m] == pytest.approx(want, abs=1e-14)
            if abs(np.sin(phi) - 1) < 1e-12:
                assert pieces[m] == pytest.approx(2 * (h * np.cos(t / 2) + r * np.sin(t / 2)))
            if abs(np.sin(phi) + 1) < 1e-12:
                assert pieces[m] == pytest.approx(2 * (h * np.cos(t / 2) - r * np.sin(t / 2)))


def test_cable_jacobian_and_velocities_against_differences(arm, rng):
    h = 1e-6
    for theta in rng.uniform(-0.26, 0.26, size=(5, 5, 2)):
        j = arm.cable_jacobian(theta)
        fd = np.zeros_like(j)
        for c in range(10):
            d = np.zeros(10)
            d[c] = h
            d = d.reshape(5, 2)
            fd[:, c] = (arm.cable_lengths(theta + d) - arm.cable_lengths(theta - d)).ravel() / (
                2 * h
            )
        np.testing.assert_allclose(j, fd, atol=1e-8)
        td = rng.normal(size=(5, 2))
        np.testing.assert_allclose(arm.cable_velocities(theta, td).ravel(), j @ td.ravel())
        drum = np.array(arm.cable_routing["drum_radius"])[:, None]
        np.testing.assert_allclose(arm.motor_angles(theta), arm.cable_displacements(theta) / drum)
        np.testing.assert_allclose(
            arm.motor_speeds(theta, td), arm.cable_velocities(theta, td) / drum
        )


def test_coupling_moves_only_distal_cables(arm):
    theta = np.zeros((5, 2))
    theta[2] = [0.2, -0.1]
    d = arm.cable_displacements(theta)
    assert np.all(d[:2] == 0)
    assert np.all(np.abs(d[2:]) > 1e-6)


@pytest.mark.parametrize("kw", [{}, {"segments": 3, "subsegments": 5}, {"segments": 1}])
def test_joint_angles_from_cables_round_trip(kw, rng):
    arm = ha.Arm(**kw)
    worst = 0.0
    for theta in rng.uniform(-np.radians(15), np.radians(15), size=(40, arm.segments, 2)):
        back, res = arm.joint_angles_from_cables(arm.cable_lengths(theta), return_residual=True)
        worst = max(worst, np.max(np.abs(back - theta)))
        assert res < 1e-9
    assert worst < 1e-10


def test_inconsistent_lengths_and_bad_routing(arm):
    lengths = arm.cable_rest_lengths()
    lengths[2, 1] += 0.01
    with pytest.raises(ha.InvalidParameterError, match="residual"):
        arm.joint_angles_from_cables(lengths)
    with pytest.raises(ha.ShapeError, match=r"lengths: expected shape \(5, 3\)"):
        arm.joint_angles_from_cables(np.zeros((5, 4)))
    with pytest.raises(ha.InvalidParameterError, match="cables.count must be >= 3, got 2"):
        ha.Arm(cables={"count": 2})
    with pytest.raises(ha.InvalidParameterError, match="cables.radius is not a cable routing key"):
        ha.Arm(cables={"radius": 0.01})
    with pytest.raises(ha.InvalidParameterError, match="hole_radius"):
        ha.Arm(cables={"hole_radius": -0.01})
    with pytest.raises(ha.ShapeError, match="cables.h1: expected 5 values"):
        ha.Arm(cables={"h1": [0.01, 0.01]})
