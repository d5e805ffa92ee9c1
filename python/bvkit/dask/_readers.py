"""Lazy point-cloud readers for bvkit.dask: one dask chunk per file or Zarr chunk.

Only headers are read when the array is built; each file is read by its own
task, when a pass needs it (and again by the next pass unless persisted).
"""

from __future__ import annotations

import os

import dask
import dask.array as da
import numpy as np

__all__ = ["from_npy_files", "from_ply_files", "from_zarr"]

_PLY_TYPES = {
    "char": "i1",
    "int8": "i1",
    "uchar": "u1",
    "uint8": "u1",
    "short": "i2",
    "int16": "i2",
    "ushort": "u2",
    "uint16": "u2",
    "int": "i4",
    "int32": "i4",
    "uint": "u4",
    "uint32": "u4",
    "float": "f4",
    "float32": "f4",
    "double": "f8",
    "float64": "f8",
}


def _paths(paths) -> list:
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [os.fspath(p) for p in paths]
    if not paths:
        raise ValueError("no files given")
    return paths


def _npy_header(path: str):
    with open(path, "rb") as f:
        version = np.lib.format.read_magic(f)
        if version == (1, 0):
            shape, _, dtype = np.lib.format.read_array_header_1_0(f)
        else:
            shape, _, dtype = np.lib.format.read_array_header_2_0(f)
    if len(shape) != 2 or shape[1] != 3:
        raise ValueError(f"{path}: points must have shape (n, 3), got {shape}")
    return shape, dtype


def _load_npy(path: str) -> np.ndarray:
    return np.load(path, allow_pickle=False)


def from_npy_files(paths) -> da.Array:
    """A dask array of the (n_i, 3) arrays in `paths` (.npy files), concatenated in order.

    One chunk per file; only the headers are read now. All files must share
    one dtype (a float32 and a float64 file would be promoted to float64).
    """
    pieces = []
    for path in _paths(paths):
        shape, dtype = _npy_header(path)
        load = dask.delayed(_load_npy, pure=True)(path)
        pieces.append(da.from_delayed(load, shape=shape, dtype=dtype))
    return pieces[0] if len(pieces) == 1 else da.concatenate(pieces, axis=0)


def _ply_header(path: str):
    """(vertex count, byte offset of the vertex data or None, structured dtype or None).

    The offset and dtype are given for binary files whose first element is the
    vertex element with fixed-size properties; other layouts read through trimesh.
    """
    with open(path, "rb") as f:
        if f.readline().strip() != b"ply":
            raise ValueError(f"{path}: not a PLY file")
        fmt, elements = None, []
        while True:
            line = f.readline()
            if not line:
                raise ValueError(f"{path}: PLY header has no end_header")
            words = line.decode("ascii", "replace").split()
            if not words:
                continue
            if words[0] == "format":
                fmt = words[1]
            elif words[0] == "element":
                elements.append((words[1], int(words[2]), []))
            elif words[0] == "property" and elements:
                elements[-1][2].append(words[1:])
            elif words[0] == "end_header":
                break
        offset = f.tell()
    vertex = next((e for e in elements if e[0] == "vertex"), None)
    if vertex is None:
        raise ValueError(f"{path}: PLY file has no vertex element")
    names = [p[-1] for p in vertex[2]]
    if not all(c in names for c in "xyz"):
        raise ValueError(f"{path}: PLY vertex element has no x, y, z properties")
    simple = (
        fmt in ("binary_little_endian", "binary_big_endian")
        and elements[0][0] == "vertex"
        and all(p[0] != "list" and p[0] in _PLY_TYPES for p in vertex[2])
    )
    if not simple:
        return vertex[1], None, None
    order = "<" if fmt == "binary_little_endian" else ">"
    dtype = np.dtype([(p[-1], order + _PLY_TYPES[p[0]]) for p in vertex[2]])
    return vertex[1], offset, dtype


def _ply_coord_dtype(dtype) -> np.dtype:
    if dtype is None:  # read through trimesh: vertices come as float64
        return np.dtype(np.float64)
    kinds = {dtype[c].str[1:] for c in "xyz"}
    return np.dtype(np.float32) if kinds == {"f4"} else np.dtype(np.float64)


def _load_ply(path: str, count: int, offset, dtype, out_dtype) -> np.ndarray:
    if dtype is None:
        from ..io import load_points

        points = np.asarray(load_points(path), dtype=out_dtype)
    else:
        records = np.fromfile(path, dtype=dtype, count=count, offset=offset)
        points = np.empty((count, 3), dtype=out_dtype)
        for c, name in enumerate("xyz"):
            points[:, c] = records[name]  # native byte order, exact widening
    if points.shape != (count, 3):
        raise ValueError(f"{path}: expected {count} vertices, read {points.shape[0]}")
    return points


def from_ply_files(paths) -> da.Array:
    """A dask array of the vertices of the PLY files in `paths`, concatenated in order.

    One chunk per file; only headers are read now. Binary files with the
    vertex element first are read directly (x, y, z as stored: float32 stays
    float32); other layouts (ASCII, vertices after faces) through trimesh.
    """
    pieces = []
    for path in _paths(paths):
        count, offset, dtype = _ply_header(path)
        out_dtype = _ply_coord_dtype(dtype)
        load = dask.delayed(_load_ply, pure=True)(path, count, offset, dtype, out_dtype)
        pieces.append(da.from_delayed(load, shape=(count, 3), dtype=out_dtype))
    return pieces[0] if len(pieces) == 1 else da.concatenate(pieces, axis=0)


def from_zarr(source, component=None) -> da.Array:
    """A dask array over an (n, 3) Zarr array (a path, URL, store or zarr.Array).

    Zarr's chunks become dask chunks, except that chunks split along columns
    are joined (rechunked lazily) so each chunk holds whole rows.
    """
    x = da.from_zarr(source, component=component)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"points must have shape (n, 3), got {x.shape}")
    if x.numblocks[1] != 1:
        x = x.rechunk({1: 3})
    return x
