#!/usr/bin/env python3
"""Run bvkit_bench and write docs/performance.md.

Usage:
    scripts/perf_table.py [BENCH] [--reps N] [--min-time S] [--quick | --full]
                          [--filter REGEX] [--interleave] [--out PATH] [--json PATH]
                          [--from-json PATH ...]

BENCH is the bvkit_bench binary; without it the script looks in build/bench/bench/,
build/cpp/bench/ and build/dev/bench/. Build it with

    cmake -S . -B build/bench -G Ninja -DBVKIT_BUILD_TESTS=OFF
    cmake --build build/bench -j2 --target bvkit_bench

Every benchmark is one thread. Numbers are medians of N repetitions (default 5, each
at least --min-time 0.01 s) of Google Benchmark's CPU time, reported as ns per point;
CPU time rather than wall time because the machine is shared. The default selection keeps a
run to a few minutes on a 2-core machine: everything on the gaussian sets up to 1M
points and on the meshes, the 10M set for the SIMD targets (and for seq/scalar only
aabb, kdop26 and the baselines), and the other layouts at 100k and 1M points.
--quick measures a handful of algorithms on three data sets; --full runs everything.
Python 3 standard library only.
"""

import argparse
import datetime
import json
import os
import re
import shlex
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

ALGOS = [
    "aabb",
    "kdop14",
    "kdop18",
    "kdop26",
    "kdop98",
    "kdop26_extremes",
    "ritter",
    "epos6",
    "epos14",
    "epos26",
    "epos98",
    "exact",
]
BASELINES = ["stream", "best_compiler_aabb", "best_compiler_kdop26"]
GAUSS = [
    "gauss_4000",
    "gauss_30000",
    "gauss_100000",
    "gauss_330000",
    "gauss_1000000",
    "gauss_10000000",
]
MESHES = ["frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"]
LAYOUTS = ["xyz32", "soa32", "stride32", "xyz64"]
REF_TARGETS = ["seq", "scalar"]
KEY_ALGOS = ["kdop26", "epos26", "aabb", "exact"]
KEY_DATA = ["gauss_100000", "gauss_1000000"]


def alt(names):
    return "(" + "|".join(re.escape(n) for n in names) + ")"


def selections(mode, simd):
    """Filters (one bvkit_bench run each) for a mode; simd: the SIMD target names.

    (Google Benchmark's regex has no look-ahead, so targets are spelled out.)"""
    if mode == "full":
        return [".*"]
    if mode == "quick":
        algos = ["aabb", "kdop26", "ritter", "epos26", "exact"] + BASELINES
        data = ["gauss_100000", "gauss_1000000", "hand"]
        return ["^%s/[^/]+/%s/xyz32$" % (alt(algos), alt(data))]
    small = GAUSS[:-1] + MESHES
    big_ref = ["aabb", "kdop26"] + BASELINES
    out = [
        # every algorithm and target on packed float32, up to 1M points, and the meshes
        "^[^/]+/[^/]+/%s/xyz32$" % alt(small),
        # 10M points: seq and scalar only where cheap, the SIMD targets everywhere
        "^%s/[^/]+/gauss_10000000/xyz32$" % alt(big_ref),
    ]
    if simd:
        out.append(
            "^%s/%s/gauss_10000000/xyz32$"
            % (alt([a for a in ALGOS if a not in big_ref]), alt(simd))
        )
    # the other layouts
    out.append("^[^/]+/[^/]+/(gauss_100000|gauss_1000000)/(soa32|stride32|xyz64)$")
    # 1 and 2 threads and automatic, wall time (the paper's Table 5)
    out.append("^threads_")
    return out


def list_targets(bench):
    """The SIMD targets bvkit_bench registered (all but seq, scalar, native)."""
    out = subprocess.run(
        [bench, "--benchmark_list_tests=true"],
        check=True,
        stdout=subprocess.PIPE,
        universal_newlines=True,
    ).stdout
    seen = []
    for line in out.splitlines():
        parts = line.strip().split("/")
        if len(parts) == 4 and parts[1] not in ("seq", "scalar", "native") and parts[1] not in seen:
            seen.append(parts[1])
    return seen


def find_bench(explicit):
    if explicit:
        return explicit
    for sub in ("build/bench/bench", "build/cpp/bench", "build/dev/bench"):
        path = os.path.join(REPO, sub, "bvkit_bench")
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    sys.exit("bvkit_bench not found: pass its path, or build it (see --help)")


def run_bench(bench, flt, reps, min_time, interleave=False):
    cmd = [
        bench,
        "--benchmark_filter=" + flt,
        "--benchmark_format=json",
        "--benchmark_repetitions=%d" % reps,
        "--benchmark_min_time=%g" % min_time,
    ]
    if reps > 1:
        cmd.append("--benchmark_report_aggregates_only=true")
    if interleave:
        cmd.append("--benchmark_enable_random_interleaving=true")
    print("+ " + " ".join(shlex.quote(c) for c in cmd), file=sys.stderr, flush=True)
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, universal_newlines=True).stdout
    return json.loads(out)


def collect(docs):
    """name -> {ns, cv, points, error} from median aggregates (or single runs)."""
    res = {}
    context = docs[0].get("context", {}) if docs else {}
    for doc in docs:
        runs = doc.get("benchmarks", [])
        have_median = any(r.get("aggregate_name") == "median" for r in runs)
        cvs = {}
        for r in runs:
            if r.get("aggregate_name") == "cv":
                cvs[r["run_name"]] = r.get("ns_per_point")
        for r in runs:
            name = r.get("run_name", r["name"])
            if r.get("error_occurred"):
                res[name] = {"error": r.get("error_message", "error")}
                continue
            if have_median:
                if r.get("aggregate_name") != "median":
                    continue
            elif r.get("run_type", "iteration") != "iteration":
                continue
            if "ns_per_point" not in r:
                continue
            res[name] = {
                "ns": float(r["ns_per_point"]),
                "points": int(r.get("points", 0)),
                "cv": cvs.get(name),
                "reps": int(r.get("repetitions", 1)),
            }
    return res, context


def sh(cmd):
    try:
        return subprocess.run(
            cmd,
            cwd=REPO,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            universal_newlines=True,
        ).stdout.strip()
    except OSError:
        return ""


def machine():
    model, caches = "unknown CPU", []
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    for line in sh(["lscpu"]).splitlines():
        m = re.match(r"\s*(L1d|L2|L3) cache:\s*(.*)", line)
        if m:
            caches.append("%s %s" % (m.group(1), m.group(2)))
    return model, os.cpu_count() or 0, ", ".join(caches)


def fmt_ns(v):
    if v is None:
        return "—"
    if v >= 100:
        return "%.0f" % v
    if v >= 10:
        return "%.1f" % v
    if v >= 1:
        return "%.2f" % v
    return "%.3f" % v


def fmt_ratio(v, suffix="x"):
    if v is None:
        return "—"
    return ("%.1f" % v if v >= 10 else "%.2f" % v) + suffix


class Table:
    def __init__(self, res):
        self.res = res
        names = [n.split("/") for n in res if n.count("/") == 3]
        self.targets = []
        for t in REF_TARGETS + ["sse4", "avx2", "avx512"] + sorted({p[1] for p in names}):
            if t != "native" and any(p[1] == t for p in names) and t not in self.targets:
                self.targets.append(t)
        self.simd = [t for t in self.targets if t not in REF_TARGETS]
        present = {p[2] for p in names}
        self.data = [d for d in GAUSS + MESHES if d in present]
        self.points = {}
        for n, v in res.items():
            if "points" in v and v["points"]:
                self.points[n.split("/")[2]] = v["points"]

    def ns(self, algo, target, data, layout="xyz32"):
        v = self.res.get("%s/%s/%s/%s" % (algo, target, data, layout))
        return v.get("ns") if v else None

    def ratio(self, a, b):
        return a / b if a is not None and b else None

    def data_label(self, d):
        n = self.points.get(d)
        if d.startswith("gauss_"):
            n = int(d.split("_")[1])
            return "g" + short_count(n)
        return "%s %s" % (d, short_count(n)) if n else d

    def header(self, first, cols):
        return ["| " + first + " | " + " | ".join(cols) + " |", "|---|" + "---:|" * len(cols)]

    def grid(self, first, rows, data):
        """rows: [(label, fn(data) -> str)]"""
        lines = self.header(first, [self.data_label(d) for d in data])
        for label, fn in rows:
            lines.append("| %s | %s |" % (label, " | ".join(fn(d) for d in data)))
        return lines


def short_count(n):
    if n is None:
        return "?"
    if n >= 1000000 and n % 1000000 == 0:
        return "%dM" % (n // 1000000)
    if n >= 1000:
        return "%gk" % round(n / 1000.0, 0 if n >= 10000 else 1)
    return str(n)


def provenance(bench):
    """Commit and tree state when the run starts (others may commit during it)."""
    meta = {
        "commit": sh(["git", "rev-parse", "--short", "HEAD"]) or "unknown",
        "dirty": bool(
            sh(["git", "--no-optional-locks", "status", "--porcelain", "--untracked-files=no"])
        ),
        "date": datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
    }
    if bench and os.path.exists(bench):
        meta["built"] = datetime.datetime.fromtimestamp(os.path.getmtime(bench)).strftime(
            "%Y-%m-%d %H:%M"
        )
    return meta


def _compiler_registers():
    """What -march=native makes of the compiler baseline here: zmm only with AVX-512."""
    try:
        with open("/proc/cpuinfo") as f:
            flags = f.read()
    except OSError:
        return "GCC vectorises it with the widest registers -march=native allows"
    if " avx512f" in flags:
        return "GCC vectorises it with zmm registers"
    return (
        "this CPU has no AVX-512, so GCC vectorises it with ymm registers, "
        "the widest -march=native allows"
    )


def render(res, context, args, cmdline, wall, meta):
    t = Table(res)
    model, ncpu, caches = machine()
    commit, dirty, today = meta["commit"], meta["dirty"], meta["date"]
    L = []
    L.append("# bvkit performance")
    L.append("")
    L.append("Generated by `scripts/perf_table.py`; do not edit by hand. Regenerate with:")
    L.append("")
    L.append("```sh")
    L.append("cmake -S . -B build/bench -G Ninja -DBVKIT_BUILD_TESTS=OFF")
    L.append("cmake --build build/bench -j2 --target bvkit_bench")
    L.append(cmdline)
    L.append("```")
    L.append("")
    L.append(
        "- **Machine:** %s, %d CPUs%s." % (model, ncpu, (" (" + caches + ")") if caches else "")
    )
    L.append(
        "- **Date:** %s. **Commit:** `%s`%s (%s)%s."
        % (
            today,
            commit,
            " with uncommitted changes in the working tree" if dirty else "",
            meta.get("when", "at the start of the run"),
            "; `bvkit_bench` built %s" % meta["built"] if meta.get("built") else "",
        )
    )
    L.append(
        "- **bvkit targets here:** %s (Google Benchmark sees %s CPUs at %s MHz)."
        % (
            context.get("bvkit_targets", "?"),
            context.get("num_cpus", "?"),
            context.get("mhz_per_cpu", "?"),
        )
    )
    reps = sorted(v["reps"] for v in res.values() if "reps" in v)
    reps = reps[len(reps) // 2] if reps else args.reps
    cvs = sorted(v["cv"] for v in res.values() if v.get("cv") is not None)
    noise = ""
    if cvs:
        noise = (
            " Spread of the repetitions (coefficient of variation of ns/point): median %.1f%%, "
            "90th percentile %.1f%%."
            % (100 * cvs[len(cvs) // 2], 100 * cvs[int(0.9 * (len(cvs) - 1))])
        )
    L.append(
        "- **Method:** one thread (`Options.threads = 1`), median of %d repetitions "
        "(min time %gs each%s) of Google Benchmark's CPU time, in **ns per point**; "
        "%d benchmarks%s. The machine is shared (other engineers compile on it): "
        "treat absolute times as rough, ratios as what matters.%s"
        % (
            reps,
            args.min_time,
            ", randomly interleaved" if args.interleave else "",
            len(res),
            "" if wall is None else ", %.0f s of wall time" % wall,
            noise,
        )
    )
    L.append(
        "- **Targets:** `seq` = the scalar reference functions called directly "
        "(`bvkit::reference::*`, the paper's Seq: no validation, no finishing of the k-DOP, "
        "compiled without auto-vectorisation); `scalar` = the public API with "
        '`Options.target = "scalar"` (validation + the same reference + finishing); '
        "the SIMD targets = the public API with that target."
    )
    L.append(
        "- **Data:** `gN` = N gaussian points (fixed seed), packed float32 xyz unless a layout "
        "says otherwise; the meshes from `$BVKIT_MESHES` as stored (chair is stored in double "
        "and converted to float32). The L2 holds about 170k packed float32 points."
    )
    L.append(
        "- **Baselines:** `stream` = a Highway sum of the same buffer (8 accumulators, the "
        "read floor) for each SIMD target; `best_compiler_*` = the plain `std::min`/`std::max` "
        "scalar AABB / 26-DOP loop compiled with `-O3 -march=native -ffast-math "
        "-mprefer-vector-width=512` (%s), with no validation, "
        "local origin or outward rounding." % _compiler_registers()
    )
    L.append("")

    # --- key table
    L.append("## Key figures")
    L.append("")
    for d in [d for d in KEY_DATA if d in t.data]:
        L.append("### %s gaussian points" % short_count(int(d.split("_")[1])))
        L.append("")
        cols = t.targets + ["native"]
        head = ["ns per point"] + cols + ["%s vs seq" % tg for tg in t.simd]
        L.append("| " + " | ".join(head) + " |")
        L.append("|---|" + "---:|" * (len(head) - 1))
        for a in KEY_ALGOS + BASELINES:
            cells = [fmt_ns(t.ns(a, tg, d)) for tg in cols]
            cells += [fmt_ratio(t.ratio(t.ns(a, "seq", d), t.ns(a, tg, d))) for tg in t.simd]
            L.append("| %s | %s |" % (a, " | ".join(cells)))
        L.append("")
        ratios = [
            ("aabb / stream", lambda tg: t.ratio(t.ns("aabb", tg, d), t.ns("stream", tg, d))),
            (
                "aabb / best_compiler_aabb",
                lambda tg: t.ratio(t.ns("aabb", tg, d), t.ns("best_compiler_aabb", "native", d)),
            ),
            (
                "kdop26 / best_compiler_kdop26",
                lambda tg: t.ratio(
                    t.ns("kdop26", tg, d), t.ns("best_compiler_kdop26", "native", d)
                ),
            ),
            ("epos26 / kdop26", lambda tg: t.ratio(t.ns("epos26", tg, d), t.ns("kdop26", tg, d))),
            ("exact / kdop26", lambda tg: t.ratio(t.ns("exact", tg, d), t.ns("kdop26", tg, d))),
        ]
        head = ["time ratio"] + t.targets
        L.append("| " + " | ".join(head) + " |")
        L.append("|---|" + "---:|" * (len(head) - 1))
        for label, fn in ratios:
            L.append("| %s | %s |" % (label, " | ".join(fmt_ratio(fn(tg)) for tg in t.targets)))
        L.append("")
    L.append(
        "`stream` is measured per SIMD target; `best_compiler_*` have one build (`native`). "
        '"X vs seq" is seq ns / X ns; a time ratio a / b is a ns / b ns (below 1: a is faster), '
        "each at the same target; there is no seq or scalar stream."
    )
    L.append("")

    # --- baselines over all data sets
    L.append("## Baselines and ratios, every data set")
    L.append("")
    L.append("ns per point, and ratios (target ns / baseline ns):")
    L.append("")
    rows = []
    for tg in t.simd:
        rows.append(("stream " + tg, lambda d, tg=tg: fmt_ns(t.ns("stream", tg, d))))
    rows.append(("best_compiler_aabb", lambda d: fmt_ns(t.ns("best_compiler_aabb", "native", d))))
    rows.append(
        ("best_compiler_kdop26", lambda d: fmt_ns(t.ns("best_compiler_kdop26", "native", d)))
    )
    for tg in t.simd:
        rows.append(
            (
                "aabb / stream, " + tg,
                lambda d, tg=tg: fmt_ratio(t.ratio(t.ns("aabb", tg, d), t.ns("stream", tg, d))),
            )
        )
    for tg in ["seq"] + t.simd:
        rows.append(
            (
                "aabb %s / best_compiler_aabb" % tg,
                lambda d, tg=tg: fmt_ratio(
                    t.ratio(t.ns("aabb", tg, d), t.ns("best_compiler_aabb", "native", d))
                ),
            )
        )
    for tg in ["seq"] + t.simd:
        rows.append(
            (
                "kdop26 %s / best_compiler_kdop26" % tg,
                lambda d, tg=tg: fmt_ratio(
                    t.ratio(t.ns("kdop26", tg, d), t.ns("best_compiler_kdop26", "native", d))
                ),
            )
        )
    for a in ["kdop14", "kdop26"]:
        for tg in t.simd:
            rows.append(
                (
                    "%s seq / %s" % (a, tg),
                    lambda d, a=a, tg=tg: fmt_ratio(t.ratio(t.ns(a, "seq", d), t.ns(a, tg, d))),
                )
            )
    for tg in t.targets:
        rows.append(
            (
                "epos26 / kdop26, " + tg,
                lambda d, tg=tg: fmt_ratio(t.ratio(t.ns("epos26", tg, d), t.ns("kdop26", tg, d))),
            )
        )
    L += t.grid("", rows, t.data)
    L.append("")

    # --- per ISA
    L.append("## Per target: ns per point")
    L.append("")
    for tg in t.targets:
        L.append("### %s" % tg)
        L.append("")
        rows = [(a, lambda d, a=a, tg=tg: fmt_ns(t.ns(a, tg, d))) for a in ALGOS]
        L += t.grid("algorithm", rows, t.data)
        L.append("")
    if t.simd:
        L.append("## Per target: speed-up over seq")
        L.append("")
        L.append("seq ns / target ns, same algorithm and data set (— where seq was not measured).")
        L.append("")
        for tg in ["scalar"] + t.simd:
            L.append("### %s" % tg)
            L.append("")
            rows = [
                (a, lambda d, a=a, tg=tg: fmt_ratio(t.ratio(t.ns(a, "seq", d), t.ns(a, tg, d))))
                for a in ALGOS
            ]
            L += t.grid("algorithm", rows, t.data)
            L.append("")

    # --- fixed cost per call
    small, mid = "gauss_4000", "gauss_30000"
    if small in t.data and mid in t.data:
        L.append("## Fixed cost per call")
        L.append("")
        L.append(
            "Estimated as 4000 x (ns/point at 4k - ns/point at 30k), in microseconds: what a call "
            "costs beyond its per-point work (dispatch, validation, allocation, setup); a rough "
            "difference of two noisy medians (negative values are noise). A few microseconds "
            "is the whole budget of a 4k-point AABB."
        )
        L.append("")
        head = ["us per call"] + t.targets
        L.append("| " + " | ".join(head) + " |")
        L.append("|---|" + "---:|" * (len(head) - 1))
        for a in ("aabb", "kdop26", "epos26", "exact"):
            cells = []
            for tg in t.targets:
                x, y = t.ns(a, tg, small), t.ns(a, tg, mid)
                cells.append("—" if x is None or y is None else "%.1f" % (4000 * (x - y) / 1000.0))
            L.append("| %s | %s |" % (a, " | ".join(cells)))
        L.append("")

    # --- layouts
    lay_data = [
        d
        for d in GAUSS
        if any(
            t.ns(a, tg, d, lay) is not None
            for a in ("aabb", "kdop26", "stream")
            for tg in t.targets + t.simd
            for lay in LAYOUTS[1:]
        )
    ]
    if lay_data:
        L.append("## Layouts")
        L.append("")
        L.append(
            "ns per point on the gaussian sets: `xyz32` packed float32, `soa32` three float "
            "arrays, `stride32` float xyz in a 32-byte vertex record, `xyz64` packed float64. "
            "`stream` reads the layout's whole buffer (12, 12, 32, 24 bytes per point)."
        )
        L.append("")
        head = ["algorithm", "target"] + [
            "%s %s" % (t.data_label(d), lay) for d in lay_data for lay in LAYOUTS
        ]
        L.append("| " + " | ".join(head) + " |")
        L.append("|---|---|" + "---:|" * (len(head) - 2))
        for a in ("aabb", "kdop26", "stream"):
            for tg in t.simd if a == "stream" else t.targets:
                cells = [fmt_ns(t.ns(a, tg, d, lay)) for d in lay_data for lay in LAYOUTS]
                L.append("| %s | %s | %s |" % (a, tg, " | ".join(cells)))
        L.append("")

    # --- threads (the paper's Table 5)
    thr = {}
    for n, v in res.items():
        p = n.split("/")
        if len(p) >= 4 and p[0].startswith("threads_") and "ns" in v and v.get("points"):
            target, _, count = p[1].rpartition("_")
            thr[(p[2], p[0][len("threads_") :], count)] = (v["ns"] * v["points"] / 1e6, target)
    if thr:
        target = next(iter(thr.values()))[1]
        L.append("## Threads: the paper's Table 5")
        L.append("")
        L.append(
            "Wall time in ms on %s with 1 and 2 threads and `threads=None` (auto), the same "
            "repetitions as above; ratios are 1-thread time / other time. Google Benchmark runs "
            "each configuration's repetitions back to back, so on a drifting VM these ratios "
            "carry the drift: `bench/thread_ratios.cc` interleaves them (docs/parallel.md)."
            % target
        )
        L.append("")
        L.append("| data | algorithm | 1 thread ms | 2 threads ms | auto ms | 2 vs 1 | auto vs 1 |")
        L.append("|---|---|---:|---:|---:|---:|---:|")
        for d in MESHES + ["gauss_1000000", "gauss_10000000"]:
            for a in ("aabb", "kdop26", "epos26", "exact"):
                one, two, auto = (thr.get((d, a, c), (None,))[0] for c in ("1", "2", "auto"))
                if one is None:
                    continue
                cells = ["—" if x is None else "%.4f" % x for x in (one, two, auto)]
                cells += [fmt_ratio(t.ratio(one, two)), fmt_ratio(t.ratio(one, auto))]
                L.append("| %s | %s | %s |" % (t.data_label(d), a, " | ".join(cells)))
        L.append("")

    errs = sorted((n, v["error"]) for n, v in res.items() if "error" in v)
    if errs:
        L.append("## Benchmarks that failed")
        L.append("")
        for n, e in errs:
            L.append("- `%s`: %s" % (n, e))
        L.append("")
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bench", nargs="?", help="path of bvkit_bench")
    ap.add_argument("--reps", type=int, default=5, help="repetitions; the median is reported (5)")
    ap.add_argument(
        "--min-time",
        type=float,
        default=0.01,
        help="benchmark_min_time per repetition, seconds (0.01)",
    )
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="a few algorithms on 3 data sets")
    mode.add_argument("--full", action="store_true", help="every registered benchmark (long)")
    ap.add_argument(
        "--filter",
        action="append",
        help="benchmark_filter regex instead of the mode's (repeatable)",
    )
    ap.add_argument(
        "--interleave",
        action="store_true",
        help="random interleaving of repetitions (for a machine whose speed drifts)",
    )
    ap.add_argument("--out", default=os.path.join(REPO, "docs", "performance.md"))
    ap.add_argument("--json", help="also save the raw benchmark JSON (and the run's commit) here")
    ap.add_argument(
        "--from-json",
        action="append",
        help="render from saved JSON instead of running (repeatable)",
    )
    args = ap.parse_args()

    modename = "quick" if args.quick else "full" if args.full else "default"
    cmdline = "python3 scripts/perf_table.py" + "".join(
        a for a, on in ((" --quick", args.quick), (" --full", args.full)) if on
    )
    if args.reps != 5:
        cmdline += " --reps %d" % args.reps
    if args.min_time != 0.01:
        cmdline += " --min-time %g" % args.min_time
    if args.interleave:
        cmdline += " --interleave"
    for f in args.filter or []:
        cmdline += " --filter " + shlex.quote(f)
    # The page's regenerate line names the page itself (else it would overwrite performance.md).
    out_rel = os.path.relpath(os.path.abspath(args.out), REPO)
    if out_rel != os.path.join("docs", "performance.md"):
        cmdline += " --out " + shlex.quote(out_rel)

    start = datetime.datetime.now()
    docs = []
    meta = None
    if args.from_json:
        for path in args.from_json:
            with open(path) as f:
                loaded = json.load(f)
            if isinstance(loaded, dict) and "runs" in loaded:  # saved by --json
                meta = meta or loaded.get("meta")
                loaded = loaded["runs"]
            docs += loaded if isinstance(loaded, list) else [loaded]
        meta = meta or dict(provenance(None), when="when rendered from saved runs")
    else:
        bench = find_bench(args.bench)
        meta = provenance(bench)
        for flt in args.filter or selections(modename, list_targets(bench)):
            docs.append(run_bench(bench, flt, args.reps, args.min_time, args.interleave))
    wall = (datetime.datetime.now() - start).total_seconds()
    if args.json and not args.from_json:
        meta["wall"] = wall
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "runs": docs}, f)
    if args.from_json:
        wall = meta.get("wall")  # from the saved run, if it was saved with --json
    res, context = collect(docs)
    if not res:
        sys.exit("no benchmark results (does the filter match anything?)")
    text = render(res, context, args, cmdline, wall, meta)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write(text)
    print("wrote %s (%d benchmarks)" % (args.out, len(res)), file=sys.stderr)


if __name__ == "__main__":
    main()
