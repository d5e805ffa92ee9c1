"""``bvkit bench --bvh``: hierarchy build and refit times of every volume type, beside the peers.

For each mesh: bvkit.bvh of every volume type (or those --bvh names) with
split median and sah, at each --threads count (default 1), and, where they are
installed, Coal's OBB and OBBRSS trees and python-fcl's OBBRSS tree (their
Python APIs, one thread, their own split) and trueform's tree (its build, the
anchor for bvkit's AABB SAH build: one CPU when --threads has 1, every CPU when
it has more). All cases of a mesh are timed in interleaved rounds (one build of
each, then one refit of each, per round; one warm-up round), median process CPU
time (wall time and spread beside it); every ratio comes from the same run.
Schema of --format json: ``bvkit.bench.bvh/1`` (docs/cli.md).
"""

from __future__ import annotations

import datetime
import io
import os
import time
from pathlib import Path

import numpy as np

import bvkit
from bvkit._bvh import BVH_SPLITS
from bvkit.cli import _bvh_peers, _load

SCHEMA = "bvkit.bench.bvh/1"
#: The volume types timed by default (issue 21's list; kdop98 and epos98 on request).
DEFAULT_VOLUMES = (
    "aabb",
    "kdop6",
    "kdop14",
    "kdop18",
    "kdop26",
    "sphere:ritter",
    "sphere:epos6",
    "sphere:epos14",
    "sphere:epos26",
    "sphere:exact",
    "obb:dito26",
    "obb:dito14",
    "obb:pca",
)
#: The default meshes of $BVKIT_MESHES: small, middle and the issue's anchor (a quick run).
QUICK_MESHES = ("frog", "bunny", "hand")
#: The default repetitions (the paper suite's 20 would take minutes here).
DEFAULT_REPS = 5
#: Which bvkit tree each peer's build is compared with, in order of preference.
_COMPARE = {
    ("coal", "OBB"): [("obb:dito26", "median"), ("kdop26", "median"), ("aabb", "median")],
    ("coal", "OBBRSS"): [("obb:dito26", "median"), ("kdop26", "median"), ("aabb", "median")],
    ("python-fcl", "OBBRSS"): [("obb:dito26", "median"), ("kdop26", "median"), ("aabb", "median")],
    ("trueform", "tree"): [("aabb", "sah"), ("aabb", "median")],
}
PEERS = ("coal", "python-fcl", "trueform")


def volumes(text) -> list:
    """The --bvh value: "all" (DEFAULT_VOLUMES) or comma-separated bvkit.bvh volume names."""
    if text in (None, "", "all"):
        return list(DEFAULT_VOLUMES)
    names = [n for n in text.replace(",", " ").split() if n]
    for n in names:
        if n not in bvkit.BVH_VOLUMES:
            raise _load.CliError(
                f"--bvh: unknown volume {n!r}; expected 'all' or some of "
                f"{', '.join(bvkit.BVH_VOLUMES)}"
            )
    return names


class Mesh:
    def __init__(self, name, vertices, faces, file=None):
        self.name, self.vertices, self.faces, self.file = name, vertices, faces, file


def load_mesh(path) -> Mesh:
    """One mesh file (CliError when it is unreadable or has no triangles)."""
    inp = _load.load(str(path))
    if inp.triangles is None:
        raise _load.CliError(f"{path}: no triangles (a hierarchy needs a mesh)")
    return Mesh(inp.name, inp.points, inp.triangles, str(path))


def load_meshes(spec) -> tuple:
    """([Mesh], where they came from). spec: None (QUICK_MESHES of $BVKIT_MESHES, else an
    icosphere), "all" (every mesh of $BVKIT_MESHES), a folder (every mesh in it), or
    comma-separated files or names of $BVKIT_MESHES."""
    folder = os.environ.get("BVKIT_MESHES")
    if spec is None or spec == "all":
        if not folder or not os.path.isdir(folder):
            from bvkit._meshes import _icosphere

            v, f = _icosphere(5)
            why = "BVKIT_MESHES is not set" if not folder else f"{folder} is missing"
            return [Mesh("icosphere", np.asarray(v), np.asarray(f))], f"an icosphere ({why})"
        files = _load.mesh_files(folder)
        if spec is None:
            quick = [p for p in files if p.stem in QUICK_MESHES]
            files = quick or files
            what = "the quick subset" if quick else "every mesh"
            return [load_mesh(p) for p in files], f"{what} of {folder} (--meshes all: every one)"
        return [load_mesh(p) for p in files], f"every mesh of {folder}"
    if os.path.isdir(spec):
        files = [p for p in _load.mesh_files(spec) if p.suffix != ".npy"]
        if not files:
            raise _load.CliError(f"{spec}: no mesh files in it")
        return [load_mesh(p) for p in files], f"{len(files)} meshes from {spec}"
    meshes = []
    for part in [p for p in spec.split(",") if p]:
        path = Path(part)
        if not path.exists() and folder:
            matches = [p for p in _load.mesh_files(folder) if p.stem == part]
            if matches:
                path = matches[0]
        if not path.exists():
            where = f" (nor a mesh of $BVKIT_MESHES={folder})" if folder else ""
            raise _load.CliError(f"--meshes: {part}: no such file{where}")
        meshes.append(load_mesh(path))
    return meshes, ", ".join(m.file for m in meshes)


def _peer_cases(mesh, threads_list, skip):
    from bvkit.cli import _bvh_trueform

    cases, notes = [], []
    for name, make in (
        ("coal", lambda: _bvh_peers.coal_cases(mesh.vertices, mesh.faces)),
        ("python-fcl", lambda: _bvh_peers.fcl_cases(mesh.vertices, mesh.faces)),
        (
            "trueform",
            lambda: _bvh_trueform.trueform_cases(
                _bvh_peers.stored_dtype(np.asarray(mesh.vertices)), mesh.faces, threads_list
            ),
        ),
    ):
        if name in skip:
            continue
        found, note = make()
        cases += found
        if note:
            notes.append(note)
    return cases, notes


def _load_avg() -> list:
    return [round(x, 2) for x in os.getloadavg()]


def _num(x):
    """x as a JSON number, or None for a missing (NaN) one."""
    return None if x is None or x != x else float(x)


def _row_json(mesh, n_t, row) -> dict:
    b, r = row["build"], row["refit"]
    return {
        "mesh": mesh,
        "triangles": n_t,
        "system": row["system"],
        "tree": row["tree"],
        "split": row["split"],
        "threads": row["threads"],
        "reps": b.reps,
        "build_cpu_ms": _num(b),
        "build_wall_ms": _num(b.wall),
        "build_spread": _num(b.spread),
        "refit_cpu_ms": _num(r),
        "refit_wall_ms": _num(r.wall),
        "refit_spread": _num(r.spread),
        "bytes_per_triangle": _num(row["bytes_per_triangle"]),
    }


def _ratios(rows) -> list:
    """Peer / bvkit for each peer tree, from the same mesh's run (build; refit where both
    have one). bvkit's tree at the peer's thread count (1), and for trueform on N CPUs the
    wall times against bvkit on N threads, where that was run."""
    out = []
    by = {(r["mesh"], r["system"], r["tree"], r["split"], r["threads"]): r for r in rows}
    for r in rows:
        prefs = _COMPARE.get((r["system"], r["tree"]))
        if not prefs:
            continue
        for bv, split in prefs:
            ours = by.get((r["mesh"], "bvkit", bv, split, r["threads"]))
            if ours is not None:
                break
        else:
            continue
        wall = r["threads"] > 1
        peer_ms = r["build_wall_ms"] if wall else r["build_cpu_ms"]
        our_ms = ours["build_wall_ms"] if wall else ours["build_cpu_ms"]
        refit = None
        if r["refit_cpu_ms"] is not None and ours["refit_cpu_ms"]:
            refit = r["refit_cpu_ms"] / ours["refit_cpu_ms"]
        out.append(
            {
                "mesh": r["mesh"],
                "peer": f"{r['system']} {r['tree']}",
                "threads": r["threads"],
                "bvkit": f"{bv} {split}",
                "time": "wall" if wall else "cpu",
                "peer_build_ms": peer_ms,
                "bvkit_build_ms": our_ms,
                "build_ratio": peer_ms / our_ms if our_ms else None,
                "refit_ratio": refit,
            }
        )
    return out


def run(meshes, bvs, splits, threads_list, reps, warmup=1, skip=(), progress=None) -> dict:
    """Times every case of every mesh; returns the JSON document (schema bvkit.bench.bvh/1)."""
    start = time.perf_counter()
    meshes = sorted(meshes, key=lambda m: len(m.faces))  # by size, as the paper's tables
    rows, notes, loads = [], [], [_load_avg()]
    for mesh in meshes:
        n_t = len(mesh.faces)
        cases = _bvh_peers.bvkit_cases(mesh.vertices, mesh.faces, bvs, splits, threads_list)
        peer_cases, peer_notes = _peer_cases(mesh, threads_list, skip)
        for note in peer_notes:
            if note not in notes:
                notes.append(note)
        cases += peer_cases
        try:
            step = None
            if progress is not None:

                def step(label, name=mesh.name):
                    progress(f"{name} {label}")

            timed = _bvh_peers.interleave(cases, reps, n_t, warmup, step)
        finally:
            for c in cases:
                c.close()
        rows += [_row_json(mesh.name, n_t, r) for r in timed]
        loads.append(_load_avg())
    return {
        "schema": SCHEMA,
        "bvkit": bvkit.__version__,
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": {"cpu": _cpu(), "cores": os.cpu_count()},
        "settings": {
            "reps": reps,
            "warmup": warmup,
            "threads": list(threads_list),
            "volumes": list(bvs),
            "splits": list(splits),
        },
        "meshes": [
            {"name": m.name, "file": m.file, "n_v": len(m.vertices), "n_t": len(m.faces)}
            for m in meshes
        ],
        "rows": rows,
        "ratios": _ratios(rows),
        "skipped": notes,
        "load": loads,
        "wall_s": time.perf_counter() - start,
    }


def _cpu() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    import platform

    return platform.machine()


# ---------------------------------------------------------------------------
# Output.


def _f(x, digits=1) -> str:
    if x is None or x != x:
        return "—"
    if x >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}f}" if x >= 1 else f"{x:.{digits + 2}f}"


def _md(header, rows, text_columns) -> str:
    rule = "|".join("---" if i < text_columns else "---:" for i in range(len(header)))
    return "\n".join(
        ["| " + " | ".join(header) + " |", "|" + rule + "|"]
        + ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    )


def _matrix(doc, field, title, digits=1, spread=None) -> str:
    names = [m["name"] for m in doc["meshes"]]
    by = {
        (r["mesh"], r["tree"], r["split"], r["threads"]): r
        for r in doc["rows"]
        if r["system"] == "bvkit"
    }
    rows = []
    for threads in doc["settings"]["threads"]:
        for bv in doc["settings"]["volumes"]:
            for split in doc["settings"]["splits"]:
                cells = []
                for m in names:
                    r = by.get((m, bv, split, threads))
                    v = None if r is None else r[field]
                    cell = _f(v, digits)
                    wall = field.replace("_cpu_", "_wall_")
                    if threads > 1 and r is not None and wall != field:
                        cell += f" ({_f(r[wall], digits)} wall)"  # what threads change
                    if spread and r is not None and r[spread] is not None and v is not None:
                        cell += f" ±{r[spread]:.2f}"
                    cells.append(cell)
                rows.append([bv, split, threads] + cells)
    return title + "\n\n" + _md(["bv", "split", "threads"] + names, rows, 3)


def peers_table(doc) -> str:
    rows = []
    for r in doc["rows"]:
        if r["system"] == "bvkit":
            continue
        rows.append(
            [
                r["mesh"],
                f"{r['system']} {r['tree']}",
                r["split"],
                r["threads"],
                _f(r["build_cpu_ms"]),
                _f(r["build_wall_ms"]),
                f"{r['build_spread']:.2f}",
                _f(r["refit_cpu_ms"], 2),
                _f(r["bytes_per_triangle"], 0),
            ]
        )
    header = [
        "mesh",
        "peer tree",
        "split",
        "threads",
        "build CPU ms",
        "wall ms",
        "spread",
        "refit CPU ms",
        "bytes/tri",
    ]
    note = (
        "Peers (their Python APIs; input converted once, outside the timing): Coal's and FCL's "
        "split is the mean on the longest axis; trueform's own tree (threads = the CPUs its "
        "worker process may use: pinned to one CPU, or all); spread = (max - min) / median"
    )
    return note + "\n\n" + _md(header, rows, 4)


def ratios_table(doc) -> str:
    rows = [
        [
            r["mesh"],
            r["peer"],
            r["threads"],
            r["bvkit"],
            r["time"],
            _f(r["peer_build_ms"]),
            _f(r["bvkit_build_ms"]),
            "—" if r["build_ratio"] is None else f"{r['build_ratio']:.2f}",
            "—" if r["refit_ratio"] is None else f"{r['refit_ratio']:.2f}",
        ]
        for r in doc["ratios"]
    ]
    header = [
        "mesh",
        "peer",
        "threads",
        "bvkit tree",
        "time",
        "peer ms",
        "bvkit ms",
        "build peer / bvkit",
        "refit peer / bvkit",
    ]
    note = (
        "Ratios from the same run (above 1: bvkit faster). Coal and FCL against bvkit's "
        "OBB (DiTO-26) median tree where timed; trueform against bvkit's AABB SAH tree "
        "(issue 21's goal: at least 1); on more than one thread, wall times"
    )
    return note + "\n\n" + _md(header, rows, 5)


def markdown(doc, source) -> str:
    s = doc["settings"]
    head = (
        f"bvkit {doc['bvkit']} bench --bvh: {source}\n"
        f"{doc['machine']['cpu']}, {doc['machine']['cores']} cores; median process CPU "
        f"time of {s['reps']} interleaved rounds after {s['warmup']} warm-up; "
        f"load averages {' -> '.join('/'.join(str(x) for x in v) for v in doc['load'])}; "
        f"{doc['date']}"
    )
    meshes = ", ".join(f"{m['name']} ({m['n_t']} triangles)" for m in doc["meshes"])
    parts = [
        head,
        "Meshes: " + meshes,
        _matrix(
            doc,
            "build_cpu_ms",
            "BVH build, bvkit.bvh (leaf size 4), CPU ms ± spread ((max - min) / median)",
            spread="build_spread",
        ),
        _matrix(
            doc,
            "refit_cpu_ms",
            "BVH refit to moved vertices, CPU ms ± spread",
            digits=2,
            spread="refit_spread",
        ),
        _matrix(
            doc,
            "bytes_per_triangle",
            "Bytes per triangle of each tree (Bvh.nbytes: nodes, volumes, primitive order, faces)",
            digits=0,
        ),
    ]
    if any(r["system"] != "bvkit" for r in doc["rows"]):
        parts += [peers_table(doc), ratios_table(doc)]
    parts += [f"# {n}" for n in doc["skipped"]]
    parts.append(f"wall time {doc['wall_s']:.1f} s")
    return "\n\n".join(parts)


CSV_COLUMNS = [
    "mesh",
    "triangles",
    "system",
    "tree",
    "split",
    "threads",
    "reps",
    "build_cpu_ms",
    "build_wall_ms",
    "build_spread",
    "refit_cpu_ms",
    "refit_wall_ms",
    "refit_spread",
    "bytes_per_triangle",
]


def as_csv(doc) -> str:
    import csv

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for r in doc["rows"]:
        writer.writerow(["" if r[c] is None else r[c] for c in CSV_COLUMNS])
    return buffer.getvalue()


def main(args, write) -> int:
    """The ``bench --bvh`` command: args from _main's bench parser, write(text, out)."""
    bvs = volumes(args.bvh)
    if args.targets:
        raise _load.CliError("--targets does not apply to --bvh (trees build on the best target)")
    threads = [1]
    if args.threads:
        threads = _load.thread_list(args.threads)
    if args.warmup < 0:
        raise _load.CliError("--warmup must be >= 0")
    reps = args.reps or DEFAULT_REPS
    meshes, source = load_meshes(args.meshes)
    progress = None
    bar = None
    import sys

    if sys.stderr.isatty():
        try:
            from tqdm import tqdm

            bar = tqdm(file=sys.stderr, leave=False, dynamic_ncols=True, bar_format="{desc}")

            def progress(label):
                bar.set_description_str(label)
        except ImportError:
            pass
    try:
        doc = run(meshes, bvs, BVH_SPLITS[::-1], threads, reps, args.warmup, (), progress)
    finally:
        if bar is not None:
            bar.close()
    doc["source"] = source
    if args.format == "json":
        import json

        text = json.dumps(doc, indent=1)
    elif args.format == "csv":
        text = as_csv(doc).rstrip("\n")
    else:
        text = markdown(doc, source)
    write(text, args.out)
    return 0
