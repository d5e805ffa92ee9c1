"""bvkit bench --collide, render --collide, and the exact pair checker they rely on."""

from __future__ import annotations

import itertools
import json
import sys
from fractions import Fraction

import numpy as np
import pytest
from bvkit import cli
from bvkit.cli import _bench_collide, _exact_pairs
from cli_fixtures import small_mesh
from PIL import Image

intersect = _exact_pairs.triangles_intersect

P = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
THIRD_BELOW = 1 / 3  # the double nearest 1/3, which lies below it
THIRD_ABOVE = float(np.nextafter(THIRD_BELOW, 1.0))
TINY = 2.0**-60
NUDGE = 2.0**-50  # a few ulps of 0.5

# (p, q, intersect?) built by hand: the answer follows from the coordinates alone.
CASES = [
    # crossing planes
    (P, [(0.2, 0.2, -1.0), (0.2, 0.2, 1.0), (0.3, 0.2, 1.0)], True),  # q pierces p
    (P, [(0.7, 0.7, -1.0), (0.7, 0.7, 1.0), (0.8, 0.7, 1.0)], False),  # crosses p's plane outside p
    (P, [(2.0, 2.0, -1.0), (2.0, 2.0, 1.0), (-1.0, 3.0, 0.0)], False),  # both cross, apart
    # touching
    (P, [(0.0, 0.0, 0.0), (-1.0, 0.0, 1.0), (0.0, -1.0, 1.0)], True),  # a shared vertex
    (P, [(0.5, 0.0, 0.0), (0.5, -1.0, 1.0), (0.5, -1.0, -1.0)], True),  # q's vertex on p's edge
    (P, [(0.25, 0.25, 0.0), (0.25, 0.25, 1.0), (0.5, 0.25, 1.0)], True),  # q's vertex on p's face
    (P, [(0.5, -0.5, 1.0), (0.5, 0.5, -1.0), (3.0, 3.0, 3.0)], True),  # q's edge through p's edge
    (P, [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0, 0.0)], True),  # coplanar, a shared edge
    (P, [(1.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 1.0, 0.0)], True),  # coplanar, one shared vertex
    (P, [(0.5, 0.5, 0.0), (2.0, 1.0, 0.0), (1.0, 2.0, 0.0)], True),  # coplanar, vertex on edge
    # coplanar
    (P, [(0.1, 0.1, 0.0), (0.3, 0.1, 0.0), (0.1, 0.3, 0.0)], True),  # q inside p
    (P, [(0.5, -0.2, 0.0), (0.5, 0.8, 0.0), (-0.5, 0.3, 0.0)], True),  # overlapping
    (P, [(0.6, 0.6, 0.0), (2.0, 1.0, 0.0), (1.0, 2.0, 0.0)], False),  # beyond the hypotenuse
    # parallel, and a hair apart
    (P, [(0.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.0, 1.0, 1.0)], False),
    (P, [(0.25, 0.25, TINY), (0.25, 0.25, 1.0), (0.5, 0.25, 1.0)], False),
    (P, [(0.5 + NUDGE, 0.5, 0.0), (0.5 + NUDGE, 0.5, 1.0), (1.0, 1.0, 1.0)], False),
    (P, [(0.5, 0.5, 0.0), (0.5, 0.5, 1.0), (1.0, 1.0, 1.0)], True),  # on the hypotenuse
    # where only exact arithmetic knows: (1, fl(1/3)) is below the edge y = x/3 of R
    (
        [(0.0, 0.0, 0.0), (3.0, 1.0, 0.0), (3.0, 0.0, 0.0)],
        [(1.0, THIRD_BELOW, 0.0), (1.0, THIRD_BELOW, 1.0), (2.0, THIRD_BELOW, 1.0)],
        True,
    ),
    (
        [(0.0, 0.0, 0.0), (3.0, 1.0, 0.0), (3.0, 0.0, 0.0)],
        [(1.0, THIRD_ABOVE, 0.0), (1.0, THIRD_ABOVE, 1.0), (2.0, THIRD_ABOVE, 1.0)],
        False,
    ),
    # degenerate triangles: a segment, a point
    (P, [(0.2, 0.2, -1.0), (0.2, 0.2, 1.0), (0.2, 0.2, 0.5)], True),  # segment through p
    (P, [(0.2, 0.2, 0.5), (0.2, 0.2, 1.0), (0.2, 0.2, 0.75)], False),  # segment above p
    (P, [(0.2, 0.3, 0.0)] * 3, True),  # a point in p
    (P, [(0.6, 0.6, 0.0)] * 3, False),  # a point beside p
    (
        [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 0.0, 0.0)],
        [(1.0, -1.0, 0.0), (1.0, 1.0, 0.0), (1.0, 0.0, 0.0)],
        True,
    ),
    (
        [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 0.0, 0.0)],
        [(1.0, -1.0, 1.0), (1.0, 1.0, 1.0), (1.0, 0.0, 1.0)],
        False,
    ),
]


def test_premise_of_the_rounding_cases():
    assert Fraction(THIRD_BELOW) < Fraction(1, 3) < Fraction(THIRD_ABOVE)


@pytest.mark.parametrize("p, q, expected", CASES)
def test_exact_checker_on_hand_built_pairs(p, q, expected):
    for pp in itertools.permutations(p):
        for qq in itertools.permutations(q):
            assert intersect(pp, qq) is expected
            assert intersect(qq, pp) is expected


def test_exact_checker_reads_float32_exactly():
    p32 = np.array(P, dtype=np.float32)
    q = np.array([(0.25, 0.25, TINY), (0.25, 0.25, 1.0), (0.5, 0.25, 1.0)], dtype=np.float32)
    assert intersect(p32, q) is False  # 2^-60 is a float32 too
    q[0, 2] = 0.0
    assert intersect(p32, q) is True


def test_moved_vertices_is_r_v_plus_t_in_order():
    v = np.array([[1.0, 2.0, 3.0], [0.1, 0.2, 0.3]])
    r = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    out = _exact_pairs.moved_vertices(v, r, (0.5, 0.0, -1.0))
    assert out.tolist() == [[-1.5, 1.0, 2.0], [-0.2 + 0.5, 0.1, 0.3 - 1.0]]
    third = np.array([[0.1, 0.2, 0.7]])
    s = np.full((3, 3), 1 / 3)  # not a rotation: only the evaluation order is checked
    got = _exact_pairs.moved_vertices(third, s, (0.3, 0.3, 0.3))
    assert got[0, 0] == ((s[0, 0] * 0.1 + s[0, 1] * 0.2) + s[0, 2] * 0.7) + 0.3


@pytest.fixture(scope="module")
def blob(tmp_path_factory):
    path = tmp_path_factory.mktemp("collide") / "blob.ply"
    small_mesh(3).export(path)
    return path


def _exact_pairs_of(path, case):
    """Every intersecting pair of the mesh and its moved copy, by the exact checker on all
    box-overlapping pairs (an independent brute force)."""
    import trimesh

    mesh = trimesh.load(str(path), process=False)
    v, f = np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces)
    name, r, t = next(c for c in _bench_collide.cases(v) if c[0] == case)
    vb = _exact_pairs.moved_vertices(v, r, t)
    ta, tb = v[f], vb[f]
    lo_a, hi_a, lo_b, hi_b = ta.min(1), ta.max(1), tb.min(1), tb.max(1)
    near = np.all((lo_a[:, None] <= hi_b[None]) & (lo_b[None] <= hi_a[:, None]), axis=2)
    return {(i, j) for i, j in zip(*np.nonzero(near)) if intersect(ta[i], tb[j])}


@pytest.fixture(scope="module")
def truth(blob):
    return {case: _exact_pairs_of(blob, case) for case in ("identity", "rotated")}


@pytest.fixture(scope="module")
def doc(blob, tmp_path_factory):
    out = tmp_path_factory.mktemp("out") / "collide.json"
    argv = ["bench", "--collide", "--meshes", str(blob), "--reps", "2", "--format", "json"]
    assert cli.main(argv + ["--out", str(out)]) == 0
    return json.loads(out.read_text())


def test_bench_collide_json(doc, truth):
    assert doc["schema"] == "bvkit.bench.collide/1"
    (mesh,) = doc["meshes"]
    assert mesh["mesh"] == "blob" and mesh["triangles"] == len(small_mesh(3).faces)
    assert [c["case"] for c in mesh["cases"]] == ["identity", "rotated"]
    for case in mesh["cases"]:
        assert len(truth[case["case"]]) > 0
        assert case["bvkit_trees_agree"] and case["bvkit_pairs"] == len(truth[case["case"]])
        systems = {(row["system"], row["mode"]) for row in case["rows"]}
        for bv in _bench_collide.VOLUMES:
            assert (f"bvkit {bv}", "all") in systems and (f"bvkit {bv}", "first") in systems
        for row in case["rows"]:
            assert row["rounds"] == 2 and 0 < row["min_ms"] <= row["median_ms"] <= row["max_ms"]
            if row["mode"] == "first":
                assert row["hit"] is True
            else:
                assert row["pairs"] > 0
        best = [r for r in case["rows"] if r["system"] == case["best_bvkit"]["all"]]
        assert best[0]["ratio_to_best_bvkit"] == 1.0


def test_bench_collide_markdown_skips_a_missing_peer(blob, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "fcl", None)  # `import fcl` raises ImportError
    assert cli.main(["bench", "--collide", "--meshes", str(blob), "--reps", "1"]) == 0
    out = capsys.readouterr().out
    assert "python-fcl is not installed (import fcl): skipped" in out
    assert "python-fcl OBBRSS" not in out
    assert "| bvkit kdop18 |" in out and "against its copy, identity" in out


def test_bench_collide_decides_differing_pairs(blob, truth, monkeypatch):
    """A made-up peer that drops one true pair and adds one disjoint pair: both are decided."""
    truth = sorted(truth["identity"])
    import trimesh

    mesh = trimesh.load(str(blob), process=False)
    v, f = np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces)
    _, r, t = _bench_collide.cases(v)[0]
    vb = _exact_pairs.moved_vertices(v, r, t)
    far = next(
        (i, j)
        for i in range(len(f))
        for j in range(len(f))
        if (i, j) not in truth and not intersect(v[f[i]], vb[f[j]])
    )
    wrong = set(truth[1:]) | {far}

    def fake_rows(v, f, motion, models):
        if motion[0][0, 0] != 1.0:
            raise ImportError  # only the identity case
        return [_bench_collide._Row("fake", "all", lambda: wrong, set, "fake")]

    monkeypatch.setattr(_bench_collide, "PEERS", (("fake", "fake", fake_rows),))
    result = _bench_collide.run([str(blob)], reps=1, log=lambda _: None)
    row = next(r for r in result["meshes"][0]["cases"][0]["rows"] if r["system"] == "fake")
    assert row["pairs"] == len(truth) and row["only_peer"] == 1 and row["only_bvkit"] == 1
    assert row["only_peer_exact"] == {"checked": 1, "intersect": 0, "disjoint": 1, "unchecked": 0}
    assert row["only_bvkit_exact"] == {"checked": 1, "intersect": 1, "disjoint": 0, "unchecked": 0}
    text = _bench_collide.markdown(result)
    assert "1 only the peer's: 0 intersect (peer right), 1 disjoint (bvkit right)" in text
    assert "1 only bvkit's: 1 intersect (bvkit right), 0 disjoint (peer right)" in text
    capped = _bench_collide.decide(v, vb, f, set(truth[:3]), cap=2)
    assert capped == {"checked": 2, "intersect": 2, "disjoint": 0, "unchecked": 1}


def test_bench_collide_errors(blob, tmp_path, capsys):
    assert cli.main(["bench", "--collide", "--meshes", str(tmp_path / "none.ply")]) == 1
    assert cli.main(["bench", "--collide", "--meshes", str(blob), "--format", "csv"]) == 1
    points = tmp_path / "points.npy"
    np.save(points, np.zeros((4, 3)))
    assert cli.main(["bench", "--collide", "--meshes", str(points)]) == 1
    err = capsys.readouterr().err
    assert "no such file" in err and "not csv" in err and "needs a mesh with faces" in err


def _red_pixels(path) -> int:
    rgb = np.asarray(Image.open(path).convert("RGB")).astype(int)
    return int(((rgb[..., 0] > 150) & (rgb[..., 1] < 60) & (rgb[..., 2] < 60)).sum())


def test_render_collide_writes_a_png(blob, truth, tmp_path, capsys):
    out = tmp_path / "blob-collide.png"
    assert cli.main(["render", str(blob), "--collide", "-o", str(out)]) == 0
    image = Image.open(out)
    assert image.format == "PNG" and image.size == (720, 720)
    assert _red_pixels(out) > 20
    printed = capsys.readouterr().out
    assert f"{len(truth['identity'])} intersecting pairs" in printed
    apart = tmp_path / "apart.png"
    assert (
        cli.main(["render", str(blob), "--collide", str(blob), "--shift", "3", "-o", str(apart)])
        == 0
    )
    assert "0 intersecting pairs" in capsys.readouterr().out
    assert _red_pixels(apart) == 0


def test_render_collide_errors(blob, tmp_path, capsys):
    out = str(tmp_path / "x.png")
    assert cli.main(["render", str(blob), str(blob), "--collide", "-o", out]) == 1
    assert (
        cli.main(["render", str(blob), "--collide", "--bv", "aabb", "--bv", "obb", "-o", out]) == 1
    )
    assert cli.main(["render", str(blob), "--collide", "--bv", "nonsense", "-o", out]) == 1
    err = capsys.readouterr().err
    assert "exactly one FILE" in err and "one --bv" in err and "nonsense" in err


def _collide_table_script():
    """bench/collide_table.py as a module (it is a script, not part of the package)."""
    import importlib.util

    from bv_checks import REPO

    spec = importlib.util.spec_from_file_location("collide_table", REPO / "bench/collide_table.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_collide_table_reads_collide_bench_output(tmp_path):
    script = _collide_table_script()
    lines = [
        "",
        "m: 10 triangles, shift 0.5 along x",
        "volume case ms (min-max) pairs nodes leaves tri",
    ]
    for i, volume in enumerate(script.VOLUMES):
        for case, ms in (("shifted", 1.0), ("translate", 2.0 + i), ("rotate", 3.0 + 2 * i)):
            lines.append(
                f"{volume:14s} {case:9s} {ms:9.3f} {ms:8.3f}-{ms + 1:<8.3f} 7 {100 + i} 9 {50 + i}"
            )
        lines.append(
            f"{volume:14s} first hit 0.0400 ms; wall 1 thread 1.0 ms, 2 threads 0.6 ms (1.67x)"
        )
    results = script.parse("\n".join(lines))
    assert results["m"]["triangles"] == 10
    assert results["m"][("kdop26", "rotate")] == {
        "ms": 9.0,
        "lo": 9.0,
        "hi": 10.0,
        "pairs": 7,
        "nodes": 103,
        "leaves": 9,
        "tri": 53,
    }
    text = script.table(results, ["m"], 1.5)
    assert "| kdop26 | 5.0 ms, 103 | 9.0 ms, 103 | 1.80 |" in text
    assert "m 7 (7 rotated)" in text and "load average of 1.5" in text
    # Several runs: each time is the median over them, the counts the first run's.
    runs = []
    for scale in (3.0, 1.0, 2.0):
        runs.append(script.parse("\n".join(lines).replace(" 9.000 ", f" {9 * scale:.3f} ")))
    assert [r["m"][("kdop26", "rotate")]["ms"] for r in runs] == [27.0, 9.0, 18.0]
    merged = script.median_of_runs(runs)
    assert merged["m"][("kdop26", "rotate")]["ms"] == 18.0
    assert merged["m"][("kdop26", "rotate")]["nodes"] == 103
    assert "median of 3 runs" in script.table(merged, ["m"], None, 3)
    doc = tmp_path / "page.md"
    doc.write_text(f"before\n{script.BEGIN}\nold\n{script.END}\nafter\n")
    script.write(str(doc), "new table")
    assert doc.read_text() == f"before\n{script.BEGIN}\nnew table\n{script.END}\nafter\n"
