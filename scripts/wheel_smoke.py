"""Smoke test of an installed bvkit wheel: every public function once, checked.

Run by scripts/test_wheel.sh in a fresh venv (numpy only). Exits non-zero on
the first failed check. Expected values come from numpy (the box is the exact
min / max) or from the single-object calls (the batches must equal them bit for
bit); containment is checked for every volume.
"""

from __future__ import annotations

import os
import sys

import bvkit
import numpy as np

here = os.path.dirname(os.path.abspath(bvkit.__file__))
assert "site-packages" in here, f"bvkit imported from {here}, not from an installed wheel"
print(f"bvkit {bvkit.__version__} from {here}")
print(f"targets: {bvkit.targets()}")

rng = np.random.default_rng(7)
points = (rng.normal(size=(5000, 3)) * (3.0, 1.0, 0.5) + (1.0, -2.0, 3.0)).astype(np.float32)

box = bvkit.aabb(points)
assert np.array_equal(box.lo, points.min(axis=0)) and np.array_equal(box.hi, points.max(axis=0))
for target in bvkit.targets():
    for k in bvkit.KDOP_SIZES:
        dop = bvkit.kdop(points, k, target=target, threads=1)
        assert dop.contains(points).all() and dop.k == k
    ball = bvkit.sphere(points, "epos26", target=target)
    assert ball.contains(points).all()
exact = bvkit.sphere(points, "exact")
assert exact.contains(points).all() and 1 <= len(exact.support) <= 4
assert exact.radius <= bvkit.sphere(points, "ritter").radius
for method in bvkit.OBB_METHODS:
    obb = bvkit.obb(points, method)
    assert obb.contains(points).all(), method
    assert obb.volume <= float(np.prod(box.extent)) * (1 + 1e-12) or method == "pca", method

offsets = np.array([0, 1000, 1000, 5000])
lo, hi = bvkit.kdop_batch(points, offsets, k=14)
single = bvkit.kdop(points[1000:5000], 14)
assert np.array_equal(lo[2], single.lo) and np.array_equal(hi[2], single.hi)
assert np.all(np.isinf(lo[1]))
centers, radii = bvkit.sphere_batch(points, offsets, "exact")
assert radii[2] == bvkit.sphere(points[1000:5000], "exact").radius and radii[1] == -1
lo, hi = bvkit.aabb_batch(points, offsets)
assert np.array_equal(lo[0], points[:1000].min(axis=0))
centers, axes, half = bvkit.obb_batch(points, offsets)
assert np.array_equal(half[2], bvkit.obb(points[1000:5000]).half_extents)

try:
    bvkit.aabb(np.array([[0.0, np.nan, 0.0]]))
except ValueError as error:
    assert "points[0] is not finite" in str(error), error
else:
    sys.exit("NaN input did not raise")
print("smoke test: all public functions passed")
