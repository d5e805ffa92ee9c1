"""bvkit.dask on a LocalCluster against the in-memory library on the same points.

    .venv/bin/python bench/dask_bench.py                  # 10^8 float32 points, 2 workers
    .venv/bin/python bench/dask_bench.py --n 10000000 --repeats 5 --json out/dask.json

The points (standard normal, scaled anisotropically) are generated chunk-wise
on the workers by dask's seeded generator and persisted there: they are never
materialised on the client for the distributed runs. The in-memory baseline
generates the same values from the same graph on the client (threaded
scheduler) and runs bvkit.* with its default threads. Each volume is timed
`--repeats` times (median reported); results are checked to be identical.
Not a test: the numbers depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

import numpy as np


def _median_time(fn, repeats: int):
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def _same(a, b) -> bool:
    if hasattr(a, "radius"):
        return a.center.tobytes() == b.center.tobytes() and a.radius == b.radius
    return a.lo.tobytes() == b.lo.tobytes() and a.hi.tobytes() == b.hi.tobytes()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=10**8, help="points (default 10^8)")
    parser.add_argument("--chunks", type=int, default=100, help="row chunks (default 100)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--threads-per-worker", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=20100527)
    parser.add_argument("--json", help="also write the results here")
    args = parser.parse_args(argv)

    import bvkit
    import bvkit.dask as bd
    import dask
    import dask.array as da
    import distributed

    rows = -(-args.n // args.chunks)
    x = da.random.default_rng(args.seed).standard_normal(
        size=(args.n, 3), chunks=(rows, 3), dtype=np.float32
    ) * np.array([3.0, 1.0, 0.25], dtype=np.float32)
    volumes = {
        "aabb": (bd.aabb, bvkit.aabb),
        "kdop26": (lambda p: bd.kdop(p, 26), lambda p: bvkit.kdop(p, 26)),
        "epos26": (lambda p: bd.sphere(p, "epos26"), lambda p: bvkit.sphere(p, "epos26")),
        "exact": (lambda p: bd.sphere(p, "exact"), lambda p: bvkit.sphere(p, "exact")),
    }
    report = {
        "n": args.n,
        "dtype": "float32",
        "chunks": x.numblocks[0],
        "workers": args.workers,
        "threads_per_worker": args.threads_per_worker,
        "cpus": os.cpu_count(),
        "repeats": args.repeats,
        "volumes": {},
    }
    with (
        distributed.LocalCluster(
            n_workers=args.workers,
            threads_per_worker=args.threads_per_worker,
            processes=True,
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        t0 = time.perf_counter()
        xp = x.persist()
        distributed.wait(xp)
        report["generate_on_workers_s"] = time.perf_counter() - t0
        dist = {}
        for name, (on_dask, _) in volumes.items():
            dist[name] = _median_time(lambda f=on_dask, p=xp: f(p), args.repeats)
        _, report["exact_passes"] = bd.minimum_sphere(xp)
        client.cancel(xp)
    with dask.config.set(scheduler="threads"):
        points = x.compute()  # the same values, generated on the client for the baseline
    for name, (_, in_memory) in volumes.items():
        t_mem, ref = _median_time(lambda f=in_memory: f(points), args.repeats)
        t_dist, got = dist[name]
        report["volumes"][name] = {
            "dask_s": t_dist,
            "dask_points_per_s": args.n / t_dist,
            "memory_s": t_mem,
            "memory_points_per_s": args.n / t_mem,
            "dask_over_memory": t_dist / t_mem,
            "identical": _same(got, ref),
        }

    print(
        f"{args.n:.3g} float32 points in {report['chunks']} chunks, {args.workers} workers x "
        f"{args.threads_per_worker} thread(s), {os.cpu_count()} CPUs; median of {args.repeats}"
    )
    print(f"generating + persisting on the workers: {report['generate_on_workers_s']:.2f} s")
    print(
        f"{'volume':8} {'dask s':>8} {'Mpts/s':>8} {'memory s':>9} {'Mpts/s':>8} {'ratio':>6}  same"
    )
    for name, r in report["volumes"].items():
        print(
            f"{name:8} {r['dask_s']:8.3f} {r['dask_points_per_s'] / 1e6:8.1f} {r['memory_s']:9.3f} "
            f"{r['memory_points_per_s'] / 1e6:8.1f} {r['dask_over_memory']:6.2f}  {r['identical']}"
        )
    print(f"exact sphere: {report['exact_passes']} passes over the data")
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)
    return 0 if all(r["identical"] for r in report["volumes"].values()) else 1


if __name__ == "__main__":
    sys.exit(main())
