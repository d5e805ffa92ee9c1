"""bvkit.bvh beside python-fcl, Coal and trueform, in one run (docs/bvh.md).

    python bench/bvh_peers.py [--meshes frog,hand] [--reps 5] [--threads 1]

Times, medians of --reps interleaved rounds, milliseconds of process CPU time
(wall in parentheses): bvkit's AABB, 26-DOP, OBB (DiTO-26) and EPOS-26 sphere
trees (median and SAH splits) through bvkit.bvh, and the peers' builds through
their Python APIs: Coal 3 (OBB and OBBRSS trees, refit too), python-fcl
(OBBRSS) and trueform (its own tree, the process pinned to one CPU). The cases
and their timing are bvkit.cli._bvh_peers and _bvh_trueform, the code that
``bvkit bench --bvh`` runs; this script keeps the older table of
this page. A missing peer is skipped with a message. Peers are benchmark-only
(``pip install 'bvkit[peers]'``; trueform: see docs/bvh.md for its licence).
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from bvkit.cli import _bvh_peers, _bvh_trueform

MESHES = os.environ.get(
    "BVKIT_MESHES", os.path.join(os.path.dirname(__file__), "..", "..", "shared", "meshes")
)
ALL = ["frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"]


def load(name):
    """(vertices as trimesh reads them (float64), faces) of a shared mesh."""
    import trimesh

    mesh = trimesh.load(os.path.join(MESHES, name + ".ply"), process=False)
    return np.asarray(mesh.vertices), np.asarray(mesh.faces)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", default=",".join(ALL))
    parser.add_argument("--reps", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument(
        "--fitted-below",
        type=int,
        default=100000,
        help="bvkit's OBB and sphere trees only on meshes of fewer triangles (slow)",
    )
    args = parser.parse_args()
    print(
        f"one run, threads={args.threads} for bvkit (the peers: one), medians of {args.reps} "
        "interleaved rounds"
    )
    print(
        "| mesh | triangles | tree | split | build CPU ms (wall) | refit CPU ms (wall) | "
        "bytes/triangle |"
    )
    print("|---|---:|---|---|---:|---:|---:|")
    for name in args.meshes.split(","):
        v, f = load(name)
        fitted = ("obb:dito26", "sphere:epos26") if len(f) < args.fitted_below else ()
        cases = _bvh_peers.bvkit_cases(
            v, f, ("aabb", "kdop26") + fitted, ("median", "sah"), [args.threads]
        )
        for found, note in (
            _bvh_peers.coal_cases(v, f),
            _bvh_peers.fcl_cases(v, f),
            _bvh_trueform.trueform_cases(_bvh_peers.stored_dtype(v), f, [1]),
        ):
            cases += found
            if note:
                print(f"# {note}")
        try:
            rows = _bvh_peers.interleave(cases, args.reps, len(f))
        finally:
            for c in cases:
                c.close()
        for r in rows:
            print(
                f"| {name} | {len(f)} | {r['system']} {r['tree']} | {r['split']} | "
                f"{r['build']:.1f} | {r['refit']:.1f} | {r['bytes_per_triangle']:.0f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
