"""``bvkit compute``: the volumes of each input file as a table, JSON or CSV.

The JSON document (schema "bvkit.compute/1", docs/cli.md) is one object with
a "results" list: one object per file and volume. Fields never change meaning
within a schema version; new fields may be added.
"""

from __future__ import annotations

import csv
import io
import json
import time

import bvkit
from bvkit import _kinds, _load

SCHEMA = "bvkit.compute/1"


def result(inp: _load.Input, kind: _kinds.Kind, target, threads) -> dict:
    """The JSON object of one volume of one file (computed here, timed with perf_counter)."""
    start = time.perf_counter()
    volume = kind.compute(inp.points, target, threads)
    seconds = time.perf_counter() - start
    out = {
        "file": str(inp.path),
        "n": int(inp.points.shape[0]),
        "kind": kind.name,
        "type": kind.family,
        "parameters": dict(kind.parameters),
    }
    out.update(kind.fields(volume))
    out["time_s"] = seconds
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


CSV_COLUMNS = ["file", "n", "kind", "type", "time_ms", "lo", "hi", "center", "radius"]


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
            ]
        )
    return buffer.getvalue()


def as_table(results: list) -> str:
    """Aligned text: file, n, kind, a summary of the volume, time in ms."""
    rows = [["file", "n", "kind", "volume", "ms"]]
    rows += [
        [r["file"], str(r["n"]), r["kind"], r["_summary"], f"{r['time_s'] * 1e3:.3f}"]
        for r in results
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    lines = []
    for row in rows:
        cells = [row[0].ljust(widths[0]), row[1].rjust(widths[1]), row[2].ljust(widths[2]),
                 row[3].ljust(widths[3]), row[4].rjust(widths[4])]  # fmt: skip
        lines.append("  ".join(cells).rstrip())
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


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
