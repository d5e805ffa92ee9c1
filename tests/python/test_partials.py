"""The partial results behind bvkit.dask (bvkit._core.*Partial): picklable,
merged in any order and grouping to the in-memory volume bit for bit, and
their byte readers refuse truncated, corrupted and foreign buffers with
ValueError."""

from __future__ import annotations

import pickle

import bvkit
import numpy as np
import pytest
from bvkit import _core


def _chunks(points, rng):
    cuts = np.sort(np.concatenate([[0, len(points)], rng.integers(0, len(points) + 1, size=5)]))
    return [(int(a), points[a:b]) for a, b in zip(cuts[:-1], cuts[1:])]


def _random_merge(parts, rng):
    """Merges via pickled copies, in a random order and grouping."""
    parts = [pickle.loads(pickle.dumps(p)) for p in parts]
    while len(parts) > 1:
        a = parts.pop(int(rng.integers(len(parts))))
        b = parts[int(rng.integers(len(parts)))]
        b.merge(a)
    return parts[0]


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_random_merges_equal_the_single_calls(dtype):
    rng = np.random.default_rng(4)
    points = (rng.normal(size=(3000, 3)) * (5, 1, 0.1)).astype(dtype)
    origin = points[0].astype(np.float64)
    for trial in range(4):
        chunks = _chunks(points, rng)
        box = _random_merge([_core.AabbPartial.of(c, first=o) for o, c in chunks], rng)
        lo, hi = box.finish()
        ref = bvkit.aabb(points)
        assert lo.tobytes() == ref.lo.tobytes() and hi.tobytes() == ref.hi.tobytes()
        for k in (6, 14, 26, 98):
            dop = _random_merge(
                [
                    _core.KdopPartial.of(c, k=k, origin=origin, first=o, extremes=True)
                    for o, c in chunks
                ],
                rng,
            )
            _, lo, hi, argmin, argmax = dop.finish_extremes()
            ref = bvkit.kdop_extremes(points, k)
            assert lo.tobytes() == ref[0].lo.tobytes() and hi.tobytes() == ref[0].hi.tobytes()
            assert np.array_equal(argmin, ref[1]) and np.array_equal(argmax, ref[2])
        kd = _random_merge(
            [
                _core.KdopPartial.of(c, k=26, origin=origin, first=o, extremes=True)
                for o, c in chunks
            ],
            rng,
        )
        center, radius = kd.epos_initial()
        grown = _random_merge(
            [_core.SphereGrowthPartial.of(c, center, radius, first=o) for o, c in chunks], rng
        )
        c, r = grown.finish()
        ref = bvkit.sphere(points, "epos26")
        assert c.tobytes() == ref.center.tobytes() and r == ref.radius
        search = _core.MinimumSphereSearch(kd)
        while not search.done:
            center, radius = search.round_sphere
            search.advance(
                _random_merge(
                    [
                        _core.MinimumSphereSearch.scan_round(
                            c, center, radius, search.keep, first=o
                        )
                        for o, c in chunks
                    ],
                    rng,
                )
            )
        c, r, support = search.result()
        ref = bvkit.sphere(points, "exact")
        assert c.tobytes() == ref.center.tobytes() and r == ref.radius, trial
        assert np.array_equal(support, ref.support)


def test_byte_readers_refuse_bad_buffers():
    rng = np.random.default_rng(1)
    points = rng.normal(size=(100, 3))
    dop = _core.KdopPartial.of(points, k=26, origin=points[0], extremes=True)
    data = dop.to_bytes()
    assert _core.KdopPartial.from_bytes(data) == dop
    with pytest.raises(ValueError, match="truncated"):
        _core.KdopPartial.from_bytes(data[:-1])
    bad = bytearray(data)
    bad[-3] ^= 1
    with pytest.raises(ValueError, match="corrupted"):
        _core.KdopPartial.from_bytes(bytes(bad))
    with pytest.raises(ValueError, match="another kind"):
        _core.AabbPartial.from_bytes(data)
    with pytest.raises(ValueError, match="not a bvkit partial"):
        _core.KdopPartial.from_bytes(b"hello")
    with pytest.raises(ValueError, match="normal sets differ"):
        _core.KdopPartial.of(points, k=14, origin=points[0], extremes=True).merge(dop)


def test_non_finite_rows_are_named_globally():
    points = np.zeros((10, 3))
    points[4, 2] = np.inf
    with pytest.raises(ValueError, match=r"points\[504\] is not finite"):
        _core.AabbPartial.of(points, first=500)
    with pytest.raises(ValueError, match=r"points\[504\] is not finite"):
        _core.KdopPartial.of(points, k=26, origin=np.zeros(3), first=500)
