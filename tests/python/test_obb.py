"""bvkit.obb and bvkit.obb_batch: exact containment (Fraction), the axis rule,
order invariance, targets and threads, the batch, the result type, bad input."""

from __future__ import annotations

from fractions import Fraction

import bvkit
import numpy as np
import pytest
from bv_checks import assert_kdop_contains_exactly, meshes_folder, require_meshes

METHODS = ("dito14", "dito26", "pca", "aabb", "minimal")
ORDER_FREE = (
    "dito14",
    "dito26",
    "aabb",
    "minimal",
)  # PCA's sums depend on the order in the last bits


def _fraction(x) -> Fraction:
    return Fraction(float(x))


def _det3(m):
    return (
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    )


def assert_frame_contains_exactly(box, points, sample: int = 100) -> None:
    """Every point is center + sum t_i axes[i] with |t_i| <= half_extents[i], in Fractions.

    t solves G t = A (p - c) with G = A A^T from the stored (rounded) axes; a
    float64 filter clears points far inside, the rest (and a sample) are exact.
    """
    p = np.asarray(points, dtype=np.float64)
    a, c, h = box.axes, box.center, box.half_extents
    t = (p - c) @ a.T
    scale = np.abs(p).sum(axis=1, keepdims=True) + np.abs(c).sum() + h
    undecided = set(np.nonzero(~np.all(np.abs(t) <= h - 1e-9 * scale, axis=1))[0].tolist())
    undecided.update(
        np.random.default_rng(0).choice(len(p), size=min(sample, len(p)), replace=False).tolist()
    )
    af = [[_fraction(v) for v in row] for row in a]
    g = [[sum(af[i][k] * af[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    det = _det3(g)
    assert det > 0
    cf = [_fraction(v) for v in c]
    for row in sorted(undecided):
        s = [sum(af[i][k] * (_fraction(p[row, k]) - cf[k]) for k in range(3)) for i in range(3)]
        for i in range(3):
            m = [[s[r] if q == i else g[r][q] for q in range(3)] for r in range(3)]
            ti = _det3(m) / det
            assert abs(ti) <= _fraction(h[i]), (
                f"point {row} {p[row].tolist()} outside the frame along axis {i}: "
                f"|t| - h = {float(abs(ti) - _fraction(h[i]))!r}"
            )


class _Slabs:
    """The slab form as the kdop checker expects it."""

    def __init__(self, box):
        self.normals, self.lo, self.hi = box.axes, box.lo, box.hi


def assert_valid_obb(box, points) -> None:
    a = box.axes
    np.testing.assert_allclose(a @ a.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(a) > 0.5
    widths = box.hi - box.lo
    assert widths[0] >= widths[1] >= widths[2]
    for i in range(2):
        j = int(np.argmax(np.abs(a[i])))  # the first of equal magnitudes
        assert a[i, j] > 0
    assert np.all(box.half_extents >= 0)
    assert_kdop_contains_exactly(_Slabs(box), points)
    assert_frame_contains_exactly(box, points)


ADVERSARIAL = {
    "single": np.array([[1.5, -2.0, 3.25]]),
    "duplicates": np.repeat(np.array([[1.0, 2.0, 3.0], [4.0, -1.0, 0.5]]), 50, axis=0),
    "collinear": np.outer(np.arange(60.0), [1.0, 2.0, 3.0]) + [0.1, 0.2, 0.3],
    "flat": np.c_[np.random.default_rng(1).normal(size=(300, 2)), np.full(300, 7.0)],
    "tilted_flat": np.random.default_rng(2).normal(size=(300, 2))
    @ np.array([[1.0, 2.0, 0.5], [-0.3, 0.1, 1.0]]),
    "lattice": np.stack(np.meshgrid(*[np.arange(5.0)] * 3), axis=-1).reshape(-1, 3),
    "far_from_origin": np.random.default_rng(3).uniform(size=(500, 3)) + [1e6, -1e6, 1e6],
    "tiny": np.random.default_rng(4).normal(size=(200, 3)) * 1e-30,
    "huge": np.random.default_rng(5).normal(size=(200, 3)) * 1e300,
}


@pytest.mark.parametrize("name", sorted(ADVERSARIAL))
@pytest.mark.parametrize("method", METHODS)
def test_adversarial_sets_contained_exactly(name, method, dtype):
    points = ADVERSARIAL[name]
    if dtype == np.float32 and name == "huge":
        pytest.skip("not representable in float32")
    points = points.astype(dtype)
    box = bvkit.obb(points, method)
    assert_valid_obb(box, points)
    assert box.contains(points).all()


def test_random_cloud(cloud):
    for method in METHODS:
        assert_valid_obb(bvkit.obb(cloud, method), cloud)


def test_degenerate_extents():
    point = bvkit.obb(ADVERSARIAL["single"])
    assert np.all(point.half_extents <= 1e-12) and point.volume <= 1e-30
    line = bvkit.obb(ADVERSARIAL["collinear"])
    direction = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
    assert abs(abs(line.axes[0] @ direction) - 1.0) < 1e-12
    assert np.all(line.half_extents[1:] < 1e-9)
    flat = bvkit.obb(ADVERSARIAL["flat"])
    # zero thickness up to the padding for the axes' rounding (~1e-16 of the extent)
    assert flat.half_extents[2] < 1e-13 and abs(flat.axes[2][2]) == 1.0


@pytest.mark.parametrize("method", ["dito14", "dito26"])
def test_dito_never_larger_than_the_aabb(method, rng, dtype):
    """DiTO's final pass also measures the axis-aligned frame, so its box is never larger than
    the AABB (numpy's box here), even where the frames fitted to ~26 extremal points are poor:
    anisotropic gaussian blobs (DiTO-26's refined frames were 9 % larger than the AABB on the
    demo's blob), points on the faces of an axis-aligned box, and plain clouds."""
    size = np.array([2.0, 1.0, 0.5])
    faces = rng.uniform(size=(5000, 3)) * size
    axis, side = rng.integers(0, 3, 5000), rng.integers(0, 2, 5000)
    faces[np.arange(5000), axis] = side * size[axis]
    blob = rng.normal(size=(25_000, 3)) * (1.0, 0.6, 0.35)
    blob *= 1.0 + 0.15 * rng.standard_normal((25_000, 1))
    clouds = (rng.normal(size=(2000, 3)), rng.uniform(size=(3000, 3)) * (5, 1, 1))
    for points in (blob, faces) + clouds:
        points = points.astype(dtype)
        p64 = points.astype(np.float64)
        aabb = float(np.prod(p64.max(axis=0) - p64.min(axis=0)))
        box = bvkit.obb(points, method)
        assert box.volume <= aabb * (1 + 1e-12)
        assert box.contains(points).all()


def test_rotated_box_is_recovered():
    c, s = np.cos(0.4), np.sin(0.4)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    grid = np.stack(
        np.meshgrid(np.linspace(0, 4, 5), np.linspace(0, 2, 5), np.linspace(0, 1, 5)), -1
    )
    points = grid.reshape(-1, 3) @ rot.T
    for method in ("dito14", "dito26"):
        assert bvkit.obb(points, method).volume == pytest.approx(8.0, rel=1e-9)
    assert bvkit.obb(points, "aabb").volume > 8.8


@pytest.mark.parametrize("method", ORDER_FREE)
def test_order_does_not_matter(method, rng, dtype):
    sets = [
        rng.normal(size=(3000, 3)) * (3, 1, 0.2),
        ADVERSARIAL["lattice"],
        ADVERSARIAL["duplicates"],
    ]
    for points in sets:
        points = points.astype(dtype)
        want = bvkit.obb(points, method).to_dict()
        for seed in range(3):
            perm = np.random.default_rng(seed).permutation(len(points))
            assert bvkit.obb(points[perm], method).to_dict() == want
        assert bvkit.obb(points[::-1], method).to_dict() == want


@pytest.mark.parametrize("method", METHODS)
def test_same_bits_on_every_target_and_thread_count(method, rng, dtype):
    points = (rng.normal(size=(150_000, 3)) * (2, 1, 0.5)).astype(dtype)
    want = bvkit.obb(points, method, target="scalar", threads=1).to_dict()
    for target in bvkit.targets():
        for threads in (1, 2, 3, None):
            assert bvkit.obb(points, method, target=target, threads=threads).to_dict() == want, (
                target,
                threads,
            )
    strided = np.empty((len(points), 5), dtype=dtype)
    strided[:, 1:4] = points
    assert bvkit.obb(strided[:, 1:4], method).to_dict() == want


def test_batch_equals_single_calls(rng):
    points = rng.normal(size=(5000, 3)) @ rng.normal(size=(3, 3))
    offsets = np.array([0, 1, 1, 50, 2000, 5000])
    for method in METHODS:
        centers, axes, half = bvkit.obb_batch(points, offsets, method=method, threads=2)
        assert centers.shape == (5, 3) and axes.shape == (5, 3, 3) and half.shape == (5, 3)
        for i in range(5):
            part = points[offsets[i] : offsets[i + 1]]
            if len(part) == 0:
                assert np.all(half[i] == -1.0) and np.all(axes[i] == np.eye(3))
                continue
            one = bvkit.obb(part, method)
            assert np.array_equal(centers[i], one.center)
            assert np.array_equal(axes[i], one.axes)
            assert np.array_equal(half[i], one.half_extents)
            # a box rebuilt from a batch row alone (slabs derived, rounded outward) still holds
            rebuilt = bvkit.Obb(centers[i], axes[i], half[i], method=method)
            assert_kdop_contains_exactly(_Slabs(rebuilt), part)
            assert_frame_contains_exactly(rebuilt, part)
    indices = rng.permutation(5000).astype(np.uint32)
    centers, axes, half = bvkit.obb_batch(points, [0, 5000], indices=indices)
    assert np.array_equal(half[0], bvkit.obb(points).half_extents)  # order-free


def test_result_type():
    points = ADVERSARIAL["lattice"] @ np.array([[1.0, 0.2, 0.0], [0.0, 1.0, 0.3], [0.1, 0.0, 1.0]])
    box = bvkit.obb(points)
    corners = box.corners()
    assert corners.shape == (8, 3)
    np.testing.assert_allclose(corners[7] - corners[0], 2 * box.half_extents @ box.axes, rtol=1e-12)
    assert box.volume == pytest.approx(np.prod(box.extents))
    d = box.to_dict()
    assert d["kind"] == "obb" and d["method"] == "dito26"
    assert np.array_equal(np.array(d["axes"]), box.axes)
    assert "Obb(" in repr(box)
    with pytest.raises(ValueError):
        box.axes[0, 0] = 2.0  # read-only
    assert box.contains(points).all()
    assert not box.contains(box.center[None] + 3 * box.extents.max()).any()
    assert isinstance(box, bvkit.Obb) and bvkit.OBB_METHODS == METHODS


def test_bad_input():
    good = np.zeros((4, 3))
    with pytest.raises(ValueError, match="unknown method"):
        bvkit.obb(good, "dito98")
    with pytest.raises(TypeError, match="method must be a str"):
        bvkit.obb(good, 26)
    with pytest.raises(ValueError, match="empty"):
        bvkit.obb(np.zeros((0, 3)))
    with pytest.raises(ValueError, match="shape"):
        bvkit.obb(np.zeros((4, 2)))
    bad = np.ones((10, 3))
    bad[6, 1] = np.nan
    for method in METHODS:
        with pytest.raises(ValueError, match="6"):
            bvkit.obb(bad, method)
    omitted = bvkit.obb(bad, nan_policy="omit")
    assert omitted.to_dict() == bvkit.obb(np.delete(bad, 6, axis=0)).to_dict()
    with pytest.raises(ValueError, match="unknown target"):
        bvkit.obb(good, target="nope")
    with pytest.raises(ValueError, match="threads"):
        bvkit.obb(good, threads=0)
    with pytest.raises(ValueError, match="offsets"):
        bvkit.obb_batch(good, [0, 3])
    with pytest.raises(ValueError, match="unknown method"):
        bvkit.obb_batch(good, [0, 4], method="x")


_MESH_NAMES = sorted(p.stem for p in meshes_folder().glob("*.ply")) or ["(none)"]


@pytest.mark.parametrize("name", _MESH_NAMES)
def test_meshes(name):
    trimesh = pytest.importorskip("trimesh")
    folder = require_meshes()
    vertices = np.asarray(trimesh.load(folder / f"{name}.ply", process=False).vertices)
    perm = np.random.default_rng(7).permutation(len(vertices))
    for dtype in (np.float32, np.float64):
        points = vertices.astype(dtype)
        for method in METHODS:
            box = bvkit.obb(points, method)
            assert_valid_obb(box, points)
            if method in ORDER_FREE:
                assert bvkit.obb(points[perm], method).to_dict() == box.to_dict()
        p64 = points.astype(np.float64)
        aabb = float(np.prod(p64.max(axis=0) - p64.min(axis=0)))  # numpy's box
        for method in ("dito14", "dito26"):
            assert bvkit.obb(points, method).volume <= aabb * (1 + 1e-12), method
        # docs/obb.md: in the stored poses DiTO-26 is no more than 2 % looser than PCA
        # (tiger was 1.04x while two descended frames held the final pass's slots).
        assert bvkit.obb(points, "dito26").volume <= 1.02 * bvkit.obb(points, "pca").volume, dtype


# ------------------------------------------------------------------ the CLI kinds


@pytest.fixture
def obb_kinds():
    """The obb kinds registered in the CLI registry for the test (removed afterwards if
    this test added them)."""
    from bvkit.cli import _kinds, _obb_kinds

    added = [m for m in METHODS if f"obb:{m}" not in _kinds.KINDS]
    _obb_kinds.register_obb_kinds()
    yield _kinds
    for m in added:
        _kinds.KINDS.pop(f"obb:{m}", None)
        for alias, target in list(_kinds._ALIASES.items()):
            if target == f"obb:{m}":
                _kinds._ALIASES.pop(alias)


def test_cli_compute_render_export(obb_kinds, tmp_path, capsys):
    import json

    pytest.importorskip("trimesh")
    from bvkit import cli

    points = np.random.default_rng(9).normal(size=(500, 3)) @ np.array(
        [[2.0, 0.3, 0.0], [0.0, 1.0, 0.4], [0.2, 0.0, 0.3]]
    )
    path = tmp_path / "cloud.npy"
    np.save(path, points)
    assert obb_kinds.parse("obb") is obb_kinds.parse("obb:dito26") is obb_kinds.parse("OBB:DiTO26")
    argv = ["compute", str(path), "--format", "json"] + [
        a for m in METHODS for a in ("--bv", f"obb:{m}")
    ]
    assert cli.main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [r["kind"] for r in doc["results"]] == [f"obb:{m}" for m in METHODS]
    for r, method in zip(doc["results"], METHODS):
        assert r["type"] == "obb" and r["parameters"] == {"method": method}
        box = bvkit.Obb(r["center"], r["axes"], r["half_extents"], r["lo"], r["hi"], method)
        assert box.to_dict() == bvkit.obb(points, method).to_dict()  # floats round-trip exactly
        assert_valid_obb(box, points)
    assert cli.main(["compute", str(path), "--bv", "pca"]) == 0
    assert "half-extents" in capsys.readouterr().out
    out = tmp_path / "box.obj"
    assert cli.main(["export", str(path), "--bv", "obb:dito14", "-o", str(out)]) == 0
    import trimesh

    mesh = trimesh.load(out, process=False)
    box = bvkit.obb(points, "dito14")
    assert mesh.is_watertight and mesh.volume == pytest.approx(box.volume, rel=1e-9)
    np.testing.assert_allclose(
        np.sort(mesh.vertices, axis=0), np.sort(box.corners(), axis=0), rtol=1e-6
    )
    png = tmp_path / "box.png"
    assert cli.main(["render", str(path), "--bv", "obb", "--panel", "120", "-o", str(png)]) == 0
    assert png.stat().st_size > 1000
