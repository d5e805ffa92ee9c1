"""The tasks of bvkit.dask: one pass over one chunk, and exact merges of their results.

Every function here is a plain module-level function of numpy arrays and
numbers returning tuples of numpy arrays (or None for an empty chunk), so the
tasks pickle for process and distributed schedulers. The arithmetic is the C++
engine's own (bvkit._core.pass_*); the merges only take minima, maxima and
sums, and break ties on the global row index, so their result is independent
of the chunking and of the order in which the scheduler combines them.

Positions: `offset` is the chunk's first global row; every index returned is
global. Coordinates travel as float64 (float32 values widen exactly).
"""

from __future__ import annotations

import numpy as np

from . import _core

# Indices of the tuples below, named once.
KD_MIN, KD_MAX, KD_ARGMIN, KD_ARGMAX, KD_PMIN, KD_PMAX, KD_LO, KD_HI, KD_ORIGIN, KD_SCALE = range(
    10
)
FAR_COUNT, FAR_UPPER, FAR_IDS, FAR_DIST, FAR_PTS = range(5)


def as_block(block) -> np.ndarray:
    """A chunk as the (m, 3) float array the bindings read (no copy for numpy input)."""
    return np.asarray(block)


def check_finite(a: np.ndarray, offset: int) -> None:
    """Raise ValueError naming the first non-finite row (global index), as the library does."""
    bad = ~np.isfinite(a).all(axis=1)
    if bad.any():
        row = int(np.argmax(bad))
        x, y, z = (float(v) for v in a[row])
        raise ValueError(f"points[{offset + row}] is not finite: ({x:.17g}, {y:.17g}, {z:.17g})")


def first_point(block) -> np.ndarray:
    """Row 0 of a non-empty chunk as float64 (3,): the k-DOP passes' local origin."""
    return as_block(block)[0].astype(np.float64)


def aabb_chunk(block, offset: int):
    """(lo, hi) of one chunk, or None if empty."""
    a = as_block(block)
    if a.shape[0] == 0:
        return None
    lo, hi, maybe_nonfinite = _core.pass_aabb(a)
    if maybe_nonfinite:
        check_finite(a, offset)
    return lo, hi


def merge_aabb(parts):
    parts = [p for p in parts if p is not None]
    if not parts:
        return None
    return (np.min([p[0] for p in parts], axis=0), np.max([p[1] for p in parts], axis=0))


def kdop_chunk(block, offset: int, origin: np.ndarray, k: int, extremes: bool, wide: bool):
    """Raw k-DOP of one chunk relative to the whole set's origin, or None if empty.

    With extremes: global argmin / argmax per direction and those points' coordinates.
    """
    a = as_block(block)
    if a.shape[0] == 0:
        return None
    mn, mx, amin, amax, lo, hi, raw_origin, maybe_nonfinite, scale = _core.pass_kdop(
        a, k, origin, extremes, wide
    )
    if maybe_nonfinite:
        check_finite(a, offset)
    if extremes:
        pmin, pmax = a[amin].astype(np.float64), a[amax].astype(np.float64)
        amin, amax = amin + offset, amax + offset
    else:
        pmin = pmax = None
    return mn, mx, amin, amax, pmin, pmax, lo, hi, raw_origin, scale


def _pick(take, new, old):
    return np.where(take[:, None] if new.ndim == 2 else take, new, old)


def merge_kdop(parts):
    """Exact merge: per direction the smaller min (larger max), the lower global index on ties."""
    parts = [p for p in parts if p is not None]
    if not parts:
        return None
    acc = list(parts[0])
    for p in parts[1:]:
        extremes = acc[KD_ARGMIN] is not None
        take_min = p[KD_MIN] < acc[KD_MIN]
        take_max = p[KD_MAX] > acc[KD_MAX]
        if extremes:
            take_min |= (p[KD_MIN] == acc[KD_MIN]) & (p[KD_ARGMIN] < acc[KD_ARGMIN])
            take_max |= (p[KD_MAX] == acc[KD_MAX]) & (p[KD_ARGMAX] < acc[KD_ARGMAX])
            for i, take in (
                (KD_ARGMIN, take_min),
                (KD_PMIN, take_min),
                (KD_ARGMAX, take_max),
                (KD_PMAX, take_max),
            ):
                acc[i] = _pick(take, p[i], acc[i])
        acc[KD_MIN] = np.where(take_min, p[KD_MIN], acc[KD_MIN])
        acc[KD_MAX] = np.where(take_max, p[KD_MAX], acc[KD_MAX])
        acc[KD_LO] = np.minimum(acc[KD_LO], p[KD_LO])
        acc[KD_HI] = np.maximum(acc[KD_HI], p[KD_HI])
    return tuple(acc)


def growth_candidates(block, offset: int, center: np.ndarray, radius: float):
    """The chunk's points, in order, that the growth pass from the initial sphere must visit."""
    a = as_block(block)
    if a.shape[0] == 0:
        return None
    idx = _core.pass_growth_candidates(a, center, radius)
    return a[idx] if idx.size else None


def concat_rows(parts):
    """The candidates of consecutive chunks, in order (None when there are none)."""
    parts = [p for p in parts if p is not None]
    if not parts:
        return None
    return parts[0] if len(parts) == 1 else np.concatenate(parts)


def grow(center: np.ndarray, radius: float, candidates):
    """(center, radius) after the growth pass over the gathered candidates in order."""
    if candidates is None:
        return center, radius
    return _core.pass_growth(candidates, center, radius)


def far_chunk(block, offset: int, center: np.ndarray, r: float, tolerance: float, keep: int):
    """The exact solver's distance pass over one chunk, or None if empty."""
    a = as_block(block)
    if a.shape[0] == 0:
        return None
    count, upper, ids, dist = _core.pass_far_points(a, center, r, tolerance, keep)
    return int(count), float(upper), ids + offset, dist, a[ids].astype(np.float64)


def merge_far(parts, keep: int):
    """Counts add, upper distances take the max, the `keep` farthest survive (earlier on ties)."""
    parts = [p for p in parts if p is not None]
    if not parts:
        return None
    count = sum(p[FAR_COUNT] for p in parts)
    upper = max(p[FAR_UPPER] for p in parts)
    ids = np.concatenate([p[FAR_IDS] for p in parts])
    dist = np.concatenate([p[FAR_DIST] for p in parts])
    pts = np.concatenate([p[FAR_PTS] for p in parts]).reshape(-1, 3)
    order = np.lexsort((ids, -dist))[:keep]
    return count, upper, ids[order], dist[order], pts[order]
