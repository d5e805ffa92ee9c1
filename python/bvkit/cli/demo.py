"""A tour of bvkit: every bounding volume of every shared mesh, with timings.

Run ``bvkit demo`` (or ``python -m bvkit.cli.demo``). It reads the meshes in
--meshes or $BVKIT_MESHES (the rule of ``bvkit bench`` and ``bvkit render``);
when neither is given, or the folder holds no meshes, it uses procedural
shapes made in numpy with a fixed seed. Sphere radii are printed in
units of the AABB's longest side, the normalisation of the paper's Table 4,
and as a ratio to the exact (minimum) radius. Times are the best of a few runs
(time.perf_counter), in milliseconds, on the default (best) target.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

import bvkit
from bvkit.cli import _load

#: Procedural shapes (name, points) when no mesh folder is found.
_SEED = 2010


def procedural_shapes() -> list:
    """A sphere, a torus, a noisy blob and a box (coplanar faces), 20-50k float32 points each."""
    rng = np.random.default_rng(_SEED)

    sphere = rng.normal(size=(30_000, 3))
    sphere /= np.linalg.norm(sphere, axis=1, keepdims=True)

    u, v = rng.uniform(0.0, 2.0 * np.pi, size=(2, 40_000))
    major, minor = 1.0, 0.3
    torus = np.stack(
        [
            (major + minor * np.cos(v)) * np.cos(u),
            (major + minor * np.cos(v)) * np.sin(u),
            minor * np.sin(v),
        ],
        axis=1,
    )

    blob = rng.normal(size=(25_000, 3)) * (1.0, 0.6, 0.35)
    blob *= 1.0 + 0.15 * rng.standard_normal((25_000, 1))

    size = np.array([2.0, 1.0, 0.5])
    box = rng.uniform(0.0, 1.0, size=(20_000, 3)) * size
    face_axis = rng.integers(0, 3, size=20_000)
    face_side = rng.integers(0, 2, size=20_000)
    box[np.arange(20_000), face_axis] = face_side * size[face_axis]  # every point on a face

    return [
        (name, points.astype(np.float32))
        for name, points in (("sphere", sphere), ("torus", torus), ("blob", blob), ("box", box))
    ]


def _best_ms(repeats: int, function, *args):
    """(result, best time in ms) of `repeats` calls of function(*args)."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        result = function(*args)
        best = min(best, time.perf_counter() - start)
    return result, best * 1e3


def _shapes(folder):
    """([(name, points)], a line saying where they come from)."""
    where = folder if folder is not None else os.environ.get("BVKIT_MESHES") or None
    if where is None:
        return procedural_shapes(), f"BVKIT_MESHES is not set: procedural shapes (seed {_SEED})"
    files = _load.mesh_files(where) if os.path.isdir(where) else []
    if files:
        shapes = [(path.stem, _load.load(path).points) for path in files]
        return shapes, f"{len(files)} meshes from {where}"
    return procedural_shapes(), f"no meshes in {where}: procedural shapes (seed {_SEED})"


def _table(header: list, rows: list) -> str:
    """Plain-text table: first column left-aligned, the others right-aligned."""
    rows = [[str(cell) for cell in row] for row in [header] + rows]
    widths = [max(len(row[i]) for row in rows) for i in range(len(header))]

    def line(cells):
        return "  ".join(
            c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths))
        )

    lines = [line(row) for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def run(folder=None, repeats: int = 5, out=None) -> None:
    """Computes every volume of every shape; prints two tables to `out` (default stdout)."""
    out = sys.stdout if out is None else out
    shapes, source = _shapes(folder)
    best_target = bvkit.targets()[-1]
    print(f"bvkit {bvkit.__version__} demo: {source}", file=out)
    print(f"target {best_target}, best of {repeats} runs per timing", file=out)

    box_rows, sphere_rows = [], []
    methods = [m for m in bvkit.SPHERE_METHODS if m != "exact"]
    for name, points in shapes:
        box, aabb_ms = _best_ms(repeats, bvkit.aabb, points)
        dop, kdop_ms = _best_ms(repeats, bvkit.kdop, points, 26)
        extent = box.extent
        scale = float(extent.max())
        widths = dop.widths
        box_rows.append(
            [
                name,
                len(points),
                " x ".join(f"{e:.4g}" for e in extent),
                f"{aabb_ms:.3f}",
                f"{widths.min():.4g} .. {widths.max():.4g}",
                f"{kdop_ms:.3f}",
            ]
        )

        exact, exact_ms = _best_ms(repeats, bvkit.sphere, points, "exact")
        row = [name, f"{exact.radius / scale:.5f}", f"{exact_ms:.3f}"]
        for method in methods:
            ball, ms = _best_ms(repeats, bvkit.sphere, points, method)
            row.append(f"{ball.radius / scale:.5f} x{ball.radius / exact.radius:.4f} {ms:.3f}")
        sphere_rows.append(row)

    print(
        "\nBoxes (AABB extent in the file's units; 26-DOP slab widths hi - lo; times in ms)",
        file=out,
    )
    print(
        _table(["mesh", "n", "AABB extent", "AABB ms", "26-DOP widths", "26-DOP ms"], box_rows),
        file=out,
    )
    print(
        "\nSpheres (radius / AABB longest side; each method: radius, ratio to exact, ms)",
        file=out,
    )
    print(_table(["mesh", "exact", "exact ms"] + methods, sphere_rows), file=out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="bvkit demo",
        description=__doc__.split("\n\n")[0],
        epilog="example: bvkit demo --meshes ../shared/meshes --repeats 3",
    )
    parser.add_argument(
        "--meshes", help="folder of mesh files (default $BVKIT_MESHES, else procedural shapes)"
    )
    parser.add_argument(
        "--repeats", type=int, default=5, help="runs per timing, best kept (default 5)"
    )
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    run(args.meshes, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
