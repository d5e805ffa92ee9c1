"""The single functions' two paths: the fast one (_core's *_try functions, for
plain arguments) and the checked one (everything else) give the same results,
and anything unusual goes the checked way, with its messages."""

from __future__ import annotations

import bvkit
import numpy as np
import pytest
from bv_checks import assert_kdop_contains_exactly, assert_sphere_contains_exactly
from bvkit import _core


def _layouts(rng, dtype):
    """Plain arrays the fast path reads in place, each with its own strides."""
    buffer = rng.normal(size=(257, 8)).astype(dtype)
    packed = np.ascontiguousarray(buffer[:, :3])
    return {
        "packed": packed,
        "interleaved": buffer[:, :3],
        "every other row": buffer[::2, 3:6],
        "reversed": packed[::-1],
        "columns reversed": packed[:, ::-1],
        "fortran": np.asfortranarray(packed),
        "broadcast": np.broadcast_to(packed[4], (5, 3)),
        "one point": packed[:1],
    }


def _volumes(points, **options):
    """Every single-volume result of `points`, as arrays and floats to compare."""
    out = {}
    box = bvkit.aabb(points, **options)
    out["aabb"] = [box.lo, box.hi]
    for k in bvkit.KDOP_SIZES:
        dop = bvkit.kdop(points, k, **options)
        out[f"kdop{k}"] = [dop.normals, dop.lo, dop.hi]
    dop, argmin, argmax = bvkit.kdop_extremes(points, 26, **options)
    out["extremes"] = [dop.normals, dop.lo, dop.hi, argmin, argmax]
    for method in bvkit.SPHERE_METHODS:
        ball = bvkit.sphere(points, method, **options)
        support = ball.support if ball.support is not None else np.array([-1])
        out[method] = [ball.center, np.array([ball.radius]), support]
    for method in ("dito26", "dito14", "pca", "aabb"):
        box = bvkit.obb(points, method, **options)
        out[f"obb {method}"] = [box.center, box.axes, box.half_extents, box.lo, box.hi]
    return out


def _assert_same(a, b):
    assert a.keys() == b.keys()
    for key in a:
        for x, y in zip(a[key], b[key]):
            assert x.dtype == y.dtype and x.shape == y.shape, key
            np.testing.assert_array_equal(x, y, err_msg=key)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_fast_path_equals_checked_path(rng, dtype):
    for name, points in _layouts(rng, dtype).items():
        assert _core.aabb_try(points, None, None) is not None, name  # the fast path serves it
        # nan_policy="omit" on finite points takes the checked path (as_points, then
        # _core's nanobind entry points) to the same computation.
        _assert_same(_volumes(points), _volumes(points, nan_policy="omit"))
        box = bvkit.aabb(points)
        np.testing.assert_array_equal(box.lo, points.min(axis=0))  # exact, the reference
        np.testing.assert_array_equal(box.hi, points.max(axis=0))


def test_fast_path_volumes_contain_the_points(rng):
    points = rng.normal(size=(500, 3))[::-1]
    assert_kdop_contains_exactly(bvkit.kdop(points, 26), points)
    assert_sphere_contains_exactly(bvkit.sphere(points, "exact"), points)
    assert_sphere_contains_exactly(bvkit.sphere(points, "epos26"), points)


def test_fast_path_with_explicit_options(rng):
    points = rng.normal(size=(100, 3))
    for target in bvkit.targets():
        for threads in (None, 1, 3, 2**31 - 1):
            _assert_same(_volumes(points, target=target, threads=threads), _volumes(points))


def test_results_are_read_only_for_good(rng):
    points = rng.normal(size=(50, 3)).astype(np.float32)
    dop, argmin, argmax = bvkit.kdop_extremes(points)
    ball = bvkit.sphere(points, "exact")
    box = bvkit.obb(points)
    frozen = [
        bvkit.aabb(points).lo,
        dop.normals,
        dop.lo,
        ball.center,
        ball.support,
        box.axes,
        box.lo,
    ]
    for array in frozen:
        assert not array.flags.writeable
        with pytest.raises(ValueError):
            array.setflags(write=True)
    for array in (argmin, argmax):  # as before: plain int64 arrays the caller may change
        assert array.dtype == np.int64 and array.flags.writeable
    assert box.axes.shape == (3, 3) and box.axes.flags.c_contiguous


def test_built_in_normals_are_the_library_normals(rng):
    points = rng.normal(size=(20, 3))
    for k in bvkit.KDOP_SIZES:
        first, second = bvkit.kdop(points, k), bvkit.kdop(points[::-1], k)
        np.testing.assert_array_equal(first.normals, bvkit.kdop_normals(k))
        assert first.normals is second.normals  # one shared read-only array per k


@pytest.mark.parametrize(
    "points",
    [
        [[0.0, 1.0, 2.0]],
        np.ones((4, 3), dtype=np.int32),
        np.ones((4, 3), dtype=np.float16),
        np.ones((4, 3), dtype=">f8"),
        np.ones((4, 3), dtype=object),
        np.ones((4, 3), dtype=np.complex128),
        np.ones(3),
        np.ones((4, 2)),
        np.ones((2, 4, 3)),
        np.zeros((0, 3)),
        np.frombuffer(bytes(8 * 12 + 1), offset=1).reshape(4, 3),  # misaligned
        np.ones((4, 3)).view(type("Sub", (np.ndarray,), {})),  # a subclass
        None,
    ],
)
def test_anything_else_takes_the_checked_path(points):
    assert _core.aabb_try(points, None, None) is None
    assert _core.kdop_try(points, 26, None, None) is None
    assert _core.sphere_try(points, "epos26", None, None) is None
    assert _core.obb_try(points, "dito26", None, None) is None


@pytest.mark.parametrize(
    "target, threads",
    [
        ("", None),
        ("no-such-target", None),
        ("scalar\x00", None),
        (b"scalar", None),
        ("\ud800", None),
        (None, 0),
        (None, -1),
        (None, True),
        (None, 2.0),
        (None, 2**31),
        (None, np.int64(2)),
    ],
)
def test_unusual_options_take_the_checked_path(target, threads):
    points = np.ones((4, 3))
    assert _core.aabb_try(points, target, threads) is None
    assert _core.kdop_try(points, 26, target, threads) is None


@pytest.mark.parametrize("k", [26.0, True, np.int64(26), 27, 0, -26, 2**70])
def test_unusual_k_takes_the_checked_path(k):
    assert _core.kdop_try(np.ones((4, 3)), k, None, None) is None


@pytest.mark.parametrize("method", ["epos26\x00", "EPOS26", "\ud800", b"epos26", None])
def test_unusual_methods_take_the_checked_path(method):
    assert _core.sphere_try(np.ones((4, 3)), method, None, None) is None
    assert _core.obb_try(np.ones((4, 3)), method, None, None) is None


def test_as_points_passes_plain_arrays_through(rng):
    from bvkit._points import as_points

    for name, points in _layouts(rng, np.float32).items():
        assert as_points(points) is points, name
    swapped = np.ones((4, 3), dtype=">f8")
    assert as_points(swapped).dtype == np.float64 and as_points(swapped).dtype.isnative


def test_checked_path_keeps_its_messages():
    points = np.ones((4, 3))
    with pytest.raises(ValueError, match="unknown target ''"):
        bvkit.aabb(points, target="")
    with pytest.raises(TypeError, match="threads must be a positive int or None, got True"):
        bvkit.kdop(points, threads=True)
    with pytest.raises(ValueError, match="threads must be a positive int or None, got 0"):
        bvkit.sphere(points, threads=0)
    with pytest.raises(ValueError, match="unknown method 'nope'"):
        bvkit.sphere(points, "nope")
    with pytest.raises(ValueError, match="unknown method 'nope'"):
        bvkit.obb(points, "nope")
    with pytest.raises(ValueError, match=r"k must be one of"):
        bvkit.kdop(points, 27)
    assert bvkit.aabb(points, threads=np.int64(2)).lo.tolist() == [1.0, 1.0, 1.0]
    assert bvkit.aabb(points, threads=2**40).hi.tolist() == [1.0, 1.0, 1.0]  # capped, as before


def test_fast_path_names_the_first_bad_row():
    points = np.zeros((5, 3))
    points[3, 1] = np.nan
    for call in (bvkit.aabb, bvkit.kdop, bvkit.sphere, bvkit.obb, lambda p: bvkit.kdop_extremes(p)):
        with pytest.raises(ValueError, match=r"points\[3\].*not finite"):
            call(points)
