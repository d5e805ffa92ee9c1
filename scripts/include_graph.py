#!/usr/bin/env python3
"""Prints the include graph between the folders of src/ (and include/bvkit as "api").

    python3 scripts/include_graph.py            # edges with include counts, then cycles
    python3 scripts/include_graph.py --files    # also each include that crosses folders
    python3 scripts/include_graph.py --check    # only errors: exit 1 on a wrong-way include

An edge A -> B counts the #include lines in A's files that name a header of B.
The layers point one way, each folder including only the ones below it (LAYERS);
the build runs --check (CMakeLists.txt), so a wrong-way include or a cycle
fails the build, and the script lists each offending include.

"""

from __future__ import annotations

import argparse
import re
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# What each folder may include besides itself. base and parallel are the
# dependency-free bottom (raw bound types, rounding, small buffers, the small
# exact solver; the thread chunking); the scalar references and the Highway
# kernels sit on them; core (validation, the engine, partials, the public
# functions) on those; the hierarchy on core, collision queries on the hierarchy.
LAYERS = {
    "api": set(),
    "base": {"api"},
    "parallel": {"api"},
    "reference": {"api", "base"},
    "kernels": {"api", "base", "parallel"},
    "core": {"api", "base", "parallel", "reference", "kernels"},
    "bvh": {"api", "base", "parallel", "core"},
    "collide": {"api", "base", "parallel", "core", "bvh"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def folder_of(path: Path) -> str:
    rel = path.relative_to(ROOT)
    if rel.parts[0] == "include":
        return "api"
    return rel.parts[1] if len(rel.parts) > 2 else "src"


def target_folder(name: str) -> str | None:
    if name.startswith("bvkit/"):
        return "api"
    first = name.split("/")[0]
    return first if (ROOT / "src" / first).is_dir() and "/" in name else None


def graph():
    edges: dict[tuple[str, str], list[str]] = defaultdict(list)
    files = sorted((ROOT / "src").rglob("*.[ch]*")) + sorted((ROOT / "include").rglob("*.h"))
    for f in files:
        src = folder_of(f)
        for name in INCLUDE.findall(f.read_text(errors="replace")):
            dst = target_folder(name)
            if dst and dst != src:
                edges[(src, dst)].append(f"{f.relative_to(ROOT)} -> {name}")
    return edges


def cycles(edges) -> list[list[str]]:
    adj = defaultdict(set)
    for a, b in edges:
        adj[a].add(b)
    found, seen = [], set()

    def walk(node, path):
        for nxt in sorted(adj[node]):
            if nxt == path[0]:
                key = frozenset(path)
                if key not in seen:
                    seen.add(key)
                    found.append(path + [nxt])
            elif nxt not in path and nxt > path[0]:
                walk(nxt, path + [nxt])

    for start in sorted(adj):
        walk(start, [start])
    return found


def wrong_way(edges) -> list[str]:
    """Each include whose folder is not among the ones its file's folder may include."""
    bad = []
    for (a, b), lines in sorted(edges.items()):
        if a not in LAYERS:
            bad.append(
                f"src/{a} is not a known layer (add it to LAYERS in scripts/include_graph.py)"
            )
        elif b not in LAYERS[a]:
            bad += [
                f"wrong-way include ({a} may include "
                f"{', '.join(sorted(LAYERS[a])) or 'nothing'}): {line}"
                for line in lines
            ]
    return bad


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--files", action="store_true", help="list each include that crosses folders")
    ap.add_argument("--check", action="store_true", help="print only errors; exit 1 on any")
    args = ap.parse_args()
    edges = graph()
    bad = wrong_way(edges)
    if args.check:
        for line in bad + ["cycle: " + " -> ".join(c) for c in cycles(edges)]:
            print(line, file=sys.stderr)
        return 1 if bad or cycles(edges) else 0
    for (a, b), lines in sorted(edges.items()):
        print(f"{a:>10} -> {b:<10} {len(lines):3d} includes")
        if args.files:
            for line in lines:
                print(f"{'':14}{line}")
    found = cycles(edges)
    for c in found:
        print("cycle: " + " -> ".join(c))
    if not found:
        print("no cycles")
    for line in bad:
        print(line)
    return 1 if found or bad else 0


if __name__ == "__main__":
    sys.exit(main())
