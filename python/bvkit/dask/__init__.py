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
makes one partial result per chunk with the C++ engine's own arithmetic
(bvkit._core.*Partial, include/bvkit/partial.h), the partials merge exactly in
a tree, ties going to the lowest global row as in memory, and the merged
partial is finished once, by the in-memory finishing step. The exact sphere
runs the in-memory core-set loop itself (MinimumSphereSearch), one pass per
round (docs/distributed.md explains each algorithm).

Scheduling: every pass is one ``dask.compute`` call, so it runs on whatever
scheduler is active (the threaded default, ``scheduler="processes"``, or a
``distributed.Client``) and shows in Dask's progress bar and dashboard. The
chunks are read (or generated) once per pass: AABB and k-DOP take one pass,
EPOS and Ritter two, the exact sphere 1 + its core-set rounds (usually 2 or 3
in all). Persist the array first (``x.persist()``) to keep it in the workers'
memory between passes. Chunk results are small picklable partials; the growth
pass of EPOS/Ritter runs over the points outside the initial sphere, gathered
in row order (usually a few hundred).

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

from .. import _core
from .._volumes import Aabb, Kdop, Sphere
from . import _chunks
from ._readers import from_npy_files, from_ply_files, from_zarr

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


def _kdop_partial(chunks: _Chunks, k: int, extremes: bool):
    """The merged KdopPartial over every chunk, as the in-memory pass leaves it: one
    pass, or two for coordinates within 1/16 of the float maximum (the wide redo)."""
    p = _Pass(chunks, f"kdop{k}")
    origin = p.origin()
    merged = p.compute(p.tree(p.map(_chunks.kdop_chunk, origin, k, extremes, False), _chunks.merge))
    if merged.needs_wide:
        p = _Pass(chunks, f"kdop{k}-wide")
        origin = p.origin()
        merged = p.compute(
            p.tree(p.map(_chunks.kdop_chunk, origin, k, extremes, True), _chunks.merge)
        )
    return merged


def aabb(x) -> Aabb:
    """The exact axis-aligned box of a dask array of points, as bvkit.aabb gives it.

    One pass; per-chunk boxes merge by min/max in a tree. Non-finite
    coordinates raise ValueError naming the global row.
    """
    p = _Pass(_Chunks(x, "aabb"), "aabb")
    return Aabb(*p.compute(p.tree(p.map(_chunks.aabb_chunk), _chunks.merge)).finish())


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
    return Kdop(*_kdop_partial(_Chunks(x, "kdop"), k, False).finish())


def _grown(chunks: _Chunks, center, radius):
    """The growth pass from (center, radius) over every point in order: one pass."""
    p = _Pass(chunks, "growth")
    merged = p.tree(p.map(_chunks.growth_chunk, center, radius), _chunks.merge)
    return p.compute(merged).finish()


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
        center, radius = _kdop_partial(chunks, 6, True).ritter_initial()
    else:
        center, radius = _kdop_partial(chunks, _EPOS_K[method], True).epos_initial()
    center, radius = _grown(chunks, center, radius)
    return Sphere(center, radius, method)


def minimum_sphere(x, *, max_rounds=None):
    """(Sphere, passes): the minimum enclosing sphere and how many passes over the data it took.

    The in-memory core-set loop (bvkit.sphere(.., "exact"); the C++
    MinimumSphereSearch) driven pass by pass: the exact sphere of the 26-DOP's
    extremal points; then, per round, one distance pass finds the points
    outside it by more than 2^-40 relative, the 16 farthest (lowest row on
    ties) join the candidates and the candidates are solved again, until no
    point is outside. The last pass also rounds the radius outward over every
    point. The same loop as in memory, so the same sphere and support, bit for
    bit, for any chunking.

    Termination: the candidate set strictly grows every round (violators lie
    outside the candidates' sphere). After 32 rounds (or `max_rounds`), the
    number of points added per round doubles each round, so any candidate
    count is reached in O(log n) further rounds, the worst case gathering
    every point onto the client; in memory too. A `max_rounds` other than the
    default changes the candidates after that round: the same sphere up to
    the guarantee's rounding, not always the same bits. passes counts the
    k-DOP pass plus one per round (usually 2 or 3).
    """
    chunks = _Chunks(x, "sphere")
    if max_rounds is None:
        search = _core.MinimumSphereSearch(_kdop_partial(chunks, 26, True))
    else:
        search = _core.MinimumSphereSearch(_kdop_partial(chunks, 26, True), int(max_rounds))
    while not search.done:
        center, radius = search.round_sphere
        p = _Pass(chunks, "far-points")
        far = p.tree(p.map(_chunks.far_chunk, center, radius, search.keep), _chunks.merge)
        search.advance(p.compute(far))
    center, radius, support = search.result()
    return Sphere(center, radius, "exact", support), 1 + search.rounds + 1
