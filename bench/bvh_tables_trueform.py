"""The trueform anchor of docs/bvh.md (issue 21): bvkit's AABB SAH build beside trueform's.

Called by bench/bvh_tables.py (every full run, and --trueform alone): times
through bvkit.cli._bench_bvh, the code of ``bvkit bench --bvh`` (trueform in a
worker process pinned to one CPU, interleaved with bvkit's builds), writes
peers_trueform.csv and renders its section of the page.
"""

from __future__ import annotations

import os
import statistics
import time

from bvh_tables import MESHES, ROOT, cpu_and_commit, fmt, load_avg, read


def trueform_step(out, reps, log):
    """bvkit's AABB and 26-DOP trees beside trueform's build on the shared meshes, one run
    per mesh (bvkit.cli._bench_bvh), into out/peers_trueform.csv."""
    from bvkit.cli import _bench_bvh

    folder = os.environ.get("BVKIT_MESHES", os.path.join(ROOT, "..", "shared", "meshes"))
    meshes = [_bench_bvh.load_mesh(os.path.join(folder, m + ".ply")) for m in MESHES]
    t = time.time()
    doc = _bench_bvh.run(
        meshes, ["aabb", "kdop26"], ["median", "sah"], [1, 2], reps, skip=("coal", "python-fcl")
    )
    if doc["skipped"]:
        print("# " + "; ".join(doc["skipped"]))
    with open(os.path.join(out, "peers_trueform.csv"), "w") as f:
        f.write(_bench_bvh.as_csv(doc))
    log.append(
        f"trueform beside bvkit --reps {reps}: {time.time() - t:.0f} s wall, load after "
        f"{load_avg()}"
    )


def trueform_tables(out, log):
    rows = read(os.path.join(out, "peers_trueform.csv"))
    ours = [x for x in log if x.startswith("trueform")]
    md = [
        "Machine: " + machine_line() + (" " + ours[-1] + "." if ours else ""),
        "",
        "trueform 0.10.7 (PyPI; PolyForm Noncommercial licence: timed here, benchmark-only, "
        "nothing copied, imported only in the benchmark's worker process) builds its own tree "
        "in `trueform.Mesh(faces, vertices).build_tree()`, both timed (what `bvkit.bvh(vertices, "
        "faces)` does), on the same vertices as stored (float32; chair float64) and int64 "
        "faces. Its oneTBB is linked into it, so its thread count is the CPUs its process may "
        "use: one thread = the worker "
        "process pinned to one CPU (`os.sched_setaffinity` before the import; it then starts no "
        "worker thread), two = unpinned. Interleaved rounds with bvkit's builds, median process "
        "CPU time; on two threads wall time (this VM's second core is shared, so treat those as "
        "rough). Its tree is a balanced exact-median tree (its shipped headers, "
        "`trueform/spatial/tree.hpp`: the primitives partitioned at the median by quickselect, "
        "pattern-defeating by default; no surface-area heuristic anywhere in them), the kind "
        "bvkit's `split=\"median\"` builds. Goal: bvkit's AABB SAH build no slower than "
        "trueform's (ratio >= 1).",
        "",
    ]
    if not rows:
        md.append("trueform not measured (pip install trueform, then --trueform): skipped.")
        return "\n".join(md)
    i = {(r["mesh"], r["system"], r["tree"], r["split"], r["threads"]): r for r in rows}
    md.append(
        "| mesh | triangles | trueform ms | bvkit AABB SAH ms | trueform / bvkit | "
        "bvkit AABB median ms | trueform / bvkit median | bvkit 26-DOP SAH ms | "
        "spread trueform / bvkit SAH | 2 threads: trueform wall ms | bvkit AABB SAH wall ms | "
        "trueform / bvkit |"
    )
    md.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    sah, med = [], []
    for m in MESHES:
        tf1, a1 = (
            i.get((m, "trueform", "tree", "own", "1")),
            i.get((m, "bvkit", "aabb", "sah", "1")),
        )
        if not (tf1 and a1):
            continue
        am, k1 = (
            i.get((m, "bvkit", "aabb", "median", "1")),
            i.get((m, "bvkit", "kdop26", "sah", "1")),
        )
        tf2, a2 = (
            i.get((m, "trueform", "tree", "own", "2")),
            i.get((m, "bvkit", "aabb", "sah", "2")),
        )
        t, a = float(tf1["build_cpu_ms"]), float(a1["build_cpu_ms"])
        sah.append(t / a)
        cells = [m, tf1["triangles"], fmt(t), fmt(a), f"{t / a:.2f}"]
        if am:
            med.append(t / float(am["build_cpu_ms"]))
            cells += [fmt(float(am["build_cpu_ms"])), f"{med[-1]:.2f}"]
        else:
            cells += ["-", "-"]
        cells.append(fmt(float(k1["build_cpu_ms"])) if k1 else "-")
        cells.append(f"{float(tf1['build_spread']):.2f} / {float(a1['build_spread']):.2f}")
        if tf2 and a2:
            w, aw = float(tf2["build_wall_ms"]), float(a2["build_wall_ms"])
            cells += [fmt(w), fmt(aw), f"{w / aw:.2f}"]
        else:
            cells += ["-", "-", "-"]
        md.append("| " + " | ".join(str(c) for c in cells) + " |")
    md.append("")
    if sah:
        md.append(
            f"Median over the meshes, trueform / bvkit (one thread): AABB SAH "
            f"{statistics.median(sah):.2f}x (range {min(sah):.2f} - {max(sah):.2f}; goal >= 1, "
            f"met on {sum(1 for x in sah if x >= 1)} of {len(sah)} meshes)"
            + (f", AABB median {statistics.median(med):.2f}x" if med else "")
            + "."
        )
    return "\n".join(md)


def machine_line():
    cpu, commit = cpu_and_commit()
    return (
        f"{cpu}, {os.cpu_count()} logical CPUs; commit {commit}; "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}."
    )
