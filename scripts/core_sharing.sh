#!/usr/bin/env bash
# How much two cores of this machine slow each other down: the ceiling of any
# 2-thread speed-up. Runs one single-threaded benchmark alone on CPU 0, then two
# copies at once on CPUs 0 and 1, and prints each copy's time. Two independent
# processes share no data and no locks, so a slowdown here comes from the
# hardware (SMT siblings on the host, a shared frequency budget, memory
# bandwidth), and 2 x alone / together bounds what 2 threads can gain.
#
# Usage: scripts/core_sharing.sh [BENCH] [FILTER...]
#   BENCH   the bvkit_bench binary (default build/cpp/bench/bvkit_bench)
#   FILTER  Google Benchmark filters (default: the 26-DOP, EPOS-26, exact and
#           AABB passes on 1M points, packed float32, on the best target of
#           this CPU: avx512, else avx2, else sse4)
set -euo pipefail
bench=${1:-build/cpp/bench/bvkit_bench}
shift || true
filters=("$@")
if [ ${#filters[@]} -eq 0 ]; then
  if grep -qw avx512f /proc/cpuinfo; then t=avx512; elif grep -qw avx2 /proc/cpuinfo; then t=avx2; else t=sse4; fi
  filters=("kdop26/$t/gauss_1000000/xyz32$" "epos26/$t/gauss_1000000/xyz32$"
           "exact/$t/gauss_1000000/xyz32$" "aabb/$t/gauss_1000000/xyz32$")
fi
run() {  # cpu filter -> median CPU ns per point
  taskset -c "$1" "$bench" --benchmark_filter="$2" --benchmark_repetitions=7 \
    --benchmark_min_time=0.1 --benchmark_report_aggregates_only=true 2>/dev/null |
    awk '/_median/ { for (i = 1; i <= NF; ++i) if ($i ~ /^ns_per_point=/) { sub("ns_per_point=", "", $i); sub("s$", "", $i); print $i } }'
}
printf '%-40s %10s %12s %12s %8s\n' benchmark alone copy_cpu0 copy_cpu1 ceiling
for f in "${filters[@]}"; do
  alone=$(run 0 "$f")
  if [ -z "$alone" ]; then  # a filter that matches nothing (a target this CPU lacks)
    printf '%-40s %10s\n' "$f" "no such benchmark here"; continue
  fi
  t0=$(mktemp); t1=$(mktemp)
  run 0 "$f" > "$t0" & p0=$!
  run 1 "$f" > "$t1" & p1=$!
  wait $p0 $p1
  a=$(cat "$t0"); b=$(cat "$t1"); rm -f "$t0" "$t1"
  ceiling=$(awk -v s="$alone" -v a="$a" -v b="$b" 'BEGIN { printf "%.2fx", s / a + s / b }')
  printf '%-40s %10s %12s %12s %8s\n' "$f" "$alone" "$a" "$b" "$ceiling"
done
echo "(ns per point, medians of CPU time; ceiling = alone/copy0 + alone/copy1, the 2-core throughput gain)"
