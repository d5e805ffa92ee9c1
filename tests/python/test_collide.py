"""bvkit.collide and bvkit.self_collide against the brute-force reference.

The reference (``_core._reference_collide``: every triangle pair whose boxes
touch, decided by the exact test) is the C++ one that tests/cpp/tri_tri_test.cc
checks against GMP oracles; the traversal shares only the exact test with
it. Hand-made cases with known answers check the reference itself.
"""

from __future__ import annotations

import threading

import bvkit
import numpy as np
import pytest
from bvkit import _core

VOLUMES = ("aabb", "kdop14", "kdop18", "kdop26", "sphere:epos26", "obb:dito26")


def sphere_mesh(n, center, radius, seed):
    """A latitude-longitude sphere (2 n (n - 1) triangles) with random radii."""
    rng = np.random.default_rng(seed)
    theta = np.linspace(0, np.pi, n + 1)[1:-1]
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    ring = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], axis=-1).reshape(
        -1, 3
    )
    vertices = np.vstack([[0, 0, 1], ring, [0, 0, -1]])
    vertices = vertices * (radius * rng.uniform(0.85, 1.15, size=(len(vertices), 1))) + center
    faces = []
    idx = lambda i, j: 1 + i * n + (j % n)  # noqa: E731
    for j in range(n):
        faces.append((0, idx(0, j), idx(0, j + 1)))
        faces.append((len(vertices) - 1, idx(n - 2, j + 1), idx(n - 2, j)))
    for i in range(n - 2):
        for j in range(n):
            faces.append((idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)))
            faces.append((idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)))
    return vertices, np.asarray(faces, dtype=np.int64)


def reference(va, fa, vb, fb, transform=None):
    r = t = None
    if transform is not None:
        if isinstance(transform, tuple):
            r, t = (
                np.ascontiguousarray(transform[0], float).ravel(),
                np.ascontiguousarray(transform[1], float),
            )
        else:
            r = np.ascontiguousarray(transform, float).ravel()
    as_faces = lambda f: np.ascontiguousarray(f, dtype=np.uint32)  # noqa: E731
    return _core._reference_collide(
        np.ascontiguousarray(va, float),
        as_faces(fa),
        np.ascontiguousarray(vb, float),
        as_faces(fb),
        r,
        t,
    )


def rotation(rng):
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


@pytest.fixture(scope="module")
def meshes():
    a = sphere_mesh(24, (0, 0, 0), 1.0, 1)
    b = sphere_mesh(20, (0.7, 0.2, 0.0), 0.8, 2)
    return a, b


def test_reference_on_known_answers():
    # Two triangles crossing, one touching at a vertex, one a hair away.
    va = np.array([[0, 0, 0], [2, 0, 0], [0, 2, 0]], float)
    vb = np.array(
        [
            [0.5, 0.5, -1],
            [0.5, 0.5, 1],
            [1.5, 1.5, 0],  # crosses
            [2, 0, 0],
            [3, 0, 1],
            [3, 1, 0],  # touches at (2, 0, 0)
            [2 + 1e-12, 0, 0],
            [3, 0, 1],
            [3, 1, 0],
        ],
        float,
    )  # misses
    fb = np.arange(9).reshape(3, 3)
    expected = np.array([[0, 0], [0, 1]])
    np.testing.assert_array_equal(reference(va, [[0, 1, 2]], vb, fb), expected)
    for bv in VOLUMES:
        got = bvkit.collide(bvkit.bvh(va, [[0, 1, 2]], bv=bv), bvkit.bvh(vb, fb, bv=bv))
        np.testing.assert_array_equal(got, expected)


@pytest.mark.parametrize("bv", VOLUMES)
def test_equals_the_reference_under_motions(meshes, bv):
    (va, fa), (vb, fb) = meshes
    a, b = bvkit.bvh(va, fa, bv=bv), bvkit.bvh(vb, fb, bv=bv)
    got = bvkit.collide(a, b)
    assert got.dtype == np.int64 and got.shape[1] == 2 and len(got) > 50
    np.testing.assert_array_equal(got, reference(va, fa, vb, fb))
    rng = np.random.default_rng(5)
    for _ in range(3):
        r, t = rotation(rng), rng.uniform(-0.3, 0.3, size=3)
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = r, t
        expected = reference(va, fa, vb, fb, (r, t))
        assert len(expected) > 10
        np.testing.assert_array_equal(bvkit.collide(a, b, transform=(r, t)), expected)
        np.testing.assert_array_equal(bvkit.collide(a, b, transform=m), expected)
        assert bvkit.collide(a, b, transform=m, first=True) is True


def test_mixed_volume_types_and_thread_counts(meshes):
    (va, fa), (vb, fb) = meshes
    rng = np.random.default_rng(9)
    r, t = rotation(rng), np.array([0.1, -0.1, 0.05])
    expected = reference(va, fa, vb, fb, (r, t))
    for bva in VOLUMES:
        a = bvkit.bvh(va, fa, bv=bva)
        for bvb in VOLUMES:
            b = bvkit.bvh(vb, fb, bv=bvb)
            for threads in (1, 2, 8):
                np.testing.assert_array_equal(
                    bvkit.collide(a, b, transform=(r, t), threads=threads), expected
                )


def test_disjoint_meshes_and_first_hit(meshes):
    (va, fa), (vb, fb) = meshes
    a, b = bvkit.bvh(va, fa), bvkit.bvh(vb + (5.0, 0, 0), fb)
    got = bvkit.collide(a, b)
    assert got.shape == (0, 2) and got.dtype == np.int64
    assert bvkit.collide(a, b, first=True) is False
    assert bvkit.collide(a, b, transform=(np.eye(3), (-5.0, 0, 0)), first=True) is True


def test_self_collide_equals_the_filtered_reference(meshes):
    (va, fa), (vb, fb) = meshes
    v = np.vstack([va, vb])
    f = np.vstack([fa, fb + len(va)])
    pairs = reference(v, f, v, f)
    keep = [(i, j) for i, j in pairs if i < j and not set(f[i]) & set(f[j])]
    expected = np.array(keep, dtype=np.int64).reshape(-1, 2)
    assert len(expected) > 50
    for bv in ("kdop26", "obb:dito26", "sphere:epos26"):
        tree = bvkit.bvh(v, f, bv=bv)
        np.testing.assert_array_equal(bvkit.self_collide(tree), expected)
        # After a refit to moved vertices the tree and the query follow them.
        moved = v.copy()
        moved[len(va) :] += (3.0, 0, 0)
        tree.refit(moved)
        assert bvkit.self_collide(tree).shape == (0, 2)


def test_several_python_threads_on_one_tree(meshes):
    (va, fa), (vb, fb) = meshes
    a, b = bvkit.bvh(va, fa, bv="kdop18"), bvkit.bvh(vb, fb, bv="obb")
    rng = np.random.default_rng(1)
    motions = [(rotation(rng), rng.uniform(-0.2, 0.2, size=3)) for _ in range(4)]
    expected = [reference(va, fa, vb, fb, m) for m in motions]
    errors = []

    def work(k):
        try:
            for _ in range(5):
                np.testing.assert_array_equal(
                    bvkit.collide(a, b, transform=motions[k]), expected[k]
                )
        except Exception as error:  # reported below
            errors.append(error)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors


def test_trees_without_vertices_take_a_pair(meshes):
    (va, fa), (vb, fb) = meshes
    a = bvkit.Bvh.from_bytes(bvkit.bvh(va, fa).to_bytes())
    b = bvkit.bvh(vb, fb)
    with pytest.raises(ValueError, match="vertices"):
        bvkit.collide(a, b)
    np.testing.assert_array_equal(bvkit.collide((a, va), b), reference(va, fa, vb, fb))
    with pytest.raises(ValueError, match="vertices"):
        bvkit.collide((a, va[:-1]), b)


def test_bad_input(meshes):
    (va, fa), (vb, fb) = meshes
    a, b = bvkit.bvh(va, fa), bvkit.bvh(vb, fb)
    with pytest.raises(ValueError, match="rotation"):
        bvkit.collide(a, b, transform=(np.diag([1.0, 1.0, 2.0]), np.zeros(3)))
    with pytest.raises(ValueError, match="reflection"):
        bvkit.collide(a, b, transform=(np.diag([1.0, 1.0, -1.0]), np.zeros(3)))
    bad_row = np.eye(4)
    bad_row[3, 0] = 1
    with pytest.raises(ValueError, match="last row"):
        bvkit.collide(a, b, transform=bad_row)
    with pytest.raises(ValueError, match="shape"):
        bvkit.collide(a, b, transform=np.eye(3))
    with pytest.raises(ValueError, match="finite"):
        bvkit.collide(a, b, transform=(np.eye(3), (np.nan, 0, 0)))
    with pytest.raises(TypeError):
        bvkit.collide(a, b, transform="identity")
    with pytest.raises(TypeError):
        bvkit.collide(a, b, transform=(np.array([["a"] * 3] * 3), np.zeros(3)))
    with pytest.raises(TypeError):
        bvkit.collide(va, b)
    with pytest.raises(TypeError):
        bvkit.collide(a, "b")
    with pytest.raises(TypeError):
        bvkit.collide(a, b, first=1)
    with pytest.raises(TypeError):
        bvkit.collide(a, b, threads=1.5)
    with pytest.raises(ValueError, match="points"):
        bvkit.collide(a, bvkit.bvh(vb))
    with pytest.raises(ValueError, match="points"):
        bvkit.self_collide(bvkit.bvh(vb))


def _box_meets_triangle(lo, hi, tri):
    """Exact: the triangle clipped by the box's six half-spaces, in fractions."""
    from fractions import Fraction

    poly = [tuple(Fraction(float(c)) for c in p) for p in tri]
    for axis in range(3):
        for sign, bound in ((1, Fraction(float(hi[axis]))), (-1, -Fraction(float(lo[axis])))):
            out = []
            for i in range(len(poly)):
                a, b = poly[i], poly[(i + 1) % len(poly)]
                da, db = sign * a[axis] - bound, sign * b[axis] - bound
                if da <= 0:
                    out.append(a)
                if (da < 0 < db) or (db < 0 < da):
                    s = da / (da - db)
                    out.append(tuple(a[k] + s * (b[k] - a[k]) for k in range(3)))
            poly = out
            if not poly:
                return False
    return True


def test_overlap_boxes_exact_and_spheres_bracketed():
    v, f = sphere_mesh(12, (0, 0, 0), 1.0, 4)
    lo, hi = np.array([-0.3, -0.2, 0.1]), np.array([0.5, 0.6, 1.5])
    expected = [j for j in range(len(f)) if _box_meets_triangle(lo, hi, v[f[j]])]
    assert 0 < len(expected) < len(f)
    center, radius = np.array([0.2, 0.1, 0.9]), 0.4
    # Distance to each triangle: sampled (an upper bound, off by at most the spacing).
    w = np.array([(i / 20, j / 20) for i in range(21) for j in range(21 - i)])
    must, may = [], []
    for j, tri in enumerate(v[f]):
        pts = tri[0] + w[:, :1] * (tri[1] - tri[0]) + w[:, 1:] * (tri[2] - tri[0])
        d = np.linalg.norm(pts - center, axis=1).min()
        edge = max(np.linalg.norm(tri[k] - tri[(k + 1) % 3]) for k in range(3))
        if d < radius:
            must.append(j)
        if d <= radius + edge / 20 + 1e-9:
            may.append(j)
    sphere = bvkit.sphere(
        np.array([center + (radius, 0, 0), center - (radius, 0, 0)]), method="exact"
    )
    assert abs(sphere.radius - radius) < 1e-12
    for bv in VOLUMES:
        tree = bvkit.bvh(v, f, bv=bv)
        got = bvkit.overlap(tree, bvkit.Aabb(lo, hi))
        assert got.dtype == np.int64
        np.testing.assert_array_equal(got, expected)
        got = set(bvkit.overlap(tree, sphere).tolist())
        assert set(must) <= got <= set(may)
        points = v[f[expected[:3]].ravel()]
        for volume in (bvkit.obb(points), bvkit.kdop(points, 26)):
            got = set(bvkit.overlap(tree, volume).tolist())
            assert set(f[expected[0]]) and expected[0] in got  # a triangle whose corners it holds
    with pytest.raises(TypeError):
        bvkit.overlap(bvkit.bvh(v, f), (lo, hi))
    with pytest.raises(ValueError, match="points"):
        bvkit.overlap(bvkit.bvh(v), bvkit.Aabb(lo, hi))
