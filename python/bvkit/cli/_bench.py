"""``bvkit bench``: the paper's Section 4 suite (its Tables 1 to 5) on this machine.

Every timing is taken by the C++ loop ``_core.time_volume`` (python/bindings/
timing.cc): `warmup` untimed calls, then `reps` timed calls with
std::chrono::steady_clock and the GIL released, through the public API. We
report the median (JSON and CSV also hold min, max and mean; the paper
reported the mean of 20 repetitions after one warm-up). "Seq" is timing
target "seq": the scalar reference functions called directly (src/reference,
compiled without auto-vectorisation; no validation pass, as the paper's plain
loops), while the SIMD columns go through the public API (validation
included). Target "scalar" (the reference through the public API, with its
separate finite-check pass) can be added with --targets. Tables 2 and 3 run on
one thread, as the paper did. Points are timed as float32 (the paper's precision;
chair.ply is stored in float64 and is rounded for timing). Table 4 computes the
radii on the points in float64 scaled so that the AABB's longest side is 1, as the paper did.

Beside each figure for one of the paper's meshes (matched by file name) the
paper's figure and the ratio bvkit / paper. A mesh whose counts differ from the
paper's Table 1 is a substitute (marked *): its ratios compare different point
sets of similar size.

After the paper's tables, an OBB table (not in the paper): every method of
``bvkit.obb`` on each mesh, timed the same way on the best target, one
thread, beside the 26-DOP's time of Table 2, with each box's volume over the
axis-aligned box's (docs/obb.md has the comparison with the minimal box).

``--peers`` adds what Python users have today, timed in this process with a
Python loop (perf_counter; one warm-up, then up to `reps` runs, fewer when a
run is slow): numpy min/max, a numpy 26-DOP (``P @ N.T`` then min/max),
trimesh's minimum_nsphere (``bounding_sphere``), cyminiball when it is
installed, and Open3D's get_axis_aligned_bounding_box,
get_oriented_bounding_box (PCA) and get_minimal_oriented_bounding_box when
Open3D is installed (beside bvkit's AABB, PCA box and DiTO-26, with both
boxes' volumes); each beside bvkit's time for the same volume (best target,
one thread, timed once per mesh and kind) and the ratio peer / bvkit.
"""

from __future__ import annotations

import csv
import datetime
import io
import os
import platform
import sys
import time

import numpy as np

import bvkit
from bvkit import _core
from bvkit.cli import _kinds, _load, _paper

SCHEMA = "bvkit.bench/1"
TABLE2_KINDS = ("aabb", "kdop14", "kdop26")
TABLE3_KINDS = ("epos6", "epos14", "epos26", "ritter")
TABLE4_KINDS = ("exact", "epos6", "epos14", "epos26", "epos98", "ritter")
#: The oriented boxes' methods, in the OBB table's order (the trivial one last).
OBB_TABLE_METHODS = ("dito26", "dito14", "pca", "aabb")
#: Seconds of peer timing per (mesh, tool) after the warm-up, at most.
PEER_BUDGET_S = 0.5


class Shape:
    """One benchmark point set: name, float32 points, triangle count, paper status."""

    def __init__(self, name, points, n_t, file=None):
        self.name = name
        self.points = np.ascontiguousarray(points, dtype=np.float32)
        self.n_v = int(points.shape[0])
        self.n_t = int(n_t)
        self.file = file
        self.status = _paper.status(name, self.n_v, self.n_t)

    @property
    def label(self) -> str:
        return self.name + ("*" if self.status == "substitute" else "")


def default_meshes_dir():
    """$BVKIT_MESHES if set (it may name a missing folder: then the procedural suite), else None."""
    return os.environ.get("BVKIT_MESHES") or None


def load_shapes(folder) -> tuple:
    """([Shape], where they came from). folder None: $BVKIT_MESHES or the procedural suite."""
    if folder is None:
        folder = default_meshes_dir()
        if folder is None or not os.path.isdir(folder):
            from bvkit.cli import demo

            shapes = [Shape(name, pts, 0) for name, pts in demo.procedural_shapes()]
            why = "BVKIT_MESHES is not set" if folder is None else f"{folder} is missing"
            return shapes, f"procedural shapes ({why})"
    files = _load.mesh_files(folder)
    if not files:
        raise _load.CliError(f"{folder}: no mesh or .npy files in it")
    shapes = []
    for path in files:
        inp = _load.load(str(path))
        shapes.append(Shape(inp.name, inp.points, inp.n_triangles, str(path)))
    shapes.sort(key=lambda s: s.n_v)  # the paper's order: by size
    return shapes, f"{len(shapes)} meshes from {folder}"


def _stats(seconds) -> dict:
    ms = np.asarray(seconds) * 1e3
    return {
        "reps": int(ms.size),
        "median_ms": float(np.median(ms)),
        "min_ms": float(ms.min()),
        "max_ms": float(ms.max()),
        "mean_ms": float(ms.mean()),
    }


def _time(points, kind_name, target, threads, reps, warmup) -> dict:
    kind = _kinds.parse(kind_name)
    if kind.timer is not None:
        seconds = _core.time_volume(points, kind.timer, target, threads, reps, warmup)
    else:  # a kind the C++ loop does not know: timed from Python, Seq as target "scalar"
        target = "scalar" if target == "seq" else target
        seconds = _python_loop(lambda: kind.compute(points, target, threads), reps, warmup)
    return _stats(seconds)


def _python_loop(call, reps, warmup, budget_s=None) -> list:
    for _ in range(warmup):
        start = time.perf_counter()
        call()
        first = time.perf_counter() - start
    seconds = []
    for _ in range(reps):
        start = time.perf_counter()
        call()
        seconds.append(time.perf_counter() - start)
        if budget_s is not None and sum(seconds) + (first if warmup else 0) > budget_s:
            break
    return seconds


# ---------------------------------------------------------------------------
# Peers: what Python users use today.


def _peer_calls(points: np.ndarray) -> list:
    """[(tool, operation, bvkit kind it compares with, call, volume of its result or None)]
    available here."""
    p32 = points
    p64 = points.astype(np.float64)
    normals = np.asarray(bvkit.kdop_normals(26), dtype=np.float32)
    calls = [
        ("numpy", "min/max", "aabb", lambda: (p32.min(axis=0), p32.max(axis=0)), None),
        ("numpy", "P @ N.T 26-DOP", "kdop26", lambda: _numpy_kdop(p32, normals), None),
    ]
    try:
        import scipy.spatial  # noqa: F401  (trimesh's minimum_nsphere needs it)
        from trimesh import nsphere

        calls.append(
            ("trimesh", "bounding_sphere", "exact", lambda: nsphere.minimum_nsphere(p64), None)
        )
    except ImportError:
        pass
    try:
        import cyminiball

        calls.append(("cyminiball", "compute", "exact", lambda: cyminiball.compute(p64), None))
    except ImportError:
        pass
    calls += _open3d_calls(p64)
    return calls


def _open3d_calls(p64: np.ndarray) -> list:
    """Open3D's boxes of a PointCloud made once (the copy into it is not timed)."""
    try:
        import open3d
    except ImportError:  # not installed, or a system library it needs (libusb) is missing
        return []
    cloud = open3d.geometry.PointCloud(open3d.utility.Vector3dVector(p64))

    def volume(box):
        return float(box.volume())

    return [
        (
            "open3d",
            "get_axis_aligned_bounding_box",
            "aabb",
            cloud.get_axis_aligned_bounding_box,
            volume,
        ),
        ("open3d", "get_oriented_bounding_box", "obb:pca", cloud.get_oriented_bounding_box, volume),
        (
            "open3d",
            "get_minimal_oriented_bounding_box",
            "obb:dito26",
            cloud.get_minimal_oriented_bounding_box,
            volume,
        ),
    ]


def _bvkit_volume(points: np.ndarray, kind: str):
    """The volume of bvkit's box of `kind` ("aabb" or "obb:METHOD"), for the peers'
    volume column."""
    if kind == "aabb":
        return float(np.prod(bvkit.aabb(points).extents))
    if kind.startswith("obb:"):
        return float(bvkit.obb(points, kind[4:]).volume)
    return None


def _numpy_kdop(points, normals):
    projections = points @ normals.T
    return projections.min(axis=0), projections.max(axis=0)


def peer_tools() -> list:
    """Names of the peer tools importable here."""
    tiny = np.zeros((4, 3), np.float32)
    tiny[1, 0] = tiny[2, 1] = tiny[3, 2] = 1
    return sorted({tool for tool, *_ in _peer_calls(tiny)})


# ---------------------------------------------------------------------------
# The run.


def _machine() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "platform": platform.platform(),
    }


def plan(shapes, targets, threads_list, peers) -> int:
    """The number of measurements run() makes (for the progress bar)."""
    per = len(targets) * (len(TABLE2_KINDS) + len(TABLE3_KINDS)) + 2 + len(threads_list)
    return len(shapes) * (per + (4 if peers else 0))


def run(shapes, targets, threads_list, reps, warmup, peers=False, progress=None) -> dict:
    """Runs the suite; returns the JSON document (schema bvkit.bench/1)."""
    start = time.perf_counter()
    step = progress.update if progress is not None else (lambda n=1: None)
    best = targets[-1]
    timings, radii, obb_rows, peer_rows = [], [], [], []

    def record(table, shape, kind, target, threads):
        if progress is not None:
            progress.set_description(f"{shape.name} {kind} {target} x{threads}")
        row = {
            "table": table,
            "mesh": shape.name,
            "kind": kind,
            "target": target,
            "threads": threads,
        }
        row.update(_time(shape.points, kind, target, threads, reps, warmup))
        timings.append(row)
        step()
        return row

    for shape in shapes:
        for table, kinds in ((2, TABLE2_KINDS), (3, TABLE3_KINDS)):
            for kind in kinds:
                for target in targets:
                    record(table, shape, kind, target, 1)
        for threads in threads_list:
            record(5, shape, "kdop26", best, threads)

        box = bvkit.aabb(shape.points)
        scale = float(np.max(box.hi - box.lo))
        scaled = shape.points.astype(np.float64) / (scale if scale > 0 else 1.0)
        for method in TABLE4_KINDS:
            radii.append(
                {
                    "mesh": shape.name,
                    "method": method,
                    "scale": scale,
                    "radius": bvkit.sphere(scaled, method).radius,
                }
            )
        step()

        box_target = "scalar" if best == "seq" else best  # the boxes have no "seq" reference
        for method in OBB_TABLE_METHODS:
            if progress is not None:
                progress.set_description(f"{shape.name} obb:{method} {box_target}")
            row = {"mesh": shape.name, "method": method, "target": box_target, "threads": 1}
            row.update(_time(shape.points, f"obb:{method}", box_target, 1, reps, warmup))
            volume = bvkit.obb(shape.points, method, target=box_target, threads=1).volume
            row["volume"] = float(volume)
            obb_rows.append(row)
        step()

        if peers:
            ours = {}  # bvkit timed once per kind: one time for the same volume in the table
            for tool, operation, kind, call, volume_of in _peer_calls(shape.points):
                if progress is not None:
                    progress.set_description(f"{shape.name} {tool} {operation}")
                row = {"mesh": shape.name, "tool": tool, "operation": operation, "kind": kind}
                row.update(_stats(_python_loop(call, reps, 1, PEER_BUDGET_S)))
                if kind not in ours:
                    ours[kind] = _time(shape.points, kind, best, 1, reps, warmup)["median_ms"]
                row["bvkit_median_ms"] = ours[kind]
                row["ratio"] = row["median_ms"] / ours[kind]
                if volume_of is not None:
                    row["volume"] = volume_of(call())
                    row["bvkit_volume"] = _bvkit_volume(shape.points, kind)
                peer_rows.append(row)
            step(4)

    return {
        "schema": SCHEMA,
        "bvkit": bvkit.__version__,
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": _machine(),
        "settings": {
            "reps": reps,
            "warmup": warmup,
            "targets": list(targets),
            "threads": list(threads_list),
            "peers": bool(peers),
        },
        "meshes": [
            {"name": s.name, "file": s.file, "n_v": s.n_v, "n_t": s.n_t, "status": s.status}
            for s in shapes
        ],
        "timings": timings,
        "radii": radii,
        "obb": obb_rows,
        "peers": peer_rows,
        "wall_s": time.perf_counter() - start,
    }


# ---------------------------------------------------------------------------
# Output.


def _ms(value) -> str:
    if value is None:
        return "—"
    return f"{value:.4f}" if value < 0.01 else f"{value:.3f}"


def _x(value) -> str:
    return "—" if value is None else f"{value:.2f}"


def _md(header, rows, text_columns=3) -> str:
    rule = "|".join("---" if i < text_columns else "---:" for i in range(len(header)))
    lines = ["| " + " | ".join(header) + " |", "|" + rule + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _lookup(doc):
    return {
        (t["table"], t["mesh"], t["kind"], t["target"], t["threads"]): t["median_ms"]
        for t in doc["timings"]
    }


def _ratio(ours, paper):
    return None if ours is None or paper is None or paper == 0 else ours / paper


def _label(mesh):
    return mesh["name"] + ("*" if mesh["status"] == "substitute" else "")


def table1(doc) -> str:
    rows = []
    for m in doc["meshes"]:
        paper = _paper.TABLE1.get(m["name"])
        rows.append(
            [
                _label(m),
                m["n_v"],
                m["n_t"] or "—",
                paper[1] if paper else "—",
                paper[2] if paper else "—",
                m["status"] or "—",
            ]
        )
    return "Table 1: meshes (n_v vertices as stored, n_t triangles; * = substitute)\n\n" + _md(
        ["mesh", "n_v", "n_t", "paper n_v", "paper n_t", "status"], rows, 1
    )


def _speed_table(doc, number, kinds, paper_table, title) -> str:
    times = _lookup(doc)
    simd = [t for t in doc["settings"]["targets"] if t != "seq"]
    header = ["mesh", "BV", "", "Seq ms"] + [c for t in simd for c in (f"{t} ms", "S")]
    rows = []
    for m in doc["meshes"]:
        for kind in kinds:
            seq = times.get((number, m["name"], kind, "seq", 1))
            ours = [seq] + [times.get((number, m["name"], kind, t, 1)) for t in simd]
            label = _kinds.parse(kind).label
            row = [_label(m), label, "bvkit", _ms(seq)]
            for value in ours[1:]:
                row += [_ms(value), _x(seq / value if seq and value else None)]
            rows.append(row)
            paper = paper_table.get(m["name"], {}).get(kind)
            # the paper's 4-wide SSE sits under our first SIMD column (not "scalar")
            sse = next((i for i, t in enumerate(simd) if t != "scalar"), None)
            if paper and sse is not None:
                p_seq, p_sse, p_s = paper
                ours_sse = ours[1 + sse]
                s_ours = seq / ours_sse if seq and ours_sse else None
                paper_row = ["", "", "paper", _ms(p_seq)] + ["", ""] * len(simd)
                ratio_row = ["", "", "ratio", _x(_ratio(seq, p_seq))] + ["", ""] * len(simd)
                paper_row[4 + 2 * sse : 6 + 2 * sse] = [_ms(p_sse), _x(p_s)]
                ratio_row[4 + 2 * sse : 6 + 2 * sse] = [
                    _x(_ratio(ours_sse, p_sse)),
                    _x(_ratio(s_ours, p_s)),
                ]
                rows += [paper_row, ratio_row]
    note = (
        f"{title}: median ms of {doc['settings']['reps']} reps after "
        f"{doc['settings']['warmup']} warm-up, one thread; Seq = the scalar reference "
        "functions called directly, the other columns the public API on that target; "
        "S = Seq / target. "
        "paper: the paper's Seq, 4-wide SSE (under the first SIMD column) and S; "
        "ratio = bvkit / paper (times: below 1 is faster than the paper; S: above 1 is a "
        "larger speed-up)"
    )
    return note + "\n\n" + _md(header, rows)


def table4(doc) -> str:
    radius = {(r["mesh"], r["method"]): r["radius"] for r in doc["radii"]}
    labels = [("exact", "Optimal")] + [(k, _kinds.parse(k).label) for k in TABLE4_KINDS[1:]]
    rows = []
    for m in doc["meshes"]:
        ours = [radius.get((m["name"], k)) for k, _ in labels]
        rows.append([_label(m), "bvkit"] + [f"{r:.5f}" for r in ours])
        paper = _paper.TABLE4.get(m["name"])
        if paper:
            seq = [paper.get(k, (None, None))[0] for k, _ in labels]
            rows.append(["", "paper (Seq)"] + [f"{p:.5f}" if p else "—" for p in seq])
            rows.append(["", "ratio"] + [f"{o / p:.4f}" if p else "—" for o, p in zip(ours, seq)])
    note = (
        "Table 4: radii with the mesh scaled so its AABB's longest side is 1 (identical on "
        "every target); Optimal = exact minimum sphere; ratio = bvkit / paper"
    )
    return note + "\n\n" + _md(["mesh", ""] + [name for _, name in labels], rows, 2)


def table5(doc) -> str:
    times = _lookup(doc)
    best = doc["settings"]["targets"][-1]
    counts = sorted(set(doc["settings"]["threads"]) | {1, 2, 4})
    run_counts = doc["settings"]["threads"]
    header = ["mesh", ""] + [f"{c} thr ms" for c in counts] + ["S max"]
    rows = []
    for m in doc["meshes"]:
        ours = {c: times.get((5, m["name"], "kdop26", best, c)) for c in run_counts}
        one = ours.get(1)
        top = ours.get(max(run_counts))
        rows.append(
            [_label(m), f"bvkit {best}"]
            + [_ms(ours.get(c)) if c in ours else "—" for c in counts]
            + [_x(one / top if one and top else None)]
        )
        paper = _paper.TABLE5.get(m["name"])
        if paper:
            rows.append(
                ["", "paper SSE"]
                + [_ms(paper.get(c)) for c in counts]
                + [_x(paper[1] / paper[max(paper)])]
            )
            rows.append(
                ["", "ratio"]
                + [_x(_ratio(ours.get(c), paper.get(c))) if c in ours else "—" for c in counts]
                + [""]
            )
    note = (
        f"Table 5: 26-DOP on {best} with 1..N threads, median ms; S max = 1 thread / most "
        "threads; the paper used 4-wide SSE and OpenMP on 4 cores; ratio = bvkit / paper"
    )
    return note + "\n\n" + _md(header, rows, 2)


def obb_table(doc) -> str:
    best = doc["obb"][0]["target"]
    kdop = _lookup(doc)
    rows = []
    for m in doc["meshes"]:
        by_method = {r["method"]: r for r in doc["obb"] if r["mesh"] == m["name"]}
        aabb = by_method.get("aabb")
        for method in OBB_TABLE_METHODS:
            r = by_method.get(method)
            if r is None:
                continue
            k26 = kdop.get((2, m["name"], "kdop26", r["target"], 1))
            vs_aabb = r["volume"] / aabb["volume"] if aabb and aabb["volume"] > 0 else None
            rows.append(
                [
                    _label(m),
                    method,
                    _ms(r["median_ms"]),
                    _x(_ratio(r["median_ms"], k26)),
                    f"{r['volume']:.6g}",
                    "—" if vs_aabb is None else f"{vs_aabb:.3f}",
                ]
            )
    note = (
        f"OBB (not in the paper): bvkit.obb on {best}, one thread, median ms of "
        f"{doc['settings']['reps']} reps; vs 26-DOP = time / Table 2's 26-DOP on {best}; "
        "volume / AABB = the box's volume over the axis-aligned box's (below 1 is tighter)"
    )
    header = ["mesh", "method", "ms", "vs 26-DOP", "volume", "volume / AABB"]
    return note + "\n\n" + _md(header, rows, 2)


def peers_table(doc) -> str:
    label = {m["name"]: _label(m) for m in doc["meshes"]}
    rows = [
        [
            label[r["mesh"]],
            f"{r['tool']} {r['operation']}",
            _kinds.parse(r["kind"]).label,
            _ms(r["median_ms"]),
            r["reps"],
            _ms(r["bvkit_median_ms"]),
            f"{r['ratio']:.1f}x",
            f"{r['volume'] / r['bvkit_volume']:.3f}" if r.get("bvkit_volume") else "—",
        ]
        for r in doc["peers"]
    ]
    best = doc["settings"]["targets"][-1]
    note = (
        f"Peers: the same float32 points, median ms (peer: Python loop, up to "
        f"{doc['settings']['reps']} reps, fewer when slow); bvkit on {best}, one thread; "
        "ratio = peer / bvkit (how many times faster bvkit is); volume ratio = the peer's "
        "box volume / bvkit's (below 1: the peer's box is tighter)"
    )
    tools = {r["tool"] for r in doc["peers"]}
    missing = [f"{tool} not installed" for tool in ("cyminiball", "open3d") if tool not in tools]
    if missing:
        note += " (" + "; ".join(missing) + ")"
    header = ["mesh", "peer", "BV", "peer ms", "reps", "bvkit ms", "ratio", "volume ratio"]
    return note + "\n\n" + _md(header, rows)


def markdown(doc, source="") -> str:
    """The tables as Markdown (readable as plain text too)."""
    s = doc["settings"]
    head = [
        f"bvkit {doc['bvkit']} bench: {source}".rstrip(": "),
        (
            f"{doc['machine']['cpu']}, {doc['machine']['cores']} cores; "
            f"targets {', '.join(s['targets'])}; "
            f"{s['reps']} reps after {s['warmup']} warm-up; {doc['date']}"
        ),
    ]
    parts = [
        "\n".join(head),
        table1(doc),
        _speed_table(doc, 2, TABLE2_KINDS, _paper.TABLE2, "Table 2: AABB and k-DOPs"),
        _speed_table(doc, 3, TABLE3_KINDS, _paper.TABLE3, "Table 3: spheres"),
        table4(doc),
        table5(doc),
    ]
    if doc.get("obb"):
        parts.append(obb_table(doc))
    if doc["peers"]:
        parts.append(peers_table(doc))
    parts.append(f"wall time {doc['wall_s']:.1f} s")
    return "\n\n".join(parts)


CSV_COLUMNS = [
    "table",
    "mesh",
    "kind",
    "target",
    "threads",
    "reps",
    "median_ms",
    "min_ms",
    "max_ms",
    "mean_ms",
    "value",
]


def as_csv(doc) -> str:
    """Every measurement as one row: tables 2, 3 and 5 (times), 4 (value = radius), obb (times,
    value = volume), peers."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for t in doc["timings"]:
        writer.writerow(
            [
                t["table"],
                t["mesh"],
                t["kind"],
                t["target"],
                t["threads"],
                t["reps"],
                t["median_ms"],
                t["min_ms"],
                t["max_ms"],
                t["mean_ms"],
                "",
            ]
        )
    for r in doc["radii"]:
        writer.writerow([4, r["mesh"], r["method"], "", "", "", "", "", "", "", r["radius"]])
    for o in doc.get("obb", []):
        writer.writerow(
            [
                "obb",
                o["mesh"],
                f"obb:{o['method']}",
                o["target"],
                o["threads"],
                o["reps"],
                o["median_ms"],
                o["min_ms"],
                o["max_ms"],
                o["mean_ms"],
                o["volume"],
            ]
        )
    for p in doc["peers"]:
        writer.writerow(
            [
                "peers",
                p["mesh"],
                f"{p['tool']}:{p['operation']}",
                "",
                1,
                p["reps"],
                p["median_ms"],
                p["min_ms"],
                p["max_ms"],
                p["mean_ms"],
                p["ratio"],
            ]
        )
    return buffer.getvalue()


def progress_bar(total: int):
    """A tqdm bar on stderr when it is a terminal, else None."""
    if not sys.stderr.isatty():
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, file=sys.stderr, unit="run", leave=False, dynamic_ncols=True)
