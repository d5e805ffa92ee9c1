"""Closed triangle meshes of the volumes (boxes, spheres, oriented boxes):
what to_trimesh() returns and what the command line draws and exports.

Boxes number their corners around the bottom face, then the top
(box_vertices); BOX_TRIANGLES are outward-facing, BOX_EDGES the 12 edges.
"""

from __future__ import annotations

import numpy as np

# fmt: off
BOX_TRIANGLES = np.array(
    [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
     [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]],
    dtype=np.int64,
)
BOX_EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
             (0, 4), (1, 5), (2, 6), (3, 7)]
# fmt: on


def box_vertices(lo, hi) -> np.ndarray:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    # fmt: off
    return np.array(
        [[lo[0], lo[1], lo[2]], [hi[0], lo[1], lo[2]], [hi[0], hi[1], lo[2]], [lo[0], hi[1], lo[2]],
         [lo[0], lo[1], hi[2]], [hi[0], lo[1], hi[2]], [hi[0], hi[1], hi[2]], [lo[0], hi[1], hi[2]]]
    )
    # fmt: on


# Obb.corners() numbers corner j by its bits (bit i set: + along axes[i]);
# box_vertices goes around the bottom face, then the top.
_CORNER_ORDER = [0, 1, 3, 2, 4, 5, 7, 6]


def obb_box_vertices(volume) -> np.ndarray:
    return volume.corners()[_CORNER_ORDER]


def _icosphere(subdivisions: int = 3):
    """(vertices on the unit sphere, triangles): a subdivided icosahedron, outward-facing."""
    g = (1.0 + 5.0**0.5) / 2.0
    # fmt: off
    v = [[-1, g, 0], [1, g, 0], [-1, -g, 0], [1, -g, 0], [0, -1, g], [0, 1, g],
         [0, -1, -g], [0, 1, -g], [g, 0, -1], [g, 0, 1], [-g, 0, -1], [-g, 0, 1]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    # fmt: on
    vertices = [np.array(p, float) / np.linalg.norm(p) for p in v]
    for _ in range(subdivisions):
        midpoint: dict = {}

        def mid(a, b, midpoint=midpoint):  # bound now: one dict per level
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                m = vertices[a] + vertices[b]
                vertices.append(m / np.linalg.norm(m))
                midpoint[key] = len(vertices) - 1
            return midpoint[key]

        f = [
            t
            for a, b, c in f
            for t in (
                [a, mid(a, b), mid(c, a)],
                [b, mid(b, c), mid(a, b)],
                [c, mid(c, a), mid(b, c)],
                [mid(a, b), mid(b, c), mid(c, a)],
            )
        ]
    return np.array(vertices), np.array(f, dtype=np.int64)


def sphere_polyhedron(center, radius, subdivisions: int = 3):
    """(vertices, triangles) of a polyhedron that contains the ball: an icosphere scaled so
    that every face plane is at least `radius` from the center (with a 1e-9 relative margin
    for the float64 arithmetic)."""
    unit, triangles = _icosphere(subdivisions)
    tri = unit[triangles]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    inradius = float(np.min(np.abs(np.einsum("ij,ij->i", normals, tri[:, 0]))))
    scale = float(radius) / inradius * (1.0 + 1e-9)
    return np.asarray(center, float) + unit * scale, triangles
