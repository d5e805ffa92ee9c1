"""Bounding volumes of point clouds too large for one machine, on Dask.

    >>> import dask.array as da, bvkit.dask
    >>> x = da.random.default_rng(0).normal(size=(10**8, 3), chunks=(5 * 10**6, 3))
    >>> box = bvkit.dask.aabb(x)                     # bvkit.Aabb
    >>> dop = bvkit.dask.kdop(x, k=26)               # bvkit.Kdop
    >>> ball = bvkit.dask.sphere(x, "epos26")        # bvkit.Sphere
    >>> ball, passes = bvkit.dask.minimum_sphere(x)  # the exact sphere and its pass count

Input: a ``dask.array.Array`` of shape (n, 3), chunked along rows only (one
chunk spans the three columns), with known chunk sizes, of float32 or float64
(float16 widens to float32, integers convert to float64, as in memory).

Results: the same bvkit types as the in-memory functions, and the same values
bit for bit as ``bvkit.aabb(np.asarray(x))`` etc. for every chunking: each pass
runs the C++ engine's own per-chunk arithmetic (bvkit._core.pass_*) and merges
chunk results exactly, ties going to the lowest global row as in memory
(docs/distributed.md explains each algorithm). The exact sphere matches too
unless the in-memory solver exhausts its core-set rounds (never seen on real
data), where both are still the unique minimum sphere up to rounding.

Scheduling: every pass is one ``dask.compute`` call, so it runs on whatever
scheduler is active (the threaded default, ``scheduler="processes"``, or a
``distributed.Client``) and shows in Dask's progress bar and dashboard. The
chunks are read (or generated) once per pass: AABB and k-DOP take one pass,
EPOS and Ritter two, the exact sphere 1 + its core-set rounds (usually 2 or 3
in all). Persist the array first (``x.persist()``) to keep it in the workers'
memory between passes. Chunk results are small numpy tuples; the growth pass
of EPOS/Ritter runs in one task over the points outside the initial sphere,
gathered in chunk order (usually a few hundred).

Readers: from_npy_files, from_ply_files and from_zarr build such arrays
lazily, one chunk per file (or per Zarr chunk), reading nothing up front but
headers. Needs ``pip install 'bvkit[dask]'`` (dask[array], distributed, zarr).
"""

from __future__ import annotations

import numbers
import uuid

import dask
import dask.array as da
import numpy as np
from dask.delayed import Delayed
from dask.highlevelgraph import HighLevelGraph

from . import _core
from . import _dask_chunks as _chunks
from ._dask_readers import from_npy_files, from_ply_files, from_zarr
from ._volumes import Aabb, Kdop, Sphere

__all__ = [
    "aabb",
    "kdop",
    "sphere",
    "minimum_sphere",
    "from_npy_files",
    "from_ply_files",
    "from_zarr",
]

# Chunk results combined per merge task (a tree of this fan-in).
_FAN_IN = 8
_EPOS_K = {"epos6": 6, "epos14": 14, "epos26": 26, "epos98": 98}


class _Chunks:
    """A validated input: the keys of its row blocks, their global offsets, its dtype."""

    def __init__(self, x, caller: str):
        if not isinstance(x, da.Array):
            raise TypeError(
                f"bvkit.dask.{caller} expects a dask.array.Array of shape (n, 3), got "
                f"{type(x).__module__}.{type(x).__name__}; for in-memory points use bvkit.{caller}"
            )
        if x.ndim != 2 or x.shape[1] != 3:
            raise ValueError(f"points must have shape (n, 3), got {x.shape}")
        if any(np.isnan(c) for c in x.chunks[0]):
            raise ValueError("points has unknown chunk sizes; call x.compute_chunk_sizes() first")
        if x.numblocks[1] != 1:
            raise ValueError(
                f"points is chunked along columns (chunks {x.chunks[1]}); each chunk must hold "
                "whole rows: use x.rechunk({1: 3})"
            )
        kind, size = x.dtype.kind, x.dtype.itemsize
        if kind == "f" and size == 2:
            x = x.astype(np.float32)
        elif kind in "iu":
            x = x.astype(np.float64)
        elif not (kind == "f" and size in (4, 8)):
            raise TypeError(f"points must be a float32 or float64 array, got dtype {x.dtype}")
        if x.shape[0] == 0:
            raise ValueError("points is empty")
        self.x = x
        self.float32 = x.dtype == np.float32
        sizes = [int(c) for c in x.chunks[0]]
        self.offsets = np.concatenate([[0], np.cumsum(sizes)])[:-1].tolist()
        self.keys = [row[0] for row in x.__dask_keys__()]
        self.first = self.keys[next(i for i, s in enumerate(sizes) if s > 0)]


class _Pass:
    """The task graph of one pass over the chunks, run by one dask.compute call.

    Tasks are plain (function, args...) tuples in one layer on top of the
    input's graph: building it costs microseconds per chunk, and its name
    (bvkit-<label>) is what the progress bar and the dashboard show.
    """

    def __init__(self, chunks: _Chunks, label: str):
        self.chunks = chunks
        self.name = f"bvkit-{label}-{uuid.uuid4().hex}"
        self.layer = {}

    def task(self, func, *args):
        key = (self.name, len(self.layer))
        self.layer[key] = (func, *args)
        return key

    def origin(self):
        """The whole set's first point (the k-DOP passes' local origin)."""
        return self.task(_chunks.first_point, self.chunks.first)

    def map(self, func, *args):
        """func(block, offset, *args) per chunk, in chunk order."""
        return [
            self.task(func, b, off, *args) for b, off in zip(self.chunks.keys, self.chunks.offsets)
        ]

    def tree(self, parts, merge, *args):
        """`merge` over `parts` in a tree of fan-in _FAN_IN, in order."""
        while len(parts) > 1:
            parts = [
                self.task(merge, parts[i : i + _FAN_IN], *args)
                for i in range(0, len(parts), _FAN_IN)
            ]
        return self.task(merge, parts, *args)

    def compute(self, key):
        graph = HighLevelGraph.from_collections(self.name, self.layer, dependencies=[self.chunks.x])
        (out,) = dask.compute(Delayed(key, graph, layer=self.name))
        return out


def _kdop_raw(chunks: _Chunks, k: int, extremes: bool) -> dict:
    """The merged raw k-DOP, as KdopPass leaves it (wide redo included). One or two passes."""
    p = _Pass(chunks, f"kdop{k}")
    merged = p.compute(
        p.tree(p.map(_chunks.kdop_chunk, p.origin(), k, extremes, False), _chunks.merge_kdop)
    )
    exact_lo, exact_hi = merged[_chunks.KD_LO], merged[_chunks.KD_HI]
    raw = {"parts": merged, "in_double": False, "exact_lo": exact_lo, "exact_hi": exact_hi}
    if _core.pass_needs_wide(exact_lo, exact_hi, chunks.float32):
        origin = merged[_chunks.KD_ORIGIN]  # unscaled: the first point
        p = _Pass(chunks, f"kdop{k}-wide")
        merged = p.compute(
            p.tree(p.map(_chunks.kdop_chunk, origin, k, extremes, True), _chunks.merge_kdop)
        )
        raw.update(parts=merged, in_double=True)
    return raw


def _finish(raw: dict, k: int, float32: bool):
    p = raw["parts"]
    return _core.pass_finish_kdop(
        k,
        float32,
        p[_chunks.KD_MIN],
        p[_chunks.KD_MAX],
        p[_chunks.KD_LO],
        p[_chunks.KD_HI],
        p[_chunks.KD_ORIGIN],
        raw["in_double"],
        int(p[_chunks.KD_SCALE]),
        raw["exact_lo"],
        raw["exact_hi"],
    )


def aabb(x) -> Aabb:
    """The exact axis-aligned box of a dask array of points, as bvkit.aabb gives it.

    One pass; per-chunk boxes merge by min/max in a tree. Non-finite
    coordinates raise ValueError naming the global row.
    """
    p = _Pass(_Chunks(x, "aabb"), "aabb")
    lo, hi = p.compute(p.tree(p.map(_chunks.aabb_chunk), _chunks.merge_aabb))
    return Aabb(lo + 0.0, hi + 0.0)  # + 0.0: one zero, as AabbPass canonicalises


def _check_k(k) -> int:
    if isinstance(k, bool) or not isinstance(k, numbers.Integral):
        raise TypeError(f"k must be an int, got {k!r}")
    sizes = tuple(_core.fixed_kdop_sizes())
    if k not in sizes:
        raise ValueError(f"k must be one of {', '.join(map(str, sizes))} (got {k})")
    return int(k)


def kdop(x, k=26) -> Kdop:
    """The k-DOP of a dask array of points, bit-identical to bvkit.kdop(x_in_memory, k).

    k is one of bvkit.KDOP_SIZES. Each chunk projects relative to the whole
    set's first point (the in-memory origin); raw extents merge exactly and are
    rounded outward once, by the in-memory finishing step. One pass (two for
    coordinates near the float maximum, like the in-memory wide redo).
    """
    k = _check_k(k)
    chunks = _Chunks(x, "kdop")
    unit, lo, hi = _finish(_kdop_raw(chunks, k, False), k, chunks.float32)
    return Kdop(unit, lo, hi)


def _extremal_points(raw: dict):
    """Global ids and float64 coordinates of the distinct extremal points, in id order."""
    p = raw["parts"]
    ids = np.concatenate([p[_chunks.KD_ARGMIN], p[_chunks.KD_ARGMAX]])
    pts = np.concatenate([p[_chunks.KD_PMIN], p[_chunks.KD_PMAX]])
    ids, first = np.unique(ids, return_index=True)
    return ids, pts[first]


def _grown(chunks: _Chunks, center, radius):
    """The growth pass from (center, radius) over every point in order: one pass."""
    p = _Pass(chunks, "growth")
    candidates = p.tree(p.map(_chunks.growth_candidates, center, radius), _chunks.concat_rows)
    return p.compute(p.task(_chunks.grow, center, radius, candidates))


def sphere(x, method="epos26") -> Sphere:
    """A bounding sphere of a dask array of points, as bvkit.sphere(x_in_memory, method).

    Methods (bvkit.SPHERE_METHODS): "ritter" and "epos6" .. "epos98" are
    bit-identical to memory: pass 1 finds the extremal points (a k-DOP with
    lowest-index ties), their initial sphere is solved on the client, pass 2
    collects per chunk the points outside it by the in-memory engine's margin
    (usually few), concatenated in chunk order, and the growth pass runs over
    them in one task. "exact" is minimum_sphere(x)[0].
    """
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    methods = tuple(_core.sphere_methods())
    if method not in methods:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(methods)}")
    if method == "exact":
        return minimum_sphere(x)[0]
    chunks = _Chunks(x, "sphere")
    if method == "ritter":
        p = _kdop_raw(chunks, 6, True)["parts"]
        six = np.concatenate([p[_chunks.KD_PMIN], p[_chunks.KD_PMAX]])
        center, radius = _core.pass_ritter_initial(six)
    else:
        _, pts = _extremal_points(_kdop_raw(chunks, _EPOS_K[method], True))
        center, radius = _core.pass_epos_initial(pts)
    center, radius = _grown(chunks, center, radius)
    return Sphere(center, radius, method)


def minimum_sphere(x, *, max_rounds=None):
    """(Sphere, passes): the minimum enclosing sphere and how many passes over the data it took.

    The in-memory core-set scheme (bvkit.sphere(.., "exact")) spread over
    chunks: the exact sphere of the 26-DOP's extremal points; then, per
    round, one distance pass finds the points outside it by more than 2^-40
    relative, the 16 farthest (lowest index on ties) join the candidates and
    the candidates are solved again, until no point is outside. The last pass
    also rounds the radius outward over every point. Same candidates, same
    solver: the same sphere and support as in memory, bit for bit.

    Termination: the candidate set strictly grows every round (violators lie
    outside the candidates' sphere), so the loop ends. After the in-memory
    limit of core-set rounds (bvkit._core.core_set_max_rounds, or
    `max_rounds`), where the in-memory solver switches to solving all points,
    the number of points added per round doubles each round instead: any
    candidate count is reached in O(log n) further rounds, the worst case
    gathering every point onto the client. The result is then still the
    minimum sphere up to the guarantee's rounding, but its bits may differ
    from the in-memory fallback's. passes counts the k-DOP pass plus one per
    round (usually 2 or 3).
    """
    chunks = _Chunks(x, "sphere")
    limit = _core.core_set_max_rounds if max_rounds is None else int(max_rounds)
    tolerance = _core.core_set_tolerance
    keep = _core.core_set_add_per_round
    ids, pts = _extremal_points(_kdop_raw(chunks, 26, True))
    passes = 1
    rounds = 0
    while True:
        center, r, support = _core.pass_solve_candidates(pts)
        p = _Pass(chunks, "far-points")
        far = p.compute(
            p.tree(p.map(_chunks.far_chunk, center, r, tolerance, keep), _chunks.merge_far, keep)
        )
        passes += 1
        count, upper, new_ids, _, new_pts = far
        if count == 0:
            return Sphere(center, max(r, upper), "exact", ids[support]), passes
        rounds += 1
        if rounds >= limit:
            keep *= 2
        ids = np.concatenate([ids, new_ids])
        pts = np.concatenate([pts, new_pts])
        ids, first = np.unique(ids, return_index=True)
        pts = pts[first]
