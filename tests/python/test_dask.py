"""bvkit.dask: every volume of a chunked dask array equals the in-memory one, bit for bit.

The oracle is the in-memory library on the same values (np.asarray of the
dask array), itself tested against the scalar references and exact
arithmetic elsewhere; here each result must be identical to it, and the
volumes are checked to contain the points exactly (bv_checks). Runs on a real
distributed.LocalCluster with 2 worker processes, and on the synchronous,
threaded and process schedulers.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor

import bvkit
import numpy as np
import pytest
from bv_checks import (
    assert_kdop_contains_exactly,
    assert_minimum_sphere,
    assert_sphere_contains_exactly,
    meshes_folder,
    require_meshes,
)

dask = pytest.importorskip("dask")
da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")
import bvkit.dask as bd  # noqa: E402  (after the skips: needs dask)

KDOP_KS = (6, 14, 18, 26, 98)
METHODS = ("ritter", "epos6", "epos14", "epos26", "epos98", "exact")


@pytest.fixture(scope="module")
def client():
    """A real 2-process LocalCluster, started and stopped here."""
    cluster = distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        memory_limit="4GiB",
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def assert_same(x, points, *, methods=METHODS, ks=KDOP_KS, check_contains=False):
    """Every bvkit.dask volume of x equals the in-memory volume of `points`."""
    box, ref = bd.aabb(x), bvkit.aabb(points)
    assert np.array_equal(box.lo, ref.lo) and np.array_equal(box.hi, ref.hi)
    assert box.lo.tobytes() == ref.lo.tobytes() and box.hi.tobytes() == ref.hi.tobytes()
    for k in ks:
        dop, ref = bd.kdop(x, k), bvkit.kdop(points, k)
        assert dop.lo.tobytes() == ref.lo.tobytes(), f"k={k} lo"
        assert dop.hi.tobytes() == ref.hi.tobytes(), f"k={k} hi"
        assert np.array_equal(dop.normals, ref.normals)
        if check_contains:
            assert_kdop_contains_exactly(dop, points)
    for method in methods:
        ball, ref = bd.sphere(x, method), bvkit.sphere(points, method)
        assert ball.method == method
        assert ball.center.tobytes() == ref.center.tobytes(), method
        assert ball.radius == ref.radius, method
        if method == "exact":
            assert np.array_equal(ball.support, ref.support)
        if check_contains:
            assert_sphere_contains_exactly(ball, points)


# ---- 10^7 points in 20 chunks, generated on the workers -------------------------------


@pytest.fixture(scope="module")
def big(client):
    rng = da.random.default_rng(20100527)
    n = 10**7
    x = rng.normal(size=(n, 3), chunks=(n // 20, 3)) * np.array([3.0, 1.0, 0.25]) + 7.5
    x = x.persist()  # on the workers; the passes below then read it from their memory
    points = x.compute()
    return x, points


@pytest.mark.parametrize("dtype", [np.float64, np.float32], ids=["float64", "float32"])
def test_ten_million_points_on_a_local_cluster(big, dtype):
    x, points = big
    if dtype == np.float32:
        x = x.astype(np.float32).persist()
        points = points.astype(np.float32)
    assert x.numblocks == (20, 1)
    assert_same(x, points, ks=(14, 18, 26, 98))
    _, passes = bd.minimum_sphere(x)
    assert 2 <= passes <= 4


@pytest.mark.parametrize("blocks", [10, 7])
def test_exact_epos_and_kdop_for_other_chunkings(client, blocks):
    # The partials merge in any grouping: 10 and 7 chunks give the in-memory bits too.
    rng = da.random.default_rng(7)
    n = 2 * 10**6
    x = (rng.normal(size=(n, 3), chunks=(-(-n // blocks), 3)) * np.array([2.0, 1.0, 0.5])).persist()
    assert x.numblocks == (blocks, 1)
    assert_same(x, x.compute(), methods=("epos26", "exact"), ks=(26,))


def test_unpersisted_chunks_regenerate_identically(client):
    # Each pass recomputes the chunks on the workers from the seeded generator.
    rng = da.random.default_rng(7)
    x = rng.uniform(-1, 1, size=(1_000_000, 3), chunks=(50_000, 3)).astype(np.float32)
    points = x.compute()
    assert_same(x, points, methods=("epos26", "exact"), ks=(26,))


# ---- the shared meshes split into chunks ---------------------------------------------


_MESHES = sorted(p.name for p in meshes_folder().glob("*.ply")) or ["(none)"]


@pytest.mark.parametrize("name", _MESHES)
def test_meshes_in_chunks(client, name):
    folder = require_meshes()
    x = bd.from_ply_files([folder / name])
    n = x.shape[0]
    x = x.rechunk(max(1, n // 7 + 1))
    points = x.compute()
    trimesh = pytest.importorskip("trimesh")
    stored = np.asarray(trimesh.load(folder / name, process=False).vertices)
    assert np.array_equal(points.astype(np.float64), stored)  # the reader reads what is stored
    assert_same(x, points)  # identical to memory, whose containment test_meshes.py checks
    assert_minimum_sphere(bd.sphere(x, "exact"), points)


# ---- adversarial chunkings, on the local schedulers -------------------------------------


@pytest.fixture
def synchronous():
    with dask.config.set(scheduler="synchronous"):
        yield


@pytest.mark.parametrize("dtype", [np.float64, np.float32], ids=["float64", "float32"])
def test_chunks_of_one_point(synchronous, rng, dtype):
    points = rng.normal(size=(40, 3)).astype(dtype)
    assert_same(da.from_array(points, chunks=(1, 3)), points, check_contains=True)


def test_empty_chunks(synchronous, rng):
    points = rng.normal(size=(30, 3))
    x = da.from_array(points, chunks=((0, 7, 0, 0, 11, 12, 0), (3,)))
    assert x.numblocks[0] == 7
    assert_same(x, points)


def test_ties_and_duplicates_across_chunk_boundaries(synchronous):
    # A lattice twice (forwards, backwards): every bound is attained by many points in
    # several chunks; the lowest global row must win as in memory.
    g = np.array(np.meshgrid(*[np.arange(-2, 3)] * 3)).reshape(3, -1).T.astype(np.float64)
    points = np.concatenate([g, g[::-1]])
    for chunks in (1, 7, 124):
        assert_same(da.from_array(points, chunks=(chunks, 3)), points)
    same = np.ones((50, 3), dtype=np.float32)
    assert_same(da.from_array(same, chunks=(6, 3)), same)


def test_spherical_shell_and_far_outliers(synchronous, rng):
    # Many points (nearly) on the minimum sphere, plus outliers in the last chunk.
    d = rng.normal(size=(20_000, 3))
    points = d / np.linalg.norm(d, axis=1, keepdims=True)
    points = np.concatenate([points, [[40.0, 0, 0], [-39.0, 3, 0], [0, 0, 41.0]]])
    assert_same(da.from_array(points, chunks=(1_500, 3)), points, check_contains=True)


def test_coordinates_near_the_float_maximum(synchronous, rng):
    # The in-memory k-DOP redoes such passes wide (in double): so must the chunked one.
    points = (rng.uniform(-1, 1, size=(500, 3)) * 3e38).astype(np.float32)
    assert_same(da.from_array(points, chunks=(64, 3)), points, methods=("epos26", "exact"))
    points = rng.uniform(-1, 1, size=(500, 3)) * 1.5e308
    assert_same(da.from_array(points, chunks=(64, 3)), points, methods=("epos26", "ritter"))


def test_threaded_and_process_schedulers(rng):
    points = (rng.normal(size=(5_000, 3)) * (1, 2, 3)).astype(np.float32)
    x = da.from_array(points, chunks=(600, 3))
    with dask.config.set(scheduler="threads"):
        assert_same(x, points, ks=(26,))
    # One pool for every pass (dask would otherwise start one per compute call).
    with ProcessPoolExecutor(2) as pool, dask.config.set(scheduler="processes", pool=pool):
        assert_same(x, points, methods=("epos26", "exact"), ks=(26,))


def test_integer_input_converts_like_memory(synchronous):
    points = np.arange(60, dtype=np.int64).reshape(20, 3) * 3 - 7
    assert_same(da.from_array(points, chunks=(6, 3)), points, methods=("epos26",), ks=(26,))


def test_exact_beyond_the_round_limit_still_minimum(synchronous, rng):
    # Force the doubling fallback after one round: still the minimum sphere.
    d = rng.normal(size=(5_000, 3))
    points = d / np.linalg.norm(d, axis=1, keepdims=True) * (1, 1.001, 0.999)
    x = da.from_array(points, chunks=(512, 3))
    ball, passes = bd.minimum_sphere(x, max_rounds=1)
    ref = bvkit.sphere(points, "exact")
    assert passes >= 2
    assert_minimum_sphere(ball, points)
    assert abs(ball.radius - ref.radius) <= 1e-12 * ref.radius
    assert np.allclose(ball.center, ref.center, rtol=0, atol=1e-12)


# ---- readers and progress -----------------------------------------------------------------


def test_npy_files_read_lazily(synchronous, rng, tmp_path):
    parts = [rng.normal(size=(m, 3)).astype(np.float32) for m in (100, 0, 37, 250)]
    paths = []
    for i, part in enumerate(parts):
        paths.append(tmp_path / f"part{i}.npy")
        np.save(paths[-1], part)
    x = bd.from_npy_files(paths)
    assert x.shape == (387, 3) and x.numblocks[0] >= 3 and x.dtype == np.float32
    points = np.concatenate(parts)
    assert np.array_equal(x.compute(), points)
    assert_same(x, points, methods=("epos26", "exact"), ks=(26,))
    np.save(tmp_path / "bad.npy", np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        bd.from_npy_files([tmp_path / "bad.npy"])


def test_zarr_array(synchronous, rng, tmp_path):
    zarr = pytest.importorskip("zarr")
    points = rng.normal(size=(3_000, 3))
    z = zarr.open_array(
        str(tmp_path / "cloud.zarr"), mode="w", shape=points.shape, chunks=(700, 2), dtype="f8"
    )
    z[:] = points
    x = bd.from_zarr(str(tmp_path / "cloud.zarr"))
    assert x.numblocks[1] == 1
    assert_same(x, points, methods=("epos26", "exact"), ks=(26,))


def test_progress_bar(capsys, rng):
    from dask.diagnostics import ProgressBar

    x = da.from_array(rng.normal(size=(1_000, 3)), chunks=(100, 3))
    with dask.config.set(scheduler="threads"), ProgressBar(out=None, minimum=0):
        bd.sphere(x, "epos26")
    assert "100%" in capsys.readouterr().out


# ---- bad input ---------------------------------------------------------------------------


def test_bad_input_raises_clear_errors(synchronous, rng):
    good = da.from_array(rng.normal(size=(10, 3)), chunks=(4, 3))
    with pytest.raises(TypeError, match="dask.array.Array"):
        bd.aabb(np.zeros((10, 3)))
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        bd.kdop(da.zeros((10, 4), chunks=(5, 4)))
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        bd.sphere(da.zeros((10,), chunks=5))
    with pytest.raises(ValueError, match="chunked along columns"):
        bd.aabb(da.zeros((10, 3), chunks=(5, 1)))
    with pytest.raises(TypeError, match="float32 or float64"):
        bd.aabb(da.zeros((10, 3), chunks=(5, 3), dtype=bool))
    with pytest.raises(ValueError, match="empty"):
        bd.sphere(da.zeros((0, 3), chunks=(5, 3)))
    with pytest.raises(ValueError, match="unknown chunk sizes"):
        bd.aabb(good[good[:, 0] > 0])
    with pytest.raises(ValueError, match="k must be one of"):
        bd.kdop(good, k=12)
    with pytest.raises(ValueError, match="unknown method"):
        bd.sphere(good, "welzl")
    bad = rng.normal(size=(20, 3))
    bad[13, 1] = np.nan
    for f in (bd.aabb, bd.kdop, bd.sphere):
        with pytest.raises(ValueError, match=r"points\[13\] is not finite"):
            f(da.from_array(bad, chunks=(6, 3)))
