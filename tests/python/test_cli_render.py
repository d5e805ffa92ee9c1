"""bvkit render, plot and export: real pictures and meshes, checked."""

from __future__ import annotations

import json

import bvkit
import numpy as np
import pytest
import scipy.spatial
import trimesh
from bv_checks import require_meshes
from bvkit import cli
from bvkit.cli import _kinds, _render
from cli_fixtures import small_mesh, write_inputs
from PIL import Image


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    return write_inputs(tmp_path_factory.mktemp("inputs"))


def assert_picture(path, size, panels):
    """A PNG of `size` that is not blank: shaded mesh pixels (blue-grey) and wireframe (red)
    pixels in every panel, on a white background."""
    image = Image.open(path)
    assert image.format == "PNG" and image.size == size
    rgb = np.asarray(image.convert("RGB")).astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    white = (r > 245) & (g > 245) & (b > 245)
    assert 0.3 < white.mean() < 0.99
    red = (r > 150) & (g < 90) & (b < 90)
    mesh = (b > r + 15) & (b > 90) & ~white
    cols, rows = panels
    h, w = rgb.shape[0] // rows, rgb.shape[1] // cols
    for i in range(rows):
        for j in range(cols):
            cell = (slice(i * h, (i + 1) * h), slice(j * w, (j + 1) * w))
            area = h * w
            assert red[cell].sum() > 0.003 * area, f"panel {i},{j} has no wireframe"
            assert mesh[cell].sum() > 0.01 * area, f"panel {i},{j} has no mesh"


def test_render_files_and_point_clouds(inputs, tmp_path, capsys):
    out = tmp_path / "fig.png"
    argv = [
        "render",
        str(inputs["ply"]),
        str(inputs["glb"]),
        str(inputs["npy"]),
        "--bv",
        "kdop26",
        "--bv",
        "sphere:epos26",
        "--panel",
        "160",
        "-o",
        str(out),
    ]
    assert cli.main(argv) == 0
    assert f"wrote {out} (480 x 320 px" in capsys.readouterr().out
    assert_picture(out, (480, 320), (3, 2))


def test_render_single_file_is_one_row(inputs, tmp_path):
    out = tmp_path / "row.png"
    assert (
        cli.main(["render", str(inputs["obj"]), "--panel", "150", "--up", "z", "-o", str(out)]) == 0
    )
    assert_picture(out, (600, 150), (4, 1))  # default kinds: AABB, 14-DOP, 26-DOP, EPOS-26


def test_figure4_of_the_seven_meshes(tmp_path):
    """The paper's Figure 4: every shared mesh (columns) in AABB, 14-DOP, 26-DOP, EPOS-26 (rows)."""
    folder = require_meshes()
    files = sorted(folder.glob("*.ply"))
    out = tmp_path / "figure4.png"
    argv = ["render", *map(str, files), "--panel", "100", "--faces", "800", "-o", str(out)]
    assert cli.main(argv) == 0
    assert_picture(out, (100 * len(files), 400), (len(files), 4))


def test_decimate_is_for_display_only():
    mesh = trimesh.creation.icosphere(subdivisions=5)  # 20480 faces
    vertices, faces = _render.decimate(mesh.vertices, mesh.faces, 2000)
    assert 200 < len(faces) <= 2000
    assert faces.max() < len(vertices)
    # merged vertices are means of originals: inside the original box
    assert np.all(vertices >= mesh.vertices.min(axis=0) - 1e-12)
    assert np.all(vertices <= mesh.vertices.max(axis=0) + 1e-12)
    _, same_f = _render.decimate(mesh.vertices, mesh.faces, 10**6)
    assert same_f is mesh.faces or np.array_equal(same_f, mesh.faces)


def test_plot(tmp_path, capsys):
    folder = tmp_path / "meshes"
    folder.mkdir()
    small_mesh(3).export(folder / "frog.ply")
    small_mesh(4).export(folder / "hand.ply")
    bench = tmp_path / "bench.json"
    assert (
        cli.main(
            [
                "bench",
                "--meshes",
                str(folder),
                "--reps",
                "1",
                "--threads",
                "1,2",
                "--format",
                "json",
                "--out",
                str(bench),
            ]
        )
        == 0
    )
    out = tmp_path / "speedups.png"
    assert cli.main(["plot", str(bench), "-o", str(out)]) == 0
    image = Image.open(out)
    assert image.size == (1600, 750)
    rgb = np.asarray(image.convert("RGB")).astype(int)
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 20  # lines, markers, text: not blank
    assert json.loads(bench.read_text())["schema"] == "bvkit.bench/1"


def halfspaces(mesh: trimesh.Trimesh):
    """(unit outward normals, offsets) of the triangles of a closed convex mesh."""
    tri = mesh.vertices[mesh.faces]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    keep = np.linalg.norm(normals, axis=1) > 1e-14
    normals = normals[keep] / np.linalg.norm(normals[keep], axis=1, keepdims=True)
    return normals, np.einsum("ij,ij->i", normals, tri[keep, 0])


_EXPORTS = [
    ("ply", spec) for spec in ("aabb", "kdop14", "kdop26", "kdop98", "sphere:epos26", "exact")
]
_EXPORTS += [(fmt, spec) for fmt in ("obj", "glb") for spec in ("aabb", "kdop98", "exact")]


@pytest.mark.parametrize("fmt, spec", _EXPORTS)
def test_export(inputs, tmp_path, capsys, fmt, spec):
    out = tmp_path / f"hull.{fmt}"
    assert cli.main(["export", str(inputs["ply"]), "--bv", spec, "-o", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    loaded = trimesh.load(out, process=False)
    if isinstance(loaded, trimesh.Scene):
        loaded = loaded.to_geometry()
    loaded.merge_vertices()  # OBJ / GLB may split vertices; closedness is about positions
    assert loaded.is_watertight and loaded.is_volume
    points = np.asarray(trimesh.load(inputs["ply"], process=False).vertices)
    # the solid it bounds is convex: its hull's planes (Qhull, float64) are its faces' planes
    hull = scipy.spatial.ConvexHull(loaded.vertices)
    normals, offsets = hull.equations[:, :3], -hull.equations[:, 3]
    # every input point inside the exported polyhedron (up to the float64 evaluation of the test)
    slack = 1e-13 * float(np.abs(points).max())
    assert np.all(points @ normals.T <= offsets + slack)
    kind = _kinds.parse(spec)
    volume = kind.compute(points, None, None)
    if kind.family == "sphere":  # the polyhedron contains the whole ball
        assert np.all(offsets - normals @ volume.center >= volume.radius * (1 - 1e-6))
    if kind.family == "kdop":  # its vertices lie on the k-DOP (within rounding)
        projections = loaded.vertices @ volume.normals.T
        scale = 1e-5 * float(np.abs(loaded.vertices).max())
        assert np.all(projections >= volume.lo - scale) and np.all(projections <= volume.hi + scale)
    if kind.family == "aabb":
        exact = fmt != "glb"  # PLY and OBJ keep the float64 corners; GLB's are grown, float32
        assert np.allclose(loaded.bounds, [volume.lo, volume.hi], rtol=0, atol=0 if exact else 1e-4)


def test_sphere_polyhedron_contains_ball():
    center, radius = np.array([1.0, -2.0, 0.5]), 0.75
    vertices, triangles = _kinds.sphere_polyhedron(center, radius)
    normals, offsets = halfspaces(trimesh.Trimesh(vertices, triangles, process=False))
    assert np.all(offsets - normals @ center >= radius)
    assert bvkit.sphere(vertices, "exact").radius < radius * 1.05  # and not much bigger
