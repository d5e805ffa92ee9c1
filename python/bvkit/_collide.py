"""Mesh-mesh collision: ``bvkit.collide`` and ``bvkit.self_collide``.

The queries run in C++ (``bvkit::Collide``, docs/collide.md) with the GIL
released, on the trees as built: nothing is copied or rebuilt per call, and
several Python threads may query the same trees at once. A ``Bvh`` made by
``bvkit.bvh`` remembers (by reference) the vertex array it was built on or
last refit with; a tree loaded from bytes does not, so pass ``(tree,
vertices)`` instead. Changing that array in place without ``refit`` leaves
the volumes bounding the old positions, and pairs may then be missed.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._bvh import Bvh
from ._obb import Obb
from ._options import thread_count
from ._points import as_points
from ._volumes import Aabb, Kdop, Sphere

__all__ = ["collide", "overlap", "self_collide"]


def _side(x, name):
    """(core tree, vertex array) of a Bvh or a (Bvh, vertices) pair."""
    if isinstance(x, Bvh):
        tree, vertices = x, x._vertices
        if vertices is None:
            raise ValueError(
                f"{name}: this Bvh does not hold its vertices (it was loaded from bytes); "
                f"pass ({name}, vertices) instead"
            )
        # The array it was built on or last refit with: its count is the tree's.
        if not tree._core.triangles:
            raise ValueError(f"{name}: a Bvh of points; collision needs a Bvh built with faces")
        return tree._core, vertices
    elif isinstance(x, tuple) and len(x) == 2 and isinstance(x[0], Bvh):
        tree, vertices = x[0], as_points(x[1], f"{name} vertices")
    else:
        raise TypeError(
            f"{name} must be a bvkit.Bvh or a (Bvh, vertices) pair, got {type(x).__name__}"
        )
    if not tree._core.triangles:
        raise ValueError(f"{name}: a Bvh of points; collision needs a Bvh built with faces")
    if vertices.shape[0] != tree._core.vertex_count:
        raise ValueError(
            f"{name}: {vertices.shape[0]} vertices given, but the tree was built on "
            f"{tree._core.vertex_count}"
        )
    return tree._core, vertices


# numpy's one float64 descriptor (an equal but distinct one takes the long way below).
_FLOAT64 = np.dtype(np.float64)


def _float64(value, shape, what):
    # A float64 C-contiguous array of the shape is used as it is (the common call).
    if (
        type(value) is np.ndarray
        and value.dtype is _FLOAT64
        and value.shape == shape
        and value.flags.c_contiguous
    ):
        return value
    try:
        array = np.asarray(value)
    except (TypeError, ValueError) as error:
        raise TypeError(f"{what} must be a numeric array: {error}") from None
    if array.dtype.kind not in "iuf" or array.dtype == np.bool_:
        raise TypeError(f"{what} must be a numeric array, got dtype {array.dtype}")
    if array.shape != shape:
        raise ValueError(f"{what} must have shape {shape}, got {array.shape}")
    return np.ascontiguousarray(array, dtype=np.float64)


def motion_arrays(transform):
    """(R or the 4x4, t or None), C-contiguous float64, for the C++ call (which reads
    them flat); None, None for no motion."""
    if transform is None:
        return None, None
    if isinstance(transform, (tuple, list)) and len(transform) == 2:
        r = _float64(transform[0], (3, 3), "transform's R")
        t = _float64(transform[1], (3,), "transform's t")
        return r, t
    if (
        isinstance(transform, (str, bytes))
        or not hasattr(transform, "__len__")
        and not hasattr(transform, "__array__")
    ):
        raise TypeError(f"transform must be a 4x4 matrix or (R, t), got {type(transform).__name__}")
    return _float64(transform, (4, 4), "transform"), None


def collide(a, b, *, transform=None, first=False, threads=None):
    """Every intersecting triangle pair of two triangle trees, exactly.

    a, b: ``bvkit.Bvh`` trees built with faces (any volume types, also
    different ones), or ``(Bvh, vertices)`` pairs. transform: b's rigid motion
    into a's frame, a 4x4 matrix ``[R t; 0 0 0 1]`` or a pair ``(R, t)``; R
    must be orthonormal within 1e-6 with det +1 (else ValueError). Returns an
    (m, 2) int64 array of (a's triangle, b's triangle), sorted, in the
    original face numbering; with ``first=True`` a bool, as soon as one pair
    is found. Touching triangles (a shared point) count as intersecting; the
    answer is exact for b's vertices moved as ``R v + t`` rounded to double,
    and the same for every volume type and thread count.
    """
    if not isinstance(first, (bool, np.bool_)):
        raise TypeError(f"first must be a bool, got {first!r}")
    core_a, va = _side(a, "a")
    core_b, vb = _side(b, "b")
    r, t = motion_arrays(transform)
    return _core.collide(core_a, va, core_b, vb, r, t, bool(first), thread_count(threads))


def self_collide(tree, *, threads=None):
    """Pairs (i, j), i < j, of intersecting triangles of one mesh that share no vertex index.

    For a deforming mesh: ``tree.refit(new_vertices)``, then this. Returns a
    sorted (m, 2) int64 array.
    """
    core, vertices = _side(tree, "tree")
    return _core.self_collide(core, vertices, thread_count(threads))


def overlap(tree, volume):
    """The triangles (original indices, sorted int64) of a triangle tree that meet a volume.

    volume: a ``bvkit.Aabb``, ``Sphere``, ``Obb`` or ``Kdop`` (closed:
    touching counts). Exact for an Aabb; for the others every triangle that
    meets the volume is returned, and triangles within rounding of it may be
    too (an OBB or sphere: within about 2^-34 of the coordinates' magnitude;
    a k-DOP: any its slabs, the triangle's normal and edge x axis directions
    do not separate from it). tree: a Bvh or a (Bvh, vertices) pair.
    """
    core, vertices = _side(tree, "tree")
    if isinstance(volume, Aabb):
        kind, values = "aabb", [volume.lo, volume.hi]
    elif isinstance(volume, Sphere):
        kind, values = "sphere", [volume.center, [volume.radius]]
    elif isinstance(volume, Obb):
        kind, values = (
            "obb",
            [volume.center, np.ravel(volume.axes), volume.half_extents, volume.lo, volume.hi],
        )
    elif isinstance(volume, Kdop):
        kind, values = "kdop", [np.ravel(volume.normals), volume.lo, volume.hi]
    else:
        raise TypeError(
            f"volume must be a bvkit.Aabb, Sphere, Obb or Kdop, got {type(volume).__name__}"
        )
    flat = np.ascontiguousarray(
        np.concatenate([np.ravel(np.asarray(v, dtype=np.float64)) for v in values])
    )
    return _core.overlap(core, vertices, kind, flat)
