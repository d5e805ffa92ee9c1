"""``bvkit export``: a volume as a closed triangle mesh (PLY, OBJ, GLB), for any 3D viewer.

The mesh of each kind comes from its registry entry (bvkit._kinds): the k-DOP's
polytope (Kdop.polytope()), the AABB's box, and for a sphere an icosphere
scaled so that every face lies at least the radius from the center (so the
mesh contains the ball). PLY (binary, double vertices) and OBJ (17 significant
digits) keep the float64 vertices exactly. GLB can only store float32, so its
mesh is first enlarged about its vertex centroid by a relative 2^-18 (4e-6,
invisible): enough for float32 rounding to keep the input points inside except
for extreme shapes (a volume very thin compared with its distance from the
origin). The tests check that every input point lies inside each export.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bvkit.cli._load import CliError

FORMATS = {".ply": "ply", ".obj": "obj", ".glb": "glb"}


#: Relative enlargement of a GLB mesh about its centroid (see the module docstring).
GLB_GROWTH = 2.0**-18


def _ply(vertices, triangles) -> bytes:
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment bvkit export\n"
        f"element vertex {len(vertices)}\nproperty double x\nproperty double y\nproperty double z\n"
        f"element face {len(triangles)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    faces = np.zeros(len(triangles), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    faces["n"] = 3
    faces["i"] = triangles
    return header.encode() + np.ascontiguousarray(vertices, "<f8").tobytes() + faces.tobytes()


def _obj(vertices, triangles) -> bytes:
    lines = ["# bvkit export"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in triangles.tolist()]
    return ("\n".join(lines) + "\n").encode()


def _glb(vertices, triangles) -> bytes:
    try:
        import trimesh
    except ImportError:
        raise CliError("GLB export needs trimesh: pip install 'bvkit[cli]'") from None
    center = vertices.mean(axis=0)
    grown = center + (vertices - center) * (1.0 + GLB_GROWTH)
    return trimesh.Trimesh(grown, triangles, process=False).export(file_type="glb")


def export(volume_mesh, out_path) -> int:
    """Writes (vertices, triangles) to out_path (format from its suffix); returns bytes written."""
    path = Path(out_path)
    fmt = FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise CliError(
            f"{path}: unknown output format {path.suffix or '(none)'!r}; use .ply, .obj or .glb"
        )
    vertices, triangles = volume_mesh
    vertices = np.asarray(vertices, np.float64)
    triangles = np.asarray(triangles, np.int64)
    data = {"ply": _ply, "obj": _obj, "glb": _glb}[fmt](vertices, triangles)
    try:
        path.write_bytes(data)
    except OSError as error:
        raise CliError(f"{path}: cannot write it ({error.strerror or error})") from None
    return len(data)
