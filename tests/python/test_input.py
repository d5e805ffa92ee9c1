"""Input forms: strided views read in place, dtypes, lists, trimesh objects."""

from __future__ import annotations

import bvkit
import numpy as np
import pytest
from bvkit import _core
from bvkit._points import as_points


def _all_volumes(points):
    """Every volume of `points`, as plain values for comparison."""
    box = bvkit.aabb(points)
    dop = bvkit.kdop(points, 26)
    result = {"aabb": (box.lo, box.hi), "kdop": (dop.lo, dop.hi)}
    for method in bvkit.SPHERE_METHODS:
        ball = bvkit.sphere(points, method)
        result[method] = (ball.center, np.array([ball.radius]))
    return result


def _assert_same_volumes(a, b):
    assert a.keys() == b.keys()
    for key in a:
        for x, y in zip(a[key], b[key]):
            np.testing.assert_array_equal(x, y, err_msg=key)


@pytest.fixture
def vertex_buffer(rng, dtype):
    """An interleaved (n, 8) buffer: position, normal, uv."""
    return rng.normal(size=(3001, 8)).astype(dtype)


def test_slice_of_interleaved_buffer_is_read_in_place(vertex_buffer):
    positions = vertex_buffer[:, :3]
    assert not positions.flags.c_contiguous
    assert as_points(positions) is positions  # no copy on the Python side
    view = _core.describe_points(positions)
    itemsize = positions.itemsize
    assert view["base"] == (
        positions.ctypes.data,
        positions.ctypes.data + itemsize,
        positions.ctypes.data + 2 * itemsize,
    )
    assert view["stride"] == 8 * itemsize and view["count"] == len(positions)
    assert view["dtype"] == positions.dtype.name
    _assert_same_volumes(_all_volumes(positions), _all_volumes(np.ascontiguousarray(positions)))


@pytest.mark.parametrize(
    "select",
    [
        lambda v: v[:, 5:8],  # the last three columns
        lambda v: v[::3, :3],  # every third row
        lambda v: v[:, [0, 2, 4]][:, :3],  # a fancy-indexed copy (contiguous)
        lambda v: np.asfortranarray(v[:, :3]),  # column-major
        lambda v: v[:, 2::-1],  # columns reversed: negative column stride
    ],
    ids=["last-columns", "row-step", "fancy", "fortran", "reversed-columns"],
)
def test_strided_input_matches_a_contiguous_copy(vertex_buffer, select):
    points = select(vertex_buffer)
    assert as_points(points) is points
    _assert_same_volumes(_all_volumes(points), _all_volumes(np.ascontiguousarray(points)))


def test_reversed_rows(vertex_buffer):
    points = vertex_buffer[::-1, :3]
    view = _core.describe_points(points)
    assert view["stride"] == -8 * points.itemsize
    copy = np.ascontiguousarray(points)
    for a, b in ((bvkit.aabb(points), bvkit.aabb(copy)), (bvkit.kdop(points), bvkit.kdop(copy))):
        np.testing.assert_array_equal(a.lo, b.lo)
        np.testing.assert_array_equal(a.hi, b.hi)
    for method in bvkit.SPHERE_METHODS:
        ball = bvkit.sphere(points, method)
        np.testing.assert_array_equal(ball.center, bvkit.sphere(copy, method).center)


def test_broadcast_and_read_only_arrays():
    row = np.array([[1.0, 2.0, 3.0]])
    repeated = np.broadcast_to(row, (10, 3))  # stride 0, read-only
    assert not repeated.flags.writeable
    box = bvkit.aabb(repeated)
    np.testing.assert_array_equal(box.lo, row[0])
    ball = bvkit.sphere(repeated, "exact")
    np.testing.assert_array_equal(ball.center, row[0])


def test_misaligned_and_byte_swapped_arrays_are_copied(rng):
    values = rng.normal(size=(100, 3))
    raw = np.zeros(100 * 24 + 1, dtype=np.uint8)
    misaligned = raw[1:].view(np.float64).reshape(100, 3)
    misaligned[:] = values
    assert not misaligned.flags.aligned
    swapped = values.astype(">f8")
    for points in (misaligned, swapped):
        box = bvkit.aabb(points)
        np.testing.assert_array_equal(box.lo, values.min(axis=0))
        np.testing.assert_array_equal(box.hi, values.max(axis=0))


def test_structured_field_with_odd_stride(rng):
    records = np.zeros(50, dtype=[("tag", "u1"), ("position", "<f4", 3)])  # 13-byte records
    records["position"] = rng.normal(size=(50, 3))
    points = records["position"]
    box = bvkit.aabb(points)
    np.testing.assert_array_equal(box.lo, points.min(axis=0))


def test_float32_and_float64_give_volumes_of_their_own_values(rng):
    points64 = rng.normal(size=(1000, 3))
    points32 = points64.astype(np.float32)
    box = bvkit.aabb(points32)
    np.testing.assert_array_equal(box.lo, points32.min(axis=0).astype(np.float64))
    assert not np.array_equal(box.lo, bvkit.aabb(points64).lo)  # float32 values are not rounded up


def test_float16_is_widened_exactly(rng):
    points = rng.normal(size=(100, 3)).astype(np.float16)
    box = bvkit.aabb(points)
    np.testing.assert_array_equal(box.lo, points.min(axis=0).astype(np.float64))


@pytest.mark.parametrize("int_dtype", [np.int8, np.int32, np.int64, np.uint16, np.uint64])
def test_integer_arrays_are_converted_to_float64(int_dtype):
    points = np.array([[0, 1, 2], [5, 4, 3], [1, 1, 1]], dtype=int_dtype)
    assert as_points(points).dtype == np.float64
    box = bvkit.aabb(points)
    np.testing.assert_array_equal(box.lo, [0, 1, 1])
    np.testing.assert_array_equal(box.hi, [5, 4, 3])


def test_lists_and_tuples():
    rows = [[0, 0, 0], [1.5, 2, -1], (3, 1, 0)]
    assert as_points(rows).dtype == np.float64
    box = bvkit.aabb(rows)
    np.testing.assert_array_equal(box.hi, [3.0, 2.0, 0.0])
    assert bvkit.aabb(tuple(map(tuple, rows))).hi.tolist() == [3.0, 2.0, 0.0]


def test_trimesh_objects(rng):
    trimesh = pytest.importorskip("trimesh")
    vertices = rng.normal(size=(200, 3))
    mesh = trimesh.Trimesh(vertices=vertices, faces=[[0, 1, 2], [2, 3, 4]], process=False)
    cloud = trimesh.PointCloud(vertices)
    expected = _all_volumes(vertices)
    _assert_same_volumes(_all_volumes(mesh), expected)
    _assert_same_volumes(_all_volumes(cloud), expected)
    assert bvkit.aabb(mesh).contains(mesh).all()


def test_concurrent_calls_from_threads(rng):
    """The GIL is released during the C++ calls: threads run them side by side, correctly."""
    from concurrent.futures import ThreadPoolExecutor

    points = rng.normal(size=(100_000, 3)).astype(np.float32)
    expected = _all_volumes(points)
    with ThreadPoolExecutor(max_workers=4) as pool:
        for result in pool.map(lambda _: _all_volumes(points), range(8)):
            _assert_same_volumes(result, expected)


def test_volume_constructors_check_shapes():
    with pytest.raises(ValueError, match=r"lo must have shape \(3,\), got \(2,\)"):
        bvkit.Aabb([0, 0], [1, 1, 1])
    with pytest.raises(ValueError, match=r"normals must have shape \(m, 3\), got \(2, 2\)"):
        bvkit.Kdop([[1, 0], [0, 1]], [0, 0], [1, 1])
    with pytest.raises(ValueError, match=r"hi must have shape \(1,\), got \(2,\)"):
        bvkit.Kdop([[1, 0, 0]], [0], [1, 2])
    with pytest.raises(ValueError, match=r"center must have shape \(3,\)"):
        bvkit.Sphere([0, 0, 0, 0], 1.0, "exact")


def test_results_own_their_memory(rng):
    points = rng.normal(size=(100, 3))
    box = bvkit.aabb(points)
    points[:] = 0.0
    assert box.hi.max() > 0.0
