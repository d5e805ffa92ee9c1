"""``bvkit plot``: speed-ups from a ``bvkit bench --format json`` file, the paper's beside ours.

One panel per volume of Tables 2 and 3 (speed-up over Seq per SIMD target, per
mesh; the paper's SSE speed-up as a dashed black line where the mesh is one of
the paper's), and one panel for Table 5 (26-DOP speed-up over one thread per
thread count; the paper's 2 and 4 cores dashed).
"""

from __future__ import annotations

import json

import numpy as np

from bvkit.cli import _bench, _kinds, _paper
from bvkit.cli._load import CliError


def read(path) -> dict:
    """The bench document at `path`; CliError if it is not one."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise CliError(f"{path}: no such file") from None
    except (OSError, ValueError) as error:
        raise CliError(f"{path}: not a JSON file ({error})") from None
    if not isinstance(doc, dict) or doc.get("schema") != _bench.SCHEMA:
        raise CliError(
            f"{path}: not a bvkit bench file (expected schema {_bench.SCHEMA!r}; "
            "make one with: bvkit bench --format json --out FILE)"
        )
    return doc


def plot(doc, out_path) -> None:
    """Writes the PNG of the speed-ups in `doc` to out_path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    times = {
        (t["table"], t["mesh"], t["kind"], t["target"], t["threads"]): t["median_ms"]
        for t in doc["timings"]
    }
    meshes = [m["name"] for m in doc["meshes"]]
    simd = [t for t in doc["settings"]["targets"] if t != "seq"]
    panels = [(2, k, _paper.TABLE2) for k in _bench.TABLE2_KINDS] + [
        (3, k, _paper.TABLE3) for k in _bench.TABLE3_KINDS
    ]
    fig, axes = plt.subplots(2, 4, figsize=(16, 7.5), dpi=100)
    x = np.arange(len(meshes))
    for ax, (table, kind, paper_table) in zip(axes.flat, panels):
        for target in simd:
            y = [
                _div(times.get((table, m, kind, "seq", 1)), times.get((table, m, kind, target, 1)))
                for m in meshes
            ]
            ax.plot(x, y, marker="o", label=f"bvkit {target}")
        paper = [paper_table.get(m, {}).get(kind, (None, None, None))[2] for m in meshes]
        if any(p is not None for p in paper):
            ax.plot(
                x, [np.nan if p is None else p for p in paper], "k--", marker="s", label="paper SSE"
            )
        ax.set_title(f"Table {table}: {_kinds.parse(kind).label}, speed-up over Seq")
        _mesh_axis(ax, x, meshes)
    ax = axes.flat[-1]
    counts = doc["settings"]["threads"]
    best = doc["settings"]["targets"][-1]
    for c in [c for c in counts if c != 1]:
        y = [
            _div(times.get((5, m, "kdop26", best, 1)), times.get((5, m, "kdop26", best, c)))
            for m in meshes
        ]
        ax.plot(x, y, marker="o", label=f"bvkit {c} threads")
    for c in (2, 4):
        paper = [
            _div(_paper.TABLE5.get(m, {}).get(1), _paper.TABLE5.get(m, {}).get(c)) for m in meshes
        ]
        if np.isfinite(paper).any():
            ax.plot(x, paper, "--", marker="s", label=f"paper {c} cores")
    ax.set_title(f"Table 5: 26-DOP ({best}) over 1 thread")
    _mesh_axis(ax, x, meshes)
    fig.suptitle(
        f"bvkit {doc['bvkit']} on {doc['machine']['cpu']} ({doc['date']}) "
        "vs the paper (Core 2 Quad, SSE)"
    )
    fig.subplots_adjust(
        left=0.04, right=0.99, bottom=0.1, top=0.9, wspace=0.2, hspace=0.5
    )  # no tight_layout: it draws twice
    fig.savefig(out_path, dpi=100, facecolor="white")
    plt.close(fig)


def _div(a, b):
    return np.nan if a is None or b is None or b == 0 else a / b


def _mesh_axis(ax, x, meshes):
    ax.set_xticks(x)
    ax.set_xticklabels(meshes, rotation=35, fontsize=8)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
