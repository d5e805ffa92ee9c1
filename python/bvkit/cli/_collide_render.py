"""``bvkit render A --collide [B]``: two meshes with their intersecting triangles in colour.

b (B, or a copy of A when B is left out) is moved by `shift` times A's
largest extent along x; ``bvkit.collide`` finds every intersecting pair on
the full meshes; the picture shows both meshes (a decimated copy of each, for
display only) with the triangles that take part in a pair drawn at full
resolution in colour: a's in red, b's in orange. All faces go into one
matplotlib collection so that its depth sort hides what is behind; the
coloured triangles are lifted towards the viewer by a fraction of a percent
of the scene so that they win over the decimated surface they lie on.
"""

from __future__ import annotations

import numpy as np

import bvkit
from bvkit.cli import _render

__all__ = ["render_collision"]

_B_RGB = np.array([0.85, 0.78, 0.62])
_A_HIT_RGB = (0.85, 0.08, 0.08)
_B_HIT_RGB = (0.98, 0.55, 0.0)


def _flat(tri, light, rgb) -> np.ndarray:
    """RGBA per triangle: two-sided Lambert shading of one base colour (as _render's mesh)."""
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals /= np.where(length > 0, length, 1.0)
    intensity = 0.35 + 0.65 * np.abs(normals @ light)
    rgba = np.ones((len(tri), 4))
    rgba[:, :3] = np.clip(np.asarray(rgb)[None, :] * intensity[:, None] * 1.1, 0, 1)
    return rgba


def render_collision(
    a_inp,
    b_inp,
    out_path,
    *,
    shift=0.1,
    bv="kdop18",
    threads=None,
    panel_px=720,
    max_faces=12000,
    up="y",
    elev=18.0,
    azim=-60.0,
):
    """Writes the PNG; returns (width, height, pairs, a's triangles hit, b's triangles hit).

    a_inp, b_inp: loaded inputs (``_load.Input``) with triangles; b_inp None
    means a copy of a."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from bvkit.cli._load import CliError

    b_inp = a_inp if b_inp is None else b_inp
    for inp in (a_inp, b_inp):
        if inp.triangles is None or len(inp.triangles) == 0:
            raise CliError(f"{inp.path}: render --collide needs meshes with faces")
    va = np.ascontiguousarray(a_inp.points, dtype=np.float64)
    vb = np.ascontiguousarray(b_inp.points, dtype=np.float64)
    fa, fb = np.asarray(a_inp.triangles), np.asarray(b_inp.triangles)
    offset = np.array([float(shift) * float(np.max(va.max(axis=0) - va.min(axis=0))), 0.0, 0.0])
    vb = vb + offset
    ta = bvkit.bvh(va, fa, bv=bv, threads=threads)
    tb = bvkit.bvh(vb, fb, bv=bv, threads=threads)
    pairs = bvkit.collide(ta, tb, threads=threads)
    hit_a, hit_b = np.unique(pairs[:, 0]), np.unique(pairs[:, 1])

    rotation = _render._UP[up]
    sa, sb = va @ rotation.T, vb @ rotation.T
    light = _render._light(elev, azim)
    every = np.concatenate([sa, sb])
    e, az = np.radians(elev), np.radians(azim)
    toward_eye = np.array([np.cos(e) * np.cos(az), np.cos(e) * np.sin(az), np.sin(e)])
    lift = 0.003 * float(np.max(every.max(axis=0) - every.min(axis=0))) * toward_eye
    parts, colours, widths = [], [], []
    for shown, faces, base, hits, hit_rgb in (
        (sa, fa, _render._MESH_RGB, hit_a, _A_HIT_RGB),
        (sb, fb, _B_RGB, hit_b, _B_HIT_RGB),
    ):
        verts, small = _render.decimate(shown, faces, max_faces)
        tri = verts[small]
        parts.append(tri)
        colours.append(_flat(tri, light, base))
        widths.append(np.zeros(len(tri)))
        if len(hits):
            tri = shown[faces[hits]] + lift
            parts.append(tri)
            colours.append(_flat(tri, light, hit_rgb))
            widths.append(np.full(len(tri), 1.6))  # full-size triangles are sub-pixel: outline
    dpi = 100
    fig = plt.figure(figsize=(panel_px / dpi, panel_px / dpi), dpi=dpi)
    ax = fig.add_subplot(1, 1, 1, projection="3d", computed_zorder=False)
    ax.add_collection3d(
        Poly3DCollection(
            np.concatenate(parts),
            facecolors=np.concatenate(colours),
            edgecolors=np.concatenate(colours),
            linewidths=np.concatenate(widths),
        )
    )
    _render.frame_axes(ax, every, elev, azim)
    b_name = "its copy" if b_inp is a_inp else b_inp.name
    ax.set_title(
        f"{a_inp.name} against {b_name} moved {shift:g} x its extent along x "
        f"({ta.bv} trees): {len(pairs):,} intersecting pairs;\n"
        f"{a_inp.name}'s {len(hit_a):,} triangles in them red, {b_name}'s {len(hit_b):,} orange",
        fontsize=9,
        pad=0,
    )
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.93)
    _render._save_png(fig, out_path, dpi)
    plt.close(fig)
    return panel_px, panel_px, len(pairs), len(hit_a), len(hit_b)
