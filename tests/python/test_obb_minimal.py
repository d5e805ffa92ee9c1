"""bvkit.obb(method="minimal") against brute force and trimesh, hostile hulls, and the exact
(unpadded) boxes of exactly representable frames for every method."""

from __future__ import annotations

import bvkit
import numpy as np
import pytest
from bv_checks import meshes_folder
from test_obb import ADVERSARIAL, METHODS, assert_valid_obb


def _random_rotations(count: int, rng) -> np.ndarray:
    """Uniform rotations (Shoemake), (count, 3, 3)."""
    u1, u2, u3 = rng.uniform(size=(3, count))
    x, y = np.sqrt(1 - u1) * np.sin(2 * np.pi * u2), np.sqrt(1 - u1) * np.cos(2 * np.pi * u2)
    z, w = np.sqrt(u1) * np.sin(2 * np.pi * u3), np.sqrt(u1) * np.cos(2 * np.pi * u3)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def _grid_best(points: np.ndarray, rotations: np.ndarray) -> float:
    t = np.einsum("rij,nj->rni", rotations, points)
    return float(np.min(np.prod(t.max(axis=1) - t.min(axis=1), axis=1)))


# ------------------------------------------------------------ exact frames, no padding


CUBE = np.array([[x, y, z] for x in (0.0, 4.0) for y in (0.0, 4.0) for z in (0.0, 4.0)])


@pytest.mark.parametrize("method", METHODS)
def test_axis_aligned_corners_give_the_exact_box(method, dtype):
    """The corners of [0, 4]^3: every method finds the axis frame, whose projections and
    center are exact, so nothing is padded: half-extents exactly 2 and volume exactly 64."""
    points = CUBE.astype(dtype)
    box = bvkit.obb(points, method)
    assert box.volume == 64.0
    assert np.array_equal(box.half_extents, [2.0, 2.0, 2.0])
    assert np.array_equal(box.center, [2.0, 2.0, 2.0])
    assert np.array_equal(np.abs(box.axes), np.eye(3)[np.argmax(np.abs(box.axes), axis=1)])
    assert_valid_obb(box, points)


@pytest.mark.parametrize("method", ["dito14", "dito26", "aabb", "minimal"])
def test_axis_aligned_boxes_are_exact(method, rng, dtype):
    """Boxes [lo, hi] with dyadic bounds, points on their faces: exact extents for every
    method that finds the axis frame (PCA's covariance of these points is not diagonal)."""
    size = np.array([3.0, 1.5, 0.75])
    for offset in ([0.0, 0.0, 0.0], [-2.5, 10.0, 0.125], [1024.0, -512.0, 64.0]):
        points = rng.uniform(size=(400, 3)) * size
        axis = rng.integers(0, 3, 400)
        points[np.arange(400), axis] = rng.integers(0, 2, 400) * size[axis]
        points = np.vstack([points, CUBE / 4.0 * size]) + offset  # the corners too
        points = points.astype(dtype)
        box = bvkit.obb(points, method)
        assert np.array_equal(box.hi - box.lo, size), (offset, box.hi - box.lo)
        assert np.array_equal(box.half_extents, size / 2)
        assert box.volume == float(np.prod(size))
        assert_valid_obb(box, points)


# ------------------------------------------------------------------- the minimal box


def _small_sets(rng):
    yield "tetrahedron", rng.normal(size=(4, 3))
    yield "cloud10", rng.normal(size=(10, 3)) * (3, 1, 0.4)
    yield "cloud25", rng.normal(size=(25, 3))
    yield (
        "sphere30",
        (lambda v: v / np.linalg.norm(v, axis=1, keepdims=True))(rng.normal(size=(30, 3))),
    )
    yield "rotated_box", (CUBE * (1.0, 0.5, 0.25)) @ _random_rotations(1, rng)[0].T
    yield "slab", rng.uniform(size=(20, 3)) * (4, 2, 0.1) @ _random_rotations(1, rng)[0].T
    yield "lattice", ADVERSARIAL["lattice"][::7] @ _random_rotations(1, rng)[0].T


def test_minimal_never_larger_than_a_fine_rotation_grid(rng):
    """On small sets, no rotation of 40,000 uniformly random ones (then 2,000 more near the
    best 20) gives a smaller box than "minimal"."""
    rotations = _random_rotations(40_000, rng)
    for name, points in _small_sets(rng):
        t = np.einsum("rij,nj->rni", rotations, points)
        volumes = np.prod(t.max(axis=1) - t.min(axis=1), axis=1)
        best = rotations[np.argsort(volumes)[:20]]
        near = []
        for r in best:  # small rotations (Rodrigues) about the grid's best
            axis = rng.normal(size=(100, 3))
            axis /= np.linalg.norm(axis, axis=1, keepdims=True)
            angle = rng.uniform(0, 0.03, size=(100, 1, 1))
            k = np.zeros((100, 3, 3))
            k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
            k -= k.transpose(0, 2, 1)
            small = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
            near.append(small @ r)
        grid = min(float(volumes.min()), _grid_best(points, np.concatenate(near)))
        box = bvkit.obb(points, "minimal")
        assert_valid_obb(box, points)
        assert box.volume <= grid * (1 + 1e-9), (name, box.volume / grid)
        for method in ("dito26", "dito14", "pca", "aabb"):
            assert box.volume <= bvkit.obb(points, method).volume * (1 + 1e-9), (name, method)


def test_minimal_not_larger_than_trimesh(rng):
    trimesh = pytest.importorskip("trimesh")
    sets = [rng.normal(size=(3000, 3)) * (3, 1, 0.3) @ _random_rotations(1, rng)[0].T]
    for name in ("frog", "chair"):
        path = meshes_folder() / f"{name}.ply"
        if path.exists():
            sets.append(np.asarray(trimesh.load(path, process=False).vertices, dtype=np.float64))
    for points in sets:
        want = trimesh.PointCloud(points).bounding_box_oriented.volume
        box = bvkit.obb(points, "minimal")
        assert box.volume <= want * (1 + 1e-9), box.volume / want


def test_minimal_order_free_and_hostile_inputs(rng):
    """Duplicates, coplanar and cospherical sets (100,000 on a sphere: past the hull's vertex
    bound, so the grid-snapped search) and a cube lattice (many coplanar faces)."""
    sphere = rng.normal(size=(100_000, 3))
    sphere /= np.linalg.norm(sphere, axis=1, keepdims=True)
    flat = np.c_[rng.normal(size=(5000, 2)), np.zeros(5000)] @ _random_rotations(1, rng)[0].T
    lattice = np.stack(np.meshgrid(*[np.arange(12.0)] * 3), axis=-1).reshape(-1, 3)
    dup = np.repeat(rng.normal(size=(50, 3)), 40, axis=0)
    for points in (sphere, flat, lattice, dup):
        box = bvkit.obb(points, "minimal")
        assert_valid_obb(box, points)
        perm = rng.permutation(len(points))
        assert bvkit.obb(points[perm], "minimal").to_dict() == box.to_dict()
    # a sphere's minimal box is near the cube of its diameter
    assert (
        7.5 < bvkit.obb(sphere, "minimal").volume <= bvkit.obb(sphere, "aabb").volume * (1 + 1e-12)
    )
    assert bvkit.obb(flat, "minimal").half_extents[2] < 1e-12
    assert bvkit.obb(lattice, "minimal").volume == pytest.approx(11.0**3, rel=1e-12)
