"""Oriented boxes on the seven shared meshes: quality against the best known box, and speed.

Quality: each bvkit method's box volume divided by the best box known for the
mesh, the smaller of trimesh's ``bounding_box_oriented`` and a brute-force
search over orientations (bench/data/obb_best.json, computed once offline by
``--compute-best``: a grid of random rotations on the convex hull's vertices,
the best few refined by a shrinking random local search).

Speed (same run, same input, medians of repeated calls, CPU time of the
process; bvkit on one thread): bvkit's DiTO-26, DiTO-14, PCA and minimal
against bvkit's own 26-DOP (``bvkit.kdop(p, 26)``), trimesh's
``bounding_box_oriented`` and a numpy PCA box.

    .venv/bin/python bench/obb_quality.py                  # tables (markdown)
    .venv/bin/python bench/obb_quality.py --json out.json  # also the numbers
    .venv/bin/python bench/obb_quality.py --compute-best   # redo obb_best.json (minutes)
    .venv/bin/python bench/obb_quality.py --rotations 40   # the rotation study only
    .venv/bin/python bench/obb_quality.py --minimal        # "minimal" against the peers
    .venv/bin/python bench/obb_quality.py --rotations 40 --with-minimal --minimal --speed --docs
                                    # all three, each table also into its section of docs/obb.md

``--docs [PAGE]`` replaces what lies between ``<!-- obb_quality:KEY -->`` and
``<!-- /obb_quality:KEY -->`` (KEY: rotations, minimal, speed) with the table
and a line saying when, on what CPU and at what load it ran.

The minimal-box comparison: bvkit's ``minimal`` against trimesh's
``bounding_box_oriented`` and Open3D's ``get_minimal_oriented_bounding_box``
(each skipped with a message where it is not installed), volumes and times
in the same run (float64; CPU seconds of the process, bvkit on one thread,
the median of ``--trimesh-repeats`` calls, trimesh and Open3D one call each),
and every bvkit method's volume over ``minimal``'s.

The rotation study: each mesh (float64) under ``--rotations`` uniformly random
rotations (seed ``--seed``), every method on each rotated copy; per mesh the
largest ratio over the rotations of DiTO-26 to PCA and of DiTO-14 to DiTO-26
(the same rotated input), and DiTO-26's largest volume over its smallest.

Needs trimesh and scipy (trimesh's box and the hull use scipy); meshes from
$BVKIT_MESHES (default ../shared/meshes). float32 input, as the meshes ship
(chair is float64 on disk and converted).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

import bvkit
import numpy as np

HERE = Path(__file__).resolve().parent
BEST = HERE / "data" / "obb_best.json"
DOCS = HERE.parent / "docs" / "obb.md"
MESHES = ["frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"]
METHODS = ["dito26", "dito14", "pca", "aabb"]  # "minimal" has its own study (--minimal)


def meshes_folder() -> Path:
    return Path(os.environ.get("BVKIT_MESHES", HERE.parent.parent / "shared" / "meshes"))


def load(name: str) -> np.ndarray:
    import trimesh

    mesh = trimesh.load(meshes_folder() / f"{name}.ply", process=False)
    return np.asarray(mesh.vertices, dtype=np.float64)


# ----------------------------------------------------------------- baselines


def numpy_pca_box(points: np.ndarray):
    """The textbook PCA box in numpy: covariance eigenvectors, then min/max along them."""
    mean = points.mean(axis=0)
    cov = np.cov((points - mean).T)
    _, vectors = np.linalg.eigh(cov)
    axes = vectors.T[::-1]
    t = points @ axes.T
    return axes, t.min(axis=0), t.max(axis=0)


def frame_volume(points: np.ndarray, axes: np.ndarray) -> float:
    """The volume of the points' box along the columns of `axes` (a peer's rotation):
    the extents' product over |det|, which is the box's volume also where the peer's
    rotation is unit and orthogonal only to ~1e-8 (Open3D's minimal box on hand:
    det - 1 = -7e-8, which its own volume() does not undo)."""
    t = points @ axes
    return float(np.prod(t.max(axis=0) - t.min(axis=0)) / abs(np.linalg.det(axes)))


def trimesh_box(points: np.ndarray):
    import trimesh

    return trimesh.PointCloud(points).bounding_box_oriented


# ------------------------------------------------------ brute force (offline)


def _random_rotations(count: int, rng) -> np.ndarray:
    """Uniform rotations (Shoemake's method on unit quaternions), (count, 3, 3)."""
    u1, u2, u3 = rng.uniform(size=(3, count))
    q = np.stack(
        [
            np.sqrt(1 - u1) * np.sin(2 * np.pi * u2),
            np.sqrt(1 - u1) * np.cos(2 * np.pi * u2),
            np.sqrt(u1) * np.sin(2 * np.pi * u3),
            np.sqrt(u1) * np.cos(2 * np.pi * u3),
        ],
        axis=1,
    )
    return _quaternion_matrices(q)


def _quaternion_matrices(q: np.ndarray) -> np.ndarray:
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def _volumes(rotations: np.ndarray, hull: np.ndarray) -> np.ndarray:
    out = np.empty(len(rotations))
    for start in range(0, len(rotations), 256):
        r = rotations[start : start + 256]
        t = np.einsum("rij,nj->rni", r, hull)
        out[start : start + 256] = np.prod(t.max(axis=1) - t.min(axis=1), axis=1)
    return out


def _refine(rotation: np.ndarray, hull: np.ndarray, rng, iterations: int) -> tuple:
    """Random local search: small rotations about random axes, the step shrinking on failure."""
    best, best_volume = rotation, _volumes(rotation[None], hull)[0]
    step = 0.05
    for _ in range(iterations):
        axis = rng.normal(size=(16, 3))
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        half = 0.5 * step * rng.uniform(size=16)
        q = np.c_[axis * np.sin(half)[:, None], np.cos(half)]
        trial = np.einsum("rij,jk->rik", _quaternion_matrices(q), best)
        volumes = _volumes(trial, hull)
        i = int(np.argmin(volumes))
        if volumes[i] < best_volume:
            best, best_volume = trial[i], volumes[i]
        else:
            step *= 0.7
            if step < 1e-7:
                break
    return best, best_volume


def compute_best(grid: int, starts: int, iterations: int, seed: int) -> dict:
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(seed)
    result = {
        "how": (
            "volume of the smallest box found for each mesh (float64 vertices): the smaller of "
            "trimesh's bounding_box_oriented and a brute-force search on the convex hull's "
            "vertices "
            f"({grid} uniformly random rotations, seed {seed}; the best {starts}, and "
            "trimesh's own "
            f"orientation, refined by a random local search of up to {iterations} rounds of 16 "
            "trial rotations with a shrinking step); computed once by "
            "`python bench/obb_quality.py --compute-best`"
        ),
        "grid": grid,
        "starts": starts,
        "iterations": iterations,
        "seed": seed,
        "meshes": {},
    }
    for name in MESHES:
        t0 = time.perf_counter()
        points = load(name)
        hull = points[ConvexHull(points).vertices]
        tm = trimesh_box(points)
        tm_rotation = np.asarray(tm.primitive.transform)[:3, :3].T
        rotations = _random_rotations(grid, rng)
        volumes = _volumes(rotations, hull)
        order = np.argsort(volumes)[:starts]
        candidates = [rotations[i] for i in order] + [tm_rotation]
        refined = [_refine(r, hull, rng, iterations) for r in candidates]
        rotation, brute_volume = min(refined, key=lambda rv: rv[1])
        entry = {
            "hull_vertices": int(len(hull)),
            "trimesh_volume": float(tm.volume),
            "grid_volume": float(volumes[order[0]]),
            "brute_force_volume": float(brute_volume),
            "brute_force_axes": rotation.tolist(),
            "best_volume": float(min(brute_volume, tm.volume)),
            "seconds": round(time.perf_counter() - t0, 1),
        }
        result["meshes"][name] = entry
        print(
            name,
            json.dumps({k: v for k, v in entry.items() if k != "brute_force_axes"}),
            flush=True,
        )
    return result


# -------------------------------------------------------------------- report


def median_ms(fn, repeats: int) -> float:
    """Median CPU milliseconds of this process per call (after one call to warm up): on a shared,
    loaded machine the wall clock mostly measures the other processes."""
    fn()  # warm up
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return 1e3 * statistics.median(times)


def report(repeats: int, trimesh_repeats: int) -> dict:
    best = json.loads(BEST.read_text())["meshes"]
    quality, speed = {}, {}
    for name in MESHES:
        p64 = load(name)
        p = p64.astype(np.float32)
        ref = best[name]["best_volume"]
        quality[name] = {m: bvkit.obb(p, m).volume / ref for m in METHODS + ["minimal"]}
        quality[name]["trimesh"] = best[name]["trimesh_volume"] / ref
        axes, lo, hi = numpy_pca_box(p64)
        quality[name]["numpy_pca"] = float(np.prod(hi - lo)) / ref
        speed[name] = {
            "n": len(p),
            "kdop26_ms": median_ms(lambda: bvkit.kdop(p, 26, threads=1), repeats),
            "dito26_ms": median_ms(lambda: bvkit.obb(p, "dito26", threads=1), repeats),
            "dito14_ms": median_ms(lambda: bvkit.obb(p, "dito14", threads=1), repeats),
            "pca_ms": median_ms(lambda: bvkit.obb(p, "pca", threads=1), repeats),
            "minimal_ms": median_ms(lambda: bvkit.obb(p, "minimal", threads=1), trimesh_repeats),
            "numpy_pca_ms": median_ms(lambda: numpy_pca_box(p), repeats),
            "trimesh_ms": median_ms(lambda: trimesh_box(p), trimesh_repeats),
        }
    return {"quality": quality, "speed": speed}


def rotation_study(count: int, seed: int, methods=("dito26", "dito14", "pca")) -> dict:
    """Volumes of each method on `count` random rotations of every mesh (float64)."""
    rng = np.random.default_rng(seed)
    out = {}
    for name in MESHES:
        points = load(name)
        rotations = _random_rotations(count, rng)
        volumes = {m: [] for m in methods}
        for r in rotations:
            rotated = np.ascontiguousarray(points @ r.T)
            for m in methods:
                volumes[m].append(bvkit.obb(rotated, m).volume)
        out[name] = {m: np.asarray(v) for m, v in volumes.items()}
    return out


def rotation_summary(study: dict) -> dict:
    summary = {}
    for name, v in study.items():
        row = {
            "dito26_over_pca": float(np.max(v["dito26"] / v["pca"])),
            "dito14_over_dito26": float(np.max(v["dito14"] / v["dito26"])),
            "dito26_max_over_min": float(np.max(v["dito26"]) / np.min(v["dito26"])),
            "dito14_max_over_min": float(np.max(v["dito14"]) / np.min(v["dito14"])),
        }
        if "minimal" in v:
            row["dito26_over_minimal"] = float(np.max(v["dito26"] / v["minimal"]))
            row["minimal_max_over_min"] = float(np.max(v["minimal"]) / np.min(v["minimal"]))
        summary[name] = row
    return summary


# The rotation study before the pose work (commit 2725c1d's message: 40
# rotations, float64, seed 2011, the AVX2 Zen 3 VM). It gives DiTO-26 / PCA
# per mesh only where above 1 ("others < 1"), and for DiTO-14 only the largest
# value over the meshes.
BEFORE = {
    "dito26_over_pca": {"frog": 1.070, "chair": 1.067, "tiger": 1.059},
    "dito26_max_over_min": {
        "frog": 1.180,
        "chair": 1.074,
        "tiger": 1.062,
        "bunny": 1.142,
        "horse": 1.012,
        "golfball": 1.157,
        "hand": 1.103,
    },
}
BEFORE_MAX = {
    "dito26_over_pca": 1.070,
    "dito14_over_dito26": 1.181,
    "dito26_max_over_min": 1.180,
    "dito14_max_over_min": 1.221,
}
GOALS = {
    "dito26_over_pca": "<= 1.02",
    "dito14_over_dito26": "<= 1.05",
    "dito26_max_over_min": "<= 1.05",
}


def rotation_table(summary: dict, count: int, seed: int) -> str:
    heads = {
        "dito26_over_pca": "max DiTO-26 / PCA",
        "dito14_over_dito26": "max DiTO-14 / DiTO-26",
        "dito26_max_over_min": "DiTO-26 max / min",
        "dito14_max_over_min": "DiTO-14 max / min",
        "dito26_over_minimal": "max DiTO-26 / minimal",
        "minimal_max_over_min": "minimal max / min",
    }
    cols = list(heads)[:4] + [c for c in list(heads)[4:] if c in next(iter(summary.values()))]

    def before(col, name):
        if name is None:
            return f"{BEFORE_MAX[col]:.3f}" if col in BEFORE_MAX else ""
        if col == "dito26_over_pca":
            return f"{BEFORE[col][name]:.3f}" if name in BEFORE[col] else "< 1"
        return f"{BEFORE[col][name]:.3f}" if name in BEFORE.get(col, {}) else ""

    lines = [
        f"{count} random rotations per mesh (seed {seed}), float64 input; for each mesh the "
        "largest "
        "ratio over the rotations (the same rotated input) and the largest volume over the "
        "smallest. "
        "Before: commit 2725c1d's message (per mesh where it gives one).",
        "",
    ]
    head, rule = ["mesh"], ["---"]
    for c in cols:
        if c in BEFORE_MAX:
            head += [f"{heads[c]} before", "after"]
            rule += ["---", "---"]
        else:
            head.append(heads[c])
            rule.append("---")
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join(rule) + "|")
    for name in list(summary) + [None]:
        cells = [name if name else "**max**"]
        for c in cols:
            value = summary[name][c] if name else max(r[c] for r in summary.values())
            text = f"{value:.3f}" if name else f"**{value:.3f}**"
            cells += [before(c, name), text] if c in BEFORE_MAX else [text]
        lines.append("| " + " | ".join(cells) + " |")
    cells = ["goal"]
    for c in cols:
        cells += ["", GOALS.get(c, "")] if c in BEFORE_MAX else [GOALS.get(c, "")]
    lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def open3d_minimal(points: np.ndarray):
    import open3d as o3d

    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    return cloud.get_minimal_oriented_bounding_box()


def timed(fn):
    """(result, wall seconds, this process's CPU seconds) of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


def minimal_study(repeats: int) -> dict:
    """Every method's volume and minimal's against trimesh and Open3D (float64, one thread for
    bvkit; times in CPU seconds of this process, minimal the median of `repeats` calls)."""
    try:
        import open3d  # noqa: F401

        have_open3d = True
    except ImportError as error:
        have_open3d = False
        print(
            f"open3d not importable ({error}): its minimal box is skipped (make peers)",
            file=sys.stderr,
        )
    out = {}
    for name in MESHES:
        points = load(name)
        row = {"n": len(points)}
        for m in METHODS + ["minimal"]:
            row[m] = bvkit.obb(points, m).volume
        runs = [timed(lambda: bvkit.obb(points, "minimal", threads=1)) for _ in range(repeats)]
        row["minimal_cpu_s"] = statistics.median(r[2] for r in runs)
        row["minimal_wall_s"] = statistics.median(r[1] for r in runs)
        tm, row["trimesh_wall_s"], row["trimesh_cpu_s"] = timed(lambda: trimesh_box(points))
        row["trimesh"] = frame_volume(points, np.asarray(tm.primitive.transform)[:3, :3])
        if have_open3d:
            box, row["open3d_wall_s"], row["open3d_cpu_s"] = timed(lambda: open3d_minimal(points))
            row["open3d"] = frame_volume(points, np.asarray(box.R))
        out[name] = row
        print(name, json.dumps(row), file=sys.stderr, flush=True)
    return out


def minimal_tables(data: dict) -> str:
    have_open3d = all("open3d" in r for r in data.values())
    cols = METHODS + ["trimesh"] + (["open3d"] if have_open3d else [])
    names = {
        "dito26": "DiTO-26",
        "dito14": "DiTO-14",
        "pca": "PCA",
        "aabb": "AABB",
        "trimesh": "trimesh",
        "open3d": "Open3D",
    }
    lines = ["Volume over minimal's (float64 input, the same run; above 1: minimal is smaller)", ""]
    lines.append("| mesh | " + " | ".join(names[c] for c in cols) + " | minimal's volume |")
    lines.append("|---" * (len(cols) + 2) + "|")
    for name, r in data.items():
        lines.append(
            f"| {name} | "
            + " | ".join(f"{r[c] / r['minimal']:.4f}" for c in cols)
            + f" | {r['minimal']:.6g} |"
        )
    lines.append(
        "| **min** | "
        + " | ".join(f"**{min(r[c] / r['minimal'] for r in data.values()):.4f}**" for c in cols)
        + " | |"
    )
    lines += [
        "",
        "Time, CPU seconds of the process (the same run; bvkit one thread, the median of "
        "its calls; trimesh and Open3D one call each)",
        "",
    ]
    head = "| mesh | n | minimal | trimesh | trimesh / minimal |"
    if have_open3d:
        head += " Open3D | Open3D / minimal |"
    lines += [head, "|---" * (head.count("|") - 1) + "|"]
    for name, r in data.items():
        line = (
            f"| {name} | {r['n']} | {r['minimal_cpu_s']:.3f} | {r['trimesh_cpu_s']:.3f} | "
            f"{r['trimesh_cpu_s'] / r['minimal_cpu_s']:.1f} |"
        )
        if have_open3d:
            line += f" {r['open3d_cpu_s']:.3f} | {r['open3d_cpu_s'] / r['minimal_cpu_s']:.1f} |"
        lines.append(line)
    return "\n".join(lines)


def speed_tables(data: dict) -> str:
    q, s = data["quality"], data["speed"]
    cols = METHODS + ["minimal", "numpy_pca", "trimesh"]
    lines = ["Volume / best known box (bench/data/obb_best.json); float32 input", ""]
    lines.append("| mesh | " + " | ".join(cols) + " | dito26 vs pca |")
    lines.append("|---" * (len(cols) + 2) + "|")
    for name in MESHES:
        row = q[name]
        lines.append(
            f"| {name} | "
            + " | ".join(f"{row[c]:.3f}" for c in cols)
            + f" | {100 * (row['dito26'] / row['pca'] - 1):+.1f}% |"
        )
    means = {c: statistics.mean(q[n][c] for n in MESHES) for c in cols}
    lines.append("| **mean** | " + " | ".join(f"{means[c]:.3f}" for c in cols) + " | |")
    lines += [
        "",
        "Time, median CPU ms of the process (same run; bvkit one thread, numpy and trimesh as they "
        "run); ratios to bvkit's 26-DOP and to the baselines",
        "",
    ]
    lines.append(
        "| mesh | n | 26-DOP | DiTO-26 | DiTO-14 | bvkit PCA | minimal | numpy PCA | trimesh | "
        "DiTO-26 / 26-DOP | trimesh / DiTO-26 | numpy PCA / DiTO-26 |"
    )
    lines.append("|---" * 12 + "|")
    for name in MESHES:
        r = s[name]
        lines.append(
            f"| {name} | {r['n']} | {r['kdop26_ms']:.3f} | {r['dito26_ms']:.3f} | "
            f"{r['dito14_ms']:.3f} | "
            f"{r['pca_ms']:.3f} | {r['minimal_ms']:.0f} | {r['numpy_pca_ms']:.3f} | "
            f"{r['trimesh_ms']:.1f} | "
            f"{r['dito26_ms'] / r['kdop26_ms']:.2f} | {r['trimesh_ms'] / r['dito26_ms']:.0f} | "
            f"{r['numpy_pca_ms'] / r['dito26_ms']:.1f} |"
        )
    return "\n".join(lines)


def machine_line() -> str:
    """What ran the tables: the date, the CPU, the load and bvkit's best target."""
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = " / ".join(f"{x:.1f}" for x in os.getloadavg())
    return (
        f"_{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {cpu}, {os.cpu_count()} CPUs, "
        f"load average {load} at the end; bvkit targets {', '.join(bvkit.targets())}._"
    )


def write_section(doc: Path, key: str, text: str) -> None:
    """Replaces what lies between `<!-- obb_quality:KEY -->` and `<!-- /obb_quality:KEY -->`."""
    begin, end = f"<!-- obb_quality:{key} -->", f"<!-- /obb_quality:{key} -->"
    page = doc.read_text()
    if begin not in page or end not in page:
        raise SystemExit(f"{doc}: no {begin} ... {end} section")
    head, rest = page.split(begin, 1)
    _, tail = rest.split(end, 1)
    doc.write_text(f"{head}{begin}\n{text}\n\n{machine_line()}\n{end}{tail}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--compute-best", action="store_true", help="redo bench/data/obb_best.json")
    parser.add_argument("--grid", type=int, default=20000)
    parser.add_argument("--starts", type=int, default=12)
    parser.add_argument("--iterations", type=int, default=300)
    parser.add_argument("--seed", type=int, default=2011)
    parser.add_argument("--repeats", type=int, default=51)
    parser.add_argument("--trimesh-repeats", type=int, default=5)
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    parser.add_argument(
        "--rotations", type=int, default=0, help="run the rotation study, with this many"
    )
    parser.add_argument("--minimal", action="store_true", help="run the minimal-box comparison")
    parser.add_argument("--speed", action="store_true", help="run the quality and speed tables")
    parser.add_argument(
        "--with-minimal", action="store_true", help="the rotation study also runs minimal"
    )
    parser.add_argument(
        "--docs",
        type=Path,
        nargs="?",
        const=DOCS,
        default=None,
        help=f"also write the tables into their sections of this page (default {DOCS})",
    )
    args = parser.parse_args(argv)
    if not meshes_folder().is_dir():
        print(f"meshes not found in {meshes_folder()} (set BVKIT_MESHES)", file=sys.stderr)
        return 2
    if args.compute_best:
        BEST.parent.mkdir(parents=True, exist_ok=True)
        result = compute_best(args.grid, args.starts, args.iterations, args.seed)
        BEST.write_text(json.dumps(result, indent=1) + "\n")
        return 0
    speed = args.speed or not (args.rotations or args.minimal)
    numbers = {}
    tables = []  # (docs section, markdown)
    if args.rotations:
        methods = ("dito26", "dito14", "pca") + (("minimal",) if args.with_minimal else ())
        numbers["rotations"] = rotation_summary(rotation_study(args.rotations, args.seed, methods))
        tables.append(
            ("rotations", rotation_table(numbers["rotations"], args.rotations, args.seed))
        )
    if args.minimal:
        numbers["minimal"] = minimal_study(max(3, args.trimesh_repeats))
        tables.append(("minimal", minimal_tables(numbers["minimal"])))
    if speed:
        numbers["speed"] = report(args.repeats, args.trimesh_repeats)
        tables.append(("speed", speed_tables(numbers["speed"])))
    for key, text in tables:
        print(text + "\n")
        if args.docs:
            write_section(args.docs, key, text)
    if args.json:
        args.json.write_text(json.dumps(numbers, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
