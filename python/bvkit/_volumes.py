"""The result types: Aabb, Kdop and Sphere.

They are small immutable wrappers around read-only float64 numpy arrays, built
from what the C++ library returns (the ``*_from_core`` functions: the arrays
_core makes are already read-only, so they are stored as they are, without a
copy or the constructors' checks). Every volume contains every input point
exactly, as real numbers computed from the stored values: the library rounds
bounds outward by a proven error bound. The ``contains`` methods here evaluate
the test in float64 numpy and are therefore approximate within rounding for
points on or within a few ulps of the boundary (Aabb.contains is the exception:
it only compares, so it is exact).

Interop (docs/interop.md): ``to_trimesh()`` on every volume (a closed
trimesh.Trimesh that contains the volume), ``Aabb.bounds`` in trimesh's (2, 3)
layout, ``extents`` (full edge lengths) on the boxes, and ``to_open3d()`` on
Aabb (and Obb, in bvkit._obb). trimesh and Open3D are imported only when
these are called.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._points import as_float64_points

__all__ = ["Aabb", "Kdop", "Sphere"]

# Makes an instance without __init__ (the *_from_core functions).
_new = object.__new__

# Rows projected at once by Kdop.contains (bounds the temporary memory).
_CONTAINS_CHUNK = 1 << 16


def _frozen(values, name: str, shape: tuple) -> np.ndarray:
    """A private, read-only float64 copy of `values`; -1 in `shape` matches any size."""
    array = np.array(values, dtype=np.float64)
    if array.ndim != len(shape) or any(w not in (-1, g) for w, g in zip(shape, array.shape)):
        expected = str(tuple("m" if w == -1 else w for w in shape)).replace("'", "")
        raise ValueError(f"{name} must have shape {expected}, got {array.shape}")
    array.setflags(write=False)
    return array


def _import_trimesh():
    try:
        import trimesh
    except ImportError:
        raise ImportError("to_trimesh() needs trimesh: pip install trimesh") from None
    return trimesh


def _import_open3d():
    try:
        import open3d
    except ImportError:
        raise ImportError("to_open3d() needs Open3D: pip install open3d") from None
    return open3d


def _trimesh_of(vertices, triangles):
    """A trimesh.Trimesh of exactly these float64 vertices (process=False: no merging)."""
    return _import_trimesh().Trimesh(
        np.asarray(vertices, np.float64), np.asarray(triangles, np.int64), process=False
    )


def _short(values: np.ndarray) -> str:
    return "[" + ", ".join(f"{float(v):.6g}" for v in values) + "]"


class Aabb:
    """An axis-aligned box: every point p has lo <= p <= hi componentwise.

    Attributes:
      lo, hi: read-only float64 arrays of shape (3,). For float32 input they are
        input values, widened exactly; the box is the exact min and max.
    """

    __slots__ = ("_lo", "_hi")

    def __init__(self, lo, hi):
        self._lo = _frozen(lo, "lo", (3,))
        self._hi = _frozen(hi, "hi", (3,))

    @property
    def lo(self) -> np.ndarray:
        return self._lo

    @property
    def hi(self) -> np.ndarray:
        return self._hi

    @property
    def extent(self) -> np.ndarray:
        """hi - lo, evaluated in float64 (rounded to nearest)."""
        return self._hi - self._lo

    @property
    def extents(self) -> np.ndarray:
        """hi - lo, the full edge lengths (trimesh's and Obb's name; the same as extent)."""
        return self._hi - self._lo

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) float64 [lo, hi]: the layout of trimesh's Trimesh.bounds."""
        return np.stack([self._lo, self._hi])

    @property
    def center(self) -> np.ndarray:
        """(lo + hi) / 2, evaluated in float64 (rounded to nearest)."""
        return (self._lo + self._hi) * 0.5

    def to_trimesh(self):
        """The box as a closed 12-triangle trimesh.Trimesh whose vertices are lo and hi exactly."""
        from ._meshes import BOX_TRIANGLES as _BOX_TRIANGLES
        from ._meshes import box_vertices as _box_vertices

        return _trimesh_of(_box_vertices(self._lo, self._hi), _BOX_TRIANGLES)

    def to_open3d(self):
        """An open3d.geometry.AxisAlignedBoundingBox with min_bound lo and max_bound hi."""
        return _import_open3d().geometry.AxisAlignedBoundingBox(
            self._lo.reshape(3, 1), self._hi.reshape(3, 1)
        )

    def contains(self, points) -> np.ndarray:
        """Bool array (n,): which points lie in the closed box. Exact (comparisons only). O(n)."""
        p = as_float64_points(points)
        return np.all((p >= self._lo) & (p <= self._hi), axis=1)

    def to_dict(self) -> dict:
        """JSON-ready: {"kind": "aabb", "lo": [x, y, z], "hi": [x, y, z]}."""
        return {"kind": "aabb", "lo": self._lo.tolist(), "hi": self._hi.tolist()}

    def __repr__(self) -> str:
        return f"Aabb(lo={_short(self._lo)}, hi={_short(self._hi)})"


class Kdop:
    """A discrete oriented polytope: lo[i] <= dot(normals[i], p) <= hi[i] for every slab i.

    Attributes:
      normals: read-only (m, 3) float64 unit normals, one per slab (k = 2m planes).
      lo, hi: read-only (m,) float64 signed distances along each normal, rounded
        outward so that the containment holds exactly with these stored normals.
      k: the number of planes, 2m.
    """

    __slots__ = ("_normals", "_lo", "_hi")

    def __init__(self, normals, lo, hi):
        self._normals = _frozen(normals, "normals", (-1, 3))
        m = self._normals.shape[0]
        if m == 0:
            raise ValueError("normals is empty")
        self._lo = _frozen(lo, "lo", (m,))
        self._hi = _frozen(hi, "hi", (m,))

    @property
    def normals(self) -> np.ndarray:
        return self._normals

    @property
    def lo(self) -> np.ndarray:
        return self._lo

    @property
    def hi(self) -> np.ndarray:
        return self._hi

    @property
    def k(self) -> int:
        return 2 * int(self._normals.shape[0])

    @property
    def widths(self) -> np.ndarray:
        """hi - lo per slab, evaluated in float64."""
        return self._hi - self._lo

    def contains(self, points) -> np.ndarray:
        """Bool array (n,): which points satisfy every slab, evaluated in float64.

        The dot products are taken left to right (x, then y, then z), as the C++
        Kdop::Contains does; points within rounding of a plane may be misjudged.
        Cost O(n m), in chunks of 65536 points.
        """
        p = as_float64_points(points)
        n = self._normals
        inside = np.empty(p.shape[0], dtype=bool)
        for start in range(0, p.shape[0], _CONTAINS_CHUNK):
            q = p[start : start + _CONTAINS_CHUNK]
            projection = q[:, 0:1] * n[:, 0] + q[:, 1:2] * n[:, 1] + q[:, 2:3] * n[:, 2]
            inside[start : start + q.shape[0]] = np.all(
                (projection >= self._lo) & (projection <= self._hi), axis=1
            )
        return inside

    def polytope(self):
        """(vertices (V, 3) float64, triangles (F, 3) int64): the intersection of the slabs.

        Triangles are counter-clockwise seen from outside. Cost O(m^4) (a few
        milliseconds for the 98-DOP); meant for display and export. A flat or
        point-like k-DOP gives its vertices and no or degenerate triangles.
        """
        return _core.kdop_polytope(self._normals, self._lo, self._hi)

    def to_trimesh(self):
        """The polytope (see polytope()) as a trimesh.Trimesh, outward-facing."""
        return _trimesh_of(*self.polytope())

    def to_dict(self) -> dict:
        """JSON-ready: {"kind": "kdop", "k": k, "normals": [[x, y, z], ..], "lo": [..], "hi": [..]}.

        Floats are the stored float64 values (json round-trips them exactly).
        """
        return {
            "kind": "kdop",
            "k": self.k,
            "normals": self._normals.tolist(),
            "lo": self._lo.tolist(),
            "hi": self._hi.tolist(),
        }

    def __repr__(self) -> str:
        widths = self.widths
        return f"Kdop(k={self.k}, widths {float(widths.min()):.6g} .. {float(widths.max()):.6g})"


class Sphere:
    """A closed ball: |p - center| <= radius for every point p.

    Attributes:
      center: read-only float64 array of shape (3,).
      radius: float, rounded outward so that containment holds exactly.
      method: the method that built it ("ritter", "epos6", ..., "exact").
      support: for method "exact", int64 indices (1 to 4) of the points on the
        sphere that determine it; None for the other methods.
    """

    __slots__ = ("_center", "_radius", "_method", "_support")

    def __init__(self, center, radius, method: str, support=None):
        self._center = _frozen(center, "center", (3,))
        self._radius = float(radius)
        self._method = str(method)
        if support is None:
            self._support = None
        else:
            self._support = np.array(support, dtype=np.int64)
            self._support.setflags(write=False)

    @property
    def center(self) -> np.ndarray:
        return self._center

    @property
    def radius(self) -> float:
        return self._radius

    @property
    def method(self) -> str:
        return self._method

    @property
    def support(self):
        return self._support

    def to_trimesh(self, subdivisions: int = 3):
        """An icosphere (20 * 4**subdivisions triangles) as a trimesh.Trimesh that
        contains the ball: scaled so that every face lies at least radius from
        the center (the mesh bvkit export writes)."""
        from ._meshes import sphere_polyhedron

        return _trimesh_of(*sphere_polyhedron(self._center, self._radius, subdivisions))

    def contains(self, points) -> np.ndarray:
        """Bool array (n,): which points satisfy |p - c|^2 <= r^2, evaluated in float64.

        Points within a few ulps of the surface may be misjudged. O(n).
        """
        p = as_float64_points(points)
        d = p - self._center
        return (
            d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2]
        ) <= self._radius * self._radius

    def to_dict(self) -> dict:
        """JSON-ready: {"kind": "sphere", "method": m, "center": [..], "radius": r, "support": s}.

        s is the list of support indices for method "exact", else None.
        """
        return {
            "kind": "sphere",
            "method": self._method,
            "center": self._center.tolist(),
            "radius": self._radius,
            "support": None if self._support is None else self._support.tolist(),
        }

    def __repr__(self) -> str:
        support = "" if self._support is None else f", support={self._support.tolist()}"
        return (
            f"Sphere(method={self._method!r}, center={_short(self._center)}, "
            f"radius={self._radius:.6g}{support})"
        )


def aabb_from_core(lo_hi: tuple) -> Aabb:
    """An Aabb of _core's (lo, hi), read-only (3,) float64 arrays, taken as they are."""
    box = _new(Aabb)
    box._lo, box._hi = lo_hi
    return box


def kdop_from_core(normals_lo_hi: tuple) -> Kdop:
    """A Kdop of _core's (normals, lo, hi), read-only float64 arrays, taken as they
    are (the normals of a built-in set are one array that its results share)."""
    kdop = _new(Kdop)
    kdop._normals, kdop._lo, kdop._hi = normals_lo_hi
    return kdop


def sphere_from_core(center_radius_support: tuple, method: str) -> Sphere:
    """A Sphere of _core's (center, radius, support) and a checked method name:
    a read-only (3,) float64 center, a float radius, and None or read-only
    int64 support indices, taken as they are."""
    sphere = _new(Sphere)
    sphere._center, sphere._radius, sphere._support = center_radius_support
    sphere._method = method
    return sphere
