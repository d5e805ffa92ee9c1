// bvkit._core.aabb and aabb_try: ComputeAabb on a numpy array, zero-copy, GIL released.
#include <nanobind/stl/string.h>

#include <optional>
#include <string>

#include "bindings.h"

namespace bvkit::python {

namespace {

/// (lo, hi), read-only (3,) float64 arrays.
nb::tuple AabbResult(const PointsView& view, const Options& options) {
  Aabb box;
  {
    nb::gil_scoped_release release;
    box = ComputeAabb(view, options);
  }
  return nb::make_tuple(FrozenArray(box.lo), FrozenArray(box.hi));
}

nb::tuple AabbOf(const PointsArray& points, const std::string& target, int threads) {
  return AabbResult(PointsFromArray(points), MakeOptions(target, threads));
}

nb::object AabbTry(nb::handle points, nb::handle target, nb::handle threads) {
  const std::optional<Options> options = PlainOptions(target, threads);
  if (!options) return nb::none();
  const PlainPoints plain(points);
  if (!plain.ok()) return nb::none();
  return AabbResult(plain.view(), *options);
}

}  // namespace

void RegisterAabb(nb::module_& m) {
  m.def("aabb", &AabbOf, nb::arg("points"), nb::arg("target") = "", nb::arg("threads") = 0,
        "(lo, hi) of the axis-aligned box of an (n, 3) float32/float64 array. Exact, O(n).");
  m.def("aabb_try", &AabbTry, nb::arg("points").none(), nb::arg("target").none(), nb::arg("threads").none(),
        "As aabb for plain arguments: a numpy array of native, aligned float32/float64 of\n"
        "shape (n, 3), n >= 1; target None or an available name; threads None or an int\n"
        "from 1 to 2**31 - 1. None for anything else, which the caller then checks.");
}

}  // namespace bvkit::python
