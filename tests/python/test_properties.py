"""Hypothesis: small random point sets (duplicates, integer lattices, wide ranges).

Every volume must contain every point exactly (checked in Fraction for all
points), the AABB must be the exact min/max, and the exact sphere must satisfy
the optimality conditions and be no larger than any other method's sphere.
"""

from __future__ import annotations

import bvkit
import numpy as np
from bv_checks import (
    assert_exact_radius_smallest,
    assert_kdop_contains_exactly,
    assert_kdop_tight,
    assert_minimum_sphere,
    assert_sphere_contains_exactly,
    tight_tolerance,
)
from hypothesis import given, settings
from hypothesis import strategies as st

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)
unit_range = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False, width=32)
lattice = st.integers(min_value=-3, max_value=3).map(float)


@st.composite
def point_sets(draw):
    """(n, 3) arrays, n in 1..50, float32 or float64, in one of several flavours."""
    n = draw(st.integers(min_value=1, max_value=50))
    flavour = draw(st.sampled_from(["uniform", "wide", "lattice", "duplicates", "flat", "offset"]))
    if flavour == "wide":
        coordinate = finite
    elif flavour == "lattice":
        coordinate = lattice
    else:
        coordinate = unit_range
    if flavour == "duplicates":
        pool = draw(st.lists(st.tuples(coordinate, coordinate, coordinate), min_size=1, max_size=4))
        rows = [draw(st.sampled_from(pool)) for _ in range(n)]
    else:
        rows = draw(st.lists(st.tuples(coordinate, coordinate, coordinate), min_size=n, max_size=n))
    points = np.array(rows, dtype=np.float64).reshape(n, 3)
    if flavour == "flat":
        points[:, 2] = 0.5  # coplanar
    if flavour == "offset":
        points += 1000.0  # far from the origin
    dtype = draw(st.sampled_from([np.float32, np.float64]))
    return points.astype(dtype)


PROPERTY_SETTINGS = settings(max_examples=100, deadline=None)


@PROPERTY_SETTINGS
@given(point_sets())
def test_aabb_property(points):
    box = bvkit.aabb(points)
    np.testing.assert_array_equal(box.lo, points.min(axis=0))
    np.testing.assert_array_equal(box.hi, points.max(axis=0))


@PROPERTY_SETTINGS
@given(point_sets(), st.sampled_from([6, 14, 18, 26, 98]))
def test_kdop_property(points, k):
    dop = bvkit.kdop(points, k)
    assert_kdop_contains_exactly(dop, points, sample=len(points))
    assert_kdop_tight(dop, points, tight_tolerance(points.dtype))


@PROPERTY_SETTINGS
@given(point_sets(), st.sampled_from(list(bvkit.SPHERE_METHODS)))
def test_sphere_property(points, method):
    ball = bvkit.sphere(points, method)
    assert_sphere_contains_exactly(ball, points, sample=len(points))


@PROPERTY_SETTINGS
@given(point_sets())
def test_exact_sphere_property(points):
    exact = bvkit.sphere(points, "exact")
    assert_sphere_contains_exactly(exact, points, sample=len(points))
    assert_minimum_sphere(exact, points)
    for method in bvkit.SPHERE_METHODS:
        assert_exact_radius_smallest(
            exact.radius, bvkit.sphere(points, method).radius, points, method
        )


@PROPERTY_SETTINGS
@given(point_sets(), st.integers(min_value=1, max_value=4))
def test_strided_view_property(points, step):
    buffer = np.zeros((len(points) * step, 5), dtype=points.dtype)
    buffer[::step, 1:4] = points
    view = buffer[::step, 1:4]
    for a, b in (
        (bvkit.kdop(view, 14), bvkit.kdop(points, 14)),
        (bvkit.aabb(view), bvkit.aabb(points)),
    ):
        np.testing.assert_array_equal(a.lo, b.lo)
        np.testing.assert_array_equal(a.hi, b.hi)
    ball_view, ball = bvkit.sphere(view, "exact"), bvkit.sphere(points, "exact")
    assert ball_view.radius == ball.radius
    np.testing.assert_array_equal(ball_view.support, ball.support)
