"""bvkit compute: every input format, every output format, the JSON schema, the kinds."""

from __future__ import annotations

import csv
import io
import json

import bvkit
import numpy as np
import pytest
from bv_checks import assert_kdop_contains_exactly, assert_sphere_contains_exactly
from bvkit import cli
from bvkit.cli import _kinds
from cli_fixtures import FORMATS, loaded_points, write_inputs


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    return write_inputs(tmp_path_factory.mktemp("inputs"))


def run_json(capsys, *args) -> dict:
    assert cli.main(["compute", *map(str, args), "--format", "json"]) == 0
    return json.loads(capsys.readouterr().out)


def check_volume(result: dict, points: np.ndarray) -> None:
    """The volume in `result` contains every point (exactly) and is the right one."""
    assert result["n"] == len(points)
    if result["type"] == "aabb":
        # exact: the min and max of the values as read
        assert result["lo"] == points.min(axis=0).tolist()
        assert result["hi"] == points.max(axis=0).tolist()
    elif result["type"] == "kdop":
        dop = bvkit.Kdop(result["normals"], result["lo"], result["hi"])
        assert dop.k == result["parameters"]["k"]
        assert_kdop_contains_exactly(dop, points)
    elif result["type"] == "obb":
        # the box as slabs along its stored axes: lo <= a . p <= hi, exactly
        assert_kdop_contains_exactly(bvkit.Kdop(result["axes"], result["lo"], result["hi"]), points)
        assert np.allclose(np.asarray(result["axes"]) @ np.asarray(result["axes"]).T, np.eye(3))
    else:
        ball = bvkit.Sphere(result["center"], result["radius"], result["parameters"]["method"])
        assert_sphere_contains_exactly(ball, points)


@pytest.mark.parametrize("fmt", FORMATS + ("npy",))
def test_every_input_format(inputs, fmt, capsys):
    doc = run_json(capsys, inputs[fmt], "--bv", "aabb", "--bv", "kdop26", "--bv", "exact")
    points = loaded_points(inputs[fmt])
    assert [r["kind"] for r in doc["results"]] == ["aabb", "kdop26", "exact"]
    for result in doc["results"]:
        assert result["file"] == str(inputs[fmt])
        check_volume(result, points)


def test_json_schema(inputs, capsys):
    kinds = _kinds.names()
    doc = run_json(capsys, inputs["ply"], inputs["npy"], *[a for k in kinds for a in ("--bv", k)])
    assert doc["schema"] == "bvkit.compute/1"
    assert doc["bvkit"] == bvkit.__version__
    assert doc["target"] == bvkit.targets()[-1] and doc["threads"] == 0
    assert len(doc["results"]) == 2 * len(kinds)  # one object per file and volume
    common = {"file", "n", "kind", "type", "parameters", "time_s", "time_warm_s"}
    fields = {
        "aabb": {"lo", "hi"},
        "kdop": {"normals", "lo", "hi"},
        "sphere": {"center", "radius"},
        "obb": {"center", "axes", "half_extents", "lo", "hi"},
    }
    for r in doc["results"]:
        extra = {"support"} if r["kind"] == "exact" else set()
        assert set(r) == common | fields[r["type"]] | extra, r["kind"]
        assert r["time_s"] >= 0 and r["time_warm_s"] >= 0 and isinstance(r["n"], int)
        if r["type"] == "kdop":
            m = r["parameters"]["k"] // 2
            assert np.shape(r["normals"]) == (m, 3) and len(r["lo"]) == len(r["hi"]) == m
            assert np.allclose(np.linalg.norm(r["normals"], axis=1), 1.0)
        if r["kind"] == "exact":
            assert 1 <= len(r["support"]) <= 4
        check_volume(r, loaded_points(r["file"]))


def test_csv_matches_json(inputs, capsys):
    args = ["compute", str(inputs["off"]), "--bv", "aabb", "--bv", "kdop14", "--bv", "ritter"]
    assert cli.main(args + ["--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    doc = run_json(capsys, *args[1:])
    assert [r["kind"] for r in rows] == ["aabb", "kdop14", "ritter"]
    for row, result in zip(rows, doc["results"]):
        assert int(row["n"]) == result["n"] and row["type"] == result["type"]
        for key in ("lo", "hi", "center"):
            if key in result:  # full precision: the floats round-trip exactly
                assert [float(v) for v in row[key].split()] == result[key]
            else:
                assert row[key] == ""
        assert (
            (float(row["radius"]) == result["radius"])
            if "radius" in result
            else row["radius"] == ""
        )
        assert float(row["time_ms"]) >= 0 and float(row["time_warm_ms"]) >= 0


def test_csv_obb_row_rebuilds_the_box(inputs, capsys):
    """An OBB row carries its axes and half-extents: the box is the JSON's, and every
    point lies in the slabs its lo/hi give along those axes."""
    args = ["compute", str(inputs["npy"]), "--bv", "obb:dito26", "--bv", "aabb"]
    assert cli.main(args + ["--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    result = run_json(capsys, *args[1:])["results"][0]
    axes = np.array([float(v) for v in rows[0]["axes"].split()]).reshape(3, 3)
    assert axes.tolist() == result["axes"]
    assert [float(v) for v in rows[0]["half_extents"].split()] == result["half_extents"]
    lo = np.array([float(v) for v in rows[0]["lo"].split()])
    hi = np.array([float(v) for v in rows[0]["hi"].split()])
    projected = loaded_points(result["file"]).astype(np.float64) @ axes.T
    assert np.all(projected >= lo - 1e-9 * np.abs(lo).max()) and np.all(
        projected <= hi + 1e-9 * np.abs(hi).max()
    )
    assert rows[1]["axes"] == rows[1]["half_extents"] == ""  # not an OBB


def test_table_format_and_default_kinds(inputs, capsys):
    assert cli.main(["compute", str(inputs["ply"]), str(inputs["stl"])]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:4] == ["file", "n", "kind", "volume"]
    assert lines[0].split()[-4:] == ["warm", "ms", "first", "ms"]
    assert lines[-1].startswith("warm ms: median of up to 5 calls after the first")
    body = lines[2:-1]
    assert len(body) == 6  # 2 files x default (aabb, kdop26, epos26)
    assert [line.split()[2] for line in body] == ["aabb", "kdop26", "epos26"] * 2
    assert body[3].split()[1] == "960"  # trimesh reads STL as 3 vertices per triangle


@pytest.mark.parametrize(
    "spec, name",
    [
        ("kdop26", "kdop26"),
        ("kdop:26", "kdop26"),
        ("KDOP:98", "kdop98"),
        ("sphere:epos26", "epos26"),
        ("sphere", "epos26"),
        ("sphere:exact", "exact"),
        ("epos6", "epos6"),
        ("box", "aabb"),
    ],
)
def test_spec_syntax(spec, name):
    assert _kinds.parse(spec).name == name


@pytest.mark.parametrize("spec", ["kdop27", "sphere:kdop26", "kdop:epos26", "cone", ""])
def test_unknown_spec(spec):
    with pytest.raises(ValueError, match="unknown volume kind"):
        _kinds.parse(spec)


def test_same_volume_on_every_target(inputs, capsys):
    results = []
    for target in bvkit.targets():
        doc = run_json(
            capsys,
            inputs["npy"],
            "--bv",
            "kdop26",
            "--bv",
            "epos26",
            "--target",
            target,
            "--threads",
            "1",
        )
        assert doc["target"] == target and doc["threads"] == 1
        results.append(
            [{k: v for k, v in r.items() if not k.startswith("time_")} for r in doc["results"]]
        )
    assert all(r == results[0] for r in results)


def test_a_registered_kind_reaches_every_command(inputs, tmp_path, capsys):
    """The extension point: one register() call and compute, export and bench's Python
    timing path all know the new kind (as bvkit.obb's kinds will)."""
    from bvkit.cli import _bench

    base = _kinds.parse("ritter")
    kind = _kinds.Kind(
        name="test:ball",
        family="test",
        label="test ball",
        parameters={"seed": 1},
        compute=base.compute,
        fields=base.fields,
        summary=base.summary,
        wireframe=base.wireframe,
        mesh=base.mesh,
        timer=None,
    )
    _kinds.register(kind, aliases=("testball",))
    try:
        with pytest.raises(ValueError, match="already registered"):
            _kinds.register(kind)
        assert _kinds.parse("TEST:BALL") is kind and _kinds.parse("testball") is kind
        doc = run_json(capsys, inputs["npy"], "--bv", "test:ball")
        (result,) = doc["results"]
        assert result["kind"] == "test:ball" and result["type"] == "test"
        assert result["parameters"] == {"seed": 1}
        ball = bvkit.Sphere(result["center"], result["radius"], "ritter")
        assert_sphere_contains_exactly(ball, loaded_points(inputs["npy"]))
        assert (
            cli.main(
                ["export", str(inputs["npy"]), "--bv", "testball", "-o", str(tmp_path / "b.obj")]
            )
            == 0
        )
        stats = _bench._time(np.load(inputs["npy"]), "test:ball", None, 1, 3, 1)
        assert stats["reps"] == 3 and stats["min_ms"] > 0
    finally:
        _kinds.KINDS.pop("test:ball", None)
        _kinds._ALIASES.pop("testball", None)
