"""Interop with trimesh and Open3D, and the shared names (docs/interop.md).

Round trips: a bvkit volume -> trimesh / Open3D -> the same box (to rounding,
or bit for bit where the conversion only moves numbers). Expected values come
from the other library's own functions (Trimesh.bounds, oriented_bounds,
Open3D's get_box_points and create_from_points) or from the definitions
(corners of center + sum t_i axes[i]). Tests that need trimesh or Open3D skip
with a message where it is not installed (the wheel's fresh venv has neither).
"""

from __future__ import annotations

import bvkit
import numpy as np
import pytest

try:
    import trimesh
except ImportError:
    trimesh = None
try:
    import open3d as o3d
except ImportError:  # not installed, or a system library it needs is missing
    o3d = None

needs_trimesh = pytest.mark.skipif(trimesh is None, reason="trimesh is not installed")
needs_open3d = pytest.mark.skipif(
    o3d is None, reason="Open3D is not installed (pip install open3d; make peers)"
)


@pytest.fixture
def points(rng):
    """A rotated, anisotropic cloud, so that an oriented box is not the AABB."""
    angle = 0.6
    rotation = np.array(
        [[np.cos(angle), -np.sin(angle), 0.0], [np.sin(angle), np.cos(angle), 0.0], [0.0, 0.0, 1.0]]
    )
    return (rng.uniform(-1, 1, size=(3000, 3)) * (4.0, 1.5, 0.5)) @ rotation.T + (2.0, -1.0, 0.5)


def same_point_set(a, b, rtol=1e-12):
    """a and b hold the same points in some order (within rtol of the coordinates' scale)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    scale = max(np.abs(a).max(), np.abs(b).max(), 1.0)
    order_a, order_b = np.lexsort(np.round(a / scale, 6).T), np.lexsort(np.round(b / scale, 6).T)
    np.testing.assert_allclose(a[order_a], b[order_b], rtol=0, atol=rtol * scale)


# --- the shared names -------------------------------------------------------


def test_extents_are_full_sizes_on_both_boxes(points):
    box = bvkit.aabb(points)
    assert np.array_equal(box.extents, box.hi - box.lo)
    assert np.array_equal(box.extents, box.extent)  # the existing name stays
    oriented = bvkit.obb(points)
    assert np.array_equal(oriented.extents, 2.0 * oriented.half_extents)


def test_aabb_bounds_layout(points):
    box = bvkit.aabb(points)
    assert box.bounds.shape == (2, 3)
    assert np.array_equal(box.bounds[0], points.min(axis=0))
    assert np.array_equal(box.bounds[1], points.max(axis=0))


def test_obb_transform_and_to_origin(points):
    box = bvkit.obb(points)
    pose = box.transform
    assert np.array_equal(pose[:3, :3].T, box.axes) and np.array_equal(pose[:3, 3], box.center)
    assert np.array_equal(pose[3], [0.0, 0.0, 0.0, 1.0])
    # The pose maps the box frame's corners (+-half_extents) to corners().
    signs = np.array([[1.0 if (j >> i) & 1 else -1.0 for i in range(3)] for j in range(8)])
    local = np.hstack([signs * box.half_extents, np.ones((8, 1))])
    np.testing.assert_allclose((local @ pose.T)[:, :3], box.corners(), rtol=0, atol=1e-12 * 8)
    np.testing.assert_allclose(box.to_origin @ pose, np.eye(4), rtol=0, atol=1e-14 * 8)
    # to_origin moves the points into the axis-aligned box +-half_extents at the origin.
    moved = np.hstack([points, np.ones((len(points), 1))]) @ box.to_origin.T
    assert np.all(np.abs(moved[:, :3]) <= box.half_extents * (1 + 1e-12) + 1e-12)


# --- batch results ----------------------------------------------------------


def test_batch_results_unpack_and_have_names(points):
    offsets = np.array([0, 1000, 1000, 3000])
    result = bvkit.aabb_batch(points, offsets)
    lo, hi = result
    assert lo is result.lo and hi is result.hi and result[0] is lo and isinstance(result, tuple)
    assert np.array_equal(result.extents[2], bvkit.aabb(points[1000:]).extents)
    assert result.volumes[0] == np.prod(bvkit.aabb(points[:1000]).extents)
    assert result.volumes[1] == 0.0 and np.all(np.isnan(result.centers[1]))
    assert np.array_equal(result.centers[0], bvkit.aabb(points[:1000]).center)

    lo, hi = bvkit.kdop_batch(points, offsets, k=14)
    named = bvkit.kdop_batch(points, offsets, k=14)
    assert np.array_equal(named.lo, lo) and np.array_equal(
        named.widths[2], bvkit.kdop(points[1000:], 14).widths
    )

    centers, radii = spheres = bvkit.sphere_batch(points, offsets, "exact")
    ball = bvkit.sphere(points[1000:], "exact")
    assert spheres.radii is radii and spheres.centers is centers
    assert spheres.volumes[2] == pytest.approx(4.0 / 3.0 * np.pi * ball.radius**3, rel=1e-15)
    assert spheres.volumes[1] == 0.0

    centers, axes, half = boxes = bvkit.obb_batch(points, offsets)
    assert boxes.half_extents is half and boxes.axes is axes and boxes.centers is centers
    assert boxes.volumes[2] == bvkit.obb(points[1000:]).volume  # the same float64 steps
    assert boxes.volumes[1] == 0.0 and np.array_equal(boxes.extents, 2 * half)


def test_longdouble_error_names_the_dtype():
    if np.dtype(np.longdouble).itemsize <= 8:
        pytest.skip("np.longdouble is float64 on this platform")
    with pytest.raises(TypeError, match=r"np\.longdouble.*astype\(np\.float64\)"):
        bvkit.aabb(np.ones((4, 3), dtype=np.longdouble))


# --- trimesh ----------------------------------------------------------------


@needs_trimesh
def test_aabb_to_trimesh_round_trip(points):
    box = bvkit.aabb(points)
    mesh = box.to_trimesh()
    assert isinstance(mesh, trimesh.Trimesh) and mesh.is_watertight and mesh.is_winding_consistent
    assert np.array_equal(mesh.bounds, box.bounds)  # bit for bit: the vertices are lo and hi
    assert np.array_equal(trimesh.PointCloud(points).bounds, box.bounds)
    assert np.array_equal(mesh.extents, box.extents)
    assert mesh.volume == pytest.approx(np.prod(box.extents), rel=1e-12)
    assert bvkit.aabb(mesh).bounds.tolist() == box.bounds.tolist()  # back to bvkit


@needs_trimesh
def test_obb_to_trimesh_round_trip(points):
    box = bvkit.obb(points)
    mesh = box.to_trimesh()
    assert mesh.is_watertight and mesh.volume == pytest.approx(box.volume, rel=1e-12)
    same_point_set(mesh.vertices, box.corners())
    rebuilt = trimesh.creation.box(extents=box.extents, transform=box.transform)
    same_point_set(rebuilt.vertices, box.corners())
    # trimesh's minimum-volume box of the eight corners is the box itself.
    to_origin, extents = trimesh.bounds.oriented_bounds(box.corners())
    np.testing.assert_allclose(np.sort(extents), np.sort(box.extents), rtol=1e-12)
    theirs = trimesh.creation.box(extents=extents, transform=np.linalg.inv(to_origin))
    same_point_set(theirs.vertices, box.corners(), rtol=1e-10)
    # Same frame up to the order and signs of the axes: |axes . their rows| is a permutation.
    overlap = np.abs(box.axes @ to_origin[:3, :3].T)
    np.testing.assert_allclose(np.sort(overlap, axis=1)[:, -1], 1.0, atol=1e-10)


@needs_trimesh
@pytest.mark.parametrize("k", [6, 14, 26, 98])
def test_kdop_to_trimesh(points, k):
    dop = bvkit.kdop(points, k)
    mesh = dop.to_trimesh()
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    # The polytope's extent along x, y, z is the k-DOP's axis slabs (normals 0..2).
    np.testing.assert_allclose(mesh.bounds, np.stack([dop.lo[:3], dop.hi[:3]]), rtol=0, atol=1e-9)
    # Every vertex lies on or inside every slab (to rounding) and the box volume bounds it.
    scale = np.abs(points).max()
    projection = mesh.vertices @ dop.normals.T
    assert np.all(projection >= dop.lo - 1e-9 * scale) and np.all(
        projection <= dop.hi + 1e-9 * scale
    )
    assert mesh.volume <= np.prod(bvkit.aabb(points).extents) * (1 + 1e-9)


@needs_trimesh
def test_sphere_to_trimesh_contains_the_ball(points):
    ball = bvkit.sphere(points, "exact")
    mesh = ball.to_trimesh()
    assert mesh.is_watertight and len(mesh.faces) == 20 * 4**3
    # Every face plane lies at least the radius from the center, and the mesh is snug.
    distance = np.einsum("ij,ij->i", mesh.face_normals, mesh.triangles[:, 0] - ball.center)
    assert distance.min() >= ball.radius
    assert np.linalg.norm(mesh.vertices - ball.center, axis=1).max() <= ball.radius * 1.02
    assert len(ball.to_trimesh(subdivisions=1).faces) == 80


# --- Open3D -----------------------------------------------------------------


@needs_open3d
def test_open3d_point_cloud_is_read_in_place(points):
    from bvkit._points import as_points

    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    assert np.shares_memory(as_points(cloud), np.asarray(cloud.points))  # no copy
    assert bvkit.aabb(cloud).bounds.tolist() == bvkit.aabb(points).bounds.tolist()
    assert bvkit.sphere(cloud, "exact").radius == bvkit.sphere(points, "exact").radius
    assert np.array_equal(bvkit.obb(cloud).axes, bvkit.obb(points).axes)


@needs_open3d
def test_open3d_triangle_mesh_and_tensor_cloud(points):
    from bvkit._points import as_points

    mesh = o3d.geometry.TriangleMesh.create_box(2.0, 3.0, 5.0)
    assert np.shares_memory(as_points(mesh), np.asarray(mesh.vertices))
    assert bvkit.aabb(mesh).bounds.tolist() == [[0, 0, 0], [2, 3, 5]]
    tensor_cloud = o3d.t.geometry.PointCloud(o3d.core.Tensor(points.astype(np.float32)))
    assert (
        bvkit.kdop(tensor_cloud, 26).hi.tolist()
        == bvkit.kdop(points.astype(np.float32), 26).hi.tolist()
    )


@needs_open3d
def test_aabb_to_open3d_round_trip(points):
    box = bvkit.aabb(points)
    theirs = box.to_open3d()
    assert isinstance(theirs, o3d.geometry.AxisAlignedBoundingBox)
    assert np.array_equal(theirs.get_min_bound(), box.lo) and np.array_equal(
        theirs.get_max_bound(), box.hi
    )
    assert np.array_equal(theirs.get_extent(), box.extents)
    back = bvkit.aabb(np.asarray(theirs.get_box_points()))
    assert back.bounds.tolist() == box.bounds.tolist()
    assert np.array_equal(
        o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
        .get_axis_aligned_bounding_box()
        .get_min_bound(),
        box.lo,
    )


@needs_open3d
def test_obb_to_open3d_round_trip(points):
    box = bvkit.obb(points)
    theirs = box.to_open3d()
    assert isinstance(theirs, o3d.geometry.OrientedBoundingBox)
    assert np.array_equal(np.asarray(theirs.R), box.axes.T)  # columns are the axes
    assert np.array_equal(np.asarray(theirs.extent), box.extents)  # full size
    assert np.array_equal(np.asarray(theirs.center), box.center)
    same_point_set(np.asarray(theirs.get_box_points()), box.corners())
    assert theirs.volume() == pytest.approx(box.volume, rel=1e-12)
    # Open3D finds every input point inside.
    cloud = o3d.utility.Vector3dVector(points)
    assert len(theirs.get_point_indices_within_bounding_box(cloud)) == len(points)
    # Back: Open3D's fields rebuild the bvkit box exactly.
    back = bvkit.Obb(
        np.asarray(theirs.center), np.asarray(theirs.R).T, np.asarray(theirs.extent) / 2
    )
    assert np.array_equal(back.half_extents, box.half_extents) and np.array_equal(
        back.axes, box.axes
    )
    # Open3D's own box of the eight corners (PCA: the box's axes) is the same box.
    again = o3d.geometry.OrientedBoundingBox.create_from_points(
        o3d.utility.Vector3dVector(box.corners())
    )
    same_point_set(np.asarray(again.get_box_points()), box.corners(), rtol=1e-9)
