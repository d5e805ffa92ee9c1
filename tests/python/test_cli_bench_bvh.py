"""bvkit bench --bvh: hierarchy build/refit tables, the peers beside bvkit, a missing peer."""

from __future__ import annotations

import csv
import importlib.util
import io
import json
import os
import sys

import bvkit
import numpy as np
import pytest
import trimesh
from bvkit import cli
from bvkit.cli import _bench_bvh, _bvh_peers
from cli_fixtures import small_mesh

INSTALLED = {
    "coal": importlib.util.find_spec("coal") is not None,
    "python-fcl": importlib.util.find_spec("fcl") is not None,
    "trueform": importlib.util.find_spec("trueform") is not None,
}


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bvh_meshes")
    small_mesh(3).export(folder / "pebble.ply")
    return folder


def _run(argv, capsys):
    status = cli.main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_every_volume_both_splits_json(folder, capsys):
    status, out, _ = _run(
        ["bench", "--bvh", "--meshes", str(folder), "--reps", "2", "--format", "json"], capsys
    )
    assert status == 0
    doc = json.loads(out)
    assert doc["schema"] == "bvkit.bench.bvh/1"
    assert doc["settings"]["reps"] == 2 and doc["settings"]["threads"] == [1]
    mesh = trimesh.load(folder / "pebble.ply", process=False)
    v = mesh.vertices.astype(np.float32)
    v = v if np.array_equal(v, mesh.vertices) else mesh.vertices  # as stored, as bench reads it
    assert doc["meshes"][0]["n_t"] == len(mesh.faces) == 320
    ours = {(r["tree"], r["split"]): r for r in doc["rows"] if r["system"] == "bvkit"}
    assert set(ours) == {(bv, s) for bv in _bench_bvh.DEFAULT_VOLUMES for s in ("median", "sah")}
    for (bv, split), r in ours.items():
        assert r["reps"] == 2 and r["threads"] == 1
        assert 0 < r["build_cpu_ms"] < 5000 and 0 < r["refit_cpu_ms"] < 5000
        assert r["build_spread"] >= 0
        # the tree's own size: the same tree built here through the API
        tree = bvkit.bvh(v, mesh.faces, bv=bv, split=split)
        assert r["bytes_per_triangle"] == pytest.approx(tree.nbytes / 320)
    peers = {r["system"] for r in doc["rows"]} - {"bvkit"}
    assert peers == {name for name, ok in INSTALLED.items() if ok}
    for ratio in doc["ratios"]:
        peer = next(r for r in doc["rows"] if f"{r['system']} {r['tree']}" == ratio["peer"])
        bv, split = ratio["bvkit"].split()
        assert ratio["peer_build_ms"] == peer["build_cpu_ms"]
        assert ratio["build_ratio"] == pytest.approx(
            peer["build_cpu_ms"] / ours[(bv, split)]["build_cpu_ms"]
        )


@pytest.mark.skipif(not INSTALLED["trueform"], reason="trueform not installed")
def test_trueform_is_pinned_to_one_cpu_and_compared_with_aabb_sah(folder, capsys):
    status, out, _ = _run(
        ["bench", "--bvh", "aabb", "--meshes", str(folder), "--reps", "1", "--format", "json"],
        capsys,
    )
    assert status == 0
    doc = json.loads(out)
    (tf,) = [r for r in doc["rows"] if r["system"] == "trueform"]
    assert tf["threads"] == 1  # the worker's own count of the CPUs it may run on
    (ratio,) = [r for r in doc["ratios"] if r["peer"] == "trueform tree"]
    assert ratio["bvkit"] == "aabb sah"


def test_missing_peers_skip_with_a_message(folder, capsys, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "coal", None)  # import coal: ImportError
    monkeypatch.setitem(sys.modules, "fcl", None)
    # trueform is imported only in its worker process: shadow it there with a failing module
    (tmp_path / "trueform.py").write_text("raise ImportError('simulated absence')\n")
    monkeypatch.setenv(
        "PYTHONPATH", os.pathsep.join(filter(None, [str(tmp_path), os.environ.get("PYTHONPATH")]))
    )
    status, out, _ = _run(
        [
            "bench",
            "--bvh",
            "aabb,kdop26",
            "--meshes",
            str(folder),
            "--reps",
            "1",
            "--threads",
            "1,2",
        ],
        capsys,
    )
    assert status == 0
    assert "# coal not installed: pip install coal (skipped)" in out
    assert "# python-fcl not installed: pip install python-fcl (skipped)" in out
    assert "# trueform not available (simulated absence): pip install trueform (skipped)" in out
    assert "Peers (" not in out and "| pebble | coal" not in out
    assert "| aabb | sah | 1 |" in out and "| kdop26 | median | 1 |" in out
    two = [line for line in out.splitlines() if line.startswith("| aabb | sah | 2 |")]
    assert len(two) == 3 and "wall)" in two[0]  # build (wall beside CPU), refit, bytes


def test_csv_and_threads(folder, capsys):
    status, out, _ = _run(
        [
            "bench",
            "--bvh",
            "kdop14",
            "--meshes",
            str(folder / "pebble.ply"),
            "--threads",
            "1,2",
            "--reps",
            "1",
            "--format",
            "csv",
        ],
        capsys,
    )
    assert status == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert list(rows[0]) == _bench_bvh.CSV_COLUMNS
    ours = sorted((r["split"], r["threads"]) for r in rows if r["system"] == "bvkit")
    assert ours == [("median", "1"), ("median", "2"), ("sah", "1"), ("sah", "2")]
    if INSTALLED["trueform"]:
        counts = sorted(int(r["threads"]) for r in rows if r["system"] == "trueform")
        assert counts[0] == 1


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--bvh", "kdop7"], "--bvh: unknown volume 'kdop7'"),
        (["--bvh", "--meshes", "no_such_mesh"], "--meshes: no_such_mesh: no such file"),
        (["--bvh", "--threads", "x"], "--threads takes positive integers"),
        (["--bvh", "--targets", "scalar"], "--targets does not apply to --bvh"),
    ],
)
def test_bad_options(argv, message, capsys):
    status, _, err = _run(["bench"] + argv, capsys)
    assert status == 1 and message in err


def test_points_without_triangles_are_refused(tmp_path, capsys):
    np.save(tmp_path / "cloud.npy", np.random.default_rng(0).normal(size=(50, 3)))
    status, _, err = _run(["bench", "--bvh", "--meshes", str(tmp_path / "cloud.npy")], capsys)
    assert status == 1 and "no triangles" in err


def test_interleave_order_and_warmup():
    log = []

    def case(name, refit):
        return _bvh_peers.Case(
            name,
            "t",
            "s",
            1,
            build=lambda: log.append(f"b{name}"),
            refit=(lambda: log.append(f"r{name}")) if refit else None,
        )

    rows = _bvh_peers.interleave([case("A", True), case("B", False)], 2, 10, warmup=1)
    assert log == ["bA", "bB", "rA"] * 3  # per round: every build, then every refit
    assert [r["build"].reps for r in rows] == [2, 2]
    assert rows[0]["refit"].reps == 2 and rows[1]["refit"].reps == 0
    assert rows[1]["bytes_per_triangle"] != rows[1]["bytes_per_triangle"]  # NaN: not known


def test_ms_median_and_spread():
    ms = _bvh_peers.Ms([0.001, 0.003, 0.002], [0.01, 0.03, 0.02])
    assert float(ms) == pytest.approx(2.0) and ms.wall == pytest.approx(20.0)
    assert ms.spread == pytest.approx(1.0)  # (3 - 1) / 2
