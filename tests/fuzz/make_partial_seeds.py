#!/usr/bin/env python3
"""Writes the seeds of fuzz_partials (tests/fuzz/corpus_partials): the bytes of
real partial results, one file per type and shape, each behind the target's
selector byte (bits 0-1: AABB, k-DOP, growth, far points; bit 2 clear: the
buffer as it is, header and checksum included).

    .venv/bin/python tests/fuzz/make_partial_seeds.py
"""

from pathlib import Path

import numpy as np
from bvkit import _core

OUT = Path(__file__).resolve().parent / "corpus_partials"


def main() -> None:
    OUT.mkdir(exist_ok=True)
    rng = np.random.default_rng(7)
    p32 = rng.normal(size=(40, 3)).astype(np.float32)
    p64 = p32.astype(np.float64) * 1e300
    origin = np.zeros(3)
    seeds = {
        "aabb_f32": (0, _core.AabbPartial.of(p32)),
        "aabb_f64_first": (0, _core.AabbPartial.of(p64, first=1000)),
        "kdop6_extremes": (1, _core.KdopPartial.of(p32, 6, origin=origin, extremes=True)),
        "kdop26_extremes": (1, _core.KdopPartial.of(p32, 26, origin=origin, extremes=True)),
        "kdop14": (1, _core.KdopPartial.of(p32, 14, origin=origin)),
        "kdop_custom": (
            1,
            _core.KdopPartial.of(
                p32, normals=rng.normal(size=(5, 3)), origin=origin, extremes=True
            ),
        ),
        "kdop26_wide": (1, _core.KdopPartial.of(p64, 26, origin=origin, extremes=True, wide=True)),
        "growth": (2, _core.SphereGrowthPartial.of(p32, np.zeros(3), 0.5)),
        "far": (3, _core.MinimumSphereSearch.scan_round(p32, np.zeros(3), 0.5, 8)),
    }
    for name, (kind, partial) in seeds.items():
        (OUT / name).write_bytes(bytes([kind]) + partial.to_bytes())
    print(f"wrote {len(seeds)} seeds to {OUT}")


if __name__ == "__main__":
    main()
