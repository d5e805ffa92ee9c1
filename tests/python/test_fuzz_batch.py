"""Hypothesis over hostile and degenerate sets, cut into batches of objects.

Each generated set (strategies.CATEGORIES, float32 or float64, in one of
strategies.LAYOUTS: strided, reversed, misaligned, read-only, transposed...)
is cut at random points into objects (some empty), optionally through a
shuffled index list; then aabb_batch, kdop_batch (a drawn k) and sphere_batch
(a drawn method) run on a drawn target and thread count. Every row must equal,
bit for bit, the single-object call on a contiguous copy of that object on the
scalar target, and contain the object exactly (strategies' Fraction checks).
The number of examples per category is written to build/fuzz_counts/batch.json.
"""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import bvkit
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import (
    CATEGORIES,
    FUZZ_SETTINGS,
    aabb_outside,
    kdop_outside,
    lay_out,
    layouts,
    point_sets,
    sphere_outside,
)

COUNTS: Counter = Counter()
REPORT = Path(__file__).resolve().parents[2] / "build" / "fuzz_counts" / "batch.json"


@st.composite
def cuts(draw, n):
    """Offsets of a batch over n rows: sorted cut points, repeats (empty objects) allowed."""
    inner = draw(st.lists(st.integers(min_value=0, max_value=n), max_size=6))
    return np.array([0, *sorted(inner), n], dtype=np.int64)


def _check_rows(points, offsets, indices, k, method, target, threads):
    source = points if indices is None else points[indices]
    kw = {"indices": indices, "target": target, "threads": threads}
    lo, hi = bvkit.aabb_batch(points, offsets, **kw)
    klo, khi = bvkit.kdop_batch(points, offsets, k, **kw)
    centers, radii = bvkit.sphere_batch(points, offsets, method, **kw)
    for i in range(len(offsets) - 1):
        obj = np.ascontiguousarray(source[offsets[i] : offsets[i + 1]])
        where = f"object {i} ({len(obj)} points), {target}/{threads} threads"
        if len(obj) == 0:
            assert np.all(lo[i] == np.inf) and np.all(hi[i] == -np.inf), where
            assert radii[i] == -1.0, where
            continue
        box = bvkit.aabb(obj, target="scalar", threads=1)
        assert lo[i].tobytes() + hi[i].tobytes() == box.lo.tobytes() + box.hi.tobytes(), (
            f"aabb row, {where}"
        )
        assert not aabb_outside(lo[i], hi[i], obj), f"aabb row leaves points out, {where}"
        dop = bvkit.kdop(obj, k, target="scalar", threads=1)
        assert klo[i].tobytes() + khi[i].tobytes() == dop.lo.tobytes() + dop.hi.tobytes(), (
            f"kdop{k} row, {where}"
        )
        assert not kdop_outside(dop.normals, klo[i], khi[i], obj), (
            f"kdop{k} row leaves points out, {where}"
        )
        ball = bvkit.sphere(obj, method, target="scalar", threads=1)
        assert centers[i].tobytes() == ball.center.tobytes() and radii[i] == ball.radius, (
            f"{method} row, {where}"
        )
        assert not sphere_outside(centers[i], radii[i], obj), (
            f"{method} row leaves points out, {where}"
        )


@pytest.mark.parametrize("category", CATEGORIES)
def test_hostile_batches(category):
    @FUZZ_SETTINGS
    @given(
        points=point_sets(category),
        layout=layouts(),
        data=st.data(),
        k=st.sampled_from(bvkit.KDOP_SIZES),
        method=st.sampled_from(bvkit.SPHERE_METHODS),
        target=st.sampled_from(bvkit.targets()),
        threads=st.sampled_from([1, 2, 4]),
        indexed=st.booleans(),
    )
    def run(points, layout, data, k, method, target, threads, indexed):
        view = lay_out(points, layout)
        indices = None
        rows = len(points)
        if indexed:
            seed = data.draw(st.integers(min_value=0, max_value=2**32 - 1))
            indices = np.random.default_rng(seed).permutation(len(points)).astype(np.int64)
        offsets = data.draw(cuts(rows))
        _check_rows(view, offsets, indices, k, method, target, threads)
        COUNTS[category] += 1

    run()
    assert COUNTS[category] > 0


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize("layout", ["vertex_buffer", "reversed", "transposed", "misaligned"])
def test_non_finite_row_in_a_batch_is_named(bad, layout):
    points = np.arange(60, dtype=np.float64).reshape(20, 3)
    points[13, 1] = bad
    view = lay_out(points, layout)
    offsets = np.array([0, 5, 12, 20])
    for call in (
        lambda: bvkit.aabb_batch(view, offsets),
        lambda: bvkit.kdop_batch(view, offsets, 26),
        lambda: bvkit.sphere_batch(view, offsets, "epos26"),
    ):
        with pytest.raises(ValueError, match=r"points\[13\] is not finite"):
            call()


def test_zz_report_counts():
    """Writes the examples run per category (the tests above ran first, in file order)."""
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    REPORT.write_text(json.dumps(dict(sorted(COUNTS.items())), indent=1))
    print("batch examples per category:", dict(sorted(COUNTS.items())))
