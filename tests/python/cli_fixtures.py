"""Small input files for the command-line tests (tests/python/test_cli_*.py)."""

from __future__ import annotations

import numpy as np
import trimesh

FORMATS = ("ply", "obj", "stl", "off", "glb")


def small_mesh(seed: int = 5) -> trimesh.Trimesh:
    """A 162-vertex icosphere, squashed, jittered and moved off the origin (fixed seed)."""
    mesh = trimesh.creation.icosphere(subdivisions=2)
    rng = np.random.default_rng(seed)
    vertices = mesh.vertices * (2.0, 1.0, 0.5) + rng.normal(scale=0.02, size=mesh.vertices.shape)
    return trimesh.Trimesh(vertices + (3.0, -1.0, 0.25), mesh.faces, process=False)


def write_inputs(folder, name: str = "blob") -> dict:
    """{format: path} of the small mesh in every format, plus "npy" (its float32 vertices)."""
    mesh = small_mesh()
    paths = {}
    for fmt in FORMATS:
        paths[fmt] = folder / f"{name}.{fmt}"
        mesh.export(paths[fmt])
    paths["npy"] = folder / f"{name}.npy"
    np.save(paths["npy"], mesh.vertices.astype(np.float32))
    return paths


def loaded_points(path) -> np.ndarray:
    """The vertices of `path` as trimesh (or numpy) reads them: the reference for the CLI."""
    if str(path).endswith(".npy"):
        return np.load(path)
    loaded = trimesh.load(str(path), process=False)
    if isinstance(loaded, trimesh.Scene):
        loaded = loaded.to_geometry()
    return np.asarray(loaded.vertices)
