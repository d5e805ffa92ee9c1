"""``bvkit render``: the paper's Figure 4, a shaded mesh inside each volume's wireframe.

One panel per (file, volume): a column per file, a row per volume, as in the
paper (rows AABB, 14-DOP, 26-DOP, sphere); a single file's panels form one row.
Drawn with matplotlib's Agg backend (headless). The volumes are computed on every
stored vertex; only the picture uses a decimated copy of the mesh (vertex
clustering on a grid, down to about `max_faces` triangles), so a 300k-triangle
mesh renders in about a second per panel. Point clouds (.npy, PLY without faces)
are drawn as a subsample of dots.
The wireframe is drawn over the mesh, so its hidden edges show, as in a
see-through volume.
"""

from __future__ import annotations

import numpy as np

#: Display axes for each "up" axis of the data: a rotation (a permutation with a
#: sign, determinant +1) that puts the up axis on matplotlib's z.
_UP = {
    "z": np.eye(3),
    "y": np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]]),
    "x": np.array([[0, 1.0, 0], [0, 0, 1.0], [1.0, 0, 0]]),
}
_MESH_RGB = np.array([0.62, 0.70, 0.80])
_LINE_RGB = (0.80, 0.10, 0.10)


def decimate(vertices: np.ndarray, triangles: np.ndarray, max_faces: int):
    """(vertices, triangles) with at most about `max_faces` triangles, for display only.

    Vertex clustering: vertices in one cell of a uniform grid merge into their
    mean; triangles that collapse are dropped. The grid is refined from coarse
    until the face count would exceed max_faces. O(F) per try.
    """
    if len(triangles) <= max_faces:
        return vertices, triangles
    lo = vertices.min(axis=0)
    extent = float(np.max(vertices.max(axis=0) - lo)) or 1.0
    best = None
    for cells in (8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256):
        keys = np.floor((vertices - lo) / extent * (cells - 1e-9)).astype(np.int64)
        flat = (keys[:, 0] * (cells + 1) + keys[:, 1]) * (cells + 1) + keys[:, 2]
        unique, inverse = np.unique(flat, return_inverse=True)
        faces = inverse.reshape(-1)[triangles]
        keep = (
            (faces[:, 0] != faces[:, 1])
            & (faces[:, 1] != faces[:, 2])
            & (faces[:, 0] != faces[:, 2])
        )
        faces = faces[keep]
        if best is not None and len(faces) > max_faces:
            break
        counts = np.bincount(inverse.reshape(-1), minlength=len(unique)).astype(float)
        merged = (
            np.stack(
                [
                    np.bincount(inverse.reshape(-1), weights=vertices[:, c], minlength=len(unique))
                    for c in range(3)
                ],
                1,
            )
            / counts[:, None]
        )
        best = (merged, faces)
    return best


def _shade(tri: np.ndarray, light: np.ndarray) -> np.ndarray:
    """RGBA per triangle: two-sided Lambert shading under `light` (a unit vector)."""
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals /= np.where(length > 0, length, 1.0)
    intensity = 0.35 + 0.65 * np.abs(normals @ light)
    rgba = np.ones((len(tri), 4))
    rgba[:, :3] = np.clip(_MESH_RGB[None, :] * intensity[:, None] * 1.1, 0, 1)
    return rgba


def _light(elev: float, azim: float) -> np.ndarray:
    """A light direction from the viewer, a little above and to the left."""
    e, a = np.radians(elev + 25.0), np.radians(azim - 30.0)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def frame_axes(ax, every, elev, azim) -> None:
    """A cube of axes around the points `every` (so that no axis is stretched), seen from
    (elev, azim), without the axes themselves."""
    center = (every.min(axis=0) + every.max(axis=0)) / 2
    half = float(np.max(every.max(axis=0) - every.min(axis=0))) / 2 or 1.0
    ax.set_xlim(center[0] - half, center[0] + half)
    ax.set_ylim(center[1] - half, center[1] + half)
    ax.set_zlim(center[2] - half, center[2] + half)
    ax.set_box_aspect((1, 1, 1), zoom=1.15)
    ax.view_init(elev=elev, azim=azim)
    ax.set_axis_off()


def render(
    inputs,
    kinds,
    out_path,
    *,
    target=None,
    threads=None,
    panel_px=360,
    max_faces=6000,
    up="y",
    elev=18.0,
    azim=-60.0,
    max_points=20000,
) -> tuple:
    """Writes the PNG; returns its (width, height) in pixels: (files * panel_px, kinds * panel_px),
    or (kinds * panel_px, panel_px) for a single file (its panels in one row)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    rotation = _UP[up]
    dpi = 100
    cols, rows = len(inputs), len(kinds)
    single = cols == 1  # one file: its volumes side by side instead of a column
    if single:
        cols, rows = rows, 1
    fig = plt.figure(figsize=(cols * panel_px / dpi, rows * panel_px / dpi), dpi=dpi)
    light = _light(elev, azim)
    for c, inp in enumerate(inputs):
        points = np.asarray(inp.points, dtype=np.float64)
        shown = points @ rotation.T
        faces = None
        if inp.triangles is not None and len(inp.triangles):
            verts, faces = decimate(shown, inp.triangles, max_faces)
            tri = verts[faces]
            colors = _shade(tri, light)
        else:
            step = max(1, len(shown) // max_points)
            cloud = shown[::step]
        for r, kind in enumerate(kinds):
            volume = kind.compute(inp.points, target, threads)
            lines = [np.asarray(line, dtype=np.float64) for line in kind.wireframe(volume)]
            if kind.family == "sphere":  # a ball looks the same turned: put the globe's poles up
                lines = [volume.center + (line - volume.center) @ rotation for line in lines]
            lines = [line @ rotation.T for line in lines]
            slot = r + 1 if single else r * cols + c + 1
            ax = fig.add_subplot(rows, cols, slot, projection="3d", computed_zorder=False)
            if faces is not None:
                ax.add_collection3d(
                    Poly3DCollection(tri, facecolors=colors, edgecolors="none", zorder=1)
                )
            else:
                ax.scatter(
                    cloud[:, 0],
                    cloud[:, 1],
                    cloud[:, 2],
                    s=0.3,
                    c=[_MESH_RGB],
                    depthshade=False,
                    zorder=1,
                )
            ax.add_collection3d(
                Line3DCollection(lines, colors=[_LINE_RGB], linewidths=0.7, zorder=2)
            )
            frame_axes(ax, np.concatenate([shown] + lines), elev, azim)
            ax.set_title(f"{inp.name}: {kind.label}", fontsize=9, pad=0)
    fig.subplots_adjust(left=0, right=1, bottom=0.01, top=1 - 0.12 / rows, wspace=0, hspace=0.02)
    _save_png(fig, out_path, dpi)
    plt.close(fig)
    return cols * panel_px, rows * panel_px


def _save_png(fig, out_path, dpi) -> None:
    """The figure as a 128-colour palette PNG: a third of the size of RGBA, same look
    (flat shading and thin lines need few colours)."""
    import io

    from PIL import Image

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, facecolor="white")
    buffer.seek(0)
    image = Image.open(buffer).convert("RGB")
    image.quantize(colors=128, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
        out_path, format="PNG", optimize=True
    )
