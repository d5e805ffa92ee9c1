"""The shared benchmark meshes ($BVKIT_MESHES, default <repo>/../shared/meshes).

Skipped with a message when the folder is missing, failed instead when CI=true.
"""

from __future__ import annotations

import bvkit
import numpy as np
import pytest
from bv_checks import (
    assert_exact_radius_smallest,
    assert_kdop_contains_exactly,
    assert_kdop_tight,
    assert_minimum_sphere,
    assert_sphere_contains_exactly,
    meshes_folder,
    require_meshes,
    tight_tolerance,
)

trimesh = pytest.importorskip("trimesh")

_MESH_NAMES = sorted(p.stem for p in meshes_folder().glob("*.ply")) or ["(none)"]
_loaded = {}


def _load(name):
    folder = require_meshes()
    if name not in _loaded:
        _loaded[name] = trimesh.load(folder / f"{name}.ply", process=False)
    return _loaded[name]


def test_meshes_are_present():
    folder = require_meshes()
    assert (folder / "horse.ply").is_file()


@pytest.fixture(params=_MESH_NAMES)
def mesh(request):
    return _load(request.param)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_mesh_volumes(mesh, dtype):
    points = np.asarray(mesh.vertices).astype(dtype)
    box = bvkit.aabb(points)
    np.testing.assert_array_equal(box.lo, points.min(axis=0))
    np.testing.assert_array_equal(box.hi, points.max(axis=0))
    for k in (26, 98):
        dop = bvkit.kdop(points, k)
        assert_kdop_contains_exactly(dop, points)
        assert_kdop_tight(dop, points, tight_tolerance(dtype))
    exact = bvkit.sphere(points, "exact")
    assert_minimum_sphere(exact, points)
    for method in bvkit.SPHERE_METHODS:
        ball = exact if method == "exact" else bvkit.sphere(points, method)
        assert_sphere_contains_exactly(ball, points)
        assert_exact_radius_smallest(exact.radius, ball.radius, points, method)
        assert ball.radius <= 1.25 * exact.radius, method  # sanity: the heuristics are close


def test_trimesh_object_equals_its_vertices(mesh):
    points = np.asarray(mesh.vertices)
    assert np.array_equal(bvkit.kdop(mesh).hi, bvkit.kdop(points).hi)
    assert bvkit.sphere(mesh, "exact").radius == bvkit.sphere(points, "exact").radius


def test_horse_reproduces_table_4():
    """Paper Table 4: horse scaled so the AABB's longest side is 1."""
    vertices = np.asarray(_load("horse").vertices, dtype=np.float64)
    lo = vertices.min(axis=0)
    scale = 1.0 / float((vertices.max(axis=0) - lo).max())
    points = (vertices - lo) * scale
    assert round(bvkit.sphere(points, "exact").radius, 5) == 0.62897
    assert round(bvkit.sphere(points, "ritter").radius, 5) == 0.63476
