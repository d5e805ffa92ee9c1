"""Hypothesis: non-finite rows in hostile sets, every layout, target and thread count.

A NaN or +-inf written into random rows of a generated set (strategies.py)
must raise ValueError naming the first bad row (in the caller's row order),
from every function; nan_policy="omit" must give, bit for bit, the volume of
the finite rows, with extremal / support indices that are caller rows.
"""

from __future__ import annotations

import bvkit
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import CATEGORIES, FUZZ_SETTINGS, lay_out, layouts, point_sets

CALLS = {
    "aabb": lambda p, **kw: bvkit.aabb(p, **kw),
    "kdop98": lambda p, **kw: bvkit.kdop(p, k=98, **kw),
    "kdop14_extremes": lambda p, **kw: bvkit.kdop_extremes(p, k=14, **kw),
    "ritter": lambda p, **kw: bvkit.sphere(p, "ritter", **kw),
    "epos26": lambda p, **kw: bvkit.sphere(p, "epos26", **kw),
    "exact": lambda p, **kw: bvkit.sphere(p, "exact", **kw),
}


@st.composite
def poisoned(draw, category):
    points = draw(point_sets(category)).copy()
    n = len(points)
    rows = sorted(draw(st.sets(st.integers(0, n - 1), min_size=1, max_size=min(n, 4))))
    for row in rows:
        points[row, draw(st.integers(0, 2))] = draw(st.sampled_from([np.nan, np.inf, -np.inf]))
    return points, rows


@pytest.mark.parametrize("category", CATEGORIES)
def test_first_bad_row_is_named(category):
    @FUZZ_SETTINGS
    @given(
        case=poisoned(category),
        layout=layouts(),
        name=st.sampled_from(sorted(CALLS)),
        threads=st.sampled_from([1, 2, 4]),
    )
    def run(case, layout, name, threads):
        points, rows = case
        view = lay_out(points, layout)
        for target in bvkit.targets():
            with pytest.raises(ValueError, match=rf"points\[{rows[0]}\] is not finite"):
                CALLS[name](view, target=target, threads=threads)
        keep = np.setdiff1d(np.arange(len(points)), rows)
        if keep.size == 0:
            with pytest.raises(ValueError, match="no finite row"):
                CALLS[name](view, nan_policy="omit")
            return
        got = CALLS[name](view, nan_policy="omit", threads=threads)
        want = CALLS[name](np.ascontiguousarray(points[keep]), target="scalar", threads=1)
        if isinstance(got, tuple):
            np.testing.assert_array_equal(got[0].lo, want[0].lo)
            np.testing.assert_array_equal(got[0].hi, want[0].hi)
            np.testing.assert_array_equal(got[1], keep[want[1]])
            np.testing.assert_array_equal(got[2], keep[want[2]])
        elif isinstance(got, bvkit.Sphere):
            assert got.center.tobytes() == want.center.tobytes() and got.radius == want.radius
            if got.support is not None:
                np.testing.assert_array_equal(got.support, keep[want.support])
        else:
            assert got.lo.tobytes() == want.lo.tobytes() and got.hi.tobytes() == want.hi.tobytes()

    run()
