"""Shared fixtures for the bvkit Python tests."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(20100527)


@pytest.fixture(params=[np.float32, np.float64], ids=["float32", "float64"])
def dtype(request):
    return request.param


@pytest.fixture
def cloud(rng, dtype):
    """2000 anisotropic, off-centre points in the fixture's dtype."""
    points = rng.normal(size=(2000, 3)) * (3.0, 1.0, 0.25) + (10.0, -4.0, 2.5)
    return points.astype(dtype)
