"""bvkit.bvh beside python-fcl and Coal, in one run (docs/bvh.md).

    python bench/bvh_peers.py [--meshes frog,hand] [--reps 5] [--threads 1]

Times, medians of --reps, milliseconds: bvkit's AABB, 26-DOP, OBB (DiTO-26)
and EPOS-26 sphere trees (median and SAH splits) through bvkit.bvh, and the
peers' builds through their Python APIs: Coal 3 (PyPI ``coal``; its Python
module exposes the OBB and OBBRSS trees; splits: mean along the longest
axis) and python-fcl (OBBRSS only). The peers' input conversion (numpy to
their vector types) is done once, outside the timing; their build is
``beginModel``/``addSubModel``/``endModel``, refit ``beginReplaceModel``/
``replaceSubModel``/``endReplaceModel`` (bottom-up). A missing peer is
skipped with a message. Peers are benchmark-only (``pip install 'bvkit[peers]'``).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import bvkit
import numpy as np

MESHES = os.environ.get(
    "BVKIT_MESHES", os.path.join(os.path.dirname(__file__), "..", "..", "shared", "meshes")
)
ALL = ["frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"]


class Ms(float):
    """Median process CPU milliseconds of the runs, carrying the median wall time too.

    On the shared VM the wall time of a one-thread build mostly measures the
    neighbours' load; the process CPU time is the work itself (every tree
    here is built on one thread, the peers' and bvkit's alike).
    """

    def __new__(cls, cpu, wall):
        self = super().__new__(cls, 1e3 * statistics.median(cpu))
        self.wall = 1e3 * statistics.median(wall)
        return self

    def __format__(self, spec):
        return f"{float(self):{spec}} ({self.wall:{spec}})"


def median_ms(fn, reps):
    cpu, wall = [], []
    for _ in range(reps):
        c, t = time.process_time(), time.perf_counter()
        fn()
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - t)
    return Ms(cpu, wall)


def load(name):
    import trimesh

    mesh = trimesh.load(os.path.join(MESHES, name + ".ply"), process=False)
    return np.asarray(mesh.vertices), np.asarray(mesh.faces)


def coal_rows(v, f, reps):
    try:
        import coal
    except ImportError:
        print("# coal not installed: pip install coal (skipped)")
        return []
    vs = coal.StdVec_Vec3s()
    for row in np.asarray(v, dtype=np.float64):
        vs.append(row)
    ts = coal.StdVec_Triangle()
    for a, b, c in f.tolist():
        ts.append(coal.Triangle(a, b, c))
    rows = []
    for name, cls in (("OBB", coal.BVHModelOBB), ("OBBRSS", coal.BVHModelOBBRSS)):
        holder = {}

        def build():
            m = cls()
            m.beginModel(len(f), len(v))
            m.addSubModel(vs, ts)
            m.endModel()
            holder["m"] = m

        build_ms = median_ms(build, reps)
        m = holder["m"]

        def refit():
            m.beginReplaceModel()
            m.replaceSubModel(vs)
            m.endReplaceModel(True, True)

        refit_ms = median_ms(refit, reps)
        rows.append((f"coal {name}", "mean", build_ms, refit_ms, m.memUsage(False) / len(f)))
    return rows


def fcl_rows(v, f, reps):
    try:
        import fcl
    except ImportError:
        print("# python-fcl not installed: pip install python-fcl (skipped)")
        return []
    v64 = np.ascontiguousarray(v, dtype=np.float64)
    f32 = np.ascontiguousarray(f, dtype=np.int32)

    def build():
        m = fcl.BVHModel()
        m.beginModel(len(v64), len(f32))
        m.addSubModel(v64, f32)
        m.endModel()

    return [
        (
            "python-fcl OBBRSS",
            "mean",
            median_ms(build, reps),
            Ms([float("nan")], [float("nan")]),
            float("nan"),
        )
    ]


def bvkit_rows(v, f, reps, threads, fitted):
    rows = []
    # The meshes store float32 (chair: float64); trimesh widens to float64.
    v32 = v.astype(np.float32) if np.array_equal(v.astype(np.float32), v) else v
    moved = (v32 * 1.01).astype(v32.dtype)
    for bv in ("aabb", "kdop26") + (("obb:dito26", "sphere:epos26") if fitted else ()):
        for split in ("median", "sah"):
            holder = {}

            def build():
                holder["t"] = bvkit.bvh(v32, f, bv=bv, split=split, threads=threads)

            build_ms = median_ms(build, reps)
            tree = holder["t"]
            tree.refit(moved, threads=threads)
            refit_ms = median_ms(lambda: tree.refit(moved, threads=threads), reps)
            rows.append((f"bvkit {bv}", split, build_ms, refit_ms, tree.nbytes / len(f)))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", default=",".join(ALL))
    parser.add_argument("--reps", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument(
        "--fitted-below",
        type=int,
        default=100000,
        help="bvkit's OBB and sphere trees only on meshes of fewer triangles (slow)",
    )
    args = parser.parse_args()
    print(
        f"one run, threads={args.threads} for bvkit (the peers are single-threaded), medians "
        f"of {args.reps}"
    )
    print(
        "| mesh | triangles | tree | split | build CPU ms (wall) | refit CPU ms (wall) | "
        "bytes/triangle |"
    )
    print("|---|---:|---|---|---:|---:|---:|")
    for name in args.meshes.split(","):
        v, f = load(name)
        for tree, split, b, r, mem in (
            bvkit_rows(v, f, args.reps, args.threads, len(f) < args.fitted_below)
            + coal_rows(v, f, args.reps)
            + fcl_rows(v, f, args.reps)
        ):
            print(
                f"| {name} | {len(f)} | {tree} | {split} | {b:.1f} | {r:.1f} | {mem:.0f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
