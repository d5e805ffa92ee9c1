"""BVH builds to time side by side: bvkit.bvh and the peers' Python APIs (benchmark-only).

Shared by ``bvkit bench --bvh`` (_bench_bvh.py) and bench/bvh_peers.py. Each
tree to time is a ``Case``: a build and, where the system has one, a refit,
both timed by ``interleave`` in rounds over all cases (one build of every case,
then one refit of every case, per round), so that the neighbours' load on the
shared machine falls on every case alike. Times are process CPU time (the work,
whatever the load); the median wall time rides along.

Peers, each imported only here and only when asked for: Coal 3 (PyPI ``coal``;
its Python module exposes the OBB and OBBRSS trees; split: mean along the
longest axis) and python-fcl (OBBRSS only, no refit). Their input conversion
(numpy to their vector types) is done once, outside the timing; their build is
``beginModel``/``addSubModel``/``endModel``, Coal's refit
``beginReplaceModel``/``replaceSubModel``/``endReplaceModel(True, True)``
(bottom-up). A peer that is not installed gives no case and a one-line note.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import bvkit

__all__ = [
    "Case",
    "Ms",
    "bvkit_cases",
    "coal_cases",
    "fcl_cases",
    "interleave",
    "median_ms",
    "stored_dtype",
]


class Ms(float):
    """Median process CPU milliseconds of the runs, carrying the median wall time and the
    spread ((max - min) / median of the CPU times).

    On the shared VM the wall time of a one-thread build mostly measures the
    neighbours' load; the process CPU time is the work itself.
    """

    def __new__(cls, cpu, wall):
        cpu = [1e3 * c for c in cpu]
        median = statistics.median(cpu) if cpu else float("nan")
        self = super().__new__(cls, median)
        self.wall = 1e3 * statistics.median(wall) if wall else float("nan")
        self.spread = (max(cpu) - min(cpu)) / median if cpu and median > 0 else float("nan")
        self.reps = len(cpu)
        return self

    def __format__(self, spec):
        return f"{float(self):{spec}} ({self.wall:{spec}})"


NO_TIME = Ms([], [])


def _clock(fn):
    """(CPU seconds, wall seconds) of one call of fn in this process."""
    c, t = time.process_time(), time.perf_counter()
    fn()
    return time.process_time() - c, time.perf_counter() - t


def median_ms(fn, reps):
    cpu, wall = [], []
    for _ in range(reps):
        c, w = _clock(fn)
        cpu.append(c)
        wall.append(w)
    return Ms(cpu, wall)


class Case:
    """One tree to time: `build()` makes it (and keeps it for `refit()`), `refit` is None where
    the system has none. `timed_build`/`timed_refit` return (CPU s, wall s); a case whose
    work runs in another process (trueform) overrides them with that process's own clocks.
    `bytes_per_triangle()` is NaN where the system does not say."""

    def __init__(self, system, tree, split, threads, build, refit=None, nbytes=None):
        self.system, self.tree, self.split, self.threads = system, tree, split, threads
        self._build, self._refit, self._nbytes = build, refit, nbytes
        self.has_refit = refit is not None

    def timed_build(self):
        return _clock(self._build)

    def timed_refit(self):
        return _clock(self._refit)

    def bytes_per_triangle(self, n_triangles):
        return float("nan") if self._nbytes is None else self._nbytes() / n_triangles

    def close(self):
        """Frees what the case holds (its tree; a worker process)."""


def interleave(cases, reps, n_triangles, warmup=1, progress=None):
    """Times every case: `warmup` untimed rounds, then `reps` rounds, each one build of every
    case then one refit of every case (in that order). Returns one dict per case."""
    step = progress or (lambda label: None)
    times = {id(c): ([], [], [], []) for c in cases}
    for r in range(warmup + reps):
        for c in cases:
            step(f"{c.system} {c.tree} {c.split} x{c.threads}: build {r + 1}")
            cpu, wall = c.timed_build()
            if r >= warmup:
                times[id(c)][0].append(cpu)
                times[id(c)][1].append(wall)
        for c in cases:
            if c.has_refit:
                step(f"{c.system} {c.tree} {c.split} x{c.threads}: refit {r + 1}")
                cpu, wall = c.timed_refit()
                if r >= warmup:
                    times[id(c)][2].append(cpu)
                    times[id(c)][3].append(wall)
    rows = []
    for c in cases:
        bc, bw, rc, rw = times[id(c)]
        rows.append(
            {
                "system": c.system,
                "tree": c.tree,
                "split": c.split,
                "threads": c.threads,
                "build": Ms(bc, bw),
                "refit": Ms(rc, rw) if c.has_refit else NO_TIME,
                "bytes_per_triangle": c.bytes_per_triangle(n_triangles),
            }
        )
    return rows


def stored_dtype(vertices):
    """The vertices as stored: trimesh widens float32 files to float64, which this undoes when
    it is exact (chair.ply stores float64 and stays so)."""
    v32 = vertices.astype(np.float32)
    return v32 if np.array_equal(v32, vertices) else vertices


def bvkit_cases(vertices, faces, bvs, splits, threads_list):
    """bvkit.bvh of every (bv, split, threads); refit to the vertices scaled by 1.01."""
    v = stored_dtype(np.asarray(vertices))
    moved = (v * 1.01).astype(v.dtype)
    cases = []
    for threads in threads_list:
        for bv in bvs:
            for split in splits:
                holder = {}

                def build(bv=bv, split=split, threads=threads, holder=holder):
                    holder.pop("t", None)  # the old tree is freed first, as for the peers
                    holder["t"] = bvkit.bvh(v, faces, bv=bv, split=split, threads=threads)

                def refit(threads=threads, holder=holder):
                    holder["t"].refit(moved, threads=threads)

                def nbytes(holder=holder):
                    return holder["t"].nbytes

                cases.append(Case("bvkit", bv, split, threads, build, refit, nbytes))
    return cases


def coal_cases(vertices, faces):
    """([Case], note): Coal's OBB and OBBRSS trees, or no case and why."""
    try:
        import coal
    except ImportError:
        return [], "coal not installed: pip install coal (skipped)"

    def vec3s(array):
        out = coal.StdVec_Vec3s()
        for row in np.asarray(array, dtype=np.float64):
            out.append(row)
        return out

    vs, moved = vec3s(vertices), vec3s(np.asarray(vertices, dtype=np.float64) * 1.01)
    ts = coal.StdVec_Triangle()
    for a, b, c in np.asarray(faces).tolist():
        ts.append(coal.Triangle(a, b, c))
    n_v, n_t = len(vertices), len(faces)
    cases = []
    for name, cls in (("OBB", coal.BVHModelOBB), ("OBBRSS", coal.BVHModelOBBRSS)):
        holder = {}

        def build(cls=cls, holder=holder):
            holder.pop("m", None)
            m = cls()
            m.beginModel(n_t, n_v)
            m.addSubModel(vs, ts)
            m.endModel()
            holder["m"] = m

        def refit(holder=holder):
            m = holder["m"]
            m.beginReplaceModel()
            m.replaceSubModel(moved)
            m.endReplaceModel(True, True)

        def nbytes(holder=holder):
            return holder["m"].memUsage(False)

        cases.append(Case("coal", name, "mean", 1, build, refit, nbytes))
    return cases, None


def fcl_cases(vertices, faces):
    """([Case], note): python-fcl's OBBRSS tree (its only one; no refit, no memory figure)."""
    try:
        import fcl
    except ImportError:
        return [], "python-fcl not installed: pip install python-fcl (skipped)"
    v64 = np.ascontiguousarray(vertices, dtype=np.float64)
    f32 = np.ascontiguousarray(faces, dtype=np.int32)
    holder = {}

    def build():
        holder.pop("m", None)
        m = fcl.BVHModel()
        m.beginModel(len(v64), len(f32))
        m.addSubModel(v64, f32)
        m.endModel()
        holder["m"] = m

    return [Case("python-fcl", "OBBRSS", "mean", 1, build)], None
