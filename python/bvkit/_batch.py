"""Batches: the volumes of many objects in one call (bvkit/batch.h).

A batch is one points array plus CSR-style ``offsets``: object i is
``points[offsets[i]:offsets[i+1]]`` or, with ``indices=``,
``points[indices[offsets[i]:offsets[i+1]]]`` (a BVH builder's nodes over one
vertex buffer, a frame's meshes packed together). One call validates the
input once and runs the objects in parallel on oneTBB (work stealing across
objects; objects above 64k points also split internally).

The rules for the arguments, in one place (the public functions refer here):

* points: as for bvkit.aabb (read in place whatever the strides).
* offsets: a 1-D integer array (any integer dtype, or a list of ints) of m + 1
  entries for m objects; converted to int64 (a copy only if it is not already
  C-contiguous native int64). It must be non-decreasing, start at or above 0
  and end at the number of points (at len(indices) when indices is given);
  the C++ library checks that and raises ValueError naming the bad entry.
* indices: None, or a 1-D integer array of positions into points. int64 and
  uint32 (native byte order, C-contiguous) are read in place; other integer
  dtypes are converted to int64. Out-of-range or negative entries raise
  ValueError (checked by the C++ library, which names the entry).
* A float or bool offsets or indices array raises TypeError; a wrong number of
  dimensions raises ValueError. Each message names the argument.
* As everywhere, points must not be empty; nor may indices be, unless there
  are no objects (m = 0): the library then reports "points is empty".

Results are named tuples (bvkit._batch_results: AabbBatch, KdopBatch,
SphereBatch, ObbBatch) of fresh, writable float64 numpy arrays (the library
writes into them directly): they unpack as ``lo, hi = ...`` and have names
(``.lo``, ``.hi``, ``.centers``, ``.radii``, ``.volumes``), row i for object i,
bit-identical to calling the single-object function on object i (for every
target and thread count). An empty object (offsets[i] == offsets[i+1]) gets the
empty volume: lo = +inf and hi = -inf in every column; center (0, 0, 0) and radius -1.

nan_policy: "raise" (default) raises ValueError naming the first row with a
NaN or infinite coordinate; "omit" drops such rows (from the object they
belong to, or the indices entries that point at them) first: object i is then
the volume of its finite rows, bit for bit what the single-object function
with nan_policy="omit" gives, and an object with no finite row is empty. That
costs one pass over the points and a compacted copy of the points (or of
indices and offsets) when any row is dropped; none when every row is finite.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._batch_results import AabbBatch, KdopBatch, SphereBatch
from ._options import SPHERE_METHODS, normal_set, target_name, thread_count
from ._points import NAN_POLICIES, as_points

__all__ = ["aabb_batch", "kdop_batch", "kdop_normals", "sphere_batch"]

_INT64_MAX = np.iinfo(np.int64).max


def _integer_array(values, name: str) -> np.ndarray:
    """np.asarray(values) as a 1-D integer array, or TypeError / ValueError naming `name`."""
    try:
        array = np.asarray(values)
    except (ValueError, TypeError) as error:  # ragged nested lists, odd objects
        raise ValueError(f"{name} must be a 1-D integer array ({error})") from None
    if array.ndim != 1:
        raise ValueError(f"{name} must be a 1-D integer array, got shape {array.shape}")
    if array.dtype.kind not in "iu":
        if array.size == 0 and array.dtype.kind == "f" and not isinstance(values, np.ndarray):
            array = array.astype(np.int64)  # [] is float64 to numpy
        else:
            raise TypeError(f"{name} must be an integer array, got dtype {array.dtype}")
    if array.dtype.kind == "u" and array.dtype.itemsize == 8 and array.size:
        top = int(array.max())
        if top > _INT64_MAX:
            position = int(np.argmax(array))
            raise ValueError(f"{name}[{position}] = {top} is out of range (larger than 2**63 - 1)")
    return array


def _offsets(offsets) -> np.ndarray:
    array = _integer_array(offsets, "offsets")
    if array.size == 0:
        raise ValueError("offsets must have m + 1 entries for m objects, got an empty array")
    return np.ascontiguousarray(array, dtype=np.int64)


def _indices(indices):
    if indices is None:
        return None
    array = _integer_array(indices, "indices")
    if array.dtype in (np.dtype(np.int64), np.dtype(np.uint32)) and array.flags.c_contiguous:
        return array  # read in place
    return np.ascontiguousarray(array, dtype=np.int64)


def _policy_name(nan_policy) -> str:
    if not isinstance(nan_policy, str) or nan_policy not in NAN_POLICIES:
        error = TypeError if not isinstance(nan_policy, str) else ValueError
        raise error(f"nan_policy must be 'raise' or 'omit', got {nan_policy!r}")
    return nan_policy


def _omit_rows(array: np.ndarray, offsets: np.ndarray, indices):
    """(points, offsets, indices) without the rows that have a non-finite coordinate.

    Without indices the points are compacted and each object's offsets shrink by
    its dropped rows; with indices the points stay and the entries pointing at
    dropped rows go. Offsets or indices the library would reject are passed on
    untouched so that its message names the bad entry.
    """
    keep = np.isfinite(array).all(axis=1)
    if keep.all():
        return array, offsets, indices
    length = array.shape[0] if indices is None else indices.shape[0]
    if (
        offsets[0] < 0
        or offsets[-1] != length
        or np.any(np.diff(offsets) < 0)
        or (indices is not None and indices.size and int(indices.max()) >= array.shape[0])
        or (
            indices is not None and indices.dtype.kind == "i" and indices.size and indices.min() < 0
        )
    ):
        return array, offsets, indices
    if not keep.any():
        raise ValueError(
            f"points has no finite row: all {array.shape[0]} rows have a NaN or infinite "
            "coordinate (nan_policy='omit' drops them)"
        )
    kept = keep if indices is None else keep[indices]
    before = np.concatenate([[0], np.cumsum(kept, dtype=np.int64)])
    new_offsets = np.ascontiguousarray(before[offsets], dtype=np.int64)
    if indices is None:
        return array[keep], new_offsets, None
    return array, new_offsets, np.ascontiguousarray(indices[kept], dtype=np.int64)


def _prepared(points, offsets, indices, nan_policy):
    """The (points, offsets, indices) arrays of a batch call, after nan_policy."""
    array = as_points(points)
    policy = _policy_name(nan_policy)
    offset_array, index_array = _offsets(offsets), _indices(indices)
    if policy == "omit":
        return _omit_rows(array, offset_array, index_array)
    return array, offset_array, index_array


def aabb_batch(points, offsets, *, indices=None, target=None, threads=None, nan_policy="raise"):
    """The axis-aligned boxes of m objects in one call.

    Args:
      points: an (n, 3) float32 or float64 array (any strides; read in place).
      offsets: (m + 1,) integers; object i is points[offsets[i]:offsets[i+1]],
        or points[indices[offsets[i]:offsets[i+1]]] with indices.
      indices: None or a 1-D integer array into points (int64 and uint32 are
        read in place); offsets then end at len(indices).
      target, threads: as for bvkit.aabb.
      nan_policy: "raise" or "omit" (see bvkit._batch).

    Returns:
      AabbBatch (lo, hi): float64 arrays of shape (m, 3); row i equals
      bvkit.aabb(object i).lo / .hi bit for bit (the exact min and max).
      Empty objects: lo = +inf, hi = -inf. Also .extents, .centers, .volumes.

    Cost: O(total points), parallel across objects on oneTBB. The rules for
    offsets and indices: see bvkit._batch.
    """
    array, offset_array, index_array = _prepared(points, offsets, indices, nan_policy)
    return AabbBatch(
        *_core.aabb_batch(
            array, offset_array, index_array, target_name(target), thread_count(threads)
        )
    )


def kdop_batch(
    points,
    offsets,
    k=26,
    *,
    normals=None,
    indices=None,
    target=None,
    threads=None,
    nan_policy="raise",
):
    """The k-DOPs of m objects in one call, all over the same directions.

    Args:
      points, offsets, indices, target, threads: as for aabb_batch.
      k, normals: as for bvkit.kdop (a built-in k, or any (d, 3) directions).

    Returns:
      KdopBatch (lo, hi): float64 arrays of shape (m, d), d = k / 2 (or len(normals)):
      signed distances along the unit normals bvkit.kdop_normals(k) (or
      bvkit.kdop_normals(normals=normals)). Row i equals bvkit.kdop(object i,
      ...).lo / .hi bit for bit, so it contains every point of object i exactly
      with those normals. Empty objects: lo = +inf, hi = -inf.

    Cost: O(total points x k), parallel across objects on oneTBB.
    """
    array, offset_array, index_array = _prepared(points, offsets, indices, nan_policy)
    k_value, directions = normal_set(k, normals)
    return KdopBatch(
        *_core.kdop_batch(
            array,
            offset_array,
            index_array,
            k_value,
            directions,
            target_name(target),
            thread_count(threads),
        )
    )


def sphere_batch(
    points,
    offsets,
    method="epos26",
    *,
    indices=None,
    target=None,
    threads=None,
    nan_policy="raise",
):
    """Bounding spheres of m objects in one call, all by the same method.

    Args:
      points, offsets, indices, target, threads: as for aabb_batch.
      method: as for bvkit.sphere ("ritter", "epos6", ..., "exact").

    Returns:
      SphereBatch (centers, radii): float64 arrays of shapes (m, 3) and (m,); row i equals
      bvkit.sphere(object i, method).center / .radius bit for bit (the radius
      is rounded outward so that every point lies in the ball exactly). The
      support points of "exact" are not returned. Empty objects: center
      (0, 0, 0), radius -1.

    Also .volumes (4/3 pi r^3, 0 for empty objects).

    Cost: O(total points) (expected, for "exact"), parallel across objects.
    """
    array, offset_array, index_array = _prepared(points, offsets, indices, nan_policy)
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    if method not in SPHERE_METHODS:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(SPHERE_METHODS)}")
    return SphereBatch(
        *_core.sphere_batch(
            array,
            offset_array,
            index_array,
            method,
            target_name(target),
            thread_count(threads),
        )
    )


def kdop_normals(k=26, *, normals=None) -> np.ndarray:
    """The unit normals of a k-DOP: a fresh (k / 2, 3) float64 array.

    For a built-in k (bvkit.KDOP_SIZES) these are the normals every bvkit.kdop
    result stores and the directions of kdop_batch's columns; with normals=,
    the library's normalisation of those directions. Cost O(k).
    """
    k_value, directions = normal_set(k, normals)
    return _core.kdop_normals(k_value, directions)
