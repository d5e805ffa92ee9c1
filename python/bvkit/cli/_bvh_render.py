"""``bvkit render FILE --bvh KIND --level N``: a mesh with one level of its
hierarchy as wireframes."""

from __future__ import annotations

import numpy as np

from bvkit._bvh import bvh

__all__ = ["render_level", "node_wireframes"]

_LINE_RGB = (0.80, 0.15, 0.10)


def _polytope_edges(normals, lo, hi):
    """The edges of a k-DOP (slab intersection) between faces of different planes."""
    from bvkit import _core

    verts, tris = _core.kdop_polytope(
        np.asarray(normals, dtype=np.float64),
        np.asarray(lo, dtype=np.float64),
        np.asarray(hi, dtype=np.float64),
    )
    if len(tris) == 0:
        return []
    p = verts[tris]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(n, axis=1)
    n = n / np.where(length > 0, length, 1.0)[:, None]
    owners = {}
    for t, tri in enumerate(tris):
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            owners.setdefault((min(a, b), max(a, b)), []).append(t)
    lines = []
    for (a, b), ts in owners.items():
        if len(ts) == 2 and float(np.dot(n[ts[0]], n[ts[1]])) > 1 - 1e-9:
            continue  # a diagonal inside one face
        lines.append(np.array([verts[a], verts[b]]))
    return lines


def node_wireframes(tree, nodes):
    """Line segments ((2, 3) arrays, or polylines) outlining the volumes of `nodes`."""
    vol = tree.volumes
    lines = []
    for i in nodes:
        if "normals" in vol:
            lines += _polytope_edges(vol["normals"], vol["lo"][i], vol["hi"][i])
        elif "radius" in vol:
            t = np.linspace(0, 2 * np.pi, 49)
            c, r = vol["center"][i], vol["radius"][i]
            for u, v in ((0, 1), (1, 2), (0, 2)):
                ring = np.zeros((len(t), 3))
                ring[:, u], ring[:, v] = np.cos(t) * r, np.sin(t) * r
                lines.append(ring + c)
        else:
            c, axes, h = vol["center"][i], vol["axes"][i], vol["half_extents"][i]
            corner = lambda s: c + sum(s[k] * h[k] * axes[k] for k in range(3))  # noqa: E731
            signs = [np.array([(j >> k & 1) * 2 - 1 for k in range(3)]) for j in range(8)]
            for j in range(8):
                for k in range(3):
                    if not j >> k & 1:
                        lines.append(np.array([corner(signs[j]), corner(signs[j | 1 << k])]))
    return lines


def render_level(
    inp,
    bv,
    level,
    out_path,
    *,
    split="sah",
    leaf_size=4,
    target=None,
    threads=None,
    panel_px=720,
    max_faces=20000,
    up="y",
    elev=18.0,
    azim=-60.0,
):
    """Writes a PNG of the mesh (or points) with the nodes at `level` drawn.

    Returns (width, height, nodes)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    from . import _render

    rotation = _render._UP[up]
    tree = bvh(
        inp.points,
        inp.triangles,
        bv=bv,
        split=split,
        leaf_size=leaf_size,
        target=target,
        threads=threads,
    )
    depth = tree.nodes["depth"]
    level = min(int(level), int(depth.max()))
    nodes = np.flatnonzero(depth == level)
    lines = [np.asarray(line) @ rotation.T for line in node_wireframes(tree, nodes)]
    shown = np.asarray(inp.points, dtype=np.float64) @ rotation.T
    dpi = 100
    fig = plt.figure(figsize=(panel_px / dpi, panel_px / dpi), dpi=dpi)
    ax = fig.add_subplot(1, 1, 1, projection="3d", computed_zorder=False)
    if inp.triangles is not None:
        verts, faces = _render.decimate(shown, inp.triangles, max_faces)
        tri = verts[faces]
        ax.add_collection3d(
            Poly3DCollection(
                tri,
                facecolors=_render._shade(tri, _render._light(elev, azim)),
                edgecolors="none",
                zorder=1,
            )
        )
    else:
        ax.scatter(shown[:, 0], shown[:, 1], shown[:, 2], s=0.3, depthshade=False, zorder=1)
    ax.add_collection3d(Line3DCollection(lines, colors=[_LINE_RGB], linewidths=0.5, zorder=2))
    _render.frame_axes(ax, np.concatenate([shown] + lines) if lines else shown, elev, azim)
    ax.set_title(
        f"{inp.name}: {tree.bv} tree ({split}), level {level}: {len(nodes)} nodes",
        fontsize=9,
        pad=0,
    )
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.95)
    _render._save_png(fig, out_path, dpi)
    plt.close(fig)
    return panel_px, panel_px, len(nodes)
