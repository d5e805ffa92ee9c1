"""Input normalisation: whatever the caller passes -> an (n, 3) float array.

The rules, in one place (the public functions document them too):

* float32 and float64 arrays are used as they are: no copy, whatever the
  strides (a slice ``v[:, :3]`` of an interleaved ``(n, 8)`` vertex buffer, a
  reversed or Fortran-ordered array). Only a misaligned or byte-swapped array
  is copied, because the C++ kernels read native, aligned values.
* float16 is widened to float32 (exact).
* Integer arrays (signed or unsigned) are converted to float64. The conversion
  is exact for magnitudes up to 2**53; larger int64 values round.
* bool, complex, object, string, datetime and structured dtypes raise
  TypeError, as does extended precision (``np.longdouble``, float96/float128
  on x86 Linux): rounding it to float64 would void the containment guarantee,
  so convert explicitly (``points.astype(np.float64)``) if you accept that.
  Where np.longdouble is only 64 bits (Windows, Arm macOS) it is float64.
* Lists and tuples go through ``np.asarray`` and then the rules above (a list
  of Python numbers becomes float64).
* A ``trimesh.Trimesh`` or ``trimesh.PointCloud`` (anything that is not an
  array and has a ``.vertices`` array) stands for its vertices. trimesh is not
  imported for this.
* An Open3D ``open3d.geometry.PointCloud`` stands for its ``.points``, a
  ``TriangleMesh`` for its ``.vertices`` (legacy geometry; both are
  Vector3dVector, whose buffer numpy reads in place: no copy). A tensor-API
  ``open3d.t.geometry.PointCloud`` stands for ``.point.positions``, read
  through ``.numpy()`` (no copy on the CPU device, one copy from a GPU).
  Open3D is not imported for this.

NaN and infinite coordinates are not looked for here under the default
``nan_policy="raise"``: the C++ library validates every point in its single
pass and raises ValueError naming the first bad row. ``nan_policy="omit"``
(apply_nan_policy) drops the rows with a non-finite coordinate first; that
costs one numpy pass, and a copy of the finite rows when any row is dropped.
"""

from __future__ import annotations

import numpy as np

__all__ = ["as_points", "as_normals", "as_float64_points", "apply_nan_policy", "NAN_POLICIES"]

#: The values nan_policy= accepts.
NAN_POLICIES = ("raise", "omit")

# The native float dtypes, compared by identity: numpy gives every native
# float32 / float64 array these very objects (a byte-swapped dtype is another).
_NATIVE_FLOATS = (np.dtype(np.float32), np.dtype(np.float64))


def _unwrap_geometry(points):
    """A trimesh or Open3D geometry (duck-typed: a non-array with .vertices, or
    an Open3D type with .points or .point.positions) -> its vertex array."""
    if isinstance(points, np.ndarray):
        return points
    vertices = getattr(points, "vertices", None)
    if vertices is not None:  # trimesh.Trimesh, trimesh.PointCloud, open3d TriangleMesh
        return vertices
    if type(points).__module__.startswith("open3d"):
        if hasattr(points, "points"):  # open3d.geometry.PointCloud: a Vector3dVector
            return points.points
        attributes = getattr(points, "point", None)  # open3d.t.geometry.PointCloud
        if attributes is not None and "positions" in attributes:
            return attributes["positions"].cpu().numpy()
    return points


def _as_numeric_array(values, name: str) -> np.ndarray:
    """np.asarray(values) with the dtype rules of the module docstring applied."""
    try:
        array = np.asarray(values)
    except (ValueError, TypeError) as error:  # ragged nested lists, odd objects
        raise ValueError(
            f"{name} must have shape (n, 3): cannot make an array of it ({error})"
        ) from None
    kind, size = array.dtype.kind, array.dtype.itemsize
    if kind == "f":
        if size == 2:
            return array.astype(np.float32)
        if size > 8:
            raise TypeError(
                f"{name} has dtype {array.dtype} (np.longdouble): extended precision is not "
                "supported (converting it to float64 rounds; do that explicitly, "
                ".astype(np.float64), if you accept it)"
            )
        return array
    if kind in "iu":
        return array.astype(np.float64)
    raise TypeError(f"{name} must be a numeric (float or integer) array, got dtype {array.dtype}")


def _check_shape(array: np.ndarray, name: str, rows: str) -> None:
    if array.size == 0 and (array.ndim == 1 or (array.ndim == 2 and array.shape[1] == 3)):
        raise ValueError(f"{name} is empty")
    if array.ndim != 2 or array.shape[1] != 3:
        hint = " (one point needs shape (1, 3))" if array.shape == (3,) else ""
        raise ValueError(f"{name} must have shape ({rows}, 3), got {array.shape}{hint}")


def as_points(points, name: str = "points") -> np.ndarray:
    """The (n, 3) float32 or float64 array the C++ library reads, copying only if needed.

    Raises TypeError for non-numeric input and ValueError for an empty array or
    a wrong shape. Cost: O(1) for float32/float64 arrays, one conversion pass
    otherwise.
    """
    if (
        type(points) is np.ndarray
        and points.ndim == 2
        and points.shape[1] == 3
        and points.shape[0] > 0
        and (points.dtype is _NATIVE_FLOATS[0] or points.dtype is _NATIVE_FLOATS[1])
        and points.flags.aligned
    ):
        return points  # what the checks below return for it, at a fraction of the cost
    array = _as_numeric_array(_unwrap_geometry(points), name)
    _check_shape(array, name, "n")
    if not array.dtype.isnative:
        array = array.astype(array.dtype.newbyteorder("="))
    if array.dtype not in (np.float32, np.float64):  # a longdouble that is 64-bit
        array = array.astype(np.float64)
    if not array.flags.aligned:
        array = np.ascontiguousarray(array)
    return array


def as_float64_points(points, name: str = "points") -> np.ndarray:
    """As as_points, widened to float64 (exact) for evaluation in numpy."""
    return as_points(points, name).astype(np.float64, copy=False)


def as_normals(normals) -> np.ndarray:
    """Caller-given k-DOP directions as a C-contiguous (m, 3) float64 array.

    Finiteness and non-zero length are checked by the C++ library (which
    normalises each direction); its message names the bad row.
    """
    array = _as_numeric_array(normals, "normals")
    _check_shape(array, "normals", "m")
    return np.ascontiguousarray(array, dtype=np.float64)


def apply_nan_policy(array: np.ndarray, nan_policy, name: str = "points"):
    """(points to compute on, original row of each of them or None) under `nan_policy`.

    "raise" returns the array untouched (the C++ library rejects non-finite
    rows, naming the first). "omit" keeps the rows whose three coordinates are
    all finite: the array itself if every row is (no copy), else a compacted
    copy, with the int64 original row numbers so that indices the library
    returns (k-DOP extremes, sphere support) can be mapped back. Raises
    ValueError for an unknown policy or when no finite row is left; TypeError
    for a non-str policy. Cost: O(1) for "raise"; one pass (plus the copy) for "omit".
    """
    if not isinstance(nan_policy, str):
        raise TypeError(f"nan_policy must be 'raise' or 'omit', got {nan_policy!r}")
    if nan_policy == "raise":
        return array, None
    if nan_policy != "omit":
        raise ValueError(f"nan_policy must be 'raise' or 'omit', got {nan_policy!r}")
    keep = np.isfinite(array).all(axis=1)
    if keep.all():
        return array, None
    rows = np.flatnonzero(keep)
    if rows.size == 0:
        raise ValueError(
            f"{name} has no finite row: all {array.shape[0]} rows have a NaN or infinite "
            "coordinate (nan_policy='omit' drops them)"
        )
    return array[rows], rows.astype(np.int64)
