"""The single-volume functions: aabb, kdop, kdop_extremes, sphere (docs in bvkit/__init__.py).

Each has two paths. The fast one serves the common call: a plain float32 or
float64 numpy array, nan_policy "raise", and the other arguments in their
usual form (None or a valid target name, None or a positive int of threads,
a built-in k, a method name). _core's *_try function recognises that call
and returns None for anything else, so that nothing is checked twice (the
library still rejects non-finite rows, naming the first). The checked path
(as_points, apply_nan_policy and the option checks) handles the rest, with
the messages the tests pin down. Both give the same bits; the costs are in
docs/python-call-cost.md.
"""

from __future__ import annotations

from . import _core
from ._options import RAISE, SPHERE_METHODS, normal_set, target_name, thread_count
from ._points import apply_nan_policy, as_points
from ._volumes import Aabb, Kdop, Sphere, aabb_from_core, kdop_from_core, sphere_from_core


def aabb(points, *, target=None, threads=None, nan_policy="raise") -> Aabb:
    """The axis-aligned bounding box of `points`.

    Exact: lo and hi are the coordinatewise min and max of the input values.
    Cost: one pass, O(n).
    """
    if nan_policy is RAISE:
        result = _core.aabb_try(points, target, threads)
        if result is not None:
            return aabb_from_core(result)
    array, _ = apply_nan_policy(as_points(points), nan_policy)
    return aabb_from_core(_core.aabb(array, target_name(target), thread_count(threads)))


def kdop(points, k=26, *, normals=None, target=None, threads=None, nan_policy="raise") -> Kdop:
    """The k-DOP of `points`: the tightest slabs along k/2 fixed directions.

    Args:
      k: 6, 14, 18, 26 or 98 (bvkit.KDOP_SIZES): the built-in sets (axes,
        corners, edges, then EPOS-98's directions).
      normals: instead of k, any (m, 3) directions (normalised; non-zero and
        finite); then k = 2m. k may then be left at its default or equal 2m.

    Guarantee: the result contains every point exactly with its stored unit
    normals. Projections are computed in the input precision and rounded
    outward by a proven error bound, so each bound is within a few ulps (of
    the input precision, relative to the points' spread) of the exact
    extreme. Cost: one pass, O(n k).
    """
    if nan_policy is RAISE and normals is None:
        result = _core.kdop_try(points, k, target, threads)
        if result is not None:
            return kdop_from_core(result)
    array, _ = apply_nan_policy(as_points(points), nan_policy)
    k_value, directions = normal_set(k, normals)
    return kdop_from_core(
        _core.kdop(array, k_value, directions, target_name(target), thread_count(threads))
    )


def kdop_extremes(points, k=26, *, normals=None, target=None, threads=None, nan_policy="raise"):
    """As kdop, also returning which points realise each bound.

    Returns:
      (Kdop, argmin, argmax): argmin[i] and argmax[i] (int64, shape (m,)) are
      the row indices of the points with the smallest and largest projection
      on normals[i]; ties go to the earliest row. Rows of the caller's
      array, also with nan_policy="omit".
    """
    if nan_policy is RAISE and normals is None:
        result = _core.kdop_extremes_try(points, k, target, threads)
        if result is not None:
            unit, lo, hi, argmin, argmax = result
            return kdop_from_core((unit, lo, hi)), argmin, argmax
    array, rows = apply_nan_policy(as_points(points), nan_policy)
    k_value, directions = normal_set(k, normals)
    unit, lo, hi, argmin, argmax = _core.kdop_extremes(
        array, k_value, directions, target_name(target), thread_count(threads)
    )
    if rows is not None:
        argmin, argmax = rows[argmin], rows[argmax]
    return kdop_from_core((unit, lo, hi)), argmin, argmax


def sphere(points, method="epos26", *, target=None, threads=None, nan_policy="raise") -> Sphere:
    """A bounding sphere of `points`.

    Methods (bvkit.SPHERE_METHODS):
      "ritter": Ritter's (Graphics Gems, 1990) two-pass sphere, O(n).
      "epos6", "epos14", "epos26", "epos98": Larsson's EPOS-k, O(n k); larger k
        is tighter and slower.
      "exact": the minimum enclosing sphere, expected O(n); the result's
        .support holds the indices of the 1 to 4 points that determine it.

    Guarantee: the radius is rounded outward so that every point lies in the
    ball exactly. The "exact" radius is the true minimum up to that rounding.
    """
    if nan_policy is RAISE:
        result = _core.sphere_try(points, method, target, threads)
        if result is not None:
            return sphere_from_core(result, method)
    array, rows = apply_nan_policy(as_points(points), nan_policy)
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    if method not in SPHERE_METHODS:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(SPHERE_METHODS)}")
    center, radius, support = _core.sphere(
        array, method, target_name(target), thread_count(threads)
    )
    if rows is not None and support is not None:
        support = rows[support]  # int64, as rows
        support.setflags(write=False)
    return sphere_from_core((center, radius, support), method)
