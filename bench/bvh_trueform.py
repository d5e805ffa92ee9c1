"""bvkit's one-thread AABB SAH build beside trueform's tree build, in one run (docs/bvh.md).

    python bench/bvh_trueform.py [--meshes frog,hand] [--reps 15] [--split sah]

trueform (PyPI ``trueform``) is under a non-commercial licence: it is used
here as a benchmark peer only, imported by this script and nowhere else.
The process is pinned to one CPU before trueform is imported, so that it
starts no worker thread; bvkit builds with ``threads=1``. Both get the same
float32 vertices and int32 faces, converted once outside the timing. The
builds alternate (bvkit, trueform, bvkit, ...) and each is timed in process
CPU time; printed: medians in ms, the spread ((max - min) / median) and
trueform / bvkit (above 1: bvkit is faster), with bvkit's SAH cost.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

MESHES = os.environ.get(
    "BVKIT_MESHES", os.path.join(os.path.dirname(__file__), "..", "..", "shared", "meshes")
)
ALL = ["frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"]


def load(name):
    import trimesh

    mesh = trimesh.load(os.path.join(MESHES, name + ".ply"), process=False)
    v = np.ascontiguousarray(mesh.vertices, dtype=np.float32)
    f = np.ascontiguousarray(mesh.faces, dtype=np.int32)
    return v, f


def cpu_ms(fn):
    c = time.process_time()
    out = fn()
    return 1e3 * (time.process_time() - c), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default=",".join(ALL))
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--split", default="sah")
    args = ap.parse_args()
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    import bvkit
    import trueform

    print(
        f"| mesh | triangles | bvkit aabb {args.split} ms | spread | trueform ms | spread "
        "| trueform / bvkit | SAH cost |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    ratios = []
    for name in args.meshes.split(","):
        v, f = load(name)
        ours, theirs, tree = [], [], None
        for rep in range(args.reps + 1):
            a, tree = cpu_ms(lambda: bvkit.bvh(v, f, bv="aabb", split=args.split, threads=1))
            b, _ = cpu_ms(lambda: trueform.Mesh(f, v).build_tree())
            if rep > 0:  # the first round warms both up
                ours.append(a), theirs.append(b)
        mo, mt = statistics.median(ours), statistics.median(theirs)
        ratios.append(mt / mo)
        print(
            f"| {name} | {len(f)} | {mo:.1f} | {(max(ours) - min(ours)) / mo:.2f} | {mt:.1f} | "
            f"{(max(theirs) - min(theirs)) / mt:.2f} | {mt / mo:.2f} | {tree.sah_cost():.2f} |",
            flush=True,
        )
    print(f"\nMedian trueform / bvkit over the meshes: {statistics.median(ratios):.2f}")


if __name__ == "__main__":
    main()
