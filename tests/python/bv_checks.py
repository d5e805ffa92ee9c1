"""Oracles for the bvkit tests: brute force in numpy, exact checks in Fraction.

Exact containment is decided in rational arithmetic (fractions.Fraction on the
float values, which converts them exactly). To keep that affordable on large
sets, a rigorous float64 filter first clears the (point, plane) pairs that are
inside by a margin far larger than the float64 evaluation error; every other
pair is checked exactly, plus a random sample of rows regardless.
"""

from __future__ import annotations

import os
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

# The built-in directions, written out from the design (axes, corners, edges,
# then EPOS-98's (0,1,2), (1,1,2) and (1,2,2) types), independently of the C++
# table, in the documented order.
AXES = [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
CORNERS = [(1, 1, 1), (1, 1, -1), (1, -1, 1), (1, -1, -1)]
EDGES = [(1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)]
TYPE_012 = [
    (0, 1, 2),
    (0, 2, 1),
    (1, 0, 2),
    (2, 0, 1),
    (1, 2, 0),
    (2, 1, 0),
    (0, 1, -2),
    (0, 2, -1),
    (1, 0, -2),
    (2, 0, -1),
    (1, -2, 0),
    (2, -1, 0),
]
TYPE_112 = [
    (1, 1, 2),
    (2, 1, 1),
    (1, 2, 1),
    (1, -1, 2),
    (1, 1, -2),
    (1, -1, -2),
    (2, -1, 1),
    (2, 1, -1),
    (2, -1, -1),
    (1, -2, 1),
    (1, 2, -1),
    (1, -2, -1),
]
TYPE_122 = [
    (2, 2, 1),
    (1, 2, 2),
    (2, 1, 2),
    (2, -2, 1),
    (2, 2, -1),
    (2, -2, -1),
    (1, -2, 2),
    (1, 2, -2),
    (1, -2, -2),
    (2, -1, 2),
    (2, 1, -2),
    (2, -1, -2),
]
INTEGER_NORMALS = {
    6: AXES,
    14: AXES + CORNERS,
    18: AXES + EDGES,
    26: AXES + CORNERS + EDGES,
    98: AXES + CORNERS + EDGES + TYPE_012 + TYPE_112 + TYPE_122,
}


def unit_normals(k: int) -> np.ndarray:
    """The fixed set for k, normalised in float64."""
    n = np.array(INTEGER_NORMALS[k], dtype=np.float64)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def fraction(x) -> Fraction:
    return Fraction(float(x))


def exact_dot(normal, point) -> Fraction:
    return sum(fraction(a) * fraction(b) for a, b in zip(normal, point))


def _sample_rows(n: int, sample: int, seed: int = 0) -> np.ndarray:
    if n <= sample:
        return np.arange(n)
    return np.random.default_rng(seed).choice(n, size=sample, replace=False)


def assert_kdop_contains_exactly(kdop, points, sample: int = 200) -> int:
    """Every point satisfies lo <= n . p <= hi in exact arithmetic, with the stored normals.

    Returns the number of (point, direction) pairs checked in Fraction.
    """
    p = np.asarray(points, dtype=np.float64)
    normals, lo, hi = kdop.normals, kdop.lo, kdop.hi
    projection = p @ normals.T
    # |float64 dot - exact dot| <= 3u * sum |n_c p_c| (any order, with or without FMA).
    margin = 1e-9 * (np.abs(p) @ np.abs(normals).T) + 1e-300
    undecided = ~((projection - lo >= margin) & (hi - projection >= margin))
    pairs = set(zip(*np.nonzero(undecided)))
    for row in _sample_rows(len(p), sample):
        pairs.update((row, j) for j in range(len(normals)))
    for row, j in sorted(pairs):
        d = exact_dot(normals[j], p[row])
        assert fraction(lo[j]) <= d <= fraction(hi[j]), (
            f"point {row} {p[row].tolist()} outside slab {j} (normal {normals[j].tolist()}): "
            f"lo={lo[j]!r} dot~{projection[row, j]!r} hi={hi[j]!r}"
        )
    return len(pairs)


def assert_kdop_tight(kdop, points, rel: float) -> None:
    """Each bound is within rel * (largest |coordinate|) of the float64 projection extreme."""
    p = np.asarray(points, dtype=np.float64)
    projection = p @ kdop.normals.T
    scale = max(float(np.abs(p).max()), 1e-300)
    slack_lo = projection.min(axis=0) - kdop.lo
    slack_hi = kdop.hi - projection.max(axis=0)
    assert np.all(slack_lo <= rel * scale), f"lo too loose by {slack_lo.max()!r} (scale {scale})"
    assert np.all(slack_hi <= rel * scale), f"hi too loose by {slack_hi.max()!r} (scale {scale})"
    # and not tighter than the extremes, beyond float64 evaluation error
    assert np.all(slack_lo >= -1e-12 * scale) and np.all(slack_hi >= -1e-12 * scale)


def assert_sphere_contains_exactly(sphere, points, sample: int = 200) -> int:
    """Every point has sum((p - c)^2) <= r^2 in exact arithmetic. Returns the rows checked so."""
    p = np.asarray(points, dtype=np.float64)
    c, r = sphere.center, sphere.radius
    assert r >= 0.0
    d = p - c
    d2 = (d * d).sum(axis=1)
    # d2's relative error is below 6u: a 1e-9 margin decides safely in float.
    undecided = set(np.nonzero(~(d2 <= (r * r) * (1.0 - 1e-9)))[0].tolist())
    undecided.update(_sample_rows(len(p), sample).tolist())
    cf = [fraction(x) for x in c]
    r2 = fraction(r) ** 2
    for row in sorted(undecided):
        exact = sum((fraction(a) - b) ** 2 for a, b in zip(p[row], cf))
        assert exact <= r2, (
            f"point {row} {p[row].tolist()} outside the sphere: "
            f"|p-c|^2 - r^2 = {float(exact - r2)!r}"
        )
    return len(undecided)


def assert_minimum_sphere(sphere, points, center_rounding: float = 0.0) -> None:
    """The optimality conditions: 1-4 support points on the sphere, the center in their hull.

    center_rounding: how far the returned center may lie from the true one
    because it was rounded to doubles elsewhere (a caller that moved the points
    to a local frame passes the spacing of the global center's coordinates:
    two points 0.8 apart at 1e7 have a center that no double holds within
    1e-9 of their spread). It widens each tolerance by what such a shift can
    change: distances and the hull residual by the shift, lambda by the shift
    over the support's diameter.
    """
    p = np.asarray(points, dtype=np.float64)
    support = sphere.support
    assert support is not None and support.dtype == np.int64
    assert 1 <= len(support) <= 4, support
    assert np.all((0 <= support) & (support < len(p)))
    s = p[support]
    r = sphere.radius
    scale = max(float(np.abs(p).max()), 1e-300)
    shift = (
        4 * center_rounding
    )  # |center error| <= sqrt(3)/2 spacing; the radius rounds up by as much
    distances = np.linalg.norm(s - sphere.center, axis=1)
    assert np.all(np.abs(distances - r) <= 1e-9 * scale + shift), (distances, r)
    # center = sum(lambda_i s_i), sum(lambda) = 1, lambda >= 0 (a convex combination)
    a = np.vstack([s.T, np.ones(len(s))])
    b = np.append(sphere.center, 1.0)
    lam, *_ = np.linalg.lstsq(a, b, rcond=None)
    assert np.allclose(a @ lam, b, atol=1e-9 * scale + 1e-12 + shift), (lam, s, sphere.center)
    diameter = max(float(np.linalg.norm(s[:, None] - s[None, :], axis=2).max()), 1e-300)
    lam_slack = 1e-7 + shift / diameter
    assert np.all(lam >= -lam_slack), f"center not in the hull of its support: lambda={lam}"


def assert_exact_radius_smallest(
    exact_radius: float, other_radius: float, points, label=""
) -> None:
    """exact <= other, up to the exact radius's documented accuracy.

    docs/guarantees.md: the exact radius is minimal to a relative 2^-40 (the
    core-set rounds' stopping rule) plus the rounding of its center to doubles
    (half an ulp of the coordinates per axis), and both radii are rounded up by
    an error bound. A heuristic that lands within those margins of the optimum
    can be the smaller one, so a strict comparison would test rounding, not
    minimality. Among the subnormals the error bounds' absolute terms (4 to 8
    times the smallest subnormal each, docs/guarantees.md) are the rounding.
    The fuzz sweeps found all three: near duplicates at 1.0, where the center's
    rounding doubles a 1.6e-16 radius; float32 points at FLT_MIN, where EPOS-6
    came out 3.6e-14 (relative) under the exact sphere; and two subnormal
    points, where Ritter came out one subnormal ulp under it.
    """
    p = np.asarray(points, dtype=np.float64)
    spread = float((p.max(axis=0) - p.min(axis=0)).max())
    magnitude = float(np.abs(p).max())
    rounding = 64 * np.finfo(np.float64).eps * max(other_radius, spread, magnitude)
    subnormal_floor = 32 * float(np.nextafter(0.0, 1.0))
    slack = max(rounding, 2.0**-40 * other_radius) + subnormal_floor
    assert exact_radius <= other_radius + slack, (label, exact_radius, other_radius)


def tight_tolerance(dtype) -> float:
    """How close k-DOP bounds must be to the float64 extremes (relative)."""
    return 1e-5 if np.dtype(dtype) == np.float32 else 1e-12


REPO = Path(__file__).resolve().parents[2]


def meshes_folder() -> Path:
    """$BVKIT_MESHES, default <repo>/../shared/meshes."""
    return Path(os.environ.get("BVKIT_MESHES", REPO.parent / "shared" / "meshes"))


def require_meshes() -> Path:
    """The mesh folder, or a skip (a failure when CI=true) if it is missing."""
    folder = meshes_folder()
    if not folder.is_dir() or not any(folder.glob("*.ply")):
        message = (
            f"shared meshes not found in {folder} (set BVKIT_MESHES to the folder of .ply files)"
        )
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(message)
        pytest.skip(message)
    return folder
