// bvkit_bench: every algorithm x target x data set, one thread.
//
// Benchmark names are  <algorithm>/<target>/<data>/<layout>:
//   algorithm  aabb kdop14 kdop18 kdop26 kdop98 kdop26_extremes ritter epos6
//              epos14 epos26 epos98 exact, and the baselines stream,
//              best_compiler_aabb, best_compiler_kdop26
//   target     seq (the scalar reference functions called directly: the
//              paper's Seq, no validation), scalar (the public API with
//              Options::target = "scalar"), every SIMD target of
//              bvkit::AvailableTargets() (sse4, avx2, avx512 on x86), and
//              native for the best_compiler_* loops
//   data       gauss_<n> (n = 4000 ... 10000000, fixed seed) and the meshes
//              found in $BVKIT_MESHES (default /work/shared/meshes)
//   layout     xyz32 (packed float32), and for aabb, kdop26 and stream on the
//              gaussian sets also soa32 (three float arrays), stride32 (float
//              xyz in a 32-byte vertex record) and xyz64 (packed float64)
// so a regular expression selects any slice, e.g.
//   --benchmark_filter='^kdop26/avx512/gauss_1000000/'
//   --benchmark_filter='^(aabb|stream)/[^/]*/(gauss_100000|hand)/xyz32$'
// Counters: items_per_second = points per second, ns_per_point, and
// bytes_per_second over the bytes of the layout (what "stream" reads).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "best_compiler_loops.h"
#include "bvkit/bvkit.h"
#include "ply/ply_reader.h"
#include "reference/reference.h"
#include "stream_kernels.h"

namespace bvkit_bench {
namespace {

// ---------------------------------------------------------------------------
// Buffers: 64-byte aligned, so that no target pays for split loads that
// another does not (malloc'ed large blocks sit 16 bytes past a page).

struct FreeDeleter {
  void operator()(void* p) const { std::free(p); }
};

template <typename T>
class AlignedArray {
 public:
  AlignedArray() = default;
  explicit AlignedArray(size_t n) : n_(n) {
    const size_t bytes = std::max<size_t>(64, (n * sizeof(T) + 63) / 64 * 64);
    p_.reset(static_cast<T*>(std::aligned_alloc(64, bytes)));
    if (!p_) throw std::bad_alloc();
  }
  T* data() { return p_.get(); }
  const T* data() const { return p_.get(); }
  size_t size() const { return n_; }
  T& operator[](size_t i) { return p_.get()[i]; }

 private:
  std::unique_ptr<T, FreeDeleter> p_;
  size_t n_ = 0;
};

// ---------------------------------------------------------------------------
// Data sets.

enum class Layout { kXyz32, kSoa32, kStride32, kXyz64 };
constexpr Layout kAllLayouts[] = {Layout::kXyz32, Layout::kSoa32, Layout::kStride32, Layout::kXyz64};

const char* LayoutName(Layout l) {
  switch (l) {
    case Layout::kXyz32: return "xyz32";
    case Layout::kSoa32: return "soa32";
    case Layout::kStride32: return "stride32";
    case Layout::kXyz64: return "xyz64";
  }
  return "?";
}

struct DataSpec {
  std::string name;  // gauss_<n> or the mesh name
  size_t gauss_n = 0;
  std::string path;  // mesh file, when gauss_n == 0
};

constexpr size_t kGaussSizes[] = {4000, 30000, 100000, 330000, 1000000, 10000000};
constexpr const char* kMeshes[] = {"frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"};
constexpr uint64_t kSeed = 20100101;  // SIGRAD 2010

/// Gaussian points (standard normal per coordinate, rounded to float).
std::vector<float> Gaussian(size_t n) {
  std::mt19937_64 rng(kSeed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<float> xyz(3 * n);
  for (float& v : xyz) v = static_cast<float>(normal(rng));
  return xyz;
}

/// A mesh's vertices as float32 (chair stores double: rounded to nearest).
std::vector<float> ReadPly(const std::string& path) {
  const bvkit::ply::PlyMesh mesh = bvkit::ply::ReadPly(path);
  return std::vector<float>(mesh.xyz.begin(), mesh.xyz.end());
}

/// A data set in one layout, with the view the algorithms get and the
/// arrays a streaming read covers.
struct Loaded {
  std::string key;
  size_t n = 0;
  AlignedArray<float> f[3];  // xyz32, stride32: f[0]; soa32: f[0..2]
  AlignedArray<double> d;    // xyz64
  bvkit::PointsView view;
  size_t bytes = 0;  // bytes of the layout's buffers
};

/// One slot: benchmarks run in registration order (data set, then layout
/// outermost), so each data set is built once per run of the binary.
const Loaded& Get(const DataSpec& spec, Layout layout) {
  static Loaded slot;
  const std::string key = spec.name + "/" + LayoutName(layout);
  if (slot.key == key) return slot;
  slot = Loaded{};
  const std::vector<float> xyz = spec.gauss_n ? Gaussian(spec.gauss_n) : ReadPly(spec.path);
  const size_t n = xyz.size() / 3;
  slot.n = n;
  switch (layout) {
    case Layout::kXyz32:
      slot.f[0] = AlignedArray<float>(3 * n);
      std::copy(xyz.begin(), xyz.end(), slot.f[0].data());
      slot.view = bvkit::PointsView::Interleaved(slot.f[0].data(), n);
      slot.bytes = 12 * n;
      break;
    case Layout::kSoa32:
      for (int c = 0; c < 3; ++c) {
        slot.f[c] = AlignedArray<float>(n);
        for (size_t i = 0; i < n; ++i) slot.f[c][i] = xyz[3 * i + c];
      }
      slot.view = bvkit::PointsView::Soa(slot.f[0].data(), slot.f[1].data(), slot.f[2].data(), n);
      slot.bytes = 12 * n;
      break;
    case Layout::kStride32: {
      // position, then a normal and a uv, as in a vertex buffer
      slot.f[0] = AlignedArray<float>(8 * n);
      std::mt19937 rng(kSeed + 1);
      std::uniform_real_distribution<float> u(-1.0f, 1.0f);
      for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) slot.f[0][8 * i + c] = xyz[3 * i + c];
        for (int c = 3; c < 8; ++c) slot.f[0][8 * i + c] = u(rng);
      }
      slot.view = bvkit::PointsView::Interleaved(slot.f[0].data(), n, 32);
      slot.bytes = 32 * n;
      break;
    }
    case Layout::kXyz64:
      slot.d = AlignedArray<double>(3 * n);
      for (size_t i = 0; i < 3 * n; ++i) slot.d[i] = xyz[i];
      slot.view = bvkit::PointsView::Interleaved(slot.d.data(), n);
      slot.bytes = 24 * n;
      break;
  }
  slot.key = key;
  return slot;
}

// ---------------------------------------------------------------------------
// Algorithms.

struct Algo {
  const char* name;
  enum Kind { kAabb, kKdop, kKdopExtremes, kRitter, kEpos, kExact } kind;
  int k;  // k-DOP k or EPOS k
};

constexpr Algo kAlgos[] = {
    {"aabb", Algo::kAabb, 6},     {"kdop14", Algo::kKdop, 14}, {"kdop18", Algo::kKdop, 18},
    {"kdop26", Algo::kKdop, 26},  {"kdop98", Algo::kKdop, 98}, {"kdop26_extremes", Algo::kKdopExtremes, 26},
    {"ritter", Algo::kRitter, 0}, {"epos6", Algo::kEpos, 6},   {"epos14", Algo::kEpos, 14},
    {"epos26", Algo::kEpos, 26},  {"epos98", Algo::kEpos, 98}, {"exact", Algo::kExact, 0},
};

bvkit::SphereMethod EposMethod(int k) {
  switch (k) {
    case 6: return bvkit::SphereMethod::kEpos6;
    case 14: return bvkit::SphereMethod::kEpos14;
    case 26: return bvkit::SphereMethod::kEpos26;
    default: return bvkit::SphereMethod::kEpos98;
  }
}

/// One call of `algo` on `v` with `target` ("seq": the reference directly).
/// A target may carry a thread count: "avx512@2", "avx512@auto" (threads = 0).
std::function<void()> MakeCall(const Algo& algo, const std::string& target_and_threads, const bvkit::PointsView& v) {
  const size_t at = target_and_threads.find('@');
  const std::string target = target_and_threads.substr(0, at);
  const bool seq = target == "seq";
  bvkit::Options opt;
  opt.target = target;
  opt.threads = 1;
  if (at != std::string::npos) {
    const std::string t = target_and_threads.substr(at + 1);
    opt.threads = t == "auto" ? 0 : std::stoi(t);
  }
  switch (algo.kind) {
    case Algo::kAabb:
      if (seq) return [v] { benchmark::DoNotOptimize(bvkit::reference::ComputeAabb(v)); };
      return [v, opt] { benchmark::DoNotOptimize(bvkit::ComputeAabb(v, opt)); };
    case Algo::kKdop:
    case Algo::kKdopExtremes: {
      const bvkit::NormalSet normals = bvkit::NormalSet::Fixed(algo.k);
      const bool extremes = algo.kind == Algo::kKdopExtremes;
      if (seq) {
        return [v, normals, extremes] {
          benchmark::DoNotOptimize(bvkit::reference::ComputeKdopRaw(v, normals, extremes));
        };
      }
      if (extremes) return [v, normals, opt] { benchmark::DoNotOptimize(bvkit::ComputeKdopExtremes(v, normals, opt)); };
      return [v, normals, opt] { benchmark::DoNotOptimize(bvkit::ComputeKdop(v, normals, opt)); };
    }
    case Algo::kRitter:
      if (seq) return [v] { benchmark::DoNotOptimize(bvkit::reference::ComputeRitter(v)); };
      return [v, opt] { benchmark::DoNotOptimize(bvkit::ComputeSphere(v, bvkit::SphereMethod::kRitter, opt)); };
    case Algo::kEpos: {
      const int k = algo.k;
      if (seq) return [v, k] { benchmark::DoNotOptimize(bvkit::reference::ComputeEpos(v, k)); };
      const bvkit::SphereMethod m = EposMethod(k);
      return [v, m, opt] { benchmark::DoNotOptimize(bvkit::ComputeSphere(v, m, opt)); };
    }
    case Algo::kExact:
      if (seq) return [v] { benchmark::DoNotOptimize(bvkit::reference::ComputeMinimumSphere(v)); };
      return [v, opt] { benchmark::DoNotOptimize(bvkit::ComputeMinimumSphere(v, opt)); };
  }
  return {};
}

void SetCounters(benchmark::State& state, const Loaded& data) {
  const auto iters = static_cast<int64_t>(state.iterations());
  state.SetItemsProcessed(iters * static_cast<int64_t>(data.n));
  state.SetBytesProcessed(iters * static_cast<int64_t>(data.bytes));
  // value n * 1e-9, times iterations, per second, inverted: ns per point.
  state.counters["ns_per_point"] = benchmark::Counter(
      static_cast<double>(data.n) * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["points"] = static_cast<double>(data.n);
}

template <typename Fn>
void Guarded(benchmark::State& state, Fn&& fn) {
  try {
    fn();
  } catch (const std::exception& e) { state.SkipWithError(e.what()); }
}

void RunAlgo(benchmark::State& state, const Algo& algo, const std::string& target, const DataSpec& spec,
             Layout layout) {
  Guarded(state, [&] {
    const Loaded& data = Get(spec, layout);
    const std::function<void()> call = MakeCall(algo, target, data.view);
    call();  // warm caches and fail early (e.g. an unsupported target)
    for (auto _ : state) call();
    SetCounters(state, data);
  });
}

void RunStream(benchmark::State& state, const std::string& target, const DataSpec& spec, Layout layout) {
  Guarded(state, [&] {
    const Loaded& data = Get(spec, layout);
    const SumF32 f32 = StreamSumF32(target);
    const SumF64 f64 = StreamSumF64(target);
    if (!f32 || !f64) throw std::runtime_error("stream: no target " + target);
    for (auto _ : state) {
      switch (layout) {
        case Layout::kXyz32: benchmark::DoNotOptimize(f32(data.f[0].data(), 3 * data.n)); break;
        case Layout::kStride32: benchmark::DoNotOptimize(f32(data.f[0].data(), 8 * data.n)); break;
        case Layout::kSoa32:
          for (int c = 0; c < 3; ++c) benchmark::DoNotOptimize(f32(data.f[c].data(), data.n));
          break;
        case Layout::kXyz64: benchmark::DoNotOptimize(f64(data.d.data(), 3 * data.n)); break;
      }
    }
    SetCounters(state, data);
  });
}

void RunBestCompiler(benchmark::State& state, bool kdop, const DataSpec& spec) {
  Guarded(state, [&] {
    const Loaded& data = Get(spec, Layout::kXyz32);
    float lo[13], hi[13], box[6];
    for (auto _ : state) {
      if (kdop) {
        BestCompilerKdop26(data.f[0].data(), data.n, lo, hi);
        benchmark::DoNotOptimize(lo);
        benchmark::DoNotOptimize(hi);
      } else {
        BestCompilerAabb(data.f[0].data(), data.n, box);
        benchmark::DoNotOptimize(box);
      }
      benchmark::ClobberMemory();
    }
    SetCounters(state, data);
  });
}

/// Lower case, [a-z0-9_] only, so that names stay regular.
std::string Sanitize(std::string s) {
  for (char& c : s) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

bool FileExists(const std::string& path) { return std::ifstream(path, std::ios::binary).good(); }

/// The batch case of the parallel issue: `objects` objects of 64..256 points
/// (cycling sizes), one kdop_batch call, on `threads` threads.
void RunBatch(benchmark::State& state, size_t objects, size_t min_size, size_t max_size, int threads) {
  Guarded(state, [&] {
    std::vector<int64_t> offsets = {0};
    for (size_t i = 0; i < objects; ++i) {
      offsets.push_back(offsets.back() + static_cast<int64_t>(min_size + (i * 37) % (max_size - min_size + 1)));
    }
    const size_t n = static_cast<size_t>(offsets.back());
    const std::vector<float> xyz = Gaussian(n);
    const bvkit::PointsView view = bvkit::PointsView::Interleaved(xyz.data(), n);
    const bvkit::NormalSet normals = bvkit::NormalSet::Fixed(26);
    std::vector<double> lo(13 * objects), hi(13 * objects);
    bvkit::Options opt;
    opt.threads = threads;
    for (auto _ : state) {
      bvkit::ComputeKdopBatch(view, offsets.data(), objects, normals, lo.data(), hi.data(), opt);
      benchmark::DoNotOptimize(lo.data());
    }
    Loaded fake;
    fake.n = n;
    fake.bytes = 12 * n;
    SetCounters(state, fake);
  });
}

/// Thread counts (wall time): 1, 2 and automatic on the best target, for the
/// algorithms of the parallel issue, and the batch throughput curve.
void RegisterThreads(const std::vector<DataSpec>& data) {
  const std::string best = bvkit::BestTarget();
  for (const DataSpec& spec : data) {
    const bool big = spec.gauss_n >= 1000000;
    if (spec.gauss_n != 0 && !big) continue;  // the meshes and the 1M / 10M sets
    for (const Algo& algo : kAlgos) {
      const std::string a = algo.name;
      if (a != "aabb" && a != "kdop26" && a != "epos26" && a != "exact") continue;
      for (const char* threads : {"1", "2", "auto"}) {
        const std::string t = best + "@" + threads;
        benchmark::RegisterBenchmark(("threads_" + a + "/" + Sanitize(t) + "/" + spec.name + "/xyz32").c_str(),
                                     [=](benchmark::State& s) { RunAlgo(s, algo, t, spec, Layout::kXyz32); })
            ->UseRealTime();
      }
    }
  }
  struct BatchCase {
    size_t objects, min_size, max_size;
  };
  // The issue's case (16M points: 192 MB, far past the caches, so it meets the
  // memory bandwidth), the same sizes on 1M points (cache-resident, like the
  // 1M single call it is compared with), and the small-object curve: 1M points
  // in objects of 4, 8, 16, 32 points (one object per lane in the kernel).
  for (const BatchCase& c :
       {BatchCase{100000, 64, 256}, BatchCase{250000, 4, 32}, BatchCase{100000, 16, 64}, BatchCase{6250, 64, 256},
        BatchCase{250000, 4, 4}, BatchCase{125000, 8, 8}, BatchCase{62500, 16, 16}, BatchCase{31250, 32, 32}}) {
    for (int threads : {1, 2}) {
      const std::string name = "batch_kdop26/" + best + "@" + std::to_string(threads) + "/objects_" +
                               std::to_string(c.objects) + "_" + std::to_string(c.min_size) + "_" +
                               std::to_string(c.max_size) + "/xyz32";
      benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
        RunBatch(s, c.objects, c.min_size, c.max_size, threads);
      })->UseRealTime();
    }
  }
}

void RegisterAll() {
  std::vector<DataSpec> data;
  for (size_t n : kGaussSizes) data.push_back({"gauss_" + std::to_string(n), n, ""});
  const char* env = std::getenv("BVKIT_MESHES");
  const std::string dir = env && *env ? env : "/work/shared/meshes";
  for (const char* m : kMeshes) {
    const std::string path = dir + "/" + m + ".ply";
    if (FileExists(path)) data.push_back({m, 0, path});
  }

  std::vector<std::string> targets = {"seq"};
  for (const std::string& t : bvkit::AvailableTargets()) targets.push_back(t);  // "scalar" first
  const std::vector<std::string> stream_targets = StreamTargets();

  for (const DataSpec& spec : data) {
    for (Layout layout : kAllLayouts) {
      const bool packed32 = layout == Layout::kXyz32;
      if (!packed32 && spec.gauss_n == 0) continue;  // other layouts on the gaussian sets only
      const std::string suffix = "/" + spec.name + "/" + LayoutName(layout);
      for (const std::string& t : stream_targets) {
        benchmark::RegisterBenchmark(("stream/" + Sanitize(t) + suffix).c_str(),
                                     [=](benchmark::State& s) { RunStream(s, t, spec, layout); });
      }
      if (packed32) {
        benchmark::RegisterBenchmark(("best_compiler_aabb/native" + suffix).c_str(),
                                     [=](benchmark::State& s) { RunBestCompiler(s, false, spec); });
        benchmark::RegisterBenchmark(("best_compiler_kdop26/native" + suffix).c_str(),
                                     [=](benchmark::State& s) { RunBestCompiler(s, true, spec); });
      }
      for (const Algo& algo : kAlgos) {
        const std::string a = algo.name;
        if (!packed32 && a != "aabb" && a != "kdop26") continue;
        for (const std::string& t : targets) {
          benchmark::RegisterBenchmark((a + "/" + Sanitize(t) + suffix).c_str(),
                                       [=](benchmark::State& s) { RunAlgo(s, algo, t, spec, layout); });
        }
      }
    }
  }
  RegisterThreads(data);
}

}  // namespace
}  // namespace bvkit_bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  bvkit_bench::RegisterAll();
  benchmark::AddCustomContext("bvkit_targets", [] {
    std::string s;
    for (const auto& t : bvkit::AvailableTargets()) s += (s.empty() ? "" : ",") + t;
    return s;
  }());
  benchmark::AddCustomContext("bvkit_version", BVKIT_VERSION_STRING);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
