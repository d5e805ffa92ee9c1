"""The batch functions' results: named tuples with the volumes' derived values.

Each is a ``typing.NamedTuple``, so it unpacks as the plain tuples the batch
functions returned before (``lo, hi = bvkit.aabb_batch(...)``), indexes the
same way (``result[0]``) and also has names: ``.lo``/``.hi``,
``.centers``/``.radii``, ``.centers``/``.axes``/``.half_extents``. The
properties beyond the fields (extents, volumes, ...) are computed on access in
float64 (rounded to nearest), row i for object i; an empty object's volume is
0 (its extents are negative: hi = -inf, lo = +inf or radius -1).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["AabbBatch", "KdopBatch", "SphereBatch", "ObbBatch"]


class AabbBatch(NamedTuple):
    """aabb_batch's result: lo, hi of shape (m, 3)."""

    lo: np.ndarray
    hi: np.ndarray

    @property
    def extents(self) -> np.ndarray:
        """(m, 3) hi - lo, the full edge lengths."""
        return self.hi - self.lo

    @property
    def centers(self) -> np.ndarray:
        """(m, 3) (lo + hi) / 2 (NaN for an empty object)."""
        with np.errstate(invalid="ignore"):
            return (self.lo + self.hi) * 0.5

    @property
    def volumes(self) -> np.ndarray:
        """(m,) the boxes' volumes, 0 for an empty object."""
        extents = self.extents
        return np.where(np.all(extents >= 0, axis=1), np.prod(np.maximum(extents, 0), axis=1), 0.0)


class KdopBatch(NamedTuple):
    """kdop_batch's result: lo, hi of shape (m, d) along bvkit.kdop_normals(k)."""

    lo: np.ndarray
    hi: np.ndarray

    @property
    def widths(self) -> np.ndarray:
        """(m, d) hi - lo per slab."""
        return self.hi - self.lo


class SphereBatch(NamedTuple):
    """sphere_batch's result: centers (m, 3) and radii (m,)."""

    centers: np.ndarray
    radii: np.ndarray

    @property
    def volumes(self) -> np.ndarray:
        """(m,) 4/3 pi r^3, 0 for an empty object (radius -1)."""
        r = np.maximum(self.radii, 0.0)
        return (4.0 / 3.0) * np.pi * r * r * r


class ObbBatch(NamedTuple):
    """obb_batch's result: centers (m, 3), axes (m, 3, 3) (rows), half_extents (m, 3)."""

    centers: np.ndarray
    axes: np.ndarray
    half_extents: np.ndarray

    @property
    def extents(self) -> np.ndarray:
        """(m, 3) 2 * half_extents, the full edge lengths (negative for an empty object)."""
        return 2.0 * self.half_extents

    @property
    def volumes(self) -> np.ndarray:
        """(m,) 8 * prod(half_extents), as Obb.volume; 0 for an empty object."""
        h = self.half_extents
        return np.where(np.all(h >= 0, axis=1), 8.0 * h[:, 0] * h[:, 1] * h[:, 2], 0.0)
