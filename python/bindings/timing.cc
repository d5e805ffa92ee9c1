// bvkit._core.time_volume: the benchmark's timing loop, in C++.
//
// A Python loop around a call that takes a microsecond measures the
// interpreter, not the library. Here the loop, the clock (steady_clock) and
// the calls all run in C++ with the GIL released: `warmup` untimed calls, then
// `reps` timed ones, each through the public API (compute.h) exactly as a user
// calls it (validation included). Target "scalar" is the scalar reference, the
// paper's "Seq" through the public API, which adds a finite-check pass; target
// "seq" calls the scalar reference functions directly (src/reference: no
// validation, no finishing of the k-DOP), as bench/bvkit_bench.cc's "seq" does:
// the paper's plain sequential loops.
#include <nanobind/stl/string.h>

#include <chrono>
#include <exception>
#include <string>
#include <vector>

#include "bindings.h"
#include "reference/reference.h"

namespace bvkit::python {

namespace {

/// Keeps the optimiser from dropping a call whose result is otherwise unused.
volatile double g_sink = 0.0;

/// The ObbMethod of an "obb:METHOD" kind, or false for another kind.
bool ObbKind(const std::string& kind, ObbMethod* method) {
  if (kind.rfind("obb:", 0) != 0) return false;
  *method = ParseObbMethod(kind.substr(4));  // a bad name throws InputError
  return true;
}

/// One call of the volume named `kind`: "aabb", "kdopK" (K in 6, 14, 18, 26,
/// 98), a sphere method ("ritter", "epos6", ..., "exact") or an oriented box
/// ("obb:dito26", "obb:dito14", "obb:pca", "obb:aabb"). Returns a value of the
/// result, for g_sink.
double ComputeOnce(const PointsView& view, const std::string& kind, const NormalSet* normals, const Options& options) {
  if (kind == "aabb") return ComputeAabb(view, options).hi.x;
  ObbMethod method;
  if (ObbKind(kind, &method)) return ComputeObb(view, method, options).half_extents.x;
  if (normals != nullptr) return ComputeKdop(view, *normals, options).hi.front();
  if (kind == "exact") return ComputeMinimumSphere(view, options).sphere.radius;
  return ComputeSphere(view, ParseSphereMethod(kind), options).radius;
}

/// The same call on the scalar reference functions, without validation.
double ReferenceOnce(const PointsView& view, const std::string& kind, const NormalSet* normals) {
  if (kind == "aabb") return reference::ComputeAabb(view).hi.x;
  if (normals != nullptr) return reference::ComputeKdopRaw(view, *normals, false).max.front();
  if (kind == "exact") return reference::ComputeMinimumSphere(view).sphere.radius;
  if (kind == "ritter") return reference::ComputeRitter(view).radius;
  const SphereMethod method = ParseSphereMethod(kind);
  const int k = method == SphereMethod::kEpos6    ? 6
                : method == SphereMethod::kEpos14 ? 14
                : method == SphereMethod::kEpos26 ? 26
                                                  : 98;
  return reference::ComputeEpos(view, k).radius;
}

DoubleArray TimeVolume(const PointsArray& points, const std::string& kind, const std::string& target, int threads,
                       int reps, int warmup) {
  if (reps < 1) throw InputError("reps must be at least 1, got " + std::to_string(reps));
  if (warmup < 0) throw InputError("warmup must be >= 0, got " + std::to_string(warmup));
  const PointsView view = PointsFromArray(points);
  const bool seq = target == "seq";
  const Options options = MakeOptions(seq ? "scalar" : target, threads);
  NormalSet normals;
  const NormalSet* kdop_normals = nullptr;
  if (kind.rfind("kdop", 0) == 0) {
    int k = 0;
    try {
      k = std::stoi(kind.substr(4));
    } catch (const std::exception&) { throw InputError("unknown volume kind '" + kind + "'"); }
    normals = NormalSet::Fixed(k);  // throws InputError for a k without a fixed set
    kdop_normals = &normals;
  } else if (ObbMethod method; ObbKind(kind, &method)) {
    // The oriented boxes have no scalar reference of their own ("scalar" is
    // their passes on Highway's scalar fallback, through the public API).
    if (seq) {
      throw InputError("volume kind '" + kind + "' has no 'seq' reference; use target 'scalar' or a SIMD one");
    }
  } else if (kind != "aabb") {
    ParseSphereMethod(kind);  // a bad name throws here, before any timing
  }
  std::vector<double> seconds(static_cast<size_t>(reps));
  {
    nb::gil_scoped_release release;
    // The reference does not validate: one public call first rejects bad input.
    if (seq) g_sink = ComputeAabb(view, options).hi.x;
    auto once = [&] {
      return seq ? ReferenceOnce(view, kind, kdop_normals) : ComputeOnce(view, kind, kdop_normals, options);
    };
    for (int i = 0; i < warmup; ++i) g_sink = once();
    for (int i = 0; i < reps; ++i) {
      const auto start = std::chrono::steady_clock::now();
      g_sink = once();
      const auto stop = std::chrono::steady_clock::now();
      seconds[static_cast<size_t>(i)] = std::chrono::duration<double>(stop - start).count();
    }
  }
  return ToArray(seconds);
}

}  // namespace

void RegisterTiming(nb::module_& m) {
  m.def("time_volume", &TimeVolume, nb::arg("points"), nb::arg("kind"), nb::arg("target") = "", nb::arg("threads") = 0,
        nb::arg("reps") = 20, nb::arg("warmup") = 1,
        "Seconds per call (float64 array of length reps) of the volume `kind` (\"aabb\",\n"
        "\"kdop6\" .. \"kdop98\", a sphere method, or \"obb:METHOD\") on an (n, 3) array:\n"
        "`warmup` untimed calls, then `reps` timed ones (steady_clock, GIL released), through\n"
        "the public API;\n"
        "target \"seq\" calls the scalar reference functions directly (no validation).");
}

}  // namespace bvkit::python
