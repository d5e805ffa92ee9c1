// ns per exact triangle-triangle test (src/collide/tri_tri.h) on random
// pairs, split by outcome and kind (docs/collide.md has the figures):
//   crossing/intersecting, crossing/disjoint: generic triangles in
//     overlapping unit cubes, whose vertices straddle each other's planes
//     or not; the filter decides nearly everything.
//   separated: q entirely on one side of p's plane (the 3-orientation exit).
//   grid: vertices on a 3x3x3 lattice, full of touching and coplanar pairs
//     (exact zeros: every zero goes to the exact path).
// Each benchmark cycles over 4,096 pre-generated pairs.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "collide/predicates.h"
#include "collide/tri_tri.h"

namespace {

using bvkit::Vec3;

struct Pair {
  Vec3 p[3], q[3];
};

uint64_t state = 0x9e3779b97f4a7c15ull;
double Uniform() {
  state += 0x9e3779b97f4a7c15ull;
  uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return double((z ^ (z >> 31)) >> 11) * 0x1p-53;
}

enum class Kind { kCrossingIntersecting, kCrossingDisjoint, kSeparated, kGrid };

bool Separated(const Pair& pr) {
  int s[3];
  for (int i = 0; i < 3; ++i) s[i] = bvkit::internal::Orient3d(pr.p[0], pr.p[1], pr.p[2], pr.q[i]);
  return s[0] == s[1] && s[1] == s[2] && s[0] != 0;
}

const std::vector<Pair>& Pairs(Kind kind) {
  static std::vector<Pair> sets[4];
  std::vector<Pair>& out = sets[int(kind)];
  while (out.size() < 4096) {
    Pair pr;
    for (int i = 0; i < 3; ++i) {
      if (kind == Kind::kGrid) {
        pr.p[i] = {double(int(Uniform() * 3)), double(int(Uniform() * 3)), double(int(Uniform() * 3))};
        pr.q[i] = {double(int(Uniform() * 3)), double(int(Uniform() * 3)), double(int(Uniform() * 3))};
      } else {
        pr.p[i] = {Uniform(), Uniform(), Uniform()};
        pr.q[i] = {0.3 + Uniform(), 0.3 + Uniform(), 0.3 + Uniform()};
      }
    }
    const bool hit = bvkit::internal::TrianglesIntersect(pr.p, pr.q);
    const bool sep = Separated(pr);
    if ((kind == Kind::kCrossingIntersecting && hit) || (kind == Kind::kCrossingDisjoint && !hit && !sep) ||
        (kind == Kind::kSeparated && sep) || kind == Kind::kGrid) {
      out.push_back(pr);
    }
  }
  return out;
}

void BM_TriTri(benchmark::State& st, Kind kind) {
  const std::vector<Pair>& pairs = Pairs(kind);
  const auto before = bvkit::internal::ThreadPredicateFallbacks();
  size_t i = 0, hits = 0, calls = 0;
  for (auto _ : st) {
    const Pair& pr = pairs[i];
    hits += bvkit::internal::TrianglesIntersect(pr.p, pr.q);
    i = (i + 1) & 4095;
    ++calls;
  }
  const auto after = bvkit::internal::ThreadPredicateFallbacks();
  st.counters["hit_rate"] = double(hits) / double(calls);
  st.counters["exact_per_pair"] =
      double((after.expansion - before.expansion) + (after.fixed_point - before.fixed_point)) / double(calls);
}

BENCHMARK_CAPTURE(BM_TriTri, crossing_intersecting, Kind::kCrossingIntersecting);
BENCHMARK_CAPTURE(BM_TriTri, crossing_disjoint, Kind::kCrossingDisjoint);
BENCHMARK_CAPTURE(BM_TriTri, separated, Kind::kSeparated);
BENCHMARK_CAPTURE(BM_TriTri, grid_touching_coplanar, Kind::kGrid);

}  // namespace

BENCHMARK_MAIN();
