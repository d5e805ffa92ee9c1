"""``bvkit bench --collide``: issue 22's collision case, bvkit beside the anchors installed here.

Each mesh against a copy of itself shifted by 10% of its largest extent
along x, in two cases: the copy only shifted ("identity"), and the copy also
turned by one fixed random rotation about its own center ("rotated"). b's
motion into a's frame is given to every system as a transform; no tree is
rebuilt for a case. Timed: every intersecting triangle pair ("all") and
whether there is one ("first").

- bvkit: ``bvkit.collide`` on kdop18, kdop26, aabb, obb:dito26 and
  sphere:epos26 trees, threads=1 (all pairs, and first=True).
- python-fcl (``import fcl``): ``fcl.collide`` on OBBRSS BVHModels (the only
  tree it exposes), num_max_contacts unlimited (and 1 for the first hit).
- Coal (``import coal``): ``coal.collide`` on OBBRSS models with the default
  request (break_distance 1e-3, an absolute length) and with break_distance=0;
  num_max_contacts unlimited (and 1, break_distance 0, for the first hit).
- trueform (``import trueform``, benchmark use only: its licence is
  non-commercial, so it is imported here and nowhere else in bvkit):
  ``gather_intersecting_ids(a, b)`` for all pairs and ``intersects(a, b)``
  for the first hit, on float64 and on float32 meshes.

A peer that is not installed is skipped with a message. Rounds are
interleaved (every system once per round); each figure is the median of the
rounds' process CPU times (a first-hit round is the mean of a batch of calls,
as one call is a few microseconds), with the min-max spread, and the ratios
are to bvkit's fastest tree of the same case in the same run. The process is
pinned to one core while it runs, so that a peer built on a thread pool
(trueform's oneTBB) runs on one thread too.

Pair sets: every bvkit tree must give the same set (checked). Where a peer's
set differs, each differing pair (at most ``CHECK_CAP`` per peer and case,
in sorted order) is decided by ``_exact_pairs.triangles_intersect``, an exact
rational test independent of bvkit's C++, on the configuration all are
judged on: a's vertices and b's vertices moved as ``R v + t`` in double
(``_exact_pairs.moved_vertices``). A peer that works in float32 is judged on
the same float64 configuration (the question is what the input's triangles
do).
"""

from __future__ import annotations

import datetime
import os
import time

import numpy as np

import bvkit
from bvkit.cli import _exact_pairs, _load

SCHEMA = "bvkit.bench.collide/1"
VOLUMES = ("kdop18", "kdop26", "aabb", "obb:dito26", "sphere:epos26")
#: Differing pairs decided exactly per peer and case, at most (a few ms each).
CHECK_CAP = 300
#: The rotated case's rotation: a uniform random one from this seed.
ROTATION_SEED = 2026
#: First-hit calls per round (their mean is the round's time).
FIRST_BATCH = 20
#: A system whose calls have taken this many CPU seconds in a case gets no more rounds.
ROW_BUDGET_S = 6.0
DEFAULT_MESH = "hand.ply"


def random_rotation(seed: int = ROTATION_SEED) -> np.ndarray:
    """A rotation matrix from a normalised Gaussian quaternion (uniform on SO(3))."""
    w, x, y, z = (q := np.random.default_rng(seed).normal(size=4)) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def cases(vertices: np.ndarray, shift_fraction: float = 0.1) -> list:
    """[(name, R, t)]: b's motion into a's frame for the identity and the rotated case."""
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    shift = np.array([shift_fraction * float((hi - lo).max()), 0.0, 0.0])
    center = (lo + hi) / 2
    r = random_rotation()
    return [("identity", np.eye(3), shift), ("rotated", r, center + shift - r @ center)]


def mesh_paths(spec) -> list:
    """The meshes to run: --meshes as comma-separated files and folders (a folder gives its
    hand.ply, else its files); default hand.ply in $BVKIT_MESHES."""
    if not spec:
        folder = os.environ.get("BVKIT_MESHES")
        path = os.path.join(folder, DEFAULT_MESH) if folder else None
        if path is None or not os.path.isfile(path):
            why = "BVKIT_MESHES is not set" if folder is None else f"no {path}"
            raise _load.CliError(f"bench --collide: {why}; name meshes with --meshes FILE,...")
        return [path]
    paths = []
    for item in spec:
        if os.path.isdir(item):
            default = os.path.join(item, DEFAULT_MESH)
            paths += (
                [default] if os.path.isfile(default) else [str(p) for p in _load.mesh_files(item)]
            )
        else:
            paths.append(item)
    return paths


class _Row:
    """One timed system: label, mode ('all' or 'first'), the call, and how to read its result."""

    def __init__(self, label, mode, call, read, peer=None):
        self.label, self.mode, self.call, self.read, self.peer = label, mode, call, read, peer
        self.times, self.result = [], None

    def time_once(self):
        batch = FIRST_BATCH if self.mode == "first" else 1
        start = time.process_time()
        for _ in range(batch):
            out = self.call()
        self.times.append((time.process_time() - start) / batch)
        self.result = out


def _bvkit_rows(v, f, motion) -> list:
    rows = []
    for bv in VOLUMES:
        tree = bvkit.bvh(v, f, bv=bv, threads=1)  # b is the same mesh: one tree serves both
        rows.append(
            _Row(
                f"bvkit {bv}",
                "all",
                lambda t=tree: bvkit.collide(t, t, transform=motion, threads=1),
                lambda out: {tuple(p) for p in out.tolist()},
            )
        )
        rows.append(
            _Row(
                f"bvkit {bv}",
                "first",
                lambda t=tree: bvkit.collide(t, t, transform=motion, first=True, threads=1),
                bool,
            )
        )
    return rows


def _fcl_rows(v, f, motion, models) -> list:
    import fcl

    if "fcl" not in models:
        model = fcl.BVHModel()
        model.beginModel(len(v), len(f))
        model.addSubModel(v, f)
        model.endModel()
        models["fcl"] = model
    a = fcl.CollisionObject(models["fcl"], fcl.Transform())
    b = fcl.CollisionObject(models["fcl"], fcl.Transform(motion[0], motion[1]))

    def run(limit):
        result = fcl.CollisionResult()
        fcl.collide(a, b, fcl.CollisionRequest(num_max_contacts=limit), result)
        return result

    return [
        _Row(
            "python-fcl OBBRSS",
            "all",
            lambda: run(2**31 - 1),
            lambda r: {(c.b1, c.b2) for c in r.contacts},
            "python-fcl",
        ),
        _Row("python-fcl OBBRSS", "first", lambda: run(1), lambda r: r.is_collision, "python-fcl"),
    ]


def _coal_rows(v, f, motion, models) -> list:
    import coal

    if "coal" not in models:
        model = coal.BVHModelOBBRSS()
        model.beginModel(len(f), len(v))
        model.addVertices(v)
        model.addTriangles(f)
        model.endModel()
        models["coal"] = model
    model, ta, tb = models["coal"], coal.Transform3s(), coal.Transform3s(motion[0], motion[1])

    def run(limit, break_distance):
        request = coal.CollisionRequest()
        request.num_max_contacts = limit
        if break_distance is not None:
            request.break_distance = break_distance
        result = coal.CollisionResult()
        coal.collide(model, ta, model, tb, request, result)
        return result

    pairs = lambda r: {(c.b1, c.b2) for c in r.getContacts()}  # noqa: E731
    return [
        _Row("Coal OBBRSS default", "all", lambda: run(2**31 - 1, None), pairs, "coal"),
        _Row("Coal OBBRSS break_distance=0", "all", lambda: run(2**31 - 1, 0.0), pairs, "coal"),
        _Row(
            "Coal OBBRSS break_distance=0",
            "first",
            lambda: run(1, 0.0),
            lambda r: r.isCollision(),
            "coal",
        ),
    ]


def _trueform_rows(v, f, motion, models) -> list:
    import trueform  # benchmark only (non-commercial licence): nothing of it is copied

    rows = []
    for dtype, name in ((np.float64, "float64"), (np.float32, "float32")):
        key = f"trueform-{name}"
        if key not in models:
            models[key] = trueform.Mesh(f.astype(np.int32), v.astype(dtype))
            models[key].build_tree()
        a = models[key]
        b = trueform.Mesh(f.astype(np.int32), v.astype(dtype))
        matrix = np.eye(4, dtype=dtype)
        matrix[:3, :3], matrix[:3, 3] = motion[0], motion[1]
        b.transformation = matrix
        b.build_tree()
        rows.append(
            _Row(
                f"trueform {name}",
                "all",
                lambda a=a, b=b: trueform.gather_intersecting_ids(a, b),
                lambda ids: {tuple(p) for p in np.asarray(ids).tolist()},
                "trueform",
            )
        )
        rows.append(
            _Row(
                f"trueform {name}",
                "first",
                lambda a=a, b=b: trueform.intersects(a, b),
                bool,
                "trueform",
            )
        )
    return rows


#: (peer name, module, row maker); each is skipped with a message where not installed.
PEERS = (
    ("python-fcl", "fcl", _fcl_rows),
    ("Coal", "coal", _coal_rows),
    ("trueform", "trueform", _trueform_rows),
)


def decide(va, vb, f, pairs, cap=CHECK_CAP, cache=None) -> dict:
    """The exact answer for each of (at most cap, sorted) pairs: {"checked", "intersect",
    "disjoint", "unchecked"}. cache: a dict of pair -> verdict shared by one case's peers."""
    cache = {} if cache is None else cache
    chosen = sorted(pairs)[:cap]
    for i, j in chosen:
        if (i, j) not in cache:
            cache[(i, j)] = _exact_pairs.triangles_intersect(va[f[i]], vb[f[j]])
    hits = sum(cache[pair] for pair in chosen)
    return {
        "checked": len(chosen),
        "intersect": int(hits),
        "disjoint": len(chosen) - int(hits),
        "unchecked": len(pairs) - len(chosen),
    }


def _summary(times) -> dict:
    ms = np.asarray(times) * 1e3
    return {
        "rounds": int(ms.size),
        "median_ms": float(np.median(ms)),
        "min_ms": float(ms.min()),
        "max_ms": float(ms.max()),
    }


def run_mesh(path, reps, cap=CHECK_CAP, log=print) -> dict:
    """Every case of one mesh: timings, pair counts, and the exact verdicts on differing pairs."""
    inp = _load.load(path)
    if inp.triangles is None:
        raise _load.CliError(f"{path}: bench --collide needs a mesh with faces")
    v = np.ascontiguousarray(inp.points, dtype=np.float64)
    f = np.ascontiguousarray(inp.triangles, dtype=np.int64)
    out = {"mesh": inp.name, "triangles": int(len(f)), "cases": [], "skipped": []}
    models = {}
    for case, r, t in cases(v):
        motion = (r, t)
        rows = _bvkit_rows(v, f, motion)
        for name, module, make in PEERS:
            try:
                rows += make(v, f, motion, models)
            except ImportError:
                if name not in out["skipped"]:
                    out["skipped"].append(name)
                    log(f"{name} is not installed (import {module}): skipped")
        for row in rows:  # one untimed call each (trees, caches, lazy imports)
            row.call()
        spent = dict.fromkeys(range(len(rows)), 0.0)
        for _ in range(reps):
            for i, row in enumerate(rows):
                if spent[i] < ROW_BUDGET_S or not row.times:
                    row.time_once()
                    spent[i] += row.times[-1] * (FIRST_BATCH if row.mode == "first" else 1)
        out["cases"].append(_case_result(case, v, f, motion, rows, cap))
    return out


def _case_result(case, v, f, motion, rows, cap) -> dict:
    vb = _exact_pairs.moved_vertices(v, *motion)
    bvkit_all = [row for row in rows if row.peer is None and row.mode == "all"]
    reference = bvkit_all[0].read(bvkit_all[0].result)
    agree = all(row.read(row.result) == reference for row in bvkit_all)
    best = {
        mode: min(
            (row for row in rows if row.peer is None and row.mode == mode),
            key=lambda row: np.median(row.times),
        )
        for mode in ("all", "first")
    }
    entries, verdicts = [], {}
    for row in rows:
        entry = {"system": row.label, "mode": row.mode, **_summary(row.times)}
        base = best[row.mode]
        entry["ratio_to_best_bvkit"] = float(np.median(row.times) / np.median(base.times))
        value = row.read(row.result)
        if row.mode == "first":
            entry["hit"] = bool(value)
        else:
            entry["pairs"] = len(value)
            if row.peer is not None:
                only_peer, only_bvkit = value - reference, reference - value
                entry["only_peer"] = len(only_peer)
                entry["only_bvkit"] = len(only_bvkit)
                if only_peer:
                    entry["only_peer_exact"] = decide(v, vb, f, only_peer, cap, verdicts)
                if only_bvkit:
                    entry["only_bvkit_exact"] = decide(v, vb, f, only_bvkit, cap, verdicts)
        entries.append(entry)
    return {
        "case": case,
        "rotation": np.asarray(motion[0]).tolist(),
        "translation": np.asarray(motion[1]).tolist(),
        "bvkit_pairs": len(reference),
        "bvkit_trees_agree": agree,
        "best_bvkit": {mode: best[mode].label for mode in best},
        "rows": entries,
    }


def run(paths, reps=5, cap=CHECK_CAP, log=print) -> dict:
    """The whole benchmark as a JSON-able document (schema bvkit.bench.collide/1)."""
    start = time.perf_counter()
    pinned = None
    if hasattr(os, "sched_setaffinity"):
        pinned = os.sched_getaffinity(0)
        os.sched_setaffinity(0, {min(pinned)})
    try:
        meshes = [run_mesh(p, reps, cap, log) for p in paths]
    finally:
        if pinned is not None:
            os.sched_setaffinity(0, pinned)
    return {
        "schema": SCHEMA,
        "bvkit": bvkit.__version__,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
        "settings": {"reps": reps, "check_cap": cap, "first_batch": FIRST_BATCH},
        "meshes": meshes,
        "wall_s": time.perf_counter() - start,
    }


def _verdict(entry) -> str:
    """Who was right on the pairs only one side found, in words."""
    parts = []
    for key, count, side, if_hit, if_not in (
        ("only_peer_exact", "only_peer", "only the peer's", "peer", "bvkit"),
        ("only_bvkit_exact", "only_bvkit", "only bvkit's", "bvkit", "peer"),
    ):
        e = entry.get(key)
        if e is None:
            continue
        text = (
            f"{entry[count]:,} {side}: {e['intersect']} intersect ({if_hit} right), "
            f"{e['disjoint']} disjoint ({if_not} right)"
        )
        if e["unchecked"]:
            text += f", {e['unchecked']:,} not checked (cap {e['checked']})"
        parts.append(text)
    return "; ".join(parts) if parts else "same pairs"


def _cell(row, reps) -> str:
    text = f"{row['median_ms']:.3g} ({row['min_ms']:.3g}-{row['max_ms']:.3g})"
    return text if row["rounds"] == reps else text + f" [{row['rounds']}]"


def _case_table(mesh, case, reps) -> list:
    lines = [
        f"{mesh['mesh']} ({mesh['triangles']:,} triangles) against its copy, {case['case']}: "
        f"bvkit finds {case['bvkit_pairs']:,} pairs"
        + ("" if case["bvkit_trees_agree"] else " (its trees DISAGREE)"),
        "",
        "| system | all pairs ms | / best bvkit | pairs | first hit ms | / best bvkit "
        "| pairs that differ from bvkit's, decided exactly |",
        "|---|---:|---:|---:|---:|---:|---|",
    ]
    by_label = {}
    for row in case["rows"]:
        by_label.setdefault(row["system"], {})[row["mode"]] = row
    for label, modes in by_label.items():
        cells = [label]
        for mode in ("all", "first"):
            row = modes.get(mode)
            if row is None:
                cells += ["", ""] + ([""] if mode == "all" else [])
                continue
            cells += [_cell(row, reps), f"{row['ratio_to_best_bvkit']:.2f}"]
            if mode == "all":
                cells.append(f"{row['pairs']:,}")
        a = modes.get("all")
        cells.append(_verdict(a) if a is not None and "only_peer" in a else "")
        lines.append("| " + " | ".join(cells) + " |")
    return lines + [""]


def markdown(doc) -> str:
    """The tables as Markdown: one per mesh and case."""
    reps, load = doc["settings"]["reps"], doc["load_average"]
    lines = [
        f"bvkit {doc['bvkit']} bench --collide, {doc['date']}: one core, median of {reps} "
        "interleaved rounds of process CPU time (min-max)"
        + (f", load average {load[0]:.1f}" if load else ""),
        "",
    ]
    for mesh in doc["meshes"]:
        for case in mesh["cases"]:
            lines += _case_table(mesh, case, reps)
        if mesh["skipped"]:
            lines += [f"not installed (skipped): {', '.join(mesh['skipped'])}", ""]
    lines.append(
        "Ratios: a system's median over bvkit's fastest tree in the same case and mode. "
        "Pairs found by one side only are decided in exact rational arithmetic "
        f"(bvkit.cli._exact_pairs, at most {doc['settings']['check_cap']} per peer, case and "
        f"side). [n]: fewer rounds (a system stops after {ROW_BUDGET_S:.0f} CPU seconds a case)."
    )
    lines.append(f"wall time {doc['wall_s']:.1f} s")
    return "\n".join(lines)
