"""trueform's tree build as a timing anchor for ``bvkit bench --bvh`` (benchmark-only).

trueform (PyPI ``trueform``, PolyForm Noncommercial licence) is used here to
time it and for nothing else: it is imported only inside the worker process
this module starts, never by bvkit itself, and nothing of it is copied.

Why a worker process: trueform runs on its own statically linked oneTBB, whose
thread count is the number of CPUs the process may run on when it first starts
a task; the only way to give it one thread is to start it in a process pinned
to one CPU (``os.sched_setaffinity`` before the import), which must not pin
bvkit's own threads. The worker times each build with its own clocks (process
CPU time, wall time) and answers over a pipe, so its builds interleave with
bvkit's as any other case does.

Protocol (text lines): the parent starts ``python -m bvkit.cli._bvh_trueform
FILE.npz CPUS``; the worker answers ``ready N`` (N: the CPUs it may use) or
``missing WHY``; then each ``build`` is answered ``CPU_S WALL_S`` (a fresh
``trueform.Mesh(faces, vertices)`` and its ``build_tree()``, both timed: that
is what ``bvkit.bvh(vertices, faces)`` does), and ``quit`` ends it.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile

import numpy as np

from bvkit.cli._bvh_peers import Case


class _Worker:
    def __init__(self, vertices, faces, cpus):
        self._dir = tempfile.TemporaryDirectory(prefix="bvkit-trueform-")
        path = os.path.join(self._dir.name, "mesh.npz")
        np.savez(path, vertices=vertices, faces=faces)
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "bvkit.cli._bvh_trueform", path, str(cpus)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        self.answer = self._read()

    def _read(self):
        line = self._proc.stdout.readline().strip()
        if not line:
            code = self._proc.wait()
            raise RuntimeError(f"the trueform worker ended (status {code})")
        return line

    def ask(self, command):
        self._proc.stdin.write(command + "\n")
        self._proc.stdin.flush()
        return self._read()

    def close(self):
        if self._proc.poll() is None:
            try:
                self._proc.stdin.write("quit\n")
                self._proc.stdin.close()
            except OSError:
                pass
            self._proc.wait(timeout=30)
        self._dir.cleanup()


class _TrueformCase(Case):
    def __init__(self, worker, threads):
        super().__init__("trueform", "tree", "own", threads, build=None)
        self._worker = worker

    def timed_build(self):
        cpu, wall = self._worker.ask("build").split()
        return float(cpu), float(wall)

    def close(self):
        self._worker.close()


def trueform_cases(vertices, faces, threads_list):
    """([Case], note): trueform's build pinned to one CPU where 1 is in threads_list, and on
    every CPU this process may use where a count above 1 is; or no case and why."""
    allowed = sorted(os.sched_getaffinity(0))
    wanted = []
    if 1 in threads_list:
        wanted.append(1)
    if any(t > 1 for t in threads_list) and len(allowed) > 1:
        wanted.append(len(allowed))
    cases = []
    for cpus in wanted:
        worker = _Worker(vertices, faces, cpus)
        kind, _, rest = worker.answer.partition(" ")
        if kind != "ready":
            worker.close()
            for c in cases:
                c.close()
            return [], f"trueform not available ({rest}): pip install trueform (skipped)"
        cases.append(_TrueformCase(worker, int(rest)))
    return cases, None


def _serve(path, cpus):
    allowed = sorted(os.sched_getaffinity(0))
    os.sched_setaffinity(0, allowed[:cpus])  # before trueform's oneTBB starts
    try:
        import trueform
    except ImportError as error:
        print(f"missing {error}", flush=True)
        return
    data = np.load(path)
    vertices, faces = data["vertices"], data["faces"]
    print(f"ready {len(os.sched_getaffinity(0))}", flush=True)
    import time

    for line in sys.stdin:
        if line.strip() != "build":
            break
        c, t = time.process_time(), time.perf_counter()
        trueform.Mesh(faces, vertices).build_tree()
        print(f"{time.process_time() - c!r} {time.perf_counter() - t!r}", flush=True)


if __name__ == "__main__":
    _serve(sys.argv[1], int(sys.argv[2]))
