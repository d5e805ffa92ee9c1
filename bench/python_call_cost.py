"""Per-call cost of the single-volume functions from Python, against the C++ time.

For n = 8 and 1000 gaussian points, float32 and float64, it times
``bvkit.aabb``, ``kdop`` (k = 26), ``kdop_extremes``, ``sphere`` (epos26 and
exact) and ``obb`` (dito26) four ways:

* ``bvkit``: the public call, ``bvkit.aabb(p)``;
* ``raw``: the ``bvkit._core`` call it makes, with prepared arguments;
* ``C++``: the same computation timed in C++ by ``bvkit._core.time_volume``
  (a C++ loop through the public C++ API: no Python at all; kdop_extremes has
  no such kind, so its C++ time is left out);
* ``C++ 1``: one such call at a time (``time_volume`` with reps=1), timed in
  C++ but between Python work, as the public call runs: what the computation
  costs with caches and branch predictors as Python leaves them;
* ``numpy``: ``p.min(0), p.max(0)``, the AABB a numpy user writes.

``overhead`` is bvkit minus C++ (the loop): what the call costs from Python,
the figure the goal of issue 20 is stated in. A second
table breaks the Python side down (input normalisation, the nan_policy pass,
option checks, building the result object).

Every figure is the median over rounds of samples (each sample a
loop of calls taking a few milliseconds, its median call on the wall clock,
in Python and in C++ alike), the cases
interleaved within each round; the spread is the interquartile range of the
samples. With ``--baseline DIR`` (a copy of an older installed ``bvkit``
package, e.g. ``build/before/bvkit``) the rounds alternate between that
package and the installed one, each in its own process, so "before" and
"after" come from the same run:

    .venv/bin/python bench/python_call_cost.py
    .venv/bin/python bench/python_call_cost.py --baseline build/before --rounds 8
    .venv/bin/python bench/python_call_cost.py --json out.json

Results: docs/python-call-cost.md.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

SIZES = (8, 1000)
DTYPES = ("float32", "float64")
#: (row name, public call, raw call of the current package, raw call of the
#: previous one, time_volume kind or None).
FUNCTIONS = (
    ("aabb", "bvkit.aabb(p)", "_core.aabb_try(p, None, None)", "_core.aabb(p, '', 0)", "aabb"),
    (
        "kdop 26",
        "bvkit.kdop(p, 26)",
        "_core.kdop_try(p, 26, None, None)",
        "_core.kdop(p, 26, None, '', 0)",
        "kdop26",
    ),
    (
        "kdop_extremes 26",
        "bvkit.kdop_extremes(p, 26)",
        "_core.kdop_extremes_try(p, 26, None, None)",
        "_core.kdop_extremes(p, 26, None, '', 0)",
        None,
    ),
    (
        "sphere epos26",
        "bvkit.sphere(p, 'epos26')",
        "_core.sphere_try(p, 'epos26', None, None)",
        "_core.sphere(p, 'epos26', '', 0)",
        "epos26",
    ),
    (
        "sphere exact",
        "bvkit.sphere(p, 'exact')",
        "_core.sphere_try(p, 'exact', None, None)",
        "_core.sphere(p, 'exact', '', 0)",
        "exact",
    ),
    (
        "obb dito26",
        "bvkit.obb(p)",
        "_core.obb_try(p, 'dito26', None, None)",
        "_core.obb(p, 'dito26', '', 0)",
        "obb:dito26",
    ),
)
#: The Python side of bvkit.aabb / kdop / sphere, step by step: (label, statement in
#: the current package, statement in the previous one). The checked path's steps; the
#: fast path skips the first five for plain arguments.
BREAKDOWN = (
    ("as_points(p)", "as_points(p)", None),
    ("apply_nan_policy(p, 'raise')", "apply_nan_policy(p, 'raise')", None),
    ("target_name(None)", "target_name(None)", None),
    ("thread_count(None)", "thread_count(None)", None),
    ("normal_set(26, None)", "normal_set(26, None)", None),
    ("the Aabb from _core's arrays", "aabb_from_core(aabb_t)", "Aabb._from_core(lo, hi)"),
    (
        "the Kdop from _core's arrays",
        "kdop_from_core(kdop_t)",
        "Kdop._from_core(normals, klo, khi)",
    ),
    (
        "the Sphere from _core's arrays",
        "sphere_from_core(sphere_t, 'epos26')",
        "Sphere._from_core(lo, 1.0, 'epos26')",
    ),
)
SAMPLE_SECONDS = 0.004


def _cloud(n: int, dtype: str):
    import numpy as np

    return np.random.default_rng(n).normal(size=(n, 3)).astype(dtype)


def _loop(stmt: str, env: dict):
    """A per-call timer of `stmt` and the call count for ~SAMPLE_SECONDS a sample.

    Each call is timed alone (perf_counter_ns around it) and a sample is the
    median call, less the median of the same timing around no statement: the
    same statistic as the C++ column (the median of time_volume's single
    calls, on its steady clock), and on a loaded machine robust to the
    preempted calls that a loop's mean would add to one side only.
    """
    source = (
        "def _sample(_n, _clock):\n"
        "    _t = [0] * _n\n"
        "    for _i in range(_n):\n"
        "        _a = _clock()\n"
        f"        {stmt}\n"
        "        _t[_i] = _clock() - _a\n"
        "    return _t\n"
    )
    space = dict(env)
    exec(source, space)
    sample = space["_sample"]
    number = 1
    while sum(sample(number, time.perf_counter_ns)) < SAMPLE_SECONDS * 1e9 and number < 1 << 16:
        number *= 4
    return sample, number


def _median_us(sample, number) -> float:
    return statistics.median(sample(number, time.perf_counter_ns)) / 1e3


def worker(samples: int) -> dict:
    """{case: [microseconds per call, one per sample]} for the installed (or sys.path's) bvkit."""
    import bvkit
    import numpy as np
    from bvkit import _core, _options, _points, _volumes

    current = hasattr(_core, "aabb_try")
    env = {"bvkit": bvkit, "_core": _core, "np": np}
    env.update(
        as_points=_points.as_points,
        apply_nan_policy=_points.apply_nan_policy,
        target_name=_options.target_name,
        thread_count=_options.thread_count,
        normal_set=_options.normal_set,
    )
    # The result constructors: functions of _core's tuple now, classmethods before.
    for name in ("aabb_from_core", "kdop_from_core", "sphere_from_core"):
        env[name] = getattr(_volumes, name, None)
    env.update(Aabb=_volumes.Aabb, Kdop=_volumes.Kdop, Sphere=_volumes.Sphere)
    cases = []  # (key, statement or C++ kind, environment)
    for n in SIZES:
        for dtype in DTYPES:
            p = _cloud(n, dtype)
            local = dict(env, p=p)
            box = bvkit.aabb(p)
            dop = bvkit.kdop(p, 26)
            local.update(
                lo=box.lo,
                hi=box.hi,
                normals=dop.normals,
                klo=dop.lo,
                khi=dop.hi,
                aabb_t=(box.lo, box.hi),
                kdop_t=(dop.normals, dop.lo, dop.hi),
                sphere_t=(box.lo, 1.0, None),
            )
            for name, public, raw_now, raw_before, kind in FUNCTIONS:
                cases.append(((n, dtype, name, "bvkit"), public, local))
                cases.append(((n, dtype, name, "raw"), raw_now if current else raw_before, local))
                if kind is not None:
                    cases.append(((n, dtype, name, "C++"), ("cpp", kind), local))
                    cases.append(((n, dtype, name, "C++ 1"), ("cpp1", kind), local))
            cases.append(((n, dtype, "aabb", "numpy"), "p.min(0), p.max(0)", local))
            if n == SIZES[0]:
                for label, now, before in BREAKDOWN:
                    cases.append(
                        ((n, dtype, label, "step"), now if current else before or now, local)
                    )
    loops = {}
    for key, stmt, local in cases:
        if isinstance(stmt, tuple):
            loops[key] = stmt
        else:
            loops[key] = _loop(stmt, local)
    results = {key: [] for key, _, _ in cases}
    nothing = _loop("pass", env)
    for _ in range(samples):
        empty = _median_us(*nothing)  # the timer's own cost, taken off every Python sample
        for key, _, local in cases:
            loop = loops[key]
            if loop[0] == "cpp":  # C++'s own loop: the same call back to back
                seconds = _core.time_volume(local["p"], loop[1], "", 0, 200, 20)
                results[key].append(float(np.median(seconds)) * 1e6)
            elif loop[0] == "cpp1":  # one call at a time, timed in C++, between Python work
                seconds = [
                    _core.time_volume(local["p"], loop[1], "", 0, 1, 0)[0] for _ in range(100)
                ]
                results[key].append(float(np.median(seconds)) * 1e6)
            else:
                sample, number = loop
                results[key].append(_median_us(sample, number) - empty)
    return {json.dumps(key): values for key, values in results.items()}


def _run_worker(path: str | None, samples: int) -> dict:
    env = dict(os.environ)
    if path is not None:
        env["PYTHONPATH"] = os.path.abspath(path) + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run(
        [sys.executable, os.path.abspath(__file__), "--worker", str(samples)],
        env=env,
        capture_output=True,
        text=True,
        cwd="/",
    )
    if out.returncode != 0:
        sys.exit(f"the worker for {path or 'the installed bvkit'} failed:\n{out.stderr}")
    return json.loads(out.stdout)


def _summary(values: list) -> tuple:
    q = statistics.quantiles(values, n=4) if len(values) >= 2 else [values[0]] * 3
    return statistics.median(values), q[0], q[2]


def _fmt(value) -> str:
    if value is None:
        return "—"
    return f"{value:.2f}" if value < 100 else f"{value:.0f}"


def _cell(stat) -> str:
    return "—" if stat is None else _fmt(stat[0])


def _table(stats: dict, label: str) -> list:
    """One package: every column, and the spread (interquartile range) of the public call."""
    lines = [
        f"### {label}",
        "",
        "| n | dtype | function | bvkit µs (IQR) | raw _core µs | C++ µs | C++ 1 µs "
        "| overhead µs | numpy min/max µs |",
        "|---:|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for n in SIZES:
        for dtype in DTYPES:
            for name, *_ in FUNCTIONS:
                bv, raw, cpp, one, npy = (
                    stats.get((n, dtype, name, col))
                    for col in ("bvkit", "raw", "C++", "C++ 1", "numpy")
                )
                over = None if cpp is None else (bv[0] - cpp[0],)
                lines.append(
                    f"| {n} | {dtype} | {name} | {_fmt(bv[0])} ({_fmt(bv[1])}–{_fmt(bv[2])}) "
                    f"| {_cell(raw)} | {_cell(cpp)} | {_cell(one)} | {_cell(over)} "
                    f"| {_cell(npy)} |"
                )
    lines.append("")
    return lines


def _comparison(before: dict, after: dict) -> list:
    """Before and after side by side: the public call and its overhead above C++ in each."""
    lines = [
        "### before and after (same run)",
        "",
        "| n | dtype | function | C++ µs | before µs | after µs | overhead before µs "
        "| overhead after µs | after / before |",
        "|---:|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for n in SIZES:
        for dtype in DTYPES:
            for name, *_ in FUNCTIONS:
                key = (n, dtype, name)
                b, a = before[key + ("bvkit",)], after[key + ("bvkit",)]
                cb, ca = before.get(key + ("C++",)), after.get(key + ("C++",))
                ob = None if cb is None else (b[0] - cb[0],)
                oa = None if ca is None else (a[0] - ca[0],)
                lines.append(
                    f"| {n} | {dtype} | {name} | {_cell(ca)} | {_cell(b)} | {_cell(a)} "
                    f"| {_cell(ob)} | {_cell(oa)} | {a[0] / b[0]:.2f} |"
                )
    lines.append("")
    return lines


def _steps(stats: dict, label: str) -> list:
    lines = [
        f"### {label}: the Python side, step by step (n = {SIZES[0]})",
        "",
        "| step | float32 µs | float64 µs |",
        "|---|---:|---:|",
    ]
    for step, *_ in BREAKDOWN:
        cells = [stats.get((SIZES[0], dtype, step, "step")) for dtype in DTYPES]
        lines.append(f"| `{step}` | " + " | ".join(_fmt(c and c[0]) for c in cells) + " |")
    lines.append("")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--worker", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--baseline", help="a folder holding an older bvkit package")
    parser.add_argument("--rounds", type=int, default=6, help="worker processes per package")
    parser.add_argument("--samples", type=int, default=5, help="samples per case per round")
    parser.add_argument("--json", help="write the samples here")
    args = parser.parse_args()
    if args.worker is not None:
        json.dump(worker(args.worker), sys.stdout)
        return
    packages = {"current": None}
    if args.baseline:
        packages = {"baseline": args.baseline, "current": None}
    samples = {name: {} for name in packages}
    for r in range(args.rounds):
        order = list(packages) if r % 2 == 0 else list(reversed(packages))
        for name in order:
            for key, values in _run_worker(packages[name], args.samples).items():
                samples[name].setdefault(key, []).extend(values)
        print(f"round {r + 1}/{args.rounds} done", file=sys.stderr)
    lines = [
        f"Rounds: {args.rounds} x {args.samples} samples per case; median (interquartile "
        f"range) of µs per call (each sample the median call, wall clock); "
        f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at the end.",
        "",
    ]
    stats = {
        name: {tuple(json.loads(k)): _summary(v) for k, v in samples[name].items()}
        for name in packages
    }
    if "baseline" in stats:
        lines += _comparison(stats["baseline"], stats["current"])
    for name in packages:
        lines += _table(stats[name], name)
        lines += _steps(stats[name], name)
    print("\n".join(lines))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(samples, f)


if __name__ == "__main__":
    main()
