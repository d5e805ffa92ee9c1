"""Bounding volume hierarchies: ``bvkit.bvh`` and the ``Bvh`` it returns.

The tree lives in C++ (``bvkit::Bvh``, docs/bvh.md); this module validates
the arguments, passes the vertex array zero-copy (the GIL is released for the
build and the refit) and exposes the flat node layout as numpy arrays.
"""

from __future__ import annotations

import numbers
import os

import numpy as np

from . import _core
from ._options import target_name, thread_count
from ._points import as_normals, as_points

__all__ = ["Bvh", "bvh", "BVH_VOLUMES", "BVH_SPLITS"]

#: The names bv= accepts (a custom k-DOP: bv="kdop" with normals=).
BVH_VOLUMES = (
    "aabb",
    "kdop6",
    "kdop14",
    "kdop18",
    "kdop26",
    "kdop98",
    "sphere:ritter",
    "sphere:epos6",
    "sphere:epos14",
    "sphere:epos26",
    "sphere:epos98",
    "sphere:exact",
    "obb:dito26",
    "obb:dito14",
    "obb:pca",
)
#: The names split= accepts.
BVH_SPLITS = ("sah", "median")

_INT32_MAX = 2**31 - 1


def _options(target, threads):
    return target_name(target), thread_count(threads)


def _as_faces(faces) -> np.ndarray:
    """(m, 3) int32 or int64, C-contiguous; raises TypeError/ValueError saying what is wrong."""
    try:
        array = np.asarray(faces)
    except (ValueError, TypeError) as error:
        raise ValueError(
            f"faces must have shape (m, 3): cannot make an array of it ({error})"
        ) from None
    if array.dtype.kind not in "iu":
        raise TypeError(f"faces must be an integer array, got dtype {array.dtype}")
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"faces must have shape (m, 3), got {array.shape}")
    if array.shape[0] == 0:
        raise ValueError("faces is empty")
    if (
        array.dtype.kind == "u"
        and array.dtype.itemsize == 8
        and int(array.max()) > np.iinfo(np.int64).max
    ):
        raise ValueError(f"faces holds {int(array.max())}, out of range")
    if array.dtype == np.int32 or array.dtype == np.int64:
        if not array.dtype.isnative:
            array = array.astype(array.dtype.newbyteorder("="))
        return np.ascontiguousarray(array)
    return np.ascontiguousarray(array, dtype=np.int64)


def _leaf_size(leaf_size) -> int:
    if isinstance(leaf_size, bool) or not isinstance(leaf_size, numbers.Integral):
        raise TypeError(f"leaf_size must be an int, got {leaf_size!r}")
    if leaf_size < 1:
        raise ValueError(f"leaf_size must be >= 1, got {leaf_size}")
    if leaf_size > _INT32_MAX:
        raise ValueError(f"leaf_size must be at most {_INT32_MAX}, got {leaf_size}")
    return int(leaf_size)


def _volume(bv, normals):
    if not isinstance(bv, str):
        raise TypeError(f"bv must be a str, got {type(bv).__name__}")
    if normals is not None:
        if bv not in ("kdop", "kdop26"):
            raise ValueError(f"normals= makes a custom k-DOP tree: pass bv='kdop' (got bv={bv!r})")
        return "kdop", as_normals(normals)
    if bv == "sphere":
        bv = "sphere:epos26"
    elif bv == "obb":
        bv = "obb:dito26"
    if bv not in BVH_VOLUMES:
        raise ValueError(
            f"unknown bv {bv!r}; expected one of {', '.join(BVH_VOLUMES)} (or 'kdop' with normals=)"
        )
    return bv, None


def bvh(
    mesh_or_points,
    faces=None,
    *,
    bv="kdop26",
    leaf_size=4,
    split="sah",
    target=None,
    threads=None,
    normals=None,
) -> "Bvh":
    """A bounding volume hierarchy over a triangle mesh or a point set.

    mesh_or_points: an (n, 3) float32/float64 vertex array (any strides, read
    without a copy), a ``trimesh.Trimesh`` (its vertices and faces) or a point
    cloud. faces: (m, 3) integer vertex indices; None makes a tree whose
    primitives are the points. bv: ``aabb``, ``kdop6|14|18|26|98``,
    ``sphere:ritter|epos6|epos14|epos26|epos98|exact``, ``obb:dito26|dito14|pca``
    (or ``kdop`` with ``normals=``, an (m, 3) array of directions). split:
    ``"sah"`` (binned SAH on centroids) or ``"median"`` (the median along the
    widest centroid extent). Every node's volume contains every vertex under
    it exactly; the tree is the same bit for bit for any target and thread count.
    """
    if faces is None and not isinstance(mesh_or_points, np.ndarray):
        mesh_faces = getattr(mesh_or_points, "faces", None)
        if mesh_faces is not None and getattr(mesh_or_points, "vertices", None) is not None:
            faces = mesh_faces
    vertices = as_points(mesh_or_points, "vertices" if faces is not None else "points")
    bv, directions = _volume(bv, normals)
    if split not in BVH_SPLITS:
        raise ValueError(f"unknown split {split!r}; expected 'sah' or 'median'")
    leaf = _leaf_size(leaf_size)
    target_name, thread_count = _options(target, threads)
    if faces is None:
        core = _core.Bvh.build_points(
            vertices, bv, directions, split, leaf, target_name, thread_count
        )
    else:
        core = _core.Bvh.build_triangles(
            vertices, _as_faces(faces), bv, directions, split, leaf, target_name, thread_count
        )
    tree = Bvh(core)
    tree._vertices = vertices  # a reference, for bvkit.collide (the C++ tree keeps none)
    return tree


class Bvh:
    """A bounding volume hierarchy (build one with ``bvkit.bvh``).

    Nodes are in depth-first order: node i's children are ``left[i] == i + 1``
    and ``right[i]`` (both -1 for a leaf), its primitives
    ``primitives[first[i] : first[i] + count[i]]`` (original triangle or point
    indices). ``nodes`` holds these arrays and ``depth``; ``volumes`` the
    per-node volumes: ``lo``, ``hi`` (float32, (nodes, slabs)) and ``normals``
    for AABB and k-DOP trees, ``center``/``radius`` for spheres, and
    ``center``/``axes``/``half_extents``/``lo``/``hi`` for OBBs.
    """

    __slots__ = ("_core", "_nodes", "_volumes", "_vertices")

    def __init__(self, core):
        if not isinstance(core, _core.Bvh):
            raise TypeError("Bvh objects come from bvkit.bvh(...) or Bvh.load(path)")
        self._core = core
        self._nodes = None
        self._volumes = None
        self._vertices = None

    @property
    def bv(self) -> str:
        return self._core.bv

    @property
    def split(self) -> str:
        return self._core.split

    @property
    def leaf_size(self) -> int:
        return self._core.leaf_size

    @property
    def node_count(self) -> int:
        return self._core.node_count

    def __len__(self) -> int:
        return self._core.node_count

    @property
    def nbytes(self) -> int:
        """Bytes of the tree: nodes, volumes, primitive order and faces."""
        return self._core.tree_bytes

    @property
    def nodes(self) -> dict:
        if self._nodes is None:
            self._nodes = self._core.nodes()
        return self._nodes

    @property
    def volumes(self) -> dict:
        if self._volumes is None:
            self._volumes = self._core.volumes()
        return self._volumes

    @property
    def primitives(self) -> np.ndarray:
        return self._core.primitives()

    @property
    def faces(self) -> np.ndarray:
        """Triangle corners in tree order (row p is the face of primitives[p])."""
        return self._core.faces()

    @property
    def origin(self) -> np.ndarray:
        """The tree-wide origin of the k-DOP projections."""
        return self._core.origin()

    def level(self, depth: int) -> np.ndarray:
        """Indices of the nodes at `depth` (root 0)."""
        return np.flatnonzero(self.nodes["depth"] == depth)

    def sah_cost(self) -> float:
        """SAH cost of the tree's boxes (traversal and intersection cost 1), relative
        to the root's area."""
        return self._core.sah_cost()

    def refit(self, vertices, *, target=None, threads=None) -> "Bvh":
        """Recomputes every node volume for moved vertices (same count); returns self.

        On a wrong count or a NaN/infinite vertex it raises ValueError and the
        tree is unchanged.
        """
        points = as_points(vertices, "vertices")
        target_name, thread_count = _options(target, threads)
        self._core.refit(points, target_name, thread_count)
        self._volumes = None
        self._vertices = points
        return self

    def to_bytes(self) -> bytes:
        return self._core.to_bytes()

    @classmethod
    def from_bytes(cls, data) -> "Bvh":
        if not isinstance(data, (bytes, bytearray, memoryview)):
            raise TypeError(f"data must be bytes, got {type(data).__name__}")
        return cls(_core.Bvh.from_bytes(bytes(data)))

    def save(self, path) -> None:
        with open(os.fspath(path), "wb") as f:
            f.write(self.to_bytes())

    @classmethod
    def load(cls, path) -> "Bvh":
        """A tree saved by save(); a truncated or foreign file raises ValueError."""
        with open(os.fspath(path), "rb") as f:
            return cls.from_bytes(f.read())

    def __reduce__(self):
        return (Bvh.from_bytes, (self.to_bytes(),))

    def __repr__(self) -> str:
        kind = "triangles" if self._core.triangles else "points"
        return (
            f"Bvh(bv={self.bv!r}, split={self.split!r}, leaf_size={self.leaf_size}, "
            f"{self._core.primitive_count} {kind}, {self.node_count} nodes)"
        )
