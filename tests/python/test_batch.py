"""bvkit.aabb_batch, kdop_batch, sphere_batch (and kdop_normals).

Each batch row must equal, bit for bit, the single-object function on that
object, for every target and thread count, float32 and float64, strided and
indexed input, objects of 0 to 300 points; each row must contain its object's
points exactly; every bad offsets / indices argument raises a clear error.
"""

from __future__ import annotations

import bvkit
import numpy as np
import pytest
from bv_checks import (
    assert_kdop_contains_exactly,
    assert_sphere_contains_exactly,
    unit_normals,
)
from hypothesis import given, settings
from hypothesis import strategies as st

THREADS = (None, 1, 2)
CUSTOM = np.array([[3.0, 0.0, 4.0], [0.0, -2.0, 0.0], [1.0, 1.0, 1.0], [0.3, -0.7, 0.2], [1, 2, 3]])
INF = np.inf


def _sizes(rng, m):
    """m object sizes in 0..300, with empty ones (first, last, two in a row) and the extremes."""
    sizes = rng.integers(0, 301, size=m)
    sizes[[0, 3, 4, m - 1]] = 0
    sizes[[1, 2, 5]] = (1, 300, 2)
    return sizes


def _offsets(sizes):
    return np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)


def _buffer(rng, n, dtype):
    """An (n, 8) interleaved vertex buffer; its [:, :3] is the (strided) points."""
    buffer = rng.normal(size=(n, 8)) * (4.0, 1.0, 0.5, 1, 1, 1, 1, 1) + (
        5.0,
        -2.0,
        1.0,
        0,
        0,
        0,
        0,
        0,
    )
    return buffer.astype(dtype)


@pytest.fixture(scope="module")
def batches():
    """Per (dtype, indexed): (points view, offsets, indices or None, list of objects)."""
    rng = np.random.default_rng(7)
    made = {}
    for dtype in (np.float32, np.float64):
        sizes = _sizes(rng, 24)
        offsets = _offsets(sizes)
        total = int(offsets[-1])
        points = _buffer(rng, total, dtype)[:, :3]
        assert not points.flags.c_contiguous
        objects = [points[offsets[i] : offsets[i + 1]] for i in range(len(sizes))]
        made[dtype, False] = (points, offsets, None, objects)
        # indexed: a larger buffer, objects picked with repeats and in any order
        big = _buffer(rng, 500, dtype)[:, :3]
        indices = rng.integers(0, 500, size=total).astype(np.int64)
        objects = [big[indices[offsets[i] : offsets[i + 1]]] for i in range(len(sizes))]
        made[dtype, True] = (big, offsets, indices, objects)
    return made


def _single_rows(objects, target):
    """What the single-object functions give, one row per object (empty: the empty volume)."""
    kw = {"target": target, "threads": 1}
    rows = {name: [] for name in ("aabb", "kdop26", "kdop-custom", *bvkit.SPHERE_METHODS)}
    for o in objects:
        if len(o) == 0:
            rows["aabb"].append((np.full(3, INF), np.full(3, -INF)))
            rows["kdop26"].append((np.full(13, INF), np.full(13, -INF)))
            rows["kdop-custom"].append((np.full(len(CUSTOM), INF), np.full(len(CUSTOM), -INF)))
            for method in bvkit.SPHERE_METHODS:
                rows[method].append((np.zeros(3), -1.0))
            continue
        box = bvkit.aabb(o, **kw)
        rows["aabb"].append((box.lo, box.hi))
        dop = bvkit.kdop(o, 26, **kw)
        rows["kdop26"].append((dop.lo, dop.hi))
        dop = bvkit.kdop(o, normals=CUSTOM, **kw)
        rows["kdop-custom"].append((dop.lo, dop.hi))
        for method in bvkit.SPHERE_METHODS:
            ball = bvkit.sphere(o, method, **kw)
            rows[method].append((ball.center, ball.radius))
    return rows


def _batch_rows(points, offsets, indices, target, threads):
    kw = {"indices": indices, "target": target, "threads": threads}
    rows = {
        "aabb": bvkit.aabb_batch(points, offsets, **kw),
        "kdop26": bvkit.kdop_batch(points, offsets, 26, **kw),
        "kdop-custom": bvkit.kdop_batch(points, offsets, normals=CUSTOM, **kw),
    }
    for method in bvkit.SPHERE_METHODS:
        rows[method] = bvkit.sphere_batch(points, offsets, method, **kw)
    return rows


def _assert_rows_equal(batch, single, where):
    for name, (first, second) in batch.items():
        assert first.dtype == np.float64 and second.dtype == np.float64, name
        assert first.shape[0] == len(single[name]) and second.shape[0] == len(single[name]), name
        for i, (a, b) in enumerate(single[name]):
            assert np.array_equal(first[i], a), f"{where} {name} object {i}: {first[i]} != {a}"
            assert np.array_equal(second[i], b), f"{where} {name} object {i}: {second[i]} != {b}"


@pytest.mark.parametrize("target", bvkit.targets())
@pytest.mark.parametrize("indexed", [False, True], ids=["plain", "indexed"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64], ids=["float32", "float64"])
def test_batch_equals_single_object_calls(batches, dtype, indexed, target):
    points, offsets, indices, objects = batches[dtype, indexed]
    single = _single_rows(objects, target)
    for threads in THREADS:
        batch = _batch_rows(points, offsets, indices, target, threads)
        _assert_rows_equal(batch, single, f"{target} threads={threads}")


@pytest.mark.parametrize("dtype", [np.float32, np.float64], ids=["float32", "float64"])
def test_batch_with_large_objects_runs_in_parallel_and_equals_single(dtype):
    """Above 16k points in total the batch runs in parallel; above 64k an object splits too."""
    rng = np.random.default_rng(11)
    sizes = np.array([70_000, 0, 300, 20_000, 5, 1])
    offsets = _offsets(sizes)
    points = _buffer(rng, int(offsets[-1]), dtype)[:, :3]
    objects = [points[offsets[i] : offsets[i + 1]] for i in range(len(sizes))]
    for target in sorted({"scalar", bvkit.targets()[-1]}):
        single = _single_rows(objects, target)
        for threads in (None, 2, 3):
            batch = _batch_rows(points, offsets, None, target, threads)
            _assert_rows_equal(batch, single, f"{target} threads={threads}")


@pytest.mark.parametrize("k", bvkit.KDOP_SIZES)
def test_kdop_batch_every_k(batches, k):
    points, offsets, indices, objects = batches[np.float32, True]
    lo, hi = bvkit.kdop_batch(points, offsets, k, indices=indices)
    assert lo.shape == hi.shape == (len(objects), k // 2)
    for i, o in enumerate(objects):
        if len(o) == 0:
            assert np.all(lo[i] == INF) and np.all(hi[i] == -INF)
            continue
        single = bvkit.kdop(o, k)
        assert np.array_equal(lo[i], single.lo) and np.array_equal(hi[i], single.hi), (k, i)


@pytest.mark.parametrize("dtype", [np.float32, np.float64], ids=["float32", "float64"])
def test_batch_rows_contain_their_objects_exactly(batches, dtype):
    points, offsets, indices, objects = batches[dtype, True]
    lo, hi = bvkit.aabb_batch(points, offsets, indices=indices)
    for i, o in enumerate(objects):
        if len(o):
            assert np.array_equal(lo[i], o.min(axis=0)) and np.array_equal(hi[i], o.max(axis=0))
    # 98 directions include the 26 (and 6, 14, 18); Fraction checks of the pairs the float
    # filter cannot clear, plus a few sampled rows per object
    normals = bvkit.kdop_normals(98)
    lo, hi = bvkit.kdop_batch(points, offsets, 98, indices=indices)
    for i, o in enumerate(objects):
        if len(o):
            assert_kdop_contains_exactly(bvkit.Kdop(normals, lo[i], hi[i]), o, sample=4)
    lo, hi = bvkit.kdop_batch(points, offsets, normals=CUSTOM, indices=indices)
    normals = bvkit.kdop_normals(normals=CUSTOM)
    for i, o in enumerate(objects):
        if len(o):
            assert_kdop_contains_exactly(bvkit.Kdop(normals, lo[i], hi[i]), o, sample=4)
    for method in bvkit.SPHERE_METHODS:
        centers, radii = bvkit.sphere_batch(points, offsets, method, indices=indices)
        for i, o in enumerate(objects):
            if len(o):
                ball = bvkit.Sphere(centers[i], radii[i], method)
                assert_sphere_contains_exactly(ball, o, sample=4)


def test_empty_objects_get_the_empty_volume():
    points = np.arange(12, dtype=np.float64).reshape(4, 3)
    offsets = [0, 0, 4, 4]
    lo, hi = bvkit.aabb_batch(points, offsets)
    np.testing.assert_array_equal(lo[[0, 2]], INF)
    np.testing.assert_array_equal(hi[[0, 2]], -INF)
    np.testing.assert_array_equal(lo[1], [0, 1, 2])
    np.testing.assert_array_equal(hi[1], [9, 10, 11])
    lo, hi = bvkit.kdop_batch(points, offsets, 14)
    assert lo.shape == (3, 7)
    np.testing.assert_array_equal(lo[[0, 2]], INF)
    np.testing.assert_array_equal(hi[[0, 2]], -INF)
    centers, radii = bvkit.sphere_batch(points, offsets, "exact")
    np.testing.assert_array_equal(centers[[0, 2]], 0.0)
    np.testing.assert_array_equal(radii[[0, 2]], -1.0)
    assert radii[1] > 0


def test_no_objects():
    points = np.ones((5, 3))
    lo, hi = bvkit.aabb_batch(points, [5])
    assert lo.shape == hi.shape == (0, 3)
    lo, hi = bvkit.kdop_batch(points, np.array([5], np.uint8), 98)
    assert lo.shape == hi.shape == (0, 49)
    centers, radii = bvkit.sphere_batch(points, [3], indices=[0, 1, 4])
    assert centers.shape == (0, 3) and radii.shape == (0,)
    with pytest.raises(ValueError, match=r"offsets must end at the number of points \(5\)"):
        bvkit.aabb_batch(points, [0])


def test_outputs_are_fresh_writable_float64_arrays():
    points = np.random.default_rng(1).normal(size=(50, 3))
    for result in (
        bvkit.aabb_batch(points, [0, 20, 50]),
        bvkit.kdop_batch(points, [0, 20, 50], 18),
        bvkit.sphere_batch(points, [0, 20, 50]),
    ):
        assert isinstance(result, tuple) and len(result) == 2
        for array in result:
            assert isinstance(array, np.ndarray) and array.dtype == np.float64
            assert array.flags.c_contiguous and array.flags.writeable
            array[...] = 0.0  # owned by the caller
    a, _ = bvkit.aabb_batch(points, [0, 50])
    b, _ = bvkit.aabb_batch(points, [0, 50])
    assert not np.shares_memory(a, b)


def test_offsets_and_indices_dtypes():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(40, 3)).astype(np.float32)
    offsets = np.array([0, 10, 10, 40])
    expected = bvkit.kdop_batch(points, offsets)
    for dtype in (np.int8, np.uint8, np.int16, np.uint16, np.int32, np.uint32, np.uint64, ">i8"):
        got = bvkit.kdop_batch(points, offsets.astype(dtype))
        assert np.array_equal(got[0], expected[0]) and np.array_equal(got[1], expected[1]), dtype
    assert np.array_equal(bvkit.kdop_batch(points, offsets.tolist())[1], expected[1])
    assert np.array_equal(bvkit.kdop_batch(points, np.repeat(offsets, 2)[::2])[1], expected[1])
    # indices: every integer dtype, strided too, equals the gathered copy
    indices = rng.integers(0, 40, size=25)
    gathered = points[indices]
    expected = bvkit.sphere_batch(gathered, [0, 7, 25], "ritter")
    for dtype in (np.int64, np.uint32, np.int32, np.uint16, np.uint8, np.uint64, ">i8", ">u4"):
        got = bvkit.sphere_batch(points, [0, 7, 25], "ritter", indices=indices.astype(dtype))
        assert np.array_equal(got[0], expected[0]) and np.array_equal(got[1], expected[1]), dtype
    strided = np.repeat(indices, 3)[::3]
    got = bvkit.sphere_batch(points, [0, 7, 25], "ritter", indices=strided)
    assert np.array_equal(got[1], expected[1])
    got = bvkit.sphere_batch(points, [0, 7, 25], "ritter", indices=indices.tolist())
    assert np.array_equal(got[1], expected[1])


def test_int64_offsets_and_int64_or_uint32_indices_are_not_copied():
    from bvkit._batch import _indices, _offsets

    offsets = np.array([0, 3, 9], np.int64)
    assert _offsets(offsets) is offsets
    for dtype in (np.int64, np.uint32):
        indices = np.arange(9, dtype=dtype)
        assert _indices(indices) is indices
    assert _indices(np.arange(9, dtype=np.int32)).dtype == np.int64
    assert _indices(np.arange(18)[::2]).flags.c_contiguous


def test_offsets_may_start_after_zero():
    """Points before offsets[0] belong to no object and are not read (a NaN there is fine)."""
    points = np.array([[np.nan, 0, 0], [1.0, 2, 3], [4, 5, 6]])
    lo, hi = bvkit.aabb_batch(points, [1, 3])
    np.testing.assert_array_equal(lo, [[1, 2, 3]])
    np.testing.assert_array_equal(hi, [[4, 5, 6]])
    with pytest.raises(ValueError, match=r"points\[0\] is not finite"):
        bvkit.aabb_batch(points, [0, 3])


def test_kdop_normals():
    for k in bvkit.KDOP_SIZES:
        normals = bvkit.kdop_normals(k)
        assert normals.shape == (k // 2, 3) and normals.dtype == np.float64
        np.testing.assert_allclose(normals, unit_normals(k), rtol=0, atol=1e-15)
        assert np.array_equal(normals, bvkit.kdop(np.ones((1, 3)), k).normals)
    custom = bvkit.kdop_normals(normals=CUSTOM)
    assert np.array_equal(custom, bvkit.kdop(np.ones((1, 3)), normals=CUSTOM).normals)
    assert np.array_equal(bvkit.kdop_normals(), bvkit.kdop_normals(26))
    with pytest.raises(ValueError, match="k must be one of"):
        bvkit.kdop_normals(8)
    with pytest.raises(ValueError, match="contradicts"):
        bvkit.kdop_normals(6, normals=CUSTOM)


# --- errors ---------------------------------------------------------------------------------

POINTS = np.random.default_rng(5).normal(size=(10, 3))
BATCH_FUNCTIONS = {
    "aabb_batch": bvkit.aabb_batch,
    "kdop_batch": bvkit.kdop_batch,
    "kdop_batch-custom": lambda p, o, **kw: bvkit.kdop_batch(p, o, normals=CUSTOM, **kw),
    "sphere_batch": bvkit.sphere_batch,
    "sphere_batch-exact": lambda p, o, **kw: bvkit.sphere_batch(p, o, "exact", **kw),
}


@pytest.fixture(params=list(BATCH_FUNCTIONS), ids=list(BATCH_FUNCTIONS))
def batch(request):
    return BATCH_FUNCTIONS[request.param]


@pytest.mark.parametrize(
    "offsets,message",
    [
        ([0, 5, 3, 10], r"offsets must be non-decreasing: offsets\[2\] = 3 < offsets\[1\] = 5"),
        ([0, 5], r"offsets must end at the number of points \(10\), got offsets\[1\] = 5"),
        ([0, 5, 11], r"offsets must end at the number of points \(10\), got offsets\[2\] = 11"),
        ([-1, 5, 10], r"offsets\[0\] = -1 is out of range for 10 points"),
        ([0, -2, 10], r"offsets must be non-decreasing: offsets\[1\] = -2 < offsets\[0\] = 0"),
        ([11, 10], r"offsets\[0\] = 11 is out of range for 10 points"),
        ([7], r"offsets must end at the number of points \(10\), got offsets\[0\] = 7"),
        ([], r"offsets must have m \+ 1 entries"),
        (np.zeros((2, 2), np.int64), r"offsets must be a 1-D integer array, got shape \(2, 2\)"),
        (np.int64(10), r"offsets must be a 1-D integer array, got shape \(\)"),
        ([[0, 10]], r"offsets must be a 1-D integer array, got shape \(1, 2\)"),
        ([0, [5], 10], r"offsets must be a 1-D integer array"),
        (
            np.array([0, 2**63 + 5], np.uint64),
            r"offsets\[1\] = 9223372036854775813 is out of range",
        ),
    ],
    ids=[
        "unsorted",
        "short",
        "past-end",
        "negative-start",
        "negative-inside",
        "start-past-end",
        "no-objects-not-at-end",
        "empty",
        "2-D",
        "0-D",
        "nested",
        "ragged",
        "uint64-huge",
    ],
)
def test_bad_offsets(batch, offsets, message):
    with pytest.raises(ValueError, match=message):
        batch(POINTS, offsets)


@pytest.mark.parametrize(
    "offsets",
    [np.array([0.0, 10.0]), [0.0, 10.0], np.array([False, True]), ["0", "10"], [0, 5.5, 10]],
    ids=["float-array", "float-list", "bool", "str", "mixed"],
)
def test_offsets_of_a_wrong_type(batch, offsets):
    with pytest.raises(TypeError, match="offsets must be an integer array, got dtype"):
        batch(POINTS, offsets)


@pytest.mark.parametrize(
    "indices,offsets,error,message",
    [
        ([0, 1, 10], [0, 3], ValueError, r"indices\[2\] = 10 is out of range for 10 points"),
        (np.array([3, -1], np.int64), [0, 2], ValueError, r"indices\[1\] = -1 is out of range"),
        (np.array([3, 4, -7], np.int32), [0, 3], ValueError, r"indices\[2\] = -7 is out of range"),
        (np.array([0, 99], np.uint32), [0, 2], ValueError, r"indices\[1\] = 99 is out of range"),
        (np.array([0, 2**64 - 1], np.uint64), [0, 2], ValueError, r"indices\[1\] = \d+ is out of"),
        # offsets end at len(indices), not at the number of points
        ([0, 1, 2], [0, 10], ValueError, r"offsets must end at the number of points \(3\)"),
        ([0, 1, 2], [0, 2], ValueError, r"offsets must end at the number of points \(3\)"),
        ([0, 1, 2], [4], ValueError, r"offsets must end at the number of points \(3\)"),
        (np.zeros((2, 2), np.int64), [0, 4], ValueError, r"indices must be a 1-D integer array"),
        (np.array([0.0, 1.0]), [0, 2], TypeError, r"indices must be an integer array, got dtype"),
        (np.array([True, False]), [0, 2], TypeError, r"indices must be an integer array"),
    ],
    ids=[
        "past-end",
        "negative-int64",
        "negative-int32",
        "uint32-past-end",
        "uint64-huge",
        "offsets-at-n",
        "offsets-short",
        "no-objects-offsets-past-len",
        "2-D",
        "float",
        "bool",
    ],
)
def test_bad_indices(batch, indices, offsets, error, message):
    with pytest.raises(error, match=message):
        batch(POINTS, offsets, indices=indices)


def test_offsets_end_at_len_indices(batch):
    result = batch(POINTS, [0, 2, 5], indices=[9, 8, 0, 0, 1])
    assert result[0].shape[0] == 2


def test_bad_points_and_options(batch):
    with pytest.raises(ValueError, match="points is empty"):
        batch(np.zeros((0, 3)), [0])
    with pytest.raises(ValueError, match=r"points must have shape \(n, 3\), got \(10, 2\)"):
        batch(np.ones((10, 2)), [0, 10])
    with pytest.raises(TypeError, match="points must be a numeric"):
        batch(np.ones((10, 3), bool), [0, 10])
    bad = POINTS.copy()
    bad[6, 1] = np.inf
    with pytest.raises(ValueError, match=r"points\[6\] is not finite"):
        batch(bad, [0, 3, 10])
    with pytest.raises(ValueError, match=r"points\[6\] is not finite"):
        batch(bad, [0, 1, 2], indices=[0, 6])
    batch(bad, [0, 1, 2], indices=[0, 5])  # row 6 belongs to no object
    with pytest.raises(ValueError, match="unknown target 'avx9000'"):
        batch(POINTS, [0, 10], target="avx9000")
    with pytest.raises(ValueError, match="threads must be a positive int"):
        batch(POINTS, [0, 10], threads=0)
    with pytest.raises(TypeError, match="threads must be a positive int"):
        batch(POINTS, [0, 10], threads=1.5)


def test_bad_k_normals_and_method():
    with pytest.raises(ValueError, match="k must be one of"):
        bvkit.kdop_batch(POINTS, [0, 10], 12)
    with pytest.raises(TypeError, match="k must be an int"):
        bvkit.kdop_batch(POINTS, [0, 10], 26.0)
    with pytest.raises(ValueError, match="contradicts normals"):
        bvkit.kdop_batch(POINTS, [0, 10], 6, normals=CUSTOM)
    with pytest.raises(ValueError, match=r"normals\[1\]"):
        bvkit.kdop_batch(POINTS, [0, 10], normals=[[1, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match="unknown method 'welzl'"):
        bvkit.sphere_batch(POINTS, [0, 10], "welzl")
    with pytest.raises(TypeError, match="method must be a str"):
        bvkit.sphere_batch(POINTS, [0, 10], 26)


# --- hypothesis -----------------------------------------------------------------------------


@st.composite
def batch_cases(draw):
    sizes = draw(st.lists(st.integers(min_value=0, max_value=60), min_size=1, max_size=10))
    dtype = draw(st.sampled_from([np.float32, np.float64]))
    seed = draw(st.integers(min_value=0, max_value=2**32 - 1))
    flavour = draw(st.sampled_from(["normal", "lattice", "far"]))
    indexed = draw(st.booleans())
    rng = np.random.default_rng(seed)
    total = int(sum(sizes))
    n = max(1, total if not indexed else draw(st.integers(min_value=1, max_value=80)))
    if flavour == "lattice":
        points = rng.integers(-2, 3, size=(n, 3)).astype(np.float64)
    elif flavour == "far":
        points = rng.normal(size=(n, 3)) + 1e5
    else:
        points = rng.normal(size=(n, 3))
    points = points.astype(dtype)
    indices = rng.integers(0, n, size=total).astype(draw(st.sampled_from([np.int64, np.uint32])))
    if not indexed:
        indices = None
        if total == 0:  # all objects empty: a last object holds the points
            sizes = sizes + [n]
    elif total == 0:  # all objects empty: a last object of one point
        sizes = sizes + [1]
        indices = np.zeros(1, indices.dtype)
    return points, np.array(sizes, np.int64), indices


@settings(max_examples=60, deadline=None)
@given(
    batch_cases(),
    st.sampled_from(bvkit.KDOP_SIZES),
    st.sampled_from(bvkit.SPHERE_METHODS),
    st.sampled_from(bvkit.targets()),
    st.sampled_from(THREADS),
)
def test_batch_property(case, k, method, target, threads):
    points, sizes, indices = case
    offsets = _offsets(sizes)
    source = points if indices is None else points[indices]
    objects = [source[offsets[i] : offsets[i + 1]] for i in range(len(sizes))]
    kw = {"indices": indices, "target": target, "threads": threads}
    lo, hi = bvkit.aabb_batch(points, offsets, **kw)
    klo, khi = bvkit.kdop_batch(points, offsets, k, **kw)
    centers, radii = bvkit.sphere_batch(points, offsets, method, **kw)
    for i, o in enumerate(objects):
        if len(o) == 0:
            assert np.all(lo[i] == INF) and np.all(hi[i] == -INF)
            assert np.all(klo[i] == INF) and np.all(khi[i] == -INF)
            assert radii[i] == -1.0 and np.all(centers[i] == 0.0)
            continue
        box = bvkit.aabb(o, target=target)
        assert np.array_equal(lo[i], box.lo) and np.array_equal(hi[i], box.hi)
        dop = bvkit.kdop(o, k, target=target)
        assert np.array_equal(klo[i], dop.lo) and np.array_equal(khi[i], dop.hi)
        ball = bvkit.sphere(o, method, target=target)
        assert np.array_equal(centers[i], ball.center) and radii[i] == ball.radius
