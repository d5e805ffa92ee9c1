"""``bvkit compute``: the volumes of each input file as a table, JSON or CSV.

The JSON document (schema "bvkit.compute/1", docs/cli.md) is one object with
a "results" list: one object per file and volume. Fields never change meaning
within a schema version; new fields may be added.
"""

from __future__ import annotations

import csv
import io
import json
import statistics
import time

import bvkit
from bvkit.cli import _kinds, _load

SCHEMA = "bvkit.compute/1"

#: Warm calls timed after the first (their median is time_warm_s), fewer once
#: WARM_BUDGET_S is spent: the first call pays one-off costs (page faults on
#: fresh result arrays, thread-pool start, the k-DOP normals' setup), so alone
#: it overstates the steady cost `bvkit bench` reports (e.g. 3.0 against 0.2 ms).
WARM_REPS = 5
WARM_BUDGET_S = 0.25


def _warm_median(kind: _kinds.Kind, points, target, threads) -> float:
    """Median seconds of up to WARM_REPS further calls (at least one)."""
    times = []
    spent = 0.0
    while len(times) < WARM_REPS and (not times or spent < WARM_BUDGET_S):
        start = time.perf_counter()
        kind.compute(points, target, threads)
        times.append(time.perf_counter() - start)
        spent += times[-1]
    return statistics.median(times)


def result(inp: _load.Input, kind: _kinds.Kind, target, threads) -> dict:
    """The JSON object of one volume of one file, timed with perf_counter: the
    first call (time_s) and the median of the warm calls after it (time_warm_s)."""
    start = time.perf_counter()
    volume = kind.compute(inp.points, target, threads)
    seconds = time.perf_counter() - start
    warm = _warm_median(kind, inp.points, target, threads)
    out = {
        "file": str(inp.path),
        "n": int(inp.points.shape[0]),
        "kind": kind.name,
        "type": kind.family,
        "parameters": dict(kind.parameters),
    }
    out.update(kind.fields(volume))
    out["time_s"] = seconds
    out["time_warm_s"] = warm
    out["_summary"] = kind.summary(volume)
    return out


def document(results: list, target, threads) -> dict:
    """The top-level JSON object."""
    return {
        "schema": SCHEMA,
        "bvkit": bvkit.__version__,
        "target": target or bvkit._core.best_target(),
        "threads": threads or 0,
        "results": [{k: v for k, v in r.items() if not k.startswith("_")} for r in results],
    }


def _numbers(values) -> str:
    return " ".join(repr(float(v)) for v in values)


# Columns are only ever added at the end. An OBB row's lo/hi are along its
# axes: "axes" (9 numbers, the rows) and "half_extents" rebuild the box.
CSV_COLUMNS = [
    "file",
    "n",
    "kind",
    "type",
    "time_ms",
    "lo",
    "hi",
    "center",
    "radius",
    "time_warm_ms",
    "axes",
    "half_extents",
]


def as_csv(results: list) -> str:
    """One row per file and volume; vector fields are space-separated full-precision floats."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for r in results:
        writer.writerow(
            [
                r["file"],
                r["n"],
                r["kind"],
                r["type"],
                f"{r['time_s'] * 1e3:.6f}",
                _numbers(r["lo"]) if "lo" in r else "",
                _numbers(r["hi"]) if "hi" in r else "",
                _numbers(r["center"]) if "center" in r else "",
                repr(float(r["radius"])) if "radius" in r else "",
                f"{r['time_warm_s'] * 1e3:.6f}",
                _numbers(sum(r["axes"], [])) if "axes" in r else "",
                _numbers(r["half_extents"]) if "half_extents" in r else "",
            ]
        )
    return buffer.getvalue()


def as_table(results: list) -> str:
    """Aligned text: file, n, kind, a summary of the volume, the warm median and
    the first call's time in ms (labelled: the first includes one-off costs)."""
    rows = [["file", "n", "kind", "volume", "warm ms", "first ms"]]
    rows += [
        [
            r["file"],
            str(r["n"]),
            r["kind"],
            r["_summary"],
            f"{r['time_warm_s'] * 1e3:.3f}",
            f"{r['time_s'] * 1e3:.3f}",
        ]
        for r in results
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(6)]
    lines = []
    for row in rows:
        cells = [
            row[0].ljust(widths[0]),
            row[1].rjust(widths[1]),
            row[2].ljust(widths[2]),
            row[3].ljust(widths[3]),
            row[4].rjust(widths[4]),
            row[5].rjust(widths[5]),
        ]
        lines.append("  ".join(cells).rstrip())
    lines.insert(1, "  ".join("-" * w for w in widths))
    footnote = (
        f"warm ms: median of up to {WARM_REPS} calls after the first (as bvkit bench); "
        "first ms: the first call"
    )
    return "\n".join(lines + [footnote])


def run(files, specs, fmt, target, threads) -> str:
    """The command's output text for `files` and the --bv `specs` (default aabb, kdop26, epos26)."""
    kinds = [_kinds.parse(s) for s in (specs or ["aabb", "kdop26", "epos26"])]
    results = []
    for path in files:
        inp = _load.load(path)
        for kind in kinds:
            results.append(result(inp, kind, target, threads))
    if fmt == "json":
        return json.dumps(document(results, target, threads), indent=2)
    if fmt == "csv":
        return as_csv(results).rstrip("\n")
    return as_table(results)
