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

import numpy as np

import bvkit

__all__ = ["KINDS", "Kind", "names", "parse", "register"]


from bvkit._meshes import box_vertices as _box_vertices
from bvkit._meshes import sphere_polyhedron

from ._kind_registry import (  # noqa: F401  (re-exported: the registry's one home)
    _ALIASES,
    _BOX_EDGES,
    _BOX_TRIANGLES,
    KINDS,
    Kind,
    _fmt,
    names,
    parse,
    register,
)

# ---------------------------------------------------------------------------
# Geometry helpers shared by the entries.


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
    """A wire globe: `meridians` great circles through the poles and `parallels`
    latitude circles."""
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


# ---------------------------------------------------------------------------
# The built-in kinds.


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
            f"{dop.normals.shape[0]} slabs, "
            f"widths {float(dop.widths.min()):.6g} .. {float(dop.widths.max()):.6g}"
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
for _k in bvkit.KDOP_SIZES:
    register(_kdop_kind(_k))
for _method in bvkit.SPHERE_METHODS:
    register(_sphere_kind(_method), aliases=("sphere",) if _method == "epos26" else ())

# The oriented boxes (bvkit.obb): obb:dito14, obb:dito26, obb:pca, obb:aabb, obb:minimal.
from ._obb_kinds import register_obb_kinds  # noqa: E402

register_obb_kinds()
