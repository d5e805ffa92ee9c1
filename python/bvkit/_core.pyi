"""
bvkit._core: the C++ implementation behind the bvkit package (private; use bvkit.*).
"""

from typing import Annotated

import numpy
from numpy.typing import NDArray


def describe_points(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)]) -> dict:
    """
    The PointsView that `points` becomes: base addresses of x, y, z of row 0, the count,
    the row stride in bytes and the dtype. No copy is made; for tests and debugging.
    """

def targets() -> list[str]:
    """
    Targets usable on this machine: "scalar" (the reference) first, the best last.
    """

def best_target() -> str:
    """The target an empty name (the default) resolves to."""

def fixed_kdop_sizes() -> list[int]:
    """The k of the built-in normal sets: 6, 14, ..."""

def sphere_methods() -> list[str]:
    """The sphere method names, Ritter first."""

def aabb(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], target: str = '', threads: int = 0) -> tuple:
    """
    (lo, hi) of the axis-aligned box of an (n, 3) float32/float64 array. Exact, O(n).
    """

def aabb_try(points: object | None, target: object | None, threads: object | None) -> object:
    """
    As aabb for plain arguments: a numpy array of native, aligned float32/float64 of
    shape (n, 3), n >= 1; target None or an available name; threads None or an int
    from 1 to 2**31 - 1. None for anything else, which the caller then checks.
    """

def kdop(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], k: int = 26, normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)] | None = None, target: str = '', threads: int = 0) -> tuple:
    """
    (unit normals (m, 3), lo (m,), hi (m,)) of the k-DOP of an (n, 3) array over the fixed
    set for k, or over `normals` (an (m, 3) float64 array) when given. O(n k).
    """

def kdop_extremes(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], k: int = 26, normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)] | None = None, target: str = '', threads: int = 0) -> tuple:
    """
    As kdop, plus argmin and argmax (int64, (m,)): the rows realising each bound.
    """

def kdop_try(points: object | None, k: object | None, target: object | None, threads: object | None) -> object:
    """
    As kdop for plain arguments (as aabb_try) and k an int naming a fixed set; None
    for anything else. The normals array is shared by every such result for k.
    """

def kdop_extremes_try(points: object | None, k: object | None, target: object | None, threads: object | None) -> object:
    """As kdop_extremes, the way kdop_try is kdop."""

def kdop_polytope(normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)], lo: Annotated[NDArray[numpy.float64], dict(shape=(None,), device='cpu', writable=False)], hi: Annotated[NDArray[numpy.float64], dict(shape=(None,), device='cpu', writable=False)]) -> tuple:
    """
    (vertices (V, 3), triangles (F, 3) int64) of the intersection of the slabs.
    O(m^4) in the number m of directions; for display and export.
    """

def sphere(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], method: str = 'epos26', target: str = '', threads: int = 0) -> tuple:
    """
    (center (3,), radius, support) of a bounding sphere of an (n, 3) array; method is
    "ritter", "epos6", "epos14", "epos26", "epos98" or "exact" (support: int64
    indices of the points that determine the exact sphere; None for the others).
    """

def sphere_try(points: object | None, method: object | None, target: object | None, threads: object | None) -> object:
    """
    As sphere for plain arguments (as aabb_try) and a method name; None for anything
    else.
    """

def aabb_batch(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], offsets: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu', writable=False)], indices: Annotated[NDArray, dict(shape=(None,), device='cpu', writable=False)] | None = None, target: str = '', threads: int = 0) -> tuple:
    """
    (lo (m, 3), hi (m, 3)) of the boxes of m objects: object i is the points at positions
    offsets[i]:offsets[i+1] (int64 offsets, (m + 1,)) of points, or of points[indices] when
    indices (int64 or uint32, contiguous) is given. Empty objects: lo = inf, hi = -inf.
    """

def kdop_batch(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], offsets: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu', writable=False)], indices: Annotated[NDArray, dict(shape=(None,), device='cpu', writable=False)] | None = None, k: int = 26, normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)] | None = None, target: str = '', threads: int = 0) -> tuple:
    """
    (lo (m, d), hi (m, d)) of the k-DOPs of m objects (as aabb_batch) over the fixed set for
    k (d = k / 2) or over `normals` ((d, 3) float64). Empty objects: lo = inf, hi = -inf.
    """

def sphere_batch(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], offsets: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu', writable=False)], indices: Annotated[NDArray, dict(shape=(None,), device='cpu', writable=False)] | None = None, method: str = 'epos26', target: str = '', threads: int = 0) -> tuple:
    """
    (centers (m, 3), radii (m,)) of bounding spheres of m objects (as aabb_batch).
    Empty objects: center 0, radius -1.
    """

def kdop_normals(k: int = 26, normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)] | None = None) -> NDArray[numpy.float64]:
    """
    The (d, 3) unit normals the library stores for the fixed set k, or for `normals`.
    """

class AabbPartial:
    """The exact box of a chunk (bvkit/partial.h)."""

    def __init__(self) -> None: ...

    @staticmethod
    def of(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], first: int = 0, target: str = '', threads: int = 0) -> AabbPartial: ...

    def merge(self, other: AabbPartial) -> None: ...

    @property
    def empty(self) -> bool: ...

    def finish(self) -> tuple: ...

    def to_bytes(self) -> bytes:
        """The partial as bytes (a versioned, checksummed format)."""

    @staticmethod
    def from_bytes(data: bytes) -> AabbPartial:
        """
        The partial from to_bytes' output; ValueError on a truncated, corrupted or foreign buffer.
        """

    def __getstate__(self) -> bytes: ...

    def __setstate__(self, arg: bytes, /) -> None: ...

    def __eq__(self, arg: AabbPartial, /) -> bool: ...

class KdopPartial:
    """A k-DOP's raw extents over a chunk (bvkit/partial.h)."""

    def __init__(self) -> None: ...

    @staticmethod
    def of(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], k: int = 26, normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)] | None = None, origin: Annotated[NDArray[numpy.float64], dict(shape=(3), device='cpu', writable=False)], first: int = 0, extremes: bool = False, wide: bool = False, target: str = '', threads: int = 0) -> KdopPartial: ...

    def merge(self, other: KdopPartial) -> None: ...

    @property
    def empty(self) -> bool: ...

    @property
    def needs_wide(self) -> bool: ...

    @property
    def has_extremes(self) -> bool: ...

    def finish(self) -> tuple: ...

    def finish_extremes(self) -> tuple: ...

    def epos_initial(self) -> tuple: ...

    def ritter_initial(self) -> tuple: ...

    def to_bytes(self) -> bytes:
        """The partial as bytes (a versioned, checksummed format)."""

    @staticmethod
    def from_bytes(data: bytes) -> KdopPartial:
        """
        The partial from to_bytes' output; ValueError on a truncated, corrupted or foreign buffer.
        """

    def __getstate__(self) -> bytes: ...

    def __setstate__(self, arg: bytes, /) -> None: ...

    def __eq__(self, arg: KdopPartial, /) -> bool: ...

class SphereGrowthPartial:
    """EPOS's / Ritter's growth candidates of a chunk (bvkit/partial.h)."""

    def __init__(self) -> None: ...

    @staticmethod
    def of(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], center: Annotated[NDArray[numpy.float64], dict(shape=(3), device='cpu', writable=False)], radius: float, first: int = 0, target: str = '', threads: int = 0) -> SphereGrowthPartial: ...

    def merge(self, other: SphereGrowthPartial) -> None: ...

    def __len__(self) -> int: ...

    def finish(self) -> tuple: ...

    def to_bytes(self) -> bytes:
        """The partial as bytes (a versioned, checksummed format)."""

    @staticmethod
    def from_bytes(data: bytes) -> SphereGrowthPartial:
        """
        The partial from to_bytes' output; ValueError on a truncated, corrupted or foreign buffer.
        """

    def __getstate__(self) -> bytes: ...

    def __setstate__(self, arg: bytes, /) -> None: ...

    def __eq__(self, arg: SphereGrowthPartial, /) -> bool: ...

class FarPointsPartial:
    """One core-set round's distance pass over a chunk (bvkit/partial.h)."""

    def __init__(self) -> None: ...

    def merge(self, other: FarPointsPartial) -> None: ...

    @property
    def violator_count(self) -> int: ...

    def to_bytes(self) -> bytes:
        """The partial as bytes (a versioned, checksummed format)."""

    @staticmethod
    def from_bytes(data: bytes) -> FarPointsPartial:
        """
        The partial from to_bytes' output; ValueError on a truncated, corrupted or foreign buffer.
        """

    def __getstate__(self) -> bytes: ...

    def __setstate__(self, arg: bytes, /) -> None: ...

    def __eq__(self, arg: FarPointsPartial, /) -> bool: ...

class MinimumSphereSearch:
    """
    The exact sphere's core-set loop, one pass at a time (bvkit/partial.h).
    """

    def __init__(self, extremes26: KdopPartial, rounds_before_doubling: int = 32) -> None: ...

    @property
    def round_sphere(self) -> tuple: ...

    @property
    def keep(self) -> int: ...

    @staticmethod
    def scan_round(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], center: Annotated[NDArray[numpy.float64], dict(shape=(3), device='cpu', writable=False)], radius: float, keep: int, first: int = 0, target: str = '', threads: int = 0) -> FarPointsPartial: ...

    def scan(self, points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], first: int = 0, target: str = '', threads: int = 0) -> FarPointsPartial: ...

    def advance(self, all: FarPointsPartial) -> bool: ...

    @property
    def done(self) -> bool: ...

    @property
    def rounds(self) -> int: ...

    def result(self) -> tuple: ...

def time_volume(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], kind: str, target: str = '', threads: int = 0, reps: int = 20, warmup: int = 1) -> NDArray[numpy.float64]:
    """
    Seconds per call (float64 array of length reps) of the volume `kind` ("aabb",
    "kdop6" .. "kdop98", a sphere method, or "obb:METHOD") on an (n, 3) array:
    `warmup` untimed calls, then `reps` timed ones (steady_clock, GIL released), through
    the public API;
    target "seq" calls the scalar reference functions directly (no validation).
    """

def obb(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], method: str = 'dito26', target: str = '', threads: int = 0) -> tuple:
    """
    (center (3,), axes (3, 3) rows, half_extents (3,), lo (3,), hi (3,)) of an oriented
    bounding box of an (n, 3) array by method dito14, dito26, pca, aabb or minimal.
    """

def obb_try(points: object | None, method: object | None, target: object | None, threads: object | None) -> object:
    """
    As obb for plain arguments (as aabb_try) and a method name; None for anything else.
    """

def obb_batch(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], offsets: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu', writable=False)], indices: Annotated[NDArray, dict(shape=(None,), device='cpu', writable=False)] | None = None, method: str = 'dito26', target: str = '', threads: int = 0) -> tuple:
    """
    (centers (m, 3), axes (m, 3, 3), half_extents (m, 3)) of the boxes of m objects (as
    aabb_batch). Empty objects: center 0, identity axes, half_extents -1.
    """

def obb_methods() -> list[str]:
    """The names accepted as method=."""

class Bvh:
    @staticmethod
    def build_triangles(vertices: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], faces: Annotated[NDArray, dict(shape=(None, None), order='C', device='cpu', writable=False)], bv: str, normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)] | None, split: str, leaf_size: int, target: str, threads: int) -> Bvh: ...

    @staticmethod
    def build_points(points: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], bv: str, normals: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), device='cpu', writable=False)] | None, split: str, leaf_size: int, target: str, threads: int) -> Bvh: ...

    def refit(self, vertices: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], target: str, threads: int) -> None: ...

    def nodes(self) -> dict: ...

    def volumes(self) -> dict: ...

    def primitives(self) -> NDArray[numpy.uint32]: ...

    def faces(self) -> NDArray[numpy.uint32]: ...

    def origin(self) -> NDArray[numpy.float64]: ...

    def to_bytes(self) -> bytes: ...

    @staticmethod
    def from_bytes(data: bytes) -> Bvh: ...

    @property
    def bv(self) -> str: ...

    @property
    def split(self) -> str: ...

    @property
    def leaf_size(self) -> int: ...

    @property
    def triangles(self) -> bool: ...

    @property
    def vertex_count(self) -> int: ...

    @property
    def primitive_count(self) -> int: ...

    @property
    def node_count(self) -> int: ...

    @property
    def tree_bytes(self) -> int: ...

    def sah_cost(self) -> float: ...

def collide(a: Bvh, a_vertices: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], b: Bvh, b_vertices: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], r: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)] | None, t: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)] | None, first: bool, threads: int) -> object: ...

def overlap(tree: Bvh, vertices: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], kind: str, values: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.int64]: ...

def self_collide(tree: Bvh, vertices: Annotated[NDArray, dict(shape=(None, None), device='cpu', writable=False)], threads: int) -> NDArray[numpy.int64]: ...
