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

from . import _core
from ._batch import aabb_batch, kdop_batch, kdop_normals, sphere_batch
from ._bvh import BVH_VOLUMES, Bvh, bvh
from ._collide import collide, overlap, self_collide
from ._obb import OBB_METHODS, Obb, obb, obb_batch
from ._options import KDOP_SIZES, SPHERE_METHODS, targets
from ._single import aabb, kdop, kdop_extremes, sphere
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
    "collide",
    "overlap",
    "self_collide",
    "__version__",
]

del annotations  # the __future__ feature, not part of the API


def __dir__():
    return sorted(__all__ + ["dask", "io"])
