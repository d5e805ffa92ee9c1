"""bvkit.kdop and kdop_extremes: exact containment, tightness, the normal sets, polytopes."""

from __future__ import annotations

import json

import bvkit
import numpy as np
import pytest
from bv_checks import (
    INTEGER_NORMALS,
    assert_kdop_contains_exactly,
    assert_kdop_tight,
    tight_tolerance,
    unit_normals,
)


def test_kdop_sizes():
    assert bvkit.KDOP_SIZES == (6, 14, 18, 26, 98)
    for k, directions in INTEGER_NORMALS.items():
        assert 2 * len(directions) == k
        assert len(set(directions)) == len(directions)
        assert not any(tuple(-c for c in d) in directions for d in directions)  # no antipodal pairs


@pytest.mark.parametrize("k", [6, 14, 18, 26, 98])
def test_kdop_contains_exactly_and_is_tight(cloud, k):
    dop = bvkit.kdop(cloud, k)
    assert isinstance(dop, bvkit.Kdop)
    assert dop.k == k
    assert (
        dop.normals.shape == (k // 2, 3) and dop.lo.shape == (k // 2,) and dop.hi.shape == (k // 2,)
    )
    np.testing.assert_allclose(dop.normals, unit_normals(k), rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(dop.normals, axis=1), 1.0, rtol=0, atol=1e-15)
    assert_kdop_contains_exactly(dop, cloud)
    assert_kdop_tight(dop, cloud, tight_tolerance(cloud.dtype))
    assert dop.contains(cloud).all()


def test_kdop_axis_slabs_equal_the_aabb(cloud):
    dop = bvkit.kdop(cloud, 6)
    box = bvkit.aabb(cloud)
    np.testing.assert_array_equal(dop.lo, box.lo)
    np.testing.assert_array_equal(dop.hi, box.hi)


def test_kdop_custom_normals(cloud):
    directions = np.array([[3.0, 0.0, 4.0], [0.0, -2.0, 0.0], [1.0, 1.0, 1.0], [0.3, -0.7, 0.2]])
    dop = bvkit.kdop(cloud, normals=directions)
    assert dop.k == 8
    expected = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    np.testing.assert_allclose(dop.normals, expected, rtol=0, atol=1e-15)
    assert_kdop_contains_exactly(dop, cloud)
    assert_kdop_tight(dop, cloud, tight_tolerance(cloud.dtype))
    # k may be left at its default or match; integer and list normals work too
    assert bvkit.kdop(cloud, 8, normals=directions.tolist()).k == 8
    assert bvkit.kdop(cloud, normals=[[0, 0, 5]]).k == 2


def test_kdop_extremes(cloud):
    dop, argmin, argmax = bvkit.kdop_extremes(cloud, 26)
    plain = bvkit.kdop(cloud, 26)
    np.testing.assert_array_equal(dop.lo, plain.lo)
    np.testing.assert_array_equal(dop.hi, plain.hi)
    assert argmin.dtype == np.int64 and argmax.dtype == np.int64
    assert argmin.shape == (13,) and argmax.shape == (13,)
    # the rows realising each bound have the extreme float64 projection (up to rounding)
    projection = cloud.astype(np.float64) @ dop.normals.T
    scale = float(np.abs(cloud).max())
    columns = np.arange(13)
    tol = tight_tolerance(cloud.dtype) * scale
    assert np.all(projection[argmin, columns] - projection.min(axis=0) <= tol)
    assert np.all(projection.max(axis=0) - projection[argmax, columns] <= tol)


def test_kdop_extremes_ties_go_to_the_first_row():
    points = np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, 0], [1, 0, 0]])
    _, argmin, argmax = bvkit.kdop_extremes(points, 6)
    assert argmin[0] == 0 and argmax[0] == 1


def test_kdop_to_dict_and_repr(cloud):
    dop = bvkit.kdop(cloud, 14)
    d = dop.to_dict()
    assert d["kind"] == "kdop" and d["k"] == 14 and type(d["k"]) is int
    assert (
        d["normals"] == dop.normals.tolist()
        and d["lo"] == dop.lo.tolist()
        and d["hi"] == dop.hi.tolist()
    )
    assert json.loads(json.dumps(d)) == d
    assert repr(dop).startswith("Kdop(k=14")


def test_kdop_contains_rejects_far_points(cloud):
    dop = bvkit.kdop(cloud)
    outside = cloud.astype(np.float64).mean(axis=0) + np.array([[100.0, 0, 0], [0, -100.0, 0]])
    assert not dop.contains(outside).any()


def test_kdop_targets_and_threads_agree(rng):
    points = rng.normal(size=(250_000, 3))
    for dtype in (np.float32, np.float64):
        data = points.astype(dtype)
        reference = bvkit.kdop(data, 26, target="scalar", threads=1)
        for target in bvkit.targets():
            for threads in (None, 1, 2):
                dop = bvkit.kdop(data, 26, target=target, threads=threads)
                np.testing.assert_array_equal(dop.lo, reference.lo, err_msg=f"{target} {threads}")
                np.testing.assert_array_equal(dop.hi, reference.hi, err_msg=f"{target} {threads}")


def _assert_polytope_encloses(vertices, triangles, points, scale):
    """Every triangle's outward plane has all points (and vertices) on its inner side."""
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    normals = np.cross(b - a, c - a)
    lengths = np.linalg.norm(normals, axis=1)
    keep = lengths > 1e-12 * scale * scale
    normals = normals[keep] / lengths[keep, None]
    offsets = np.einsum("ij,ij->i", normals, a[keep])
    assert np.all(points @ normals.T - offsets <= 1e-9 * scale)
    assert np.all(vertices @ normals.T - offsets <= 1e-9 * scale)


def test_polytope_of_a_cube():
    cube = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 2.0) for z in (0.0, 3.0)])
    vertices, triangles = bvkit.kdop(cube, 6).polytope()
    assert vertices.shape == (8, 3) and triangles.shape == (12, 3)
    assert triangles.dtype == np.int64
    assert {tuple(v) for v in np.round(vertices, 12).tolist()} == {tuple(v) for v in cube.tolist()}
    _assert_polytope_encloses(vertices, triangles, cube, 3.0)


@pytest.mark.parametrize("k", [14, 26, 98])
def test_polytope_encloses_the_points(rng, k):
    points = rng.normal(size=(500, 3))
    dop = bvkit.kdop(points, k)
    vertices, triangles = dop.polytope()
    assert vertices.ndim == 2 and vertices.shape[1] == 3 and len(vertices) >= 4
    assert triangles.ndim == 2 and triangles.shape[1] == 3 and len(triangles) >= 4
    assert triangles.min() >= 0 and triangles.max() < len(vertices)
    # vertices lie in every slab
    projection = vertices @ dop.normals.T
    assert np.all(projection >= dop.lo - 1e-9) and np.all(projection <= dop.hi + 1e-9)
    _assert_polytope_encloses(vertices, triangles, points, float(np.abs(points).max()))
