"""Regenerates the measurements section of docs/bvh.md (issue 21's "What it must show").

    python bench/bvh_tables.py [--build build/cpp] [--out build/bvh_tables] [--reps 5]
                               [--reuse] [--no-docs] [--trueform]

Runs, in two streams side by side (--serial: one after the other), writing each
program's CSV into --out:
  bvh_build (bvkit, every volume type, both splits, one thread, the seven shared
  meshes), bvh_build on the 1.3M-triangle icosphere (one and two threads),
  bvh_peers_embree / bvh_peers_coal / bvh_peers_fcl (each peer beside bvkit in
  one process, interleaved; a peer whose binary was not built is skipped with a
  message: make bvh-peers, then re-run CMake), and bvkit.bvh from Python against
  the C++ build (bvh_build) on hand and the icosphere, alternated. Then it
  replaces the text between the markers in docs/bvh.md with the tables, the
  machine and its load. --reuse takes the CSVs already in --out (only the docs
  are rewritten). Times are medians of process CPU time unless a table says wall.

The trueform anchor (issue 21: bvkit's AABB SAH build no slower than trueform's)
has its own markers in docs/bvh.md: every full run times it too (the code of
``bvkit bench --bvh``: trueform's build in a worker process pinned to one CPU,
interleaved with bvkit's; then unpinned against bvkit on all threads), and
--trueform reruns only it and rewrites only its section.
"""

from __future__ import annotations

import argparse
import csv
import io
import os
import platform
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "bvh.md")
BEGIN, END = "<!-- bvh_tables.py: begin -->", "<!-- bvh_tables.py: end -->"
TF_BEGIN, TF_END = "<!-- bvh_tables.py trueform: begin -->", "<!-- bvh_tables.py trueform: end -->"
MESHES = ["frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"]
ICO = "icosphere_1.3M"
ALL_BV = [
    "aabb",
    "kdop6",
    "kdop14",
    "kdop18",
    "kdop26",
    "sphere:ritter",
    "sphere:epos6",
    "sphere:epos26",
    "sphere:exact",
    "obb:dito26",
    "obb:dito14",
    "obb:pca",
]


def load_avg():
    return " / ".join(f"{x:.1f}" for x in os.getloadavg())


def run_csv(cmd, out_path, log):
    print("$", " ".join(cmd), flush=True)
    t = time.time()
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit(f"{cmd[0]} failed ({res.returncode}):\n{res.stderr}")
    with open(out_path, "w") as f:
        f.write(res.stdout)
    log.append(
        f"{os.path.basename(cmd[0])} {' '.join(cmd[1:])}: {time.time() - t:.0f} s wall, load "
        f"after {load_avg()}"
    )


def read(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def python_vs_cpp(build_dir, out, reps, log, rounds=4):
    """bvkit.bvh from Python and bvh_build (C++), alternated `rounds` times, same input "
    "(float32 as stored)."""
    import bvkit
    import numpy as np

    sys.path.insert(0, os.path.join(ROOT, "bench"))
    from bvh_peers import load

    rows = []
    configs = [("aabb", "median"), ("kdop26", "median"), ("aabb", "sah"), ("kdop26", "sah")]
    v, f = load("hand")
    v32 = v.astype(np.float32)
    if not np.array_equal(v32, v):
        v32 = v
    cpp = {}
    py = {}
    for rnd in range(rounds):
        res = subprocess.run(
            [
                os.path.join(build_dir, "bench", "bvh_build"),
                "--csv",
                "--meshes",
                "hand",
                "--no-ico",
                "--bv",
                "aabb,kdop26",
                "--threads",
                "1",
                "--reps",
                str(reps),
            ],
            capture_output=True,
            text=True,
            check=True,
        )
        for r in csv.DictReader(io.StringIO(res.stdout)):
            cpp.setdefault((r["bv"], r["split"]), []).append(float(r["build_cpu_ms"]))
        for bv, split in configs:
            times = []
            for _ in range(reps):
                c = time.process_time()
                tree = bvkit.bvh(v32, f, bv=bv, split=split, threads=1)
                times.append(1e3 * (time.process_time() - c))
                del tree  # freed after the clock stops, as bvh_build frees its trees
            py.setdefault((bv, split), []).append(statistics.median(times))
    for bv, split in configs:
        c, p = statistics.median(cpp[(bv, split)]), statistics.median(py[(bv, split)])
        rows.append({"mesh": "hand", "bv": bv, "split": split, "cpp_ms": c, "py_ms": p})
    with open(os.path.join(out, "python_vs_cpp.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["mesh", "bv", "split", "cpp_ms", "py_ms"])
        w.writeheader()
        w.writerows(rows)
    log.append(f"python vs C++ ({rounds} rounds): load after {load_avg()}")


def fmt(x, digits=1):
    if x is None or x != x:
        return "-"
    if x >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}f}"


def index(rows, *keys):
    return {tuple(r[k] for k in keys): r for r in rows}


def tables(out):
    b1 = read(os.path.join(out, "bvkit_meshes.csv")) + read(os.path.join(out, "bvkit_ico.csv"))
    emb = read(os.path.join(out, "peers_embree.csv"))
    coal = read(os.path.join(out, "peers_coal.csv"))
    fcl = read(os.path.join(out, "peers_fcl.csv"))
    pyc = read(os.path.join(out, "python_vs_cpp.csv"))
    meshes = [m for m in MESHES + [ICO] if any(r["mesh"] == m for r in b1 + emb + coal + fcl)]
    tri = {r["mesh"]: int(r["triangles"]) for r in b1 + emb + coal + fcl}
    md = []
    md.append(goal_summary(b1, emb, coal, fcl, pyc))

    def peer_table(rows, peer, trees):
        i = index(rows, "mesh", "system", "tree")
        md.append(
            "| mesh | triangles | "
            + " | ".join(f"bvkit {b} ms | {peer} {p} ms | {peer} / bvkit" for b, p in trees)
            + " |"
        )
        md.append("|---|---:|" + "---:|---:|---:|" * len(trees))
        ratios = {t: [] for t in trees}
        for m in meshes:
            cells = []
            for b, p in trees:
                rb, rp = i.get((m, "bvkit", b)), i.get((m, peer, p))
                if rb is None or rp is None:
                    cells += ["-", "-", "-"]
                    continue
                x, y = float(rb["build_cpu_ms"]), float(rp["build_cpu_ms"])
                ratios[(b, p)].append(y / x)
                cells += [fmt(x), fmt(y), f"{y / x:.2f}"]
            if any(c != "-" for c in cells):
                md.append(f"| {m} | {tri[m]} | " + " | ".join(cells) + " |")
        return ratios

    md.append("### Median split against Coal and FCL (one thread, CPU ms)\n")
    md.append(
        "Coal 3.0.3 and FCL 0.7 build with their default split (mean along the longest axis); "
        'bvkit with `split="median"`. Goal: 26-DOP and OBB (DiTO-26) trees at least 20x '
        "faster than Coal's KDOP24 and OBB builds.\n"
    )
    trees = [("kdop26", "kdop24"), ("obb:dito26", "obb"), ("aabb", "aabb")]
    if coal:
        r = peer_table(coal, "coal", trees)
        md.append("")
        md.append(
            "Median over the meshes of Coal / bvkit: "
            + ", ".join(f"{b} vs {p} {statistics.median(v):.2f}x" for (b, p), v in r.items() if v)
            + ".\n"
        )
    else:
        md.append("Coal not installed (make bvh-peers): skipped.\n")
    if fcl:
        r = peer_table(fcl, "fcl", trees)
        md.append("")
        md.append(
            "Median over the meshes of FCL / bvkit: "
            + ", ".join(f"{b} vs {p} {statistics.median(v):.2f}x" for (b, p), v in r.items() if v)
            + ".\n"
        )
    else:
        md.append("FCL not installed (make bvh-peers): skipped.\n")

    md.append("### Binned SAH against Embree (one thread, CPU ms), and tree quality\n")
    if emb:
        md.append(
            "Embree 3.13.5 (Debian), `rtcBuildBVH` with user callbacks, "
            "`RTC_BUILD_QUALITY_MEDIUM`, "
            "binary, leaves up to 4, device `threads=1`; its time includes the primitive "
            "boxes from the "
            "triangles (as bvkit's does). SAH cost: the same formula on both trees (inner "
            "nodes' area plus "
            "leaves' area times primitives, over the root's). Goals: AABB no slower than "
            "Embree; 26-DOP "
            "SAH at most 1.3x the AABB SAH; SAH cost within 5 % of Embree's.\n"
        )
        i = index(emb, "mesh", "system", "tree")
        md.append(
            "| mesh | triangles | bvkit AABB ms | Embree ms | Embree / bvkit | bvkit 26-DOP "
            "ms | 26-DOP / AABB | "
            "SAH cost bvkit | SAH cost Embree | bvkit / Embree | spread bvkit / Embree |"
        )
        md.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        rs, ks, qs = [], [], []
        for m in meshes:
            a, k, e = (
                i.get((m, "bvkit", "aabb")),
                i.get((m, "bvkit", "kdop26")),
                i.get((m, "embree", "aabb")),
            )
            if not (a and k and e):
                continue
            ta, tk, te = (
                float(a["build_cpu_ms"]),
                float(k["build_cpu_ms"]),
                float(e["build_cpu_ms"]),
            )
            sa, se = float(a["sah_cost"]), float(e["sah_cost"])
            rs.append(te / ta), ks.append(tk / ta), qs.append(sa / se)
            md.append(
                f"| {m} | {tri[m]} | {fmt(ta)} | {fmt(te)} | {te / ta:.2f} | {fmt(tk)} | "
                f"{tk / ta:.2f} | "
                f"{sa:.2f} | {se:.2f} | {sa / se:.3f} | {float(a['build_spread']):.2f} / "
                f"{float(e['build_spread']):.2f} |"
            )
        md.append("")
        md.append(
            f"Medians over the meshes: Embree / bvkit AABB {statistics.median(rs):.2f}x, "
            "26-DOP / AABB "
            f"{statistics.median(ks):.2f}x, SAH cost bvkit / Embree {statistics.median(qs):.3f}.\n"
        )
    else:
        md.append("Embree not installed (make bvh-peers): skipped.\n")

    md.append("### Every volume type (bvkit, one thread, build CPU ms)\n")
    md.append(
        "`bvh_build`: medians of 5 (spheres and OBBs on meshes above 50k triangles: 1 run).\n"
    )
    i = index(b1, "mesh", "bv", "split", "threads")
    md.append("| bv | split | " + " | ".join(meshes) + " |")
    md.append("|---|---|" + "---:|" * len(meshes))
    for bv in ALL_BV:
        for split in ("median", "sah"):
            cells = [
                fmt(float(i[(m, bv, split, "1")]["build_cpu_ms"]))
                if (m, bv, split, "1") in i
                else "-"
                for m in meshes
            ]
            md.append(f"| {bv} | {split} | " + " | ".join(cells) + " |")
    md.append("")

    md.append("### Two threads against one (the 1.3M-triangle icosphere, wall ms)\n")
    md.append(
        "Goal: at least 1.7x. Wall time is what threads change, and on this VM (2 cores, load 5-13 "
        "from other work during the run, below) the second core was mostly someone else's: these "
        "ratios measure the load, not the build, and need a quiet machine. The CPU column is the "
        "process CPU time of the one-thread build.\n"
    )
    md.append("| bv | split | 1 thread CPU ms | 1 thread wall ms | 2 threads wall ms | speed-up |")
    md.append("|---|---|---:|---:|---:|---:|")
    for bv in ALL_BV:
        for split in ("median", "sah"):
            a, b = i.get((ICO, bv, split, "1")), i.get((ICO, bv, split, "2"))
            if a and b:
                wa, wb = float(a["build_ms"]), float(b["build_ms"])
                md.append(
                    f"| {bv} | {split} | {fmt(float(a['build_cpu_ms']))} | {fmt(wa)} | {fmt(wb)} | "
                    f"{wa / wb:.2f} |"
                )
    md.append("")

    md.append("### Refit (one thread, CPU ms)\n")
    md.append(
        "Goal: the 26-DOP refit no slower than Coal's AABB refit (bottom-up, "
        "`endUpdateModel(true, true)`). "
        "bvkit's refit recomputes every volume from the moved vertices (median-split trees).\n"
    )
    if coal:
        ic = index(coal, "mesh", "system", "tree")
        md.append(
            "| mesh | bvkit 26-DOP refit | bvkit AABB refit | Coal AABB refit | Coal / bvkit "
            "26-DOP | "
            "Coal KDOP24 refit | Coal OBB refit | bvkit OBB refit |"
        )
        md.append("|---|---:|---:|---:|---:|---:|---:|---:|")
        for m in meshes:
            k, a, ca = (
                ic.get((m, "bvkit", "kdop26")),
                ic.get((m, "bvkit", "aabb")),
                ic.get((m, "coal", "aabb")),
            )
            ck, co, bo = (
                ic.get((m, "coal", "kdop24")),
                ic.get((m, "coal", "obb")),
                ic.get((m, "bvkit", "obb:dito26")),
            )
            if not (k and a and ca):
                continue
            tk, tca = float(k["refit_cpu_ms"]), float(ca["refit_cpu_ms"])
            md.append(
                f"| {m} | {fmt(tk, 2)} | {fmt(float(a['refit_cpu_ms']), 2)} | {fmt(tca, 2)} | "
                f"{tca / tk:.2f} | "
                f"{fmt(float(ck['refit_cpu_ms']), 2) if ck else '-'} | "
                f"{fmt(float(co['refit_cpu_ms']), 2) if co else '-'} | "
                f"{fmt(float(bo['refit_cpu_ms']), 2) if bo else '-'} |"
            )
        md.append("")
    md.append("Every type (bvh_build, median and SAH trees):\n")
    md.append("| bv | split | " + " | ".join(meshes) + " |")
    md.append("|---|---|" + "---:|" * len(meshes))
    for bv in ALL_BV:
        for split in ("median", "sah"):
            cells = [
                fmt(float(i[(m, bv, split, "1")]["refit_cpu_ms"]), 2)
                if (m, bv, split, "1") in i
                else "-"
                for m in meshes
            ]
            md.append(f"| {bv} | {split} | " + " | ".join(cells) + " |")
    md.append("")

    md.append("### Memory (bytes per triangle, hand)\n")
    md.append(
        "bvkit: `TreeBytes()` (nodes, volumes, primitive order, and the 12-byte face copy "
        "refit reads; "
        "'without faces' leaves that out). Coal and FCL: `memUsage()` (their vertices, "
        "triangles, nodes "
        "and volumes). Goal: at most 64 for the AABB and 26-DOP trees.\n"
    )
    md.append("| tree | split | bytes / triangle | without faces |")
    md.append("|---|---|---:|---:|")
    for bv in ALL_BV:
        for split in ("median", "sah"):
            r = i.get(("hand", bv, split, "1"))
            if r:
                md.append(
                    f"| bvkit {bv} | {split} | {float(r['bytes_per_triangle']):.1f} | "
                    f"{float(r['bytes_per_triangle_without_faces']):.1f} |"
                )
    for rows, peer in ((coal, "Coal"), (fcl, "FCL")):
        for r in rows:
            if r["mesh"] == "hand" and r["system"] != "bvkit":
                md.append(
                    f"| {peer} {r['tree']} | {r['split']} | "
                    f"{float(r['bytes_per_triangle']):.1f} | - |"
                )
    md.append("")

    md.append("### From Python (hand, one thread, CPU ms)\n")
    md.append(
        "`bvkit.bvh(vertices_float32, faces_int64, ...)` against `bvh_build` (C++) on the "
        "same input, "
        "alternated (4 rounds of 5 builds each), medians of the rounds' medians. Goal: within 5 %. "
        "Python below 1 is the harness, not Python: bvh_build assigns each new tree over the "
        "previous one (so each build allocates while the old tree is alive), the Python loop drops "
        "each tree before the next build.\n"
    )
    if pyc:
        md.append("| bv | split | C++ ms | Python ms | Python / C++ |")
        md.append("|---|---|---:|---:|---:|")
        for r in pyc:
            c, p = float(r["cpp_ms"]), float(r["py_ms"])
            md.append(f"| {r['bv']} | {r['split']} | {fmt(c)} | {fmt(p)} | {p / c:.3f} |")
        md.append("")
    return "\n".join(md)


def goal_summary(b1, emb, coal, fcl, pyc):
    """One line per goal of issue 21: the median over the meshes (min - max), met or not."""

    def ratios(rows, num, den, field="build_cpu_ms"):
        i = index(rows, "mesh", "system", "tree")
        out = []
        for (m, sysname, tree), r in i.items():
            if (sysname, tree) == den and (m, *num) in i:
                out.append(float(i[(m, *num)][field]) / float(r[field]))
        return out

    def line(goal, vals, ok, fmt_="{:.2f}x", what="meshes"):
        if not vals:
            return f"- {goal}: not measured"
        med = statistics.median(vals)
        met = sum(1 for v in vals if ok(v))
        return (
            f"- {goal}: median {fmt_.format(med)} (range {fmt_.format(min(vals))} - "
            f"{fmt_.format(max(vals))}); "
            f"met on {met} of {len(vals)} {what}"
        )

    out = ["Against the goals of issue 21 (medians over the meshes, one thread, CPU time):", ""]
    out.append(
        line(
            "26-DOP median build, Coal KDOP24 / bvkit (goal >= 20x)",
            ratios(coal, ("coal", "kdop24"), ("bvkit", "kdop26")),
            lambda x: x >= 20,
        )
    )
    out.append(
        line(
            "OBB (DiTO-26) median build, Coal OBB / bvkit (goal >= 20x)",
            ratios(coal, ("coal", "obb"), ("bvkit", "obb:dito26")),
            lambda x: x >= 20,
        )
    )
    out.append(
        line(
            "AABB SAH build, Embree / bvkit (goal >= 1)",
            ratios(emb, ("embree", "aabb"), ("bvkit", "aabb")),
            lambda x: x >= 1,
        )
    )
    out.append(
        line(
            "26-DOP SAH / AABB SAH build (goal <= 1.3x)",
            ratios(emb, ("bvkit", "kdop26"), ("bvkit", "aabb")),
            lambda x: x <= 1.3,
        )
    )
    out.append(
        line(
            "SAH cost, bvkit AABB / Embree (goal within 5 %)",
            ratios(emb, ("bvkit", "aabb"), ("embree", "aabb"), "sah_cost"),
            lambda x: x <= 1.05,
            "{:.3f}",
        )
    )
    out.append(
        line(
            "Refit, Coal AABB / bvkit 26-DOP (goal >= 1)",
            ratios(coal, ("coal", "aabb"), ("bvkit", "kdop26"), "refit_cpu_ms"),
            lambda x: x >= 1,
        )
    )
    i = index(b1, "mesh", "bv", "split", "threads")
    two = [
        float(i[(ICO, bv, sp, "1")]["build_ms"]) / float(i[(ICO, bv, sp, "2")]["build_ms"])
        for bv in ("aabb", "kdop26")
        for sp in ("median", "sah")
        if (ICO, bv, sp, "2") in i
    ]
    out.append(
        line(
            "Two threads / one, wall, AABB and 26-DOP trees of the 1.3M icosphere (goal >= 1.7x)",
            two,
            lambda x: x >= 1.7,
            what="trees",
        )
    )
    for bv, label in (("aabb", "AABB"), ("kdop26", "26-DOP")):
        for sp in ("median", "sah"):
            mem = [
                float(r["bytes_per_triangle"])
                for r in b1
                if r["threads"] == "1" and r["bv"] == bv and r["split"] == sp
            ]
            out.append(
                line(
                    f"Bytes per triangle, {label} {sp} trees (goal <= 64)",
                    mem,
                    lambda x: x <= 64,
                    "{:.0f}",
                )
            )
    out.append(
        line(
            "Python / C++ build (goal within 5 %: at most 1.05; below 1 is the harness)",
            [float(r["py_ms"]) / float(r["cpp_ms"]) for r in pyc],
            lambda x: x <= 1.05,
            "{:.3f}",
            "trees",
        )
    )
    return "\n".join(out) + "\n"


def cpu_and_commit():
    """(the CPU's model name, the short commit of ROOT) for the tables' machine lines."""
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    commit = subprocess.run(
        ["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    return cpu, commit


def machine(log):
    cpu, commit = cpu_and_commit()
    lines = [
        f"Machine: {cpu}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}; "
        f"commit {commit}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}. Load "
        "averages (1/5/15 min) "
        "after each program:",
        "",
    ]
    lines += [f"- {x}" for x in log]
    return "\n".join(lines)


def replace_section(doc, begin, end, text):
    if begin not in doc:
        sys.exit(f"{DOC} has no {begin} marker")
    head, rest = doc.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + begin + "\n\n" + text + "\n\n" + end + tail


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "cpp"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bvh_tables"))
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--reuse", action="store_true", help="use the CSVs already in --out")
    ap.add_argument("--no-docs", action="store_true")
    ap.add_argument("--serial", action="store_true", help="one program at a time (a quiet machine)")
    ap.add_argument(
        "--only",
        default="",
        help="rerun only these steps (meshes,ico,embree,coal,fcl,python), "
        "one after the other, keeping the other CSVs in --out",
    )
    ap.add_argument(
        "--rounds", type=int, default=4, help="alternations of the Python/C++ comparison"
    )
    ap.add_argument(
        "--trueform",
        action="store_true",
        help="rerun only the trueform anchor and rewrite only its section of docs/bvh.md",
    )
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    log_path = os.path.join(args.out, "log.txt")
    log = []
    if args.reuse or args.only or args.trueform:
        if os.path.exists(log_path):
            log = open(log_path).read().splitlines()
    from bvh_tables_trueform import trueform_step, trueform_tables

    if args.trueform:
        log = [x for x in log if not x.startswith("trueform")]
        trueform_step(args.out, args.reps, log)
        with open(log_path, "w") as f:
            f.write("\n".join(log) + "\n")
        text = trueform_tables(args.out, log)
        if args.no_docs:
            print(text)
            return
        doc = replace_section(open(DOC).read(), TF_BEGIN, TF_END, text)
        with open(DOC, "w") as f:
            f.write(doc)
        print(f"wrote {DOC} (the trueform section)")
        return
    if args.only:
        bench = os.path.join(args.build, "bench")
        reps = ["--reps", str(args.reps)]
        steps = {
            "meshes": [os.path.join(bench, "bvh_build"), "--csv", "--no-ico", "--threads", "1"]
            + reps,
            "ico": [
                os.path.join(bench, "bvh_build"),
                "--csv",
                "--meshes",
                "none",
                "--threads",
                "1,2",
            ]
            + reps,
        }
        names = {"meshes": "bvkit_meshes.csv", "ico": "bvkit_ico.csv"}
        for step in args.only.split(","):
            log = [x for x in log if not x.startswith(f"rerun {step}:")]
            if step == "python":
                python_vs_cpp(args.build, args.out, args.reps, log, args.rounds)
                continue
            cmd = steps.get(step, [os.path.join(bench, f"bvh_peers_{step}")] + reps)
            sub = []
            run_csv(cmd, os.path.join(args.out, names.get(step, f"peers_{step}.csv")), sub)
            log.append(f"rerun {step}: {sub[0]}")
        with open(log_path, "w") as f:
            f.write("\n".join(log) + "\n")
    elif args.reuse:
        pass
    else:
        log.append(f"start: load {load_avg()}")
        bench = os.path.join(args.build, "bench")
        reps = ["--reps", str(args.reps)]
        # Two streams at once (bvkit alone; the peers beside bvkit, then Python): every ratio
        # below comes from one process, so running them side by side changes load, not ratios.
        stream_a = [
            (
                [os.path.join(bench, "bvh_build"), "--csv", "--no-ico", "--threads", "1"] + reps,
                "bvkit_meshes.csv",
            ),
            (
                [os.path.join(bench, "bvh_build"), "--csv", "--meshes", "none", "--threads", "1,2"]
                + reps,
                "bvkit_ico.csv",
            ),
        ]
        stream_b = []
        for peer in ("embree", "coal", "fcl"):
            exe = os.path.join(bench, f"bvh_peers_{peer}")
            if not os.path.exists(exe):
                print(f"# {peer}: {exe} not built (make bvh-peers, then re-run CMake): skipped")
                continue
            stream_b.append(([exe] + reps, f"peers_{peer}.csv"))

        def run_stream(cmds, with_python):
            for cmd, name in cmds:
                run_csv(cmd, os.path.join(args.out, name), log)
            if with_python:
                try:
                    python_vs_cpp(args.build, args.out, args.reps, log)
                except ImportError as e:
                    print(f"# Python comparison skipped: {e}")
                trueform_step(args.out, args.reps, log)

        if args.serial:
            run_stream(stream_a + stream_b, True)
        else:
            import threading

            t = threading.Thread(target=run_stream, args=(stream_a, False))
            t.start()
            run_stream(stream_b, True)
            t.join()
        with open(log_path, "w") as f:
            f.write("\n".join(log) + "\n")
    text = machine(log) + "\n\n" + tables(args.out)
    if args.no_docs:
        print(text + "\n\n" + trueform_tables(args.out, log))
        return
    doc = replace_section(open(DOC).read(), BEGIN, END, text)
    if TF_BEGIN in doc:
        doc = replace_section(doc, TF_BEGIN, TF_END, trueform_tables(args.out, log))
    with open(DOC, "w") as f:
        f.write(doc)
    print(f"wrote {DOC}")


if __name__ == "__main__":
    main()
