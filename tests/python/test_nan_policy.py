"""nan_policy on aabb, kdop, kdop_extremes and sphere.

"raise" (the default): ValueError naming the first row with a NaN or infinite
coordinate. "omit": those rows are dropped first; the volume is, bit for bit,
the one of the finite rows, and every returned index (k-DOP extremes, exact
sphere support) is a row of the caller's array.
"""

from __future__ import annotations

import bvkit
import numpy as np
import pytest
from bv_checks import assert_kdop_contains_exactly, assert_sphere_contains_exactly

BAD_VALUES = [np.nan, np.inf, -np.inf]


def _with_bad_rows(rng, dtype, rows, value, n=300):
    points = (rng.normal(size=(n, 3)) * 5 + 2).astype(dtype)
    for row, col in rows:
        points[row, col] = value
    return points


CALLS = {
    "aabb": lambda p, **kw: bvkit.aabb(p, **kw),
    "kdop": lambda p, **kw: bvkit.kdop(p, k=26, **kw),
    "kdop_extremes": lambda p, **kw: bvkit.kdop_extremes(p, k=14, **kw),
    "sphere_epos26": lambda p, **kw: bvkit.sphere(p, "epos26", **kw),
    "sphere_exact": lambda p, **kw: bvkit.sphere(p, "exact", **kw),
    "sphere_ritter": lambda p, **kw: bvkit.sphere(p, "ritter", **kw),
}


@pytest.mark.parametrize("name", list(CALLS))
@pytest.mark.parametrize("value", BAD_VALUES, ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize("policy", [None, "raise"])
def test_raise_names_the_first_bad_row(rng, dtype, name, value, policy):
    points = _with_bad_rows(rng, dtype, [(211, 2), (37, 1)], value)
    kwargs = {} if policy is None else {"nan_policy": policy}
    with pytest.raises(ValueError, match=r"points\[37\] is not finite"):
        CALLS[name](points, **kwargs)


def _same(a, b):
    if isinstance(a, tuple):
        return all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.tobytes() == b.tobytes()
    if isinstance(a, bvkit.Aabb):
        return _same(a.lo, b.lo) and _same(a.hi, b.hi)
    if isinstance(a, bvkit.Kdop):
        return _same(a.lo, b.lo) and _same(a.hi, b.hi) and _same(a.normals, b.normals)
    return _same(a.center, b.center) and a.radius == b.radius


@pytest.mark.parametrize("name", list(CALLS))
@pytest.mark.parametrize("value", BAD_VALUES, ids=["nan", "inf", "-inf"])
def test_omit_equals_the_finite_rows(rng, dtype, name, value):
    bad = [(0, 0), (5, 1), (6, 2), (150, 0), (299, 1)]
    points = _with_bad_rows(rng, dtype, bad, value)
    keep = np.setdiff1d(np.arange(len(points)), [r for r, _ in bad])
    got = CALLS[name](points, nan_policy="omit")
    want = CALLS[name](points[keep])
    if name == "kdop_extremes":
        kdop, argmin, argmax = got
        want_kdop, want_min, want_max = want
        assert _same(kdop, want_kdop)
        # indices are rows of the caller's array: the same points as the
        # compacted call's indices, mapped back through `keep`
        np.testing.assert_array_equal(argmin, keep[want_min])
        np.testing.assert_array_equal(argmax, keep[want_max])
        assert np.isfinite(points[argmin]).all() and np.isfinite(points[argmax]).all()
        assert_kdop_contains_exactly(kdop, points[keep])
        return
    assert _same(got, want)
    if isinstance(got, bvkit.Sphere):
        assert_sphere_contains_exactly(got, points[keep])
        if got.support is not None:
            np.testing.assert_array_equal(got.support, keep[want.support])
            assert np.isfinite(points[got.support]).all()
            # the support points lie on the sphere (as rows of the caller's array)
            d = np.linalg.norm(points[got.support].astype(np.float64) - got.center, axis=1)
            np.testing.assert_allclose(d, got.radius, rtol=1e-6)


@pytest.mark.parametrize("name", list(CALLS))
def test_omit_without_bad_rows_is_the_default(rng, dtype, name):
    points = _with_bad_rows(rng, dtype, [], 0.0)
    assert _same(CALLS[name](points, nan_policy="omit"), CALLS[name](points))


def test_omit_strided_and_reversed_views(rng):
    buffer = rng.normal(size=(400, 8)).astype(np.float32)
    buffer[17, 1] = np.nan
    buffer[2, 5] = np.nan  # outside the view's columns: not a bad row
    view = buffer[::-1, :3]
    kdop, argmin, argmax = bvkit.kdop_extremes(view, k=26, nan_policy="omit")
    bad_row = 400 - 1 - 17
    keep = np.array([r for r in range(400) if r != bad_row])
    want = bvkit.kdop_extremes(np.ascontiguousarray(view[keep]), k=26)
    assert _same(kdop, want[0])
    np.testing.assert_array_equal(argmin, keep[want[1]])
    assert bad_row not in set(argmin.tolist()) | set(argmax.tolist())


@pytest.mark.parametrize("name", list(CALLS))
def test_omit_with_no_finite_row_raises(name):
    points = np.full((4, 3), np.nan)
    points[1] = [1.0, np.inf, 2.0]
    with pytest.raises(ValueError, match="no finite row"):
        CALLS[name](points, nan_policy="omit")


@pytest.mark.parametrize("name", list(CALLS))
def test_bad_policy(name):
    points = np.zeros((3, 3))
    with pytest.raises(ValueError, match="nan_policy"):
        CALLS[name](points, nan_policy="ignore")
    with pytest.raises(TypeError, match="nan_policy"):
        CALLS[name](points, nan_policy=None)


# --- the batch functions ------------------------------------------------------

BATCHES = {
    "aabb": (
        lambda p, o, **kw: bvkit.aabb_batch(p, o, **kw),
        lambda p: (bvkit.aabb(p, nan_policy="omit").lo, bvkit.aabb(p, nan_policy="omit").hi),
    ),
    "kdop14": (
        lambda p, o, **kw: bvkit.kdop_batch(p, o, k=14, **kw),
        lambda p: (
            bvkit.kdop(p, 14, nan_policy="omit").lo,
            bvkit.kdop(p, 14, nan_policy="omit").hi,
        ),
    ),
    "exact": (
        lambda p, o, **kw: bvkit.sphere_batch(p, o, "exact", **kw),
        lambda p: (
            bvkit.sphere(p, "exact", nan_policy="omit").center,
            bvkit.sphere(p, "exact", nan_policy="omit").radius,
        ),
    ),
    "obb": (
        lambda p, o, **kw: bvkit.obb_batch(p, o, **kw),
        lambda p: (
            bvkit.obb(p, nan_policy="omit").center,
            bvkit.obb(p, nan_policy="omit").axes,
            bvkit.obb(p, nan_policy="omit").half_extents,
        ),
    ),
}


def _rows_of(result, i):
    return tuple(np.asarray(field)[i] for field in result)


@pytest.mark.parametrize("name", list(BATCHES))
@pytest.mark.parametrize("use_indices", [False, True], ids=["ranges", "indices"])
def test_batch_omit_equals_single_omit(rng, dtype, name, use_indices):
    """Object i under "omit" is, bit for bit, the single call with "omit" on its rows;
    an object whose rows are all bad is empty; the caller's arrays are unchanged."""
    points = _with_bad_rows(rng, dtype, [(3, 0), (7, 2), (150, 1), (151, 0), (152, 2)], np.nan)
    points[200, 1] = np.inf
    offsets = np.array([0, 100, 150, 153, 300])  # object 2 (rows 150..152) is all bad
    batch, single = BATCHES[name]
    if use_indices:
        indices = rng.permutation(300)
        objects = [points[indices[a:b]] for a, b in zip(offsets[:-1], offsets[1:])]
        kept = indices.copy()
        result = batch(points, offsets, indices=indices, nan_policy="omit")
        assert np.array_equal(indices, kept)
    else:
        objects = [points[a:b] for a, b in zip(offsets[:-1], offsets[1:])]
        before = points.copy()
        result = batch(points, offsets, nan_policy="omit")
        assert np.array_equal(points, before, equal_nan=True)
    for i, rows in enumerate(objects):
        got = _rows_of(result, i)
        if np.isfinite(rows).all(axis=1).any():
            for a, b in zip(got, single(rows)):
                assert np.array_equal(a, b), (name, i)
        elif name in ("aabb", "kdop14"):  # the empty volume (bvkit._batch)
            assert np.all(got[0] == np.inf) and np.all(got[1] == -np.inf)
        elif name == "exact":
            assert got[1] == -1.0
        else:
            assert np.all(got[2] == -1.0)
    with pytest.raises(
        ValueError, match=r"points\[3\] is not finite" if not use_indices else "not finite"
    ):
        batch(
            points, offsets, **({"indices": indices} if use_indices else {})
        )  # "raise": the default


@pytest.mark.parametrize("name", list(BATCHES))
def test_batch_omit_all_finite_is_the_plain_call(rng, name):
    points = rng.normal(size=(500, 3))
    offsets = [0, 250, 500]
    batch, _ = BATCHES[name]
    for a, b in zip(batch(points, offsets, nan_policy="omit"), batch(points, offsets)):
        assert np.array_equal(a, b)


def test_batch_nan_policy_errors(rng):
    points = rng.normal(size=(10, 3))
    with pytest.raises(ValueError, match="nan_policy must be 'raise' or 'omit'"):
        bvkit.aabb_batch(points, [0, 10], nan_policy="drop")
    with pytest.raises(TypeError, match="nan_policy"):
        bvkit.sphere_batch(points, [0, 10], nan_policy=None)
    points[:, 0] = np.nan
    with pytest.raises(ValueError, match="no finite row"):
        bvkit.kdop_batch(points, [0, 10], nan_policy="omit")
    # Bad offsets still get the library's message, also under "omit".
    points[0, 0] = 1.0
    with pytest.raises(ValueError, match="offsets"):
        bvkit.aabb_batch(points, [0, 11], nan_policy="omit")
