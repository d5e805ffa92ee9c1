"""bvkit.sphere: every method contains every point exactly; "exact" is minimal."""

from __future__ import annotations

import json

import bvkit
import numpy as np
import pytest
from bv_checks import (
    assert_exact_radius_smallest,
    assert_minimum_sphere,
    assert_sphere_contains_exactly,
)

METHODS = ["ritter", "epos6", "epos14", "epos26", "epos98", "exact"]


def test_sphere_methods_listed():
    assert bvkit.SPHERE_METHODS == tuple(METHODS)


@pytest.mark.parametrize("method", METHODS)
def test_sphere_contains_every_point_exactly(cloud, method):
    ball = bvkit.sphere(cloud, method)
    assert isinstance(ball, bvkit.Sphere)
    assert ball.method == method
    assert ball.center.shape == (3,) and ball.center.dtype == np.float64
    assert isinstance(ball.radius, float)
    assert_sphere_contains_exactly(ball, cloud)
    if method == "exact":
        assert_minimum_sphere(ball, cloud)
    else:
        assert ball.support is None


def test_default_method_is_epos26(cloud):
    ball = bvkit.sphere(cloud)
    assert ball.method == "epos26"
    assert ball.radius == bvkit.sphere(cloud, "epos26").radius


def test_exact_radius_is_the_smallest(cloud):
    exact = bvkit.sphere(cloud, "exact").radius
    for method in METHODS[:-1]:
        radius = bvkit.sphere(cloud, method).radius
        assert_exact_radius_smallest(exact, radius, cloud, method)
        assert radius <= 1.5 * exact, (method, exact, radius)  # sanity: the heuristics are close


# Sets the fuzz sweeps (BVKIT_FUZZ_EXAMPLES=800 and 2500) found where a
# heuristic comes out a hair under the exact sphere, within the exact radius's
# documented accuracy (docs/guarantees.md): 2^-40 relative, plus the center's
# rounding, plus the error bounds' subnormal floor.
_ULP = float(np.spacing(1.0))
_FLT_MIN = float(np.finfo(np.float32).tiny)
_MARGIN_SETS = {
    # Near duplicates at 1.0: the true center is no double; rounding it
    # doubles the exact radius (3.1e-16 against a true 1.6e-16), while
    # Ritter's center sits on a better double.
    "near_duplicates_at_one": np.array(
        [[1.0, 5e-324, 1.0 + _ULP], [1.0 + _ULP, 5e-324, 1.0 + _ULP], [1.0, 0.0, 1.0]]
    ),
    # float32 points at FLT_MIN, two of them a float subnormal apart from
    # others: EPOS-6 lands within 4e-14 (relative) of the optimum, the
    # exact sphere's stopping rule allows 2^-40.
    "flt_min_lattice": np.array(
        [
            [0.0, 0.0, _FLT_MIN],
            [0.0, 0.0, 0.0],
            [0.0, 5.6051939e-45, _FLT_MIN],
            [0.0, _FLT_MIN, 7.0064923e-45],
            [0.0, _FLT_MIN, -_FLT_MIN],
            [0.0, -_FLT_MIN, -_FLT_MIN],
        ],
        dtype=np.float32,
    ),
    # Two points among the double subnormals: the radii differ by one
    # subnormal ulp (Ritter 44, exact 45 times 5e-324).
    "subnormal_pair": np.array([[5e-324, 2.87e-322, 0.0], [0.0, -5e-324, 2.72e-322]]),
}


@pytest.mark.parametrize("name", sorted(_MARGIN_SETS))
def test_exact_radius_within_its_accuracy_of_every_heuristic(name):
    points = _MARGIN_SETS[name]
    exact = bvkit.sphere(points, "exact")
    assert_sphere_contains_exactly(exact, points)
    spread = float(np.ptp(points.astype(np.float64), axis=0).max())
    for method in METHODS[:-1]:
        ball = bvkit.sphere(points, method)
        assert_sphere_contains_exactly(ball, points)
        assert_exact_radius_smallest(exact.radius, ball.radius, points, method)
    # And not loose beyond them: by Jung's theorem the minimum radius is at most
    # sqrt(3/8) of the diameter, itself at most sqrt(3) times the largest axis
    # extent (1.07 x spread), plus the center's rounding.
    assert exact.radius <= 1.07 * spread + 4 * _ULP * float(np.abs(points).max())


def test_exact_sphere_of_simple_sets():
    two = bvkit.sphere([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]], "exact")
    np.testing.assert_allclose(two.center, [1.0, 0.0, 0.0], atol=1e-15)
    assert 1.0 <= two.radius <= 1.0 + 1e-12
    assert sorted(two.support.tolist()) == [0, 1]

    one = bvkit.sphere([[3.0, -1.0, 2.0]] * 5, "exact")
    np.testing.assert_array_equal(one.center, [3.0, -1.0, 2.0])
    assert 0.0 <= one.radius <= 1e-12
    assert len(one.support) == 1

    # a regular tetrahedron: all four points support the sphere
    tetra = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])
    ball = bvkit.sphere(tetra, "exact")
    np.testing.assert_allclose(ball.center, 0.0, atol=1e-12)
    assert np.sqrt(3.0) <= ball.radius <= np.sqrt(3.0) * (1 + 1e-12)
    assert sorted(ball.support.tolist()) == [0, 1, 2, 3]


def test_exact_sphere_of_co_spherical_points(rng):
    points = rng.normal(size=(1000, 3))
    points /= np.linalg.norm(points, axis=1, keepdims=True)
    ball = bvkit.sphere(points, "exact")
    assert_sphere_contains_exactly(ball, points)
    assert_minimum_sphere(ball, points)
    assert ball.radius <= 1.0 + 1e-9


def test_sphere_contains_method(cloud):
    ball = bvkit.sphere(cloud, "ritter")
    probes = ball.center + ball.radius * np.array(
        [[0.5, 0, 0], [0, -0.99, 0], [1.01, 0, 0], [0, 0, -2]]
    )
    np.testing.assert_array_equal(ball.contains(probes), [True, True, False, False])
    # float64 evaluation may misjudge points within a few ulps of the surface, no more
    assert ball.contains(cloud).sum() >= len(cloud) - 4


def test_sphere_to_dict_and_repr(cloud):
    for method in ("epos14", "exact"):
        ball = bvkit.sphere(cloud, method)
        d = ball.to_dict()
        assert d["kind"] == "sphere" and d["method"] == method
        assert d["center"] == ball.center.tolist() and d["radius"] == ball.radius
        assert d["support"] == (None if method != "exact" else ball.support.tolist())
        assert json.loads(json.dumps(d)) == d
        assert repr(ball).startswith(f"Sphere(method={method!r}")


@pytest.mark.parametrize("method", METHODS)
def test_sphere_targets_and_threads_agree(rng, method):
    """compute.h: results are the same for every target (and thread count), bit for bit."""
    points = rng.normal(size=(200_000, 3)).astype(np.float32)
    reference = bvkit.sphere(points, method, target="scalar", threads=1)
    for target in bvkit.targets():
        for threads in (None, 1, 2):
            ball = bvkit.sphere(points, method, target=target, threads=threads)
            where = f"{method}, target {target}, threads {threads}"
            np.testing.assert_array_equal(ball.center, reference.center, err_msg=where)
            assert ball.radius == reference.radius, where
