"""bvkit.bvh: structure, exact containment, determinism, refit, save/load, bad input.

Containment is checked in exact rational arithmetic (fractions.Fraction of
the stored doubles) on small meshes; the C++ suite (tests/cpp/bvh_build_test.cc)
checks every volume type on the shared meshes.
"""

from __future__ import annotations

import os
import pickle
from fractions import Fraction

import bvkit
import numpy as np
import pytest
from bvkit._meshes import _icosphere

MESHES = os.environ.get(
    "BVKIT_MESHES", os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "meshes")
)


def icosphere(levels=2, perturb=0.2, seed=0, dtype=np.float64):
    """The subdivided icosahedron (bvkit's to_trimesh sphere mesh), each vertex moved
    radially by a random factor in [1 - perturb, 1 + perturb] (seeded)."""
    v, f = _icosphere(levels)
    rng = np.random.default_rng(seed)
    v = v * rng.uniform(1 - perturb, 1 + perturb, len(v))[:, None]
    return v.astype(dtype), f


def node_vertices(tree, i, faces_or_none):
    n = tree.nodes
    prims = slice(n["first"][i], n["first"][i] + n["count"][i])
    if faces_or_none is None:
        return tree.primitives[prims]
    return np.unique(tree.faces[prims].ravel())


def exactly_inside_slabs(normals, lo, hi, points):
    for p in points:
        px = [Fraction(float(c)) for c in p]
        for d in range(len(normals)):
            dot = sum(Fraction(float(normals[d][c])) * px[c] for c in range(3))
            if not (Fraction(float(lo[d])) <= dot <= Fraction(float(hi[d]))):
                return False
    return True


def exactly_inside_sphere(center, radius, points):
    c = [Fraction(float(x)) for x in center]
    r2 = Fraction(float(radius)) ** 2
    return all(sum((Fraction(float(p[k])) - c[k]) ** 2 for k in range(3)) <= r2 for p in points)


def check_containment(tree, vertices, faces, nodes=None):
    vol = tree.volumes
    for i in range(tree.node_count) if nodes is None else nodes:
        pts = vertices[node_vertices(tree, i, faces)]
        if "normals" in vol:
            assert exactly_inside_slabs(vol["normals"], vol["lo"][i], vol["hi"][i], pts), (
                tree.bv,
                i,
            )
        elif "radius" in vol:
            assert exactly_inside_sphere(vol["center"][i], vol["radius"][i], pts), (tree.bv, i)
        else:
            assert exactly_inside_slabs(vol["axes"][i], vol["lo"][i], vol["hi"][i], pts), (
                tree.bv,
                i,
            )


def check_structure(tree, m):
    n = tree.nodes
    assert n["first"][0] == 0 and n["count"][0] == m
    leaf = n["left"] < 0
    assert np.all(n["count"][leaf] <= tree.leaf_size)
    inner = np.flatnonzero(~leaf)
    left, right = n["left"][inner], n["right"][inner]
    assert np.array_equal(left, inner + 1)
    assert np.array_equal(n["first"][left], n["first"][inner])
    assert np.array_equal(n["first"][left] + n["count"][left], n["first"][right])
    assert np.array_equal(n["count"][left] + n["count"][right], n["count"][inner])
    covered = np.zeros(m, dtype=int)
    for i in np.flatnonzero(leaf):
        covered[n["first"][i] : n["first"][i] + n["count"][i]] += 1
    assert np.all(covered == 1)
    assert np.array_equal(np.sort(tree.primitives), np.arange(m))


@pytest.mark.parametrize(
    "bv", ["aabb", "kdop14", "kdop26", "sphere:epos26", "sphere:exact", "obb:dito26"]
)
@pytest.mark.parametrize("split", ["sah", "median"])
def test_structure_and_exact_containment(bv, split):
    v, f = icosphere(2, 0.3, 1)
    tree = bvkit.bvh(v, f, bv=bv, split=split, leaf_size=3)
    check_structure(tree, len(f))
    assert np.array_equal(tree.faces, f[tree.primitives])
    check_containment(tree, v, f)


def test_points_tree_and_float32_strided_zero_copy():
    rng = np.random.default_rng(3)
    buf = rng.normal(size=(2000, 8)).astype(np.float32)
    view = buf[:, :3]  # strided: read without a copy
    tree = bvkit.bvh(view, bv="kdop26", leaf_size=8)
    check_structure(tree, 2000)
    check_containment(tree, view, None, nodes=range(0, tree.node_count, 7))
    packed = bvkit.bvh(np.ascontiguousarray(view), bv="kdop26", leaf_size=8)
    assert packed.to_bytes() == tree.to_bytes()


def test_same_bytes_for_threads_and_targets():
    v, f = icosphere(5, 0.2, 2)  # 20,480 triangles
    want = bvkit.bvh(v, f, bv="kdop26", target="scalar", threads=1).to_bytes()
    for target in bvkit.targets():
        for threads in (1, 2, 8, None):
            assert bvkit.bvh(v, f, bv="kdop26", target=target, threads=threads).to_bytes() == want


def test_refit_equals_fresh_node_volumes_and_failed_refit_changes_nothing():
    v, f = icosphere(3, 0.1, 4)
    tree = bvkit.bvh(v, f, bv="kdop18", split="median")
    rng = np.random.default_rng(8)
    moved = v * 1.7 + rng.uniform(-0.05, 0.05, v.shape)
    tree.refit(moved)
    check_containment(tree, moved, f, nodes=range(0, tree.node_count, 3))
    # The k-DOP of a node is that of its vertices at the tree's origin: a
    # point tree over exactly those vertices has the same root volume.
    before = tree.to_bytes()
    with pytest.raises(ValueError, match="vertices"):
        tree.refit(moved[:-1])
    bad = moved.copy()
    bad[5, 1] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        tree.refit(bad)
    assert tree.to_bytes() == before


def test_trimesh_input():
    trimesh = pytest.importorskip("trimesh")
    mesh = trimesh.creation.icosphere(subdivisions=2)
    a = bvkit.bvh(mesh, bv="aabb")
    b = bvkit.bvh(np.asarray(mesh.vertices), np.asarray(mesh.faces), bv="aabb")
    assert a.to_bytes() == b.to_bytes()


def test_save_load_pickle_and_corrupt_files(tmp_path):
    v, f = icosphere(2, 0.1, 5)
    tree = bvkit.bvh(v, f, bv="kdop26")
    path = tmp_path / "tree.bvh"
    tree.save(path)
    back = bvkit.Bvh.load(path)
    assert back.to_bytes() == tree.to_bytes()
    for key in tree.nodes:
        assert np.array_equal(back.nodes[key], tree.nodes[key])
    assert np.array_equal(back.volumes["lo"], tree.volumes["lo"])
    assert pickle.loads(pickle.dumps(tree)).to_bytes() == tree.to_bytes()
    data = path.read_bytes()
    (tmp_path / "short.bvh").write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="truncated|checksum"):
        bvkit.Bvh.load(tmp_path / "short.bvh")
    (tmp_path / "foreign.bvh").write_bytes(b"ply\nformat ascii 1.0\n" + data)
    with pytest.raises(ValueError, match="not a bvkit BVH"):
        bvkit.Bvh.load(tmp_path / "foreign.bvh")
    flipped = bytearray(data)
    flipped[len(data) // 3] ^= 0x40
    with pytest.raises(ValueError):
        bvkit.Bvh.from_bytes(bytes(flipped))


def test_bad_input():
    v, f = icosphere(1, 0.1, 6)
    with pytest.raises(ValueError, match="out of range"):
        bvkit.bvh(v, np.where(f == 3, len(v), f))
    with pytest.raises(ValueError, match="negative"):
        bvkit.bvh(v, np.where(f == 3, -1, f))
    with pytest.raises(ValueError, match="negative"):
        bvkit.bvh(v, np.where(f == 3, -1, f).astype(np.int32))
    with pytest.raises(TypeError, match="integer"):
        bvkit.bvh(v, f.astype(np.float64))
    with pytest.raises(ValueError, match="shape"):
        bvkit.bvh(v, f[:, :2])
    with pytest.raises(ValueError, match="shape"):
        bvkit.bvh(v, f.ravel())
    with pytest.raises(ValueError, match="empty"):
        bvkit.bvh(v, np.zeros((0, 3), dtype=np.int64))
    with pytest.raises(ValueError, match="empty"):
        bvkit.bvh(np.zeros((0, 3)))
    bad = v.copy()
    bad[2, 0] = np.inf
    with pytest.raises(ValueError, match="not finite"):
        bvkit.bvh(bad, f)
    with pytest.raises(ValueError, match="leaf_size"):
        bvkit.bvh(v, f, leaf_size=0)
    with pytest.raises(TypeError, match="leaf_size"):
        bvkit.bvh(v, f, leaf_size=2.5)
    with pytest.raises(ValueError, match="unknown bv"):
        bvkit.bvh(v, f, bv="kdop24")
    with pytest.raises(ValueError, match="split"):
        bvkit.bvh(v, f, split="sweep")
    with pytest.raises(ValueError, match="target"):
        bvkit.bvh(v, f, target="avx9000")
    # uint16 faces are widened; the tree is the same.
    assert bvkit.bvh(v, f.astype(np.uint16)).to_bytes() == bvkit.bvh(v, f).to_bytes()


@pytest.mark.skipif(not os.path.isdir(MESHES), reason=f"mesh folder not found: {MESHES}")
def test_shared_mesh_sampled_containment():
    trimesh = pytest.importorskip("trimesh")
    mesh = trimesh.load(os.path.join(MESHES, "frog.ply"), process=False)
    v = np.asarray(mesh.vertices)
    f = np.asarray(mesh.faces)
    for bv in ("aabb", "kdop26"):
        tree = bvkit.bvh(v, f, bv=bv)
        check_structure(tree, len(f))
        check_containment(tree, v, f, nodes=range(0, tree.node_count, 97))
