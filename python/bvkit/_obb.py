"""Oriented bounding boxes: bvkit.obb, bvkit.obb_batch and the Obb result type.

Methods (bvkit.OBB_METHODS):
  "dito26", "dito14": DiTO (Larsson and Kallberg, 2011) on the extremal
    points of the 26- or 14-DOP: the ditetrahedron's candidate frames scored
    by surface area on the extremal points, a rotating-calipers refinement
    about the best ones' axes, then one pass over all points measuring the
    two best refined frames and the axis-aligned one; the smallest box is
    kept, so it is never larger than the AABB. The default.
  "pca": the eigenvectors of the points' covariance (as DirectXMath and
    Open3D), for comparison; usually looser.
  "aabb": the axis-aligned box, as an Obb.
  "minimal": the smallest box over the convex hull's face directions,
    refined by a descent over rotations about its axes: never larger than
    trimesh's bounding_box_oriented or Open3D's minimal box, near the exact
    minimum (docs/obb.md). Serial, O(n log n) plus O(F^2) for F hull faces;
    much slower than DiTO.

The box is stored two ways, both holding every input point exactly (as real
numbers, from the stored float64 values): the slabs
``lo[i] <= axes[i] . p <= hi[i]`` and the frame
``p = center + sum_i t_i axes[i]`` with ``|t_i| <= half_extents[i]``. The
axes are orthonormal only up to rounding (~1e-16); half_extents include a
proven padding for that (docs/obb.md).

Axis rule (the same box for any order of the points, and no flipping between
frames of a slowly moving object): axes sorted by decreasing extent; axes[0]
and axes[1] signed so that their largest-magnitude component is positive (the
first such component on a tie); axes[2] signed for a right-handed frame.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._batch import _prepared
from ._batch_results import ObbBatch
from ._options import RAISE, target_name, thread_count
from ._points import apply_nan_policy, as_points
from ._volumes import Kdop, _frozen, _import_open3d, _new, _short, _trimesh_of

__all__ = ["Obb", "obb", "obb_batch", "OBB_METHODS"]

#: The names accepted by obb(method=...).
OBB_METHODS: tuple = tuple(_core.obb_methods())


def _slabs_of_frame(axes, center, half):
    """Slab bounds that hold every point of the frame form, rounded outward.

    a_i . (c + sum_j t_j a_j) = a_i . c + sum_j t_j G_ij with G = A A^T, so the
    slab half-width is sum_j h_j |G_ij| <= h_i + eps * sum_j h_j (eps bounds
    |G - I| including its float64 evaluation), plus the evaluation error of
    a_i . c; the margins are generous multiples of the float64 error bounds.
    """
    eps = float(np.abs(axes @ axes.T - np.eye(3)).max()) + 1e-15
    mid = axes @ center
    reach = half + eps * half.sum() + 1e-15 * (np.abs(axes) @ np.abs(center))
    reach = reach * (1 + 1e-12) + 1e-300
    return mid - reach, mid + reach


class Obb:
    """An oriented box: p = center + sum_i t_i axes[i], |t_i| <= half_extents[i].

    Attributes:
      center: read-only float64 (3,).
      axes: read-only float64 (3, 3), one unit axis per row, right-handed,
        ordered by decreasing extent (see bvkit._obb for the sign rule).
      half_extents: read-only float64 (3,), padded so that the frame form holds
        exactly with the stored (rounded) axes.
      lo, hi: read-only float64 (3,): the slab form along the same axes.
      volume: 8 * prod(half_extents), in float64.
      method: the method that built it.
    """

    __slots__ = ("_center", "_axes", "_half", "_lo", "_hi", "_method")

    def __init__(self, center, axes, half_extents, lo=None, hi=None, method: str = "dito26"):
        self._center = _frozen(center, "center", (3,))
        self._axes = _frozen(axes, "axes", (3, 3))
        self._half = _frozen(half_extents, "half_extents", (3,))
        if lo is None or hi is None:  # from the frame form (e.g. a batch row)
            lo, hi = _slabs_of_frame(self._axes, self._center, self._half)
        self._lo = _frozen(lo, "lo", (3,))
        self._hi = _frozen(hi, "hi", (3,))
        self._method = str(method)

    @property
    def center(self) -> np.ndarray:
        return self._center

    @property
    def axes(self) -> np.ndarray:
        return self._axes

    @property
    def half_extents(self) -> np.ndarray:
        return self._half

    @property
    def lo(self) -> np.ndarray:
        return self._lo

    @property
    def hi(self) -> np.ndarray:
        return self._hi

    @property
    def method(self) -> str:
        return self._method

    @property
    def extents(self) -> np.ndarray:
        """2 * half_extents (the edge lengths)."""
        return 2.0 * self._half

    @property
    def volume(self) -> float:
        h = self._half
        return float(8.0 * h[0] * h[1] * h[2])

    @property
    def transform(self) -> np.ndarray:
        """(4, 4) float64 pose of the box: the box frame (centered, axes along x, y, z)
        to world. Its rotation's columns are the axes, its translation the center;
        it is trimesh's Box.primitive.transform (``trimesh.creation.box(extents,
        transform)`` rebuilds the box) and the inverse of to_origin."""
        pose = np.eye(4)
        pose[:3, :3] = self._axes.T
        pose[:3, 3] = self._center
        return pose

    @property
    def to_origin(self) -> np.ndarray:
        """(4, 4) float64 world to box frame, the matrix trimesh.bounds.oriented_bounds
        returns: it moves the box's center to the origin and its axes onto x, y, z
        (rows: the axes; translation -axes @ center). Exact inverse of transform
        only up to the axes' orthonormality (~1e-16)."""
        inverse = np.eye(4)
        inverse[:3, :3] = self._axes
        inverse[:3, 3] = -(self._axes @ self._center)
        return inverse

    def to_trimesh(self):
        """The box as a closed 12-triangle trimesh.Trimesh (its 8 corners(), rounded to nearest)."""
        from ._meshes import BOX_TRIANGLES as _BOX_TRIANGLES
        from ._meshes import obb_box_vertices as _box

        return _trimesh_of(_box(self), _BOX_TRIANGLES)

    def to_open3d(self):
        """An open3d.geometry.OrientedBoundingBox: center, R = axes.T (Open3D's R holds
        the axes as columns) and extent = extents (Open3D's extent is the full size)."""
        return _import_open3d().geometry.OrientedBoundingBox(
            self._center.copy(), np.ascontiguousarray(self._axes.T), 2.0 * self._half
        )

    def contains(self, points) -> np.ndarray:
        """Bool array (n,): which points satisfy the three slabs, evaluated in float64.

        Points within a few ulps of a face may be misjudged (the guarantee is
        exact; this check is not). Cost O(n), in chunks of 65536 points.
        """
        return Kdop(self._axes, self._lo, self._hi).contains(points)  # the same three slabs

    def corners(self) -> np.ndarray:
        """(8, 3) float64: corner j = center + sum_i s_i half_extents[i] axes[i],
        s_i = +1 when bit i of j is set, else -1 (rounded to nearest)."""
        signs = np.array([[1.0 if (j >> i) & 1 else -1.0 for i in range(3)] for j in range(8)])
        return self._center + (signs * self._half) @ self._axes

    def to_dict(self) -> dict:
        """JSON-ready: {"kind": "obb", "method", "center", "axes", "half_extents", "lo", "hi"}."""
        return {
            "kind": "obb",
            "method": self._method,
            "center": self._center.tolist(),
            "axes": self._axes.tolist(),
            "half_extents": self._half.tolist(),
            "lo": self._lo.tolist(),
            "hi": self._hi.tolist(),
        }

    def __repr__(self) -> str:
        return (
            f"Obb(method={self._method!r}, center={_short(self._center)}, "
            f"half_extents={_short(self._half)}, volume={self.volume:.6g})"
        )


def _obb_from_core(arrays: tuple, method: str) -> Obb:
    """An Obb of _core's (center, axes, half_extents, lo, hi), read-only float64
    arrays, and a checked method name, taken as they are."""
    box = _new(Obb)
    box._center, box._axes, box._half, box._lo, box._hi = arrays
    box._method = method
    return box


def _method_name(method) -> str:
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    if method not in OBB_METHODS:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(OBB_METHODS)}")
    return method


def obb(points, method="dito26", *, target=None, threads=None, nan_policy="raise") -> Obb:
    """An oriented bounding box of `points` (methods: see bvkit.OBB_METHODS).

    Guarantee: every point lies in the box exactly, in both forms (slabs and
    center/axes/half_extents), with the stored float64 values; the same bits
    for every target and thread count; for "dito14", "dito26" and "aabb" the
    same box for any order of the points; a DiTO box is never larger than
    the AABB. Cost: DiTO two passes, O(n k) (the k-DOP, a scan of the few
    blocks holding its extremes, then the frames' axes, skipping blocks that
    cannot widen them); "pca" two passes and a covariance pass in double;
    "aabb" one.
    nan_policy: as for bvkit.aabb ("raise", or "omit" to drop rows with a NaN
    or infinite coordinate first).
    """
    if nan_policy is RAISE:  # the fast path for plain arguments (as bvkit._single's)
        result = _core.obb_try(points, method, target, threads)
        if result is not None:  # _obb_from_core, inlined: a call is a tenth of the overhead
            box = _new(Obb)
            box._center, box._axes, box._half, box._lo, box._hi = result
            box._method = method
            return box
    array, _ = apply_nan_policy(as_points(points), nan_policy)
    name = _method_name(method)
    return _obb_from_core(_core.obb(array, name, target_name(target), thread_count(threads)), name)


def obb_batch(
    points,
    offsets,
    method="dito26",
    *,
    indices=None,
    target=None,
    threads=None,
    nan_policy="raise",
):
    """Oriented boxes of m objects in one call (the batch rules and nan_policy: bvkit._batch).

    Returns:
      ObbBatch (centers (m, 3), axes (m, 3, 3), half_extents (m, 3)), float64;
      row i equals bvkit.obb(object i, method) bit for bit. Empty objects:
      center 0, identity axes, half_extents -1. Also .extents, .volumes.
    """
    array, offset_array, index_array = _prepared(points, offsets, indices, nan_policy)
    name = _method_name(method)
    return ObbBatch(
        *_core.obb_batch(
            array, offset_array, index_array, name, target_name(target), thread_count(threads)
        )
    )
