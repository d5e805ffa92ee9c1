"""bvkit.collide against python-fcl (OBBRSS) on a mesh and its shifted copy.

Interleaved rounds, median of 7, one thread, process CPU time of the call
(python-fcl's includes making its contact objects); the pair sets are compared.
Usage: python bench/collide_peers.py [mesh.ply]  (default: hand.ply under
BVKIT_MESHES). Needs trimesh and python-fcl (pip install python-fcl).
"""

from __future__ import annotations

import os
import sys
import time

import bvkit
import numpy as np
import trimesh


def cpu_ms(f, reps=5):
    out, times = None, []
    for _ in range(reps):
        a = time.process_time()
        out = f()
        times.append(1e3 * (time.process_time() - a))
    return float(np.median(times)), min(times), max(times), out


def main():
    path = (
        sys.argv[1]
        if len(sys.argv) > 1
        else os.path.join(os.environ.get("BVKIT_MESHES", "/work/shared/meshes"), "hand.ply")
    )
    mesh = trimesh.load(path, process=False)
    v, f = np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int64)
    shift = 0.1 * float((v.max(0) - v.min(0)).max())
    print(f"{os.path.basename(path)}: {len(f)} triangles, copy shifted by {shift:.4g} along x")
    rows = []
    try:
        import fcl

        def fcl_model(vertices):
            m = fcl.BVHModel()
            m.beginModel(len(vertices), len(f))
            m.addSubModel(vertices, f)
            m.endModel()
            return m

        oa = fcl.CollisionObject(fcl_model(v), fcl.Transform())
        ob = fcl.CollisionObject(fcl_model(v), fcl.Transform(np.eye(3), [shift, 0, 0]))

        def run_fcl():
            request = fcl.CollisionRequest(num_max_contacts=10**8, enable_contact=True)
            result = fcl.CollisionResult()
            fcl.collide(oa, ob, request, result)
            return result

        rows.append(("python-fcl OBBRSS", run_fcl, lambda r: {(c.b1, c.b2) for c in r.contacts}))
    except ImportError:
        print("python-fcl not installed: bvkit only")
    for bv in ("kdop18", "kdop26", "obb:dito26"):
        a, b = bvkit.bvh(v, f, bv=bv, threads=1), bvkit.bvh(v, f, bv=bv, threads=1)
        rows.append(
            (
                f"bvkit {bv}",
                lambda a=a, b=b: bvkit.collide(
                    a, b, transform=(np.eye(3), (shift, 0, 0)), threads=1
                ),
                lambda r: {tuple(p) for p in r.tolist()},
            )
        )
    results = {name: [] for name, _, _ in rows}
    sets = {}
    for _ in range(7):  # interleaved rounds; the call alone is timed, the pair set made after
        for name, fn, as_set in rows:
            ms, _, _, out = cpu_ms(fn, reps=1)
            results[name].append(ms)
            sets[name] = as_set(out)
    base = sets[rows[-1][0]]
    for name, _, _ in rows:
        t = results[name]
        extra, missing = len(sets[name] - base), len(base - sets[name])
        print(
            f"{name:20s} {np.median(t):8.2f} ms ({min(t):.2f}-{max(t):.2f})  "
            f"{len(sets[name])} pairs"
            f"  (+{extra} / -{missing} vs bvkit)"
        )


if __name__ == "__main__":
    main()
