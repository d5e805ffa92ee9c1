"""The volume kinds the command line knows: one registry entry per kind.

Each entry (a Kind) says everything the CLI does with that kind of volume:
how to compute it, its name for the C++ timing loop, its JSON fields, a
one-line summary, its wireframe (for ``bvkit render``) and its closed mesh (for
``bvkit export``). ``bvkit compute/render/export/bench`` look kinds up here
only, so adding a kind is one ``register(Kind(...))`` call.

Extension point (for example the oriented boxes of ``bvkit.obb``): build a Kind
with a canonical name "family:variant" ("obb:dito14"), family "obb", a
``compute(points, target, threads)`` returning the volume, ``fields(volume)``
giving its JSON dict (no "kind" key; e.g. center, axes, half_extents),
``summary``, ``wireframe(volume) -> [polyline (m, 3)]`` and ``mesh(volume) ->
(vertices, triangles)``; leave ``timer`` None (bench times it with a Python
loop then) unless ``_core.time_volume`` learns its name. Then call
``register(kind, aliases=("dito14",))``, e.g. at the bottom of this module
guarded by an import of the new module.

Spec syntax accepted by parse(): the canonical name ("kdop26", "epos26",
"obb:dito14"), "family:variant" ("kdop:26", "sphere:epos26", "sphere:exact"),
or an alias ("sphere" = epos26, "box" = aabb), case-insensitive.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

import bvkit

__all__ = ["KINDS", "Kind", "names", "parse", "register"]


@dataclass(frozen=True)
class Kind:
    """One volume kind of the CLI; see the module docstring."""

    name: str  #: canonical spec, e.g. "kdop26"
    family: str  #: "aabb", "kdop", "sphere" (, "obb")
    label: str  #: for tables, e.g. "26-DOP"
    parameters: dict  #: JSON "parameters", e.g. {"k": 26}
    compute: Callable  #: (points, target, threads) -> volume
    fields: Callable  #: volume -> JSON dict (without "kind")
    summary: Callable  #: volume -> one short line
    wireframe: Callable  #: volume -> list of (m, 3) polylines
    mesh: Callable  #: volume -> (vertices (V, 3), triangles (F, 3)), closed, contains the volume
    timer: str | None = None  #: kind name for _core.time_volume; None: timed in Python
    extra: dict = field(default_factory=dict)


KINDS: dict = {}
_ALIASES: dict = {}


def register(kind: Kind, aliases=()) -> None:
    """Adds `kind` (and alias spellings) to the registry; a name already taken raises."""
    for name in (kind.name, *aliases):
        if name in KINDS or name in _ALIASES:
            raise ValueError(f"volume kind {name!r} is already registered")
    KINDS[kind.name] = kind
    for alias in aliases:
        _ALIASES[alias] = kind.name


def names() -> list:
    """The canonical kind names, in registration order."""
    return list(KINDS)


def parse(spec: str) -> Kind:
    """The Kind for a --bv spec; ValueError naming the valid kinds otherwise."""
    s = str(spec).strip().lower()
    if s in KINDS:
        return KINDS[s]
    if s in _ALIASES:
        return KINDS[_ALIASES[s]]
    if ":" in s:
        family, variant = s.split(":", 1)
        for candidate in (family + variant, variant):
            kind = KINDS.get(candidate) or KINDS.get(_ALIASES.get(candidate, ""))
            if kind is not None and kind.family == family:
                return kind
    raise ValueError(f"unknown volume kind {spec!r}; choose from {', '.join(KINDS)}")


# ---------------------------------------------------------------------------
# Geometry helpers shared by the entries.

_BOX_TRIANGLES = np.array(
    [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
     [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]],
    dtype=np.int64,
)  # fmt: skip
_BOX_EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
              (0, 4), (1, 5), (2, 6), (3, 7)]  # fmt: skip


def _box_vertices(lo, hi) -> np.ndarray:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return np.array(
        [[lo[0], lo[1], lo[2]], [hi[0], lo[1], lo[2]], [hi[0], hi[1], lo[2]], [lo[0], hi[1], lo[2]],
         [lo[0], lo[1], hi[2]], [hi[0], lo[1], hi[2]], [hi[0], hi[1], hi[2]], [lo[0], hi[1], hi[2]]]
    )  # fmt: skip


def polytope_edges(vertices: np.ndarray, triangles: np.ndarray) -> list:
    """The edges of a triangulated convex polytope that are real edges: an edge
    whose two triangles lie in one plane is a diagonal of a face and dropped."""
    if len(triangles) == 0:
        return [vertices[[i, j]] for i in range(len(vertices)) for j in range(i + 1, len(vertices))]
    tri = vertices[triangles]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = normals / np.where(lengths > 0, lengths, 1.0)
    owners: dict = {}
    for t, (a, b, c) in enumerate(triangles.tolist()):
        for u, v in ((a, b), (b, c), (c, a)):
            owners.setdefault((min(u, v), max(u, v)), []).append(t)
    edges = []
    for (u, v), faces in owners.items():
        if len(faces) == 2 and float(normals[faces[0]] @ normals[faces[1]]) > 1.0 - 1e-9:
            continue
        edges.append(vertices[[u, v]])
    return edges


def _globe(center, radius, meridians: int = 12, parallels: int = 7, steps: int = 72) -> list:
    """A wire globe: `meridians` great circles through the poles and `parallels` latitude circles."""
    c = np.asarray(center, float)
    t = np.linspace(0.0, 2.0 * np.pi, steps + 1)
    lines = []
    for i in range(meridians):
        phi = np.pi * i / meridians
        lines.append(
            c + radius * np.stack([np.cos(t) * np.cos(phi), np.cos(t) * np.sin(phi), np.sin(t)], 1)
        )
    for j in range(1, parallels + 1):
        lat = -np.pi / 2 + np.pi * j / (parallels + 1)
        ring = np.stack(
            [np.cos(t) * np.cos(lat), np.sin(t) * np.cos(lat), np.full_like(t, np.sin(lat))], 1
        )
        lines.append(c + radius * ring)
    return lines


def _icosphere(subdivisions: int = 3):
    """(vertices on the unit sphere, triangles): a subdivided icosahedron, outward-facing."""
    g = (1.0 + 5.0**0.5) / 2.0
    v = [[-1, g, 0], [1, g, 0], [-1, -g, 0], [1, -g, 0], [0, -1, g], [0, 1, g],
         [0, -1, -g], [0, 1, -g], [g, 0, -1], [g, 0, 1], [-g, 0, -1], [-g, 0, 1]]  # fmt: skip
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]  # fmt: skip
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

        f = [t for a, b, c in f for t in ([a, mid(a, b), mid(c, a)], [b, mid(b, c), mid(a, b)],
                                            [c, mid(c, a), mid(b, c)],
                                            [mid(a, b), mid(b, c), mid(c, a)])]  # fmt: skip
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


# ---------------------------------------------------------------------------
# The built-in kinds.


def _fmt(values) -> str:
    return "[" + ", ".join(f"{float(v):.6g}" for v in values) + "]"


def _aabb_kind() -> Kind:
    def fields(box):
        return {"lo": box.lo.tolist(), "hi": box.hi.tolist()}

    return Kind(
        name="aabb",
        family="aabb",
        label="AABB",
        parameters={},
        compute=lambda p, target, threads: bvkit.aabb(p, target=target, threads=threads),
        fields=fields,
        summary=lambda box: f"lo {_fmt(box.lo)} hi {_fmt(box.hi)}",
        wireframe=lambda box: [_box_vertices(box.lo, box.hi)[[i, j]] for i, j in _BOX_EDGES],
        mesh=lambda box: (_box_vertices(box.lo, box.hi), _BOX_TRIANGLES.copy()),
        timer="aabb",
    )


def _kdop_kind(k: int) -> Kind:
    def fields(dop):
        return {"normals": dop.normals.tolist(), "lo": dop.lo.tolist(), "hi": dop.hi.tolist()}

    def wireframe(dop):
        vertices, triangles = dop.polytope()
        return polytope_edges(np.asarray(vertices), np.asarray(triangles))

    def mesh(dop):
        vertices, triangles = dop.polytope()
        return np.asarray(vertices, float), np.asarray(triangles, np.int64)

    return Kind(
        name=f"kdop{k}",
        family="kdop",
        label=f"{k}-DOP",
        parameters={"k": k},
        compute=lambda p, target, threads: bvkit.kdop(p, k, target=target, threads=threads),
        fields=fields,
        summary=lambda dop: (
            f"{dop.normals.shape[0]} slabs, widths {float(dop.widths.min()):.6g} .. {float(dop.widths.max()):.6g}"
        ),
        wireframe=wireframe,
        mesh=mesh,
        timer=f"kdop{k}",
    )


def _sphere_kind(method: str) -> Kind:
    def fields(ball):
        out = {"center": ball.center.tolist(), "radius": ball.radius}
        if ball.support is not None:
            out["support"] = ball.support.tolist()
        return out

    label = {"ritter": "Ritter", "exact": "exact sphere"}.get(
        method, method.replace("epos", "EPOS-")
    )
    return Kind(
        name=method,
        family="sphere",
        label=label,
        parameters={"method": method},
        compute=lambda p, target, threads: bvkit.sphere(p, method, target=target, threads=threads),
        fields=fields,
        summary=lambda ball: f"center {_fmt(ball.center)} radius {ball.radius:.9g}",
        wireframe=lambda ball: _globe(ball.center, ball.radius),
        mesh=lambda ball: sphere_polyhedron(ball.center, ball.radius),
        timer=method,
    )


register(_aabb_kind(), aliases=("box",))
for _k in (6, 14, 18, 26, 98):
    register(_kdop_kind(_k))
for _method in ("ritter", "epos6", "epos14", "epos26", "epos98", "exact"):
    register(_sphere_kind(_method), aliases=("sphere",) if _method == "epos26" else ())

# The oriented boxes (bvkit.obb): obb:dito14, obb:dito26, obb:pca, obb:aabb.
from ._obb_kinds import register_obb_kinds  # noqa: E402  (needs register, defined above)

register_obb_kinds()
