"""Loading point sets from mesh files (needs trimesh: pip install 'bvkit[mesh]').

trimesh is imported on first use only, so ``import bvkit`` stays light.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

__all__ = ["load_points", "meshes_dir", "mesh_files"]

#: File types listed by mesh_files().
MESH_SUFFIXES = (".ply", ".obj", ".off", ".stl", ".glb", ".gltf")


def _trimesh():
    try:
        import trimesh
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ImportError("reading mesh files needs trimesh: pip install 'bvkit[mesh]'") from error
    return trimesh


def load_points(path) -> np.ndarray:
    """The vertices of a mesh or point-cloud file as an (n, 3) array, as stored.

    Loads with ``trimesh.load(path, process=False)``: no vertex is merged or
    dropped, unreferenced vertices included (they count for bounding volumes
    of the point set). A scene is flattened with its transforms applied.
    """
    trimesh = _trimesh()
    loaded = trimesh.load(path, process=False)
    if isinstance(loaded, trimesh.Scene):
        loaded = loaded.dump(concatenate=True)
    vertices = getattr(loaded, "vertices", None)
    if vertices is None:
        raise ValueError(f"{path}: trimesh found no vertices in it")
    return np.asarray(vertices)


def meshes_dir() -> Path:
    """The shared benchmark meshes: $BVKIT_MESHES, default ../shared/meshes.

    The default is relative to the current directory: right when run from the
    repository root.
    """
    return Path(os.environ.get("BVKIT_MESHES", os.path.join("..", "shared", "meshes")))


def mesh_files(folder=None) -> list:
    """Mesh files in `folder` (default meshes_dir()), sorted by name; [] if it is missing."""
    folder = Path(folder) if folder is not None else meshes_dir()
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.iterdir() if p.suffix.lower() in MESH_SUFFIXES)
