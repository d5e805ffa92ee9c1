"""Hypothesis over hostile and degenerate sets: every algorithm, target, thread count, layout.

For each generated set (strategies.CATEGORIES, float32 or float64, in one of
strategies.LAYOUTS) and each algorithm (AABB, every built-in k-DOP, a custom
k-DOP, k-DOP extremes, every sphere method):
  * the scalar target on one thread is the reference; every target in
    bvkit.targets() at 1, 2 and 4 threads, on the laid-out view, returns the
    same bits (and the same extremal / support indices);
  * the reference contains every point exactly (strategies' Fraction checks);
  * the exact sphere is no larger than any other sphere (beyond rounding) and
    its support points are rows of the input.
The number of examples run per category is written to
build/fuzz_counts/<module>.json and printed with -s.
"""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from types import SimpleNamespace

import bvkit
import numpy as np
import pytest
from bv_checks import assert_exact_radius_smallest, assert_minimum_sphere
from hypothesis import given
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

THREADS = (1, 2, 4)
CUSTOM_NORMALS = np.array([[1, 2, 3], [0.3, -1, 0], [0, 0, -5], [1e-3, 1, 1], [-2, 1, 0.5]])
COUNTS: Counter = Counter()
REPORT = Path(__file__).resolve().parents[2] / "build" / "fuzz_counts" / "containment.json"


def _algorithms():
    calls = {"aabb": lambda p, **kw: bvkit.aabb(p, **kw)}
    for k in bvkit.KDOP_SIZES:
        calls[f"kdop{k}"] = lambda p, k=k, **kw: bvkit.kdop(p, k=k, **kw)
    calls["kdop_custom"] = lambda p, **kw: bvkit.kdop(p, normals=CUSTOM_NORMALS, **kw)
    calls["kdop26_extremes"] = lambda p, **kw: bvkit.kdop_extremes(p, k=26, **kw)
    for method in bvkit.SPHERE_METHODS:
        calls[f"sphere_{method}"] = lambda p, m=method, **kw: bvkit.sphere(p, m, **kw)
    return calls


ALGORITHMS = _algorithms()


def _bits(result):
    """Everything a result holds, as bytes (bit identity, -0 != +0, NaN == NaN)."""
    if isinstance(result, tuple):
        return b"|".join(_bits(r) for r in result)
    if isinstance(result, np.ndarray):
        return result.tobytes()
    if isinstance(result, bvkit.Aabb):
        return result.lo.tobytes() + result.hi.tobytes()
    if isinstance(result, bvkit.Kdop):
        return result.normals.tobytes() + result.lo.tobytes() + result.hi.tobytes()
    support = b"" if result.support is None else result.support.tobytes()
    return result.center.tobytes() + np.float64(result.radius).tobytes() + support


def _check_contains(name, result, points):
    if isinstance(result, tuple):
        kdop, argmin, argmax = result
        assert np.all(
            (0 <= argmin) & (argmin < len(points)) & (0 <= argmax) & (argmax < len(points))
        )
        result = kdop
    if isinstance(result, bvkit.Aabb):
        bad = aabb_outside(result.lo, result.hi, points)
    elif isinstance(result, bvkit.Kdop):
        bad = kdop_outside(result.normals, result.lo, result.hi, points)
    else:
        bad = sphere_outside(result.center, result.radius, points)
    assert not bad, f"{name}: points outside (row, slab): {bad[:5]} of {len(points)}"


def _run_case(category, points, layout):
    view = lay_out(points, layout)
    spheres = {}
    for name, call in ALGORITHMS.items():
        reference = call(points, target="scalar", threads=1)
        _check_contains(name, reference, points)
        want = _bits(reference)
        for target in bvkit.targets():
            for threads in THREADS:
                got = _bits(call(view, target=target, threads=threads))
                assert got == want, (
                    f"{name}: {target}/{threads} threads/{layout} differs from scalar"
                )
        if name.startswith("sphere_"):
            spheres[name] = reference
    exact = spheres["sphere_exact"]
    assert exact.support is not None and np.all(
        (0 <= exact.support) & (exact.support < len(points))
    )
    for name, other in spheres.items():
        assert_exact_radius_smallest(exact.radius, other.radius, points, name)
    # The optimality oracle (bv_checks: float64 norms and a least-squares hull
    # test with tolerances) is only meaningful at moderate scales: its norms
    # overflow or underflow, and its lstsq loses all digits across 1e30 ranges.
    magnitudes = np.abs(points[points != 0]).astype(np.float64)
    moderate = magnitudes.size == 0 or (magnitudes.min() > 1e-100 and magnitudes.max() < 1e100)
    # near_duplicates: a set 1 ulp wide has no representable center, so its
    # support points are not all on the sphere (degenerate_test.cc bounds r <= 2R there).
    if moderate and category not in (
        "huge",
        "tiny",
        "mix",
        "mixed_scales",
        "n1_n2",
        "near_duplicates",
    ):
        # in a local frame: lstsq on coordinates 1e7 from the origin loses the digits it needs
        origin = points[0].astype(np.float64)
        local = SimpleNamespace(
            center=exact.center - origin, radius=exact.radius, support=exact.support
        )
        # the center was rounded at the points' global scale, not the local one
        center_rounding = float(np.spacing(np.abs(exact.center)).max())
        assert_minimum_sphere(local, points.astype(np.float64) - origin, center_rounding)
    COUNTS[category] += 1


@pytest.mark.parametrize("category", CATEGORIES)
def test_hostile_sets(category):
    @FUZZ_SETTINGS
    @given(points=point_sets(category), layout=layouts())
    def run(points, layout):
        _run_case(category, points, layout)

    run()
    assert COUNTS[category] > 0


def test_zz_report_counts():
    """Writes the examples run per category (the tests above ran first, in file order)."""
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    REPORT.write_text(json.dumps(dict(sorted(COUNTS.items())), indent=1))
    print("examples per category:", dict(sorted(COUNTS.items())))
