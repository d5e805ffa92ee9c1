"""Results are bit-identical for every target and thread count (compute.h's promise).

test_aabb, test_kdop and test_sphere already compare targets and threads in
(None, 1, 2) on one large Gaussian set (aabb, kdop k=26, every sphere method).
This file covers the rest: every function (aabb; kdop for every built-in k and
custom normals; kdop_extremes; sphere for every method), thread counts up to
8, small sets sized around the SIMD vector widths and the 256-point chunks,
adversarial sets (duplicates, lattice ties, collinear, coplanar, far from the
origin) and the shared meshes; and 8 Python threads calling the library at
once (the GIL is released, so the calls really run concurrently).

The reference for each set is target "scalar" on one thread; every other
(target, threads) pair must give the same bytes (-0.0 and 0.0 differ).
"""

from __future__ import annotations

import threading

import bvkit
import numpy as np
import pytest
from bv_checks import meshes_folder, require_meshes

THREADS = (1, 2, 4, 8, None)
TARGETS = bvkit.targets()
CUSTOM = np.array(
    [[3.0, 0.0, 4.0], [0.0, -2.0, 0.0], [1.0, 1.0, 1.0], [0.3, -0.7, 0.2], [1e-3, 1.0, -1.0]]
)


def _kdop(k=26, normals=None):
    def run(points, **kw):
        dop = bvkit.kdop(points, k, normals=normals, **kw)
        return dop.normals, dop.lo, dop.hi

    return run


def _kdop_extremes(k=26, normals=None):
    def run(points, **kw):
        dop, argmin, argmax = bvkit.kdop_extremes(points, k, normals=normals, **kw)
        return dop.normals, dop.lo, dop.hi, argmin, argmax

    return run


def _sphere(method):
    def run(points, **kw):
        ball = bvkit.sphere(points, method, **kw)
        return ball.center, np.float64(ball.radius), ball.support

    return run


def _aabb(points, **kw):
    box = bvkit.aabb(points, **kw)
    return box.lo, box.hi


FUNCTIONS = {"aabb": _aabb}
FUNCTIONS.update({f"kdop{k}": _kdop(k) for k in bvkit.KDOP_SIZES})
FUNCTIONS["kdop-custom"] = _kdop(normals=CUSTOM)
FUNCTIONS["kdop_extremes26"] = _kdop_extremes(26)
FUNCTIONS["kdop_extremes98"] = _kdop_extremes(98)
FUNCTIONS["kdop_extremes-custom"] = _kdop_extremes(normals=CUSTOM)
FUNCTIONS.update({f"sphere-{m}": _sphere(m) for m in bvkit.SPHERE_METHODS})


def _same(a, b) -> bool:
    """Equal shape, dtype and bytes (None only equals None)."""
    if a is None or b is None:
        return a is None and b is None
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def assert_same_everywhere(points, label, functions=FUNCTIONS, threads=THREADS):
    """Every function gives the scalar single-thread bytes on every target and thread count."""
    for name, run in functions.items():
        reference = run(points, target="scalar", threads=1)
        for target in TARGETS:
            for t in threads:
                if target == "scalar" and t == 1:
                    continue  # the reference itself
                got = run(points, target=target, threads=t)
                for part, (g, r) in enumerate(zip(got, reference)):
                    assert _same(g, r), (
                        f"{label}: {name} part {part} differs on target {target}, threads {t}:\n"
                        f"got       {g!r}\nreference {r!r}"
                    )


# Around the vector widths (2 to 16 lanes, unrolled up to 4x), the 256-point
# chunk size and the 512-point threshold above which threads > 1 split a set.
SIZES = list(range(1, 71)) + [127, 128, 129, 255, 256, 257, 511, 512, 513, 1025]


@pytest.mark.parametrize("dtype", [np.float32, np.float64], ids=["float32", "float64"])
def test_random_sets_around_vector_widths(dtype):
    rng = np.random.default_rng(1234)
    for n in SIZES:
        points = rng.normal(size=(n, 3)) * (2.0, 1.0, 0.5) + (3.0, -1.0, 0.25)
        assert_same_everywhere(points.astype(dtype), f"random n={n} {np.dtype(dtype)}")


def _adversarial_sets():
    rng = np.random.default_rng(99)
    sets = {}
    for n in (61, 3001):
        pool = rng.normal(size=(5, 3))
        sets[f"duplicates-{n}"] = pool[rng.integers(0, 5, size=n)]
        sets[f"one-point-{n}"] = np.tile([[0.1, -7.0, 3.5]], (n, 1))
        grid = np.array(np.meshgrid(*[np.arange(-2.0, 3.0)] * 3)).reshape(3, -1).T  # 125 points
        sets[f"lattice-{n}"] = grid[rng.permutation(np.resize(np.arange(125), n))]
        t = rng.uniform(-1.0, 1.0, size=(n, 1))
        sets[f"collinear-{n}"] = np.array([0.5, -1.0, 2.0]) + t * np.array([1.0, 2.0, -3.0])
        # (+ 0.0 turns the -0.0 of negative t * 0 into 0.0: signed zeros have their own test)
        sets[f"collinear-lattice-{n}"] = np.round(t * 8) * np.array([1.0, 1.0, 0.0]) + 0.0
        flat = rng.uniform(-1.0, 1.0, size=(n, 3))
        flat[:, 2] = 0.75
        sets[f"coplanar-axis-{n}"] = flat
        tilted = rng.uniform(-1.0, 1.0, size=(n, 3))
        tilted[:, 2] = 1.0 - tilted[:, 0] - tilted[:, 1]
        sets[f"coplanar-tilted-{n}"] = tilted
        sphere = rng.normal(size=(n, 3))
        sets[f"co-spherical-{n}"] = sphere / np.linalg.norm(sphere, axis=1, keepdims=True)
    cases = []
    for name, points in sets.items():
        for dtype in (np.float32, np.float64):
            cases.append((f"{name}-{np.dtype(dtype)}", points.astype(dtype)))
    for n in (61, 3001):
        far = (rng.normal(size=(n, 3)) + 1e6).astype(np.float32)
        cases.append((f"offset-1e6-{n}-float32", far))
        cases.append(
            (
                f"offset-1e6-lattice-{n}-float32",
                (np.round(rng.normal(size=(n, 3))) + 1e6).astype(np.float32),
            )
        )
    return cases


ADVERSARIAL = _adversarial_sets()


@pytest.mark.parametrize("points", [p for _, p in ADVERSARIAL], ids=[n for n, _ in ADVERSARIAL])
def test_adversarial_sets(request, points):
    assert_same_everywhere(points, request.node.callspec.id)


def _signed_zero_sets():
    rng = np.random.default_rng(0)
    cases = [("two-points", np.array([[0.0, 0.0, 0.0], [-0.0, 0.0, 0.0]]))]
    for n in (5, 61, 3001):
        points = rng.uniform(-1.0, 1.0, size=(n, 3))
        points[:, 2] = np.where(rng.integers(0, 2, size=n) == 1, 0.0, -0.0)
        cases.append((f"mixed-zeros-{n}", points))
    return [
        (f"{name}-{np.dtype(t)}", p.astype(t))
        for name, p in cases
        for t in (np.float32, np.float64)
    ]


SIGNED_ZEROS = _signed_zero_sets()


@pytest.mark.parametrize("points", [p for _, p in SIGNED_ZEROS], ids=[n for n, _ in SIGNED_ZEROS])
def test_signed_zeros_except_aabb(request, points):
    """Coordinates mixing 0.0 and -0.0: the k-DOPs (relative to the first point) and spheres."""
    others = {name: run for name, run in FUNCTIONS.items() if name != "aabb"}
    assert_same_everywhere(points, request.node.callspec.id, others)


def test_signed_zeros_aabb():
    # e.g. [[0.0, 0, 0], [-0.0, 0, 0]] (float64): min/max may return either zero;
    # the library canonicalises bounds to +0.0 so that every target agrees.
    for name, points in SIGNED_ZEROS:
        assert_same_everywhere(points, name, {"aabb": _aabb})


_MESH_NAMES = sorted(p.stem for p in meshes_folder().glob("*.ply")) or ["(none)"]


@pytest.mark.parametrize("name", _MESH_NAMES)
def test_shared_meshes(name):
    folder = require_meshes()
    trimesh = pytest.importorskip("trimesh")
    vertices = np.asarray(trimesh.load(folder / f"{name}.ply", process=False).vertices)
    assert_same_everywhere(vertices.astype(np.float32), f"mesh {name} float32")
    # float64: the same kernels' other precision; fewer thread counts to keep the time down
    assert_same_everywhere(
        vertices.astype(np.float64), f"mesh {name} float64", threads=(1, 8, None)
    )


def test_eight_python_threads_at_once():
    """8 threads call kdop / sphere (and the batches) at once on one 200k-point array."""
    points = np.random.default_rng(8).normal(size=(200_000, 3)) * (1.0, 3.0, 0.5)
    offsets = [0, 1000, 1000, 70_000, 150_000, 200_000]
    calls = {
        "kdop26": lambda **kw: _kdop(26)(points, **kw),
        "kdop98": lambda **kw: _kdop(98)(points, **kw),
        "sphere-epos26": lambda **kw: _sphere("epos26")(points, **kw),
        "sphere-exact": lambda **kw: _sphere("exact")(points, **kw),
        "sphere-ritter": lambda **kw: _sphere("ritter")(points, **kw),
        "kdop_batch": lambda **kw: bvkit.kdop_batch(points, offsets, 18, **kw),
        "sphere_batch": lambda **kw: bvkit.sphere_batch(points, offsets, "epos14", **kw),
    }
    reference = {name: call(target="scalar", threads=1) for name, call in calls.items()}
    barrier = threading.Barrier(8)
    failures = []

    def worker(w):
        try:
            barrier.wait()
            options = [{}, {"threads": 1}, {"threads": 2}, {"target": TARGETS[w % len(TARGETS)]}]
            for i, name in enumerate(list(calls) * 2):
                kw = options[(w + i) % len(options)]
                got = calls[name](**kw)
                if not all(_same(g, r) for g, r in zip(got, reference[name])):
                    failures.append(f"worker {w}: {name} {kw} differs")
        except Exception as error:  # noqa: BLE001 - reported below
            failures.append(f"worker {w}: {error!r}")

    workers = [threading.Thread(target=worker, args=(w,)) for w in range(8)]
    for t in workers:
        t.start()
    for t in workers:
        t.join()
    assert not failures, failures
