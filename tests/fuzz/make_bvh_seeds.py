#!/usr/bin/env python3
"""Writes the seeds of fuzz_bvh (tests/fuzz/corpus_bvh): small hierarchies of
every volume type, split and primitive kind as files (Bvh.to_bytes), each
behind the target's selector byte (bit 0 clear: the file as it is, its
checksum included).

    .venv/bin/python tests/fuzz/make_bvh_seeds.py
"""

from pathlib import Path

import bvkit
import numpy as np

OUT = Path(__file__).resolve().parent / "corpus_bvh"


def main() -> None:
    OUT.mkdir(exist_ok=True)
    rng = np.random.default_rng(5)
    vertices = rng.normal(size=(14, 3))
    faces = rng.integers(0, len(vertices), size=(12, 3))
    faces[0] = (0, 0, 1)  # a degenerate triangle
    points = rng.normal(size=(20, 3)).astype(np.float32)
    trees = {
        "aabb_sah": bvkit.bvh(vertices, faces, bv="aabb"),
        "kdop26_median": bvkit.bvh(vertices, faces, bv="kdop26", split="median", leaf_size=2),
        "kdop_custom": bvkit.bvh(vertices, faces, bv="kdop", normals=rng.normal(size=(4, 3))),
        "sphere_exact": bvkit.bvh(vertices, faces, bv="sphere:exact", leaf_size=1),
        "obb_dito26": bvkit.bvh(vertices, faces, bv="obb:dito26", split="median"),
        "points_kdop14": bvkit.bvh(points, bv="kdop14", leaf_size=3),
    }
    for name, tree in trees.items():
        (OUT / name).write_bytes(bytes([0]) + tree.to_bytes())
    print(f"wrote {len(trees)} seeds to {OUT}")


if __name__ == "__main__":
    main()
