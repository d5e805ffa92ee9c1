"""Reading the CLI's input files: meshes and point clouds, with one-line errors.

load() turns every way a file can be unusable (missing, a folder, unreadable,
no vertices, NaN or infinite coordinates, a wrong .npy shape or dtype) into a
CliError whose message names the file and the problem, so the command line can
print one line and exit non-zero instead of a traceback.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bvkit.io import MESH_SUFFIXES  # read with trimesh; .npy is read with numpy


class CliError(Exception):
    """A user-facing error: the CLI prints its message on one line and exits with 1."""


@dataclass
class Input:
    """One loaded file: its name (stem), its points as stored, and its triangles (or None)."""

    path: Path
    name: str
    points: np.ndarray
    triangles: np.ndarray | None

    @property
    def n_triangles(self) -> int:
        return 0 if self.triangles is None else len(self.triangles)


def thread_list(values) -> list:
    """The sorted distinct thread counts of a --threads option (strings)."""
    try:
        threads = sorted({int(t) for t in values})
    except ValueError:
        raise CliError(f"--threads takes positive integers, got {','.join(values)}") from None
    if threads[0] < 1:
        raise CliError("--threads takes positive integers")
    return threads


def _read_npy(path: Path):
    try:
        array = np.load(path, allow_pickle=False)
    except Exception as error:  # noqa: BLE001 - numpy raises ValueError, OSError, EOFError, ...
        raise CliError(f"{path}: not a readable .npy file ({error})") from None
    if array.ndim != 2 or array.shape[1] != 3:
        raise CliError(f"{path}: a .npy input must be an (n, 3) array, got shape {array.shape}")
    if array.dtype.kind not in "fiu":
        raise CliError(f"{path}: a .npy input must hold numbers, got dtype {array.dtype}")
    return array, None


def _read_mesh(path: Path):
    try:
        import trimesh
    except ImportError:
        raise CliError("reading mesh files needs trimesh: pip install 'bvkit[cli]'") from None
    try:
        loaded = trimesh.load(str(path), process=False)
    except Exception as error:  # noqa: BLE001 - trimesh raises many types on malformed files
        raise CliError(f"{path}: cannot read it as a mesh ({error})") from None
    if isinstance(loaded, trimesh.Scene):
        if len(loaded.geometry) == 0:
            raise CliError(f"{path}: the file holds no geometry")
        loaded = (
            loaded.to_geometry()
            if hasattr(loaded, "to_geometry")
            else loaded.dump(concatenate=True)
        )
    vertices = getattr(loaded, "vertices", None)
    faces = getattr(loaded, "faces", None)
    points = None if vertices is None else np.asarray(vertices)
    triangles = None if faces is None or len(faces) == 0 else np.asarray(faces, dtype=np.int64)
    return points, triangles


def load(path_text: str) -> Input:
    """The points (as stored, no vertex merged or dropped) and triangles of one input file.

    Raises CliError for a missing or unreadable file, an unknown suffix, no
    vertices, or a NaN or infinite coordinate (the message names the first such row).
    """
    path = Path(path_text)
    if not path.exists():
        raise CliError(f"{path}: no such file")
    if path.is_dir():
        raise CliError(f"{path}: is a folder, not a mesh or .npy file")
    suffix = path.suffix.lower()
    if suffix == ".npy":
        points, triangles = _read_npy(path)
    elif suffix in MESH_SUFFIXES:
        points, triangles = _read_mesh(path)
    else:
        kinds = ", ".join(MESH_SUFFIXES + (".npy",))
        raise CliError(f"{path}: unknown file type {suffix or '(none)'!r}; bvkit reads {kinds}")
    if points is None or points.size == 0:
        raise CliError(f"{path}: the file has no vertices")
    bad = ~np.isfinite(points).all(axis=1)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise CliError(
            f"{path}: vertex {row} is not finite ({_row(points[row])}); "
            f"{int(bad.sum())} such vertices in all"
        )
    return Input(path=path, name=path.stem, points=points, triangles=triangles)


def _row(values) -> str:
    return ", ".join(str(float(v)) for v in values)


def mesh_files(folder) -> list:
    """Mesh and .npy files in `folder`, sorted by name; CliError if it is not a folder."""
    folder = Path(folder)
    if not folder.is_dir():
        raise CliError(f"{folder}: no such folder")
    return sorted(
        p for p in folder.iterdir() if p.suffix.lower() in MESH_SUFFIXES + (".npy",) and p.is_file()
    )
