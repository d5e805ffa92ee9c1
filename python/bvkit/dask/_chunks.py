"""The tasks of bvkit.dask: one pass over one chunk, and the merge of their results.

Every function here is a plain module-level function of numpy arrays and
numbers returning a partial result of the C++ library (bvkit._core.*Partial:
opaque, picklable, merged exactly, associatively and commutatively), so the
tasks pickle for process and distributed schedulers and the merged result is
independent of the chunking and of the order in which the scheduler combines
them. `offset` is the chunk's first global row.
"""

from __future__ import annotations

import numpy as np

from .. import _core


def first_point(block) -> np.ndarray:
    """Row 0 of a non-empty chunk as float64 (3,): the k-DOP passes' local origin."""
    return np.asarray(block)[0].astype(np.float64)


def aabb_chunk(block, offset: int):
    return _core.AabbPartial.of(np.asarray(block), first=offset)


def kdop_chunk(block, offset: int, origin: np.ndarray, k: int, extremes: bool, wide: bool):
    return _core.KdopPartial.of(
        np.asarray(block), k=k, origin=origin, first=offset, extremes=extremes, wide=wide
    )


def growth_chunk(block, offset: int, center: np.ndarray, radius: float):
    return _core.SphereGrowthPartial.of(np.asarray(block), center, radius, first=offset)


def far_chunk(block, offset: int, center: np.ndarray, radius: float, keep: int):
    return _core.MinimumSphereSearch.scan_round(
        np.asarray(block), center, radius, keep, first=offset
    )


def merge(parts):
    """The merge of partials of one kind, into a new one (the inputs stay as they are)."""
    out = type(parts[0])()
    for p in parts:
        out.merge(p)
    return out
