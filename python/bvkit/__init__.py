"""bvkit: fast, tight, guaranteed bounding volumes of 3D point sets.

    >>> import numpy as np, bvkit
    >>> points = np.random.default_rng(0).normal(size=(10_000, 3)).astype(np.float32)
    >>> box = bvkit.aabb(points)                  # exact min / max
    >>> dop = bvkit.kdop(points, k=26)            # 13 slabs
    >>> ball = bvkit.sphere(points, "exact")      # the minimum enclosing sphere
    >>> offsets = np.array([0, 4000, 4000, 10_000])  # 3 objects (the second empty)
    >>> lo, hi = bvkit.kdop_batch(points, offsets, k=26)  # (3, 13) each

Batches (aabb_batch, kdop_batch, sphere_batch) compute the volumes of many
objects in one call: object i is points[offsets[i]:offsets[i+1]] (or, with
indices=, points[indices[offsets[i]:offsets[i+1]]]); the results are arrays
with row i for object i, bit-identical to the single-object functions, and
the objects run in parallel. The rules are in bvkit._batch's docstring.

Guarantee: every volume contains every input point exactly, as real numbers
computed from the stored values (bounds that need arithmetic are rounded
outward by a proven error bound), and results are the same for every target
and thread count.

Points: an (n, 3) float32 or float64 array with any strides (read in place, no
copy: ``vertex_buffer[:, :3]`` works), a trimesh.Trimesh or trimesh.PointCloud
(its vertices), or a list of rows. Integer arrays are converted to float64
(exact up to 2**53); bool, complex, object and string dtypes raise TypeError.
Empty input, a wrong shape, and NaN or infinite coordinates (the message names
the row) raise ValueError.

Options shared by every function:
  target: None (the best SIMD target this CPU supports) or a name from
    bvkit.targets(); "scalar" is the plain reference.
  threads: None (automatic) or a positive int, the most threads to use.
  nan_policy (aabb, kdop, kdop_extremes, sphere): "raise" (default) raises
    ValueError naming the first row with a NaN or infinite coordinate;
    "omit" drops such rows first (one extra pass, and a copy of the finite
    rows when any is dropped); returned indices still refer to the
    caller's rows.
The GIL is released while the C++ library runs.
"""

from __future__ import annotations

import functools
import numbers

import numpy as np

from . import _core
from ._points import apply_nan_policy, as_normals, as_points
from ._volumes import Aabb, Kdop, Sphere

__version__: str = _core.__version__

__all__ = [
    "Aabb",
    "Kdop",
    "Sphere",
    "Obb",
    "aabb",
    "kdop",
    "kdop_extremes",
    "sphere",
    "aabb_batch",
    "kdop_batch",
    "sphere_batch",
    "obb",
    "obb_batch",
    "OBB_METHODS",
    "kdop_normals",
    "targets",
    "KDOP_SIZES",
    "SPHERE_METHODS",
    "Bvh",
    "bvh",
    "BVH_VOLUMES",
    "__version__",
]

#: The k of the built-in normal sets.
KDOP_SIZES: tuple = tuple(_core.fixed_kdop_sizes())
#: The names accepted by sphere(method=...).
SPHERE_METHODS: tuple = tuple(_core.sphere_methods())

_INT_MAX = 2**31 - 1


@functools.lru_cache(maxsize=None)
def _available_targets() -> tuple:
    return tuple(_core.targets())


def targets() -> list:
    """Names usable as target= on this machine: "scalar" first, the best last."""
    return list(_available_targets())


def _target_name(target) -> str:
    if target is None:
        return ""
    if not isinstance(target, str):
        raise TypeError(f"target must be a str or None, got {type(target).__name__}")
    available = _available_targets()
    if target not in available:
        raise ValueError(
            f"unknown target {target!r}; available on this machine: {', '.join(available)}"
        )
    return target


def _thread_count(threads) -> int:
    if threads is None:
        return 0
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral):
        raise TypeError(f"threads must be a positive int or None, got {threads!r}")
    if threads <= 0:
        raise ValueError(f"threads must be a positive int or None, got {threads}")
    return min(int(threads), _INT_MAX)


def _normal_set(k, normals):
    """(k for the C++ call, normals array or None), validated."""
    # The common call first, without the numbers.Integral (ABC) check.
    if normals is None and type(k) is int and k in KDOP_SIZES:
        return k, None
    if isinstance(k, bool) or not isinstance(k, numbers.Integral):
        raise TypeError(f"k must be an int, got {k!r}")
    if normals is None:
        if k not in KDOP_SIZES:
            raise ValueError(
                f"k must be one of {', '.join(map(str, KDOP_SIZES))} (got {k}); "
                "for other directions pass normals="
            )
        return int(k), None
    directions = as_normals(normals)
    m = directions.shape[0]
    if k not in (26, 2 * m):  # 26 is the default: left alone, k follows the normals
        raise ValueError(f"k={k} contradicts normals: {m} directions make k = {2 * m}")
    return 2 * m, directions


def aabb(points, *, target=None, threads=None, nan_policy="raise") -> Aabb:
    """The axis-aligned bounding box of `points`.

    Exact: lo and hi are the coordinatewise min and max of the input values.
    Cost: one pass, O(n).
    """
    array, _ = apply_nan_policy(as_points(points), nan_policy)
    lo, hi = _core.aabb(array, _target_name(target), _thread_count(threads))
    return Aabb._from_core(lo, hi)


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
    array, _ = apply_nan_policy(as_points(points), nan_policy)
    k_value, directions = _normal_set(k, normals)
    unit, lo, hi = _core.kdop(
        array, k_value, directions, _target_name(target), _thread_count(threads)
    )
    return Kdop._from_core(unit, lo, hi)


def kdop_extremes(points, k=26, *, normals=None, target=None, threads=None, nan_policy="raise"):
    """As kdop, also returning which points realise each bound.

    Returns:
      (Kdop, argmin, argmax): argmin[i] and argmax[i] (int64, shape (m,)) are
      the row indices of the points with the smallest and largest projection
      on normals[i]; ties go to the earliest row. Rows of the caller's
      array, also with nan_policy="omit".
    """
    array, rows = apply_nan_policy(as_points(points), nan_policy)
    k_value, directions = _normal_set(k, normals)
    unit, lo, hi, argmin, argmax = _core.kdop_extremes(
        array, k_value, directions, _target_name(target), _thread_count(threads)
    )
    if rows is not None:
        argmin, argmax = rows[argmin], rows[argmax]
    return Kdop._from_core(unit, lo, hi), argmin, argmax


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
    array, rows = apply_nan_policy(as_points(points), nan_policy)
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    if method not in SPHERE_METHODS:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(SPHERE_METHODS)}")
    center, radius, support = _core.sphere(
        array, method, _target_name(target), _thread_count(threads)
    )
    if rows is not None and support is not None:
        support = rows[np.asarray(support, dtype=np.int64)]
    return Sphere._from_core(center, radius, method, support)


# The batch functions use the helpers above (_target_name, _thread_count,
# _normal_set, SPHERE_METHODS), so they are imported once those exist.
from ._batch import aabb_batch, kdop_batch, kdop_normals, sphere_batch
from ._obb import OBB_METHODS, Obb, obb, obb_batch  # noqa: E402 (uses the helpers above)
from ._bvh import BVH_VOLUMES, Bvh, bvh  # noqa: E402 (uses the helpers above)
