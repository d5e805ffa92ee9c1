"""bvkit bench: the C++ timing loop, the suite's tables, its JSON and CSV, --peers."""

from __future__ import annotations

import csv
import io
import json

import bvkit
import numpy as np
import pytest
from bv_checks import require_meshes
from bvkit import _core, cli
from bvkit.cli import _bench, _paper
from cli_fixtures import small_mesh


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """Two small meshes; one named after a paper mesh (a substitute: other counts)."""
    folder = tmp_path_factory.mktemp("meshes")
    small_mesh(1).export(folder / "horse.ply")
    small_mesh(2).export(folder / "pebble.obj")
    return folder


@pytest.fixture(scope="module")
def doc(folder, tmp_path_factory):
    out = tmp_path_factory.mktemp("out") / "bench.json"
    argv = [
        "bench",
        "--meshes",
        str(folder),
        "--reps",
        "3",
        "--threads",
        "1,2",
        "--peers",
        "--format",
        "json",
        "--out",
        str(out),
    ]
    assert cli.main(argv) == 0
    return json.loads(out.read_text())


def test_time_volume_runs_in_cpp():
    points = np.random.default_rng(0).normal(size=(5000, 3)).astype(np.float32)
    for kind in (
        "aabb",
        "kdop14",
        "kdop26",
        "kdop98",
        "ritter",
        "epos6",
        "epos26",
        "epos98",
        "exact",
        "obb:dito26",
        "obb:pca",
    ):
        seq = () if kind.startswith("obb") else ("seq",)  # the boxes have no "seq" reference
        for target in ("scalar", bvkit.targets()[-1]) + seq:
            seconds = _core.time_volume(points, kind, target, 1, 4, 1)
            assert seconds.shape == (4,) and seconds.dtype == np.float64
            assert np.all(seconds > 0) and np.all(seconds < 1.0)
    bad = points.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match="7"):  # the reference path validates first too
        _core.time_volume(bad, "kdop26", "seq", 1, 1, 0)
    with pytest.raises(ValueError, match="reps"):
        _core.time_volume(points, "aabb", "", 0, 0, 0)
    with pytest.raises(ValueError, match="k must be"):
        _core.time_volume(points, "kdop7", "", 0, 1, 0)
    with pytest.raises(ValueError, match="unknown sphere method"):
        _core.time_volume(points, "obb", "", 0, 1, 0)
    with pytest.raises(ValueError, match="unknown obb method 'nope'"):
        _core.time_volume(points, "obb:nope", "", 0, 1, 0)
    with pytest.raises(ValueError, match="no 'seq' reference"):
        _core.time_volume(points, "obb:dito26", "seq", 0, 1, 0)
    with pytest.raises(ValueError, match="target"):
        _core.time_volume(points, "aabb", "nope", 0, 1, 0)


def test_time_volume_scales_with_work():
    """More points take longer: the loop times the call, not a constant overhead."""
    small = np.random.default_rng(1).normal(size=(1000, 3)).astype(np.float32)
    large = np.random.default_rng(1).normal(size=(400_000, 3)).astype(np.float32)
    for target in ("seq", "scalar"):
        t_small = np.median(_core.time_volume(small, "kdop26", target, 1, 5, 1))
        t_large = np.median(_core.time_volume(large, "kdop26", target, 1, 5, 1))
        assert t_large > 20 * t_small


def test_json_document(doc, folder):
    assert doc["schema"] == "bvkit.bench/1" and doc["bvkit"] == bvkit.__version__
    settings = doc["settings"]
    assert settings == {
        "reps": 3,
        "warmup": 1,
        "targets": ["seq"] + bvkit.targets()[1:],  # Seq, then the SIMD targets
        "threads": [1, 2],
        "peers": True,
    }
    meshes = {m["name"]: m for m in doc["meshes"]}
    assert meshes["horse"]["status"] == "substitute" and meshes["pebble"]["status"] == ""
    assert meshes["horse"]["n_v"] == 162 and meshes["horse"]["n_t"] == 320
    kinds = {2: _bench.TABLE2_KINDS, 3: _bench.TABLE3_KINDS}
    expected = {
        (t, m, k, target, 1)
        for m in meshes
        for t in (2, 3)
        for k in kinds[t]
        for target in settings["targets"]
    }
    expected |= {(5, m, "kdop26", settings["targets"][-1], c) for m in meshes for c in (1, 2)}
    got = {(r["table"], r["mesh"], r["kind"], r["target"], r["threads"]) for r in doc["timings"]}
    assert got == expected and len(doc["timings"]) == len(expected)
    for r in doc["timings"]:
        assert r["reps"] == 3 and 0 < r["min_ms"] <= r["median_ms"] <= r["max_ms"]
        assert r["min_ms"] <= r["mean_ms"] <= r["max_ms"]
    assert doc["wall_s"] > 0


def test_table4_radii_are_normalised(doc, folder):
    """Each radius is the volume of the mesh scaled to AABB longest side 1; exact is the
    smallest."""
    import trimesh

    radii = {(r["mesh"], r["method"]): r for r in doc["radii"]}
    for name, path in (("horse", folder / "horse.ply"), ("pebble", folder / "pebble.obj")):
        points = np.asarray(trimesh.load(path, process=False).vertices).astype(np.float32)
        p64 = points.astype(np.float64)
        scale = float((p64.max(axis=0) - p64.min(axis=0)).max())  # numpy, not bvkit
        assert radii[(name, "exact")]["scale"] == scale
        exact = radii[(name, "exact")]["radius"]
        # every point of the scaled set lies within the reported exact radius
        scaled = points.astype(np.float64) / scale
        center = bvkit.sphere(scaled, "exact").center
        assert np.linalg.norm(scaled - center, axis=1).max() <= exact * (1 + 1e-12)
        for method in _bench.TABLE4_KINDS[1:]:
            assert radii[(name, method)]["radius"] >= exact * (1 - 1e-12)


def test_obb_rows(doc, folder):
    """Every method on every mesh, timed on the best target; each volume is at least the convex
    hull's (no box holding the points is smaller) and the axis-aligned one is numpy's box."""
    import trimesh

    best = doc["settings"]["targets"][-1]
    rows = {(r["mesh"], r["method"]): r for r in doc["obb"]}
    assert set(rows) == {(m, k) for m in ("horse", "pebble") for k in _bench.OBB_TABLE_METHODS}
    assert len(doc["obb"]) == len(rows)
    for name, path in (("horse", folder / "horse.ply"), ("pebble", folder / "pebble.obj")):
        mesh = trimesh.load(path, process=False)
        p64 = np.asarray(mesh.vertices).astype(np.float32).astype(np.float64)
        hull = trimesh.Trimesh(p64, process=False).convex_hull.volume
        for method in _bench.OBB_TABLE_METHODS:
            r = rows[(name, method)]
            assert r["target"] == best and r["threads"] == 1 and r["reps"] == 3
            assert 0 < r["min_ms"] <= r["median_ms"] <= r["max_ms"]
            assert r["volume"] >= hull * (1 - 1e-9), (name, method)
        box = float(np.prod(p64.max(axis=0) - p64.min(axis=0)))
        assert rows[(name, "aabb")]["volume"] == pytest.approx(box, rel=1e-9)


def test_peers(doc):
    tools = {(r["mesh"], r["tool"], r["kind"]) for r in doc["peers"]}
    for mesh in ("horse", "pebble"):
        assert (mesh, "numpy", "aabb") in tools and (mesh, "numpy", "kdop26") in tools
    for r in doc["peers"]:
        assert 1 <= r["reps"] <= 3 and r["bvkit_median_ms"] > 0
        assert r["ratio"] == pytest.approx(r["median_ms"] / r["bvkit_median_ms"])
    # One bvkit time per mesh and kind, however many peers compare with it.
    ours = {}
    for r in doc["peers"]:
        assert ours.setdefault((r["mesh"], r["kind"]), r["bvkit_median_ms"]) == r["bvkit_median_ms"]


def test_peers_open3d(doc, folder):
    try:
        import open3d  # noqa: F401
    except ImportError:
        pytest.skip("Open3D is not installed (pip install open3d; make peers)")
    rows = {(r["mesh"], r["operation"]): r for r in doc["peers"] if r["tool"] == "open3d"}
    expected = {
        "get_axis_aligned_bounding_box": "aabb",
        "get_oriented_bounding_box": "obb:pca",
        "get_minimal_oriented_bounding_box": "obb:dito26",
    }
    for mesh in ("horse", "pebble"):
        for operation, kind in expected.items():
            r = rows[(mesh, operation)]
            assert r["kind"] == kind and r["volume"] > 0 and r["bvkit_volume"] > 0
        # Open3D's AABB is the same box: the same volume to rounding.
        r = rows[(mesh, "get_axis_aligned_bounding_box")]
        assert r["volume"] == pytest.approx(r["bvkit_volume"], rel=1e-12)


def test_markdown_tables(folder, capsys):
    assert cli.main(["bench", "--meshes", str(folder), "--reps", "1", "--threads", "1"]) == 0
    text = capsys.readouterr().out
    for title in ("Table 1:", "Table 2:", "Table 3:", "Table 4:", "Table 5:"):
        assert title in text
    assert "Peers" not in text and "wall time" in text
    assert "OBB (not in the paper)" in text
    for method in _bench.OBB_TABLE_METHODS:
        assert f"| horse* | {method} |" in text and f"| pebble | {method} |" in text
    # the substitute is marked and the paper's figures and ratios stand beside ours
    assert "| horse* | 162 | 320 | 48485 | 96966 | substitute |" in text
    assert f"| paper | {_paper.TABLE2['horse']['kdop26'][0]:.3f} |" in text
    assert "| paper (Seq) | 0.62897 |" in text
    assert text.count("| ratio |") == len(_bench.TABLE2_KINDS) + len(_bench.TABLE3_KINDS) + 2
    assert "| pebble |" in text  # a mesh the paper has no figures for: no paper rows


def test_csv(folder, capsys):
    argv = [
        "bench",
        "--meshes",
        str(folder),
        "--reps",
        "1",
        "--threads",
        "1",
        "--targets",
        "sse4",
        "--format",
        "csv",
    ]
    if "sse4" not in bvkit.targets():
        pytest.skip("no sse4 target here")
    assert cli.main(argv) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert list(rows[0]) == _bench.CSV_COLUMNS
    assert {r["target"] for r in rows if r["table"] == "2"} == {"seq", "sse4"}
    assert sum(r["table"] == "4" for r in rows) == 2 * len(_bench.TABLE4_KINDS)
    obb = [r for r in rows if r["table"] == "obb"]
    assert len(obb) == 2 * len(_bench.OBB_TABLE_METHODS) and {r["target"] for r in obb} == {"sse4"}
    assert all(float(r["value"]) > 0 and float(r["median_ms"]) > 0 for r in obb)
    assert all(float(r["median_ms"]) > 0 for r in rows if r["table"] in ("2", "3", "5"))


def test_procedural_default(monkeypatch, capsys):
    monkeypatch.delenv("BVKIT_MESHES", raising=False)
    best = bvkit.targets()[-1]
    assert (
        cli.main(["bench", "--reps", "1", "--warmup", "0", "--threads", "1", "--targets", best])
        == 0
    )
    text = capsys.readouterr().out
    assert "procedural shapes (BVKIT_MESHES is not set)" in text
    for name in ("sphere", "torus", "blob", "box"):
        assert f"| {name} |" in text


def test_horse_reproduces_the_paper():
    """On the paper's own horse, Table 4's exact radius is the paper's 0.62897."""
    horse = require_meshes() / "horse.ply"
    if not horse.exists():
        pytest.skip("horse.ply not in the shared meshes")
    shapes, _ = _bench.load_shapes(str(horse.parent))
    shape = next(s for s in shapes if s.name == "horse")
    assert shape.status == "paper"
    doc = _bench.run([shape], ["seq"], [1], reps=1, warmup=0)
    radii = {r["method"]: r["radius"] for r in doc["radii"]}
    for method, (seq, _sse) in _paper.TABLE4["horse"].items():
        assert round(radii[method], 5) == seq, method
