"""Shared fixtures of the Python tests."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest

import hyperarm as ha

DATA = pathlib.Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def reference():
    """The independent forward-kinematics reference vectors."""
    return json.loads((DATA / "fk_vectors.json").read_text())


@pytest.fixture
def arm():
    return ha.Arm.paper()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_q(rng, n, k=None, alpha_max=None):
    """Random equivalent coordinates within the eq. 29 cone."""
    amax = np.arccos(np.cos(np.radians(15)) ** 2) if alpha_max is None else alpha_max
    shape = (n,) if k is None else (k, n)
    b = rng.uniform(-np.pi, np.pi, size=shape)
    a = rng.uniform(0, amax, size=shape)
    q = np.empty(shape[:-1] + (2 * n,))
    q[..., 0::2] = b
    q[..., 1::2] = a
    return q
