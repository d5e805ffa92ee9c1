"""bvkit.collide against python-fcl (OBBRSS) and trueform on a mesh and its shifted copy.

Interleaved rounds, median of 7, one thread, process CPU time of the call
(python-fcl's includes making its contact objects); the pair sets are compared.
Also the first hit: bvkit's collide(first=True) against trueform's any-hit
intersects (its trees built beforehand). Usage: python bench/collide_peers.py
[mesh.ply]  (default: hand.ply under BVKIT_MESHES). Needs trimesh; python-fcl
(pip install python-fcl) and trueform (pip install trueform: benchmark use
only, its licence is non-commercial) are timed where installed.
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
    firsts = []
    try:
        import trueform as tf

        ta = tf.Mesh(f.astype(np.int32), v)
        tb = tf.Mesh(f.astype(np.int32), v)
        tb.transformation = np.array(
            [[1, 0, 0, shift], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=np.float64
        )
        ta.build_tree(), tb.build_tree()
        rows.append(
            (
                "trueform float64",
                lambda: tf.gather_intersecting_ids(ta, tb),
                lambda r: {tuple(p) for p in np.asarray(r).tolist()},
            )
        )
        firsts.append(("trueform intersects", lambda: tf.intersects(ta, tb)))
    except ImportError:
        print("trueform not installed")
    for bv in ("aabb", "kdop18", "kdop26", "obb:dito26"):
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
        firsts.append(
            (
                f"bvkit {bv} first",
                lambda a=a, b=b: bvkit.collide(
                    a, b, transform=(np.eye(3), (shift, 0, 0)), first=True, threads=1
                ),
            )
        )
    results = {name: [] for name, _, _ in rows}
    sets = {}
    for _ in range(7):  # interleaved rounds; the call alone is timed, the pair set made after
        for name, fn, as_set in rows:
            ms, _, _, out = cpu_ms(fn, reps=1)
            results[name].append(ms)
            sets[name] = as_set(out)
    first_ms = {name: [] for name, _ in firsts}
    for _ in range(7):  # interleaved; each value the median of 20 calls (one call is ~0.1 ms)
        for name, fn in firsts:
            assert fn()
            ms, _, _, _ = cpu_ms(fn, reps=20)
            first_ms[name].append(ms)
    base = sets[rows[-1][0]]
    for name, _, _ in rows:
        t = results[name]
        extra, missing = len(sets[name] - base), len(base - sets[name])
        print(
            f"{name:20s} {np.median(t):8.2f} ms ({min(t):.2f}-{max(t):.2f})  "
            f"{len(sets[name])} pairs"
            f"  (+{extra} / -{missing} vs bvkit)"
        )
    for name, _ in firsts:
        t = first_ms[name]
        print(f"{name:26s} {np.median(t):8.4f} ms ({min(t):.4f}-{max(t):.4f})")


if __name__ == "__main__":
    main()
