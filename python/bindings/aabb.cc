// bvkit._core.aabb: ComputeAabb on a numpy array, zero-copy, GIL released.
#include <nanobind/stl/string.h>

#include <string>

#include "bindings.h"

namespace bvkit::python {

namespace {

nb::tuple AabbOf(const PointsArray& points, const std::string& target, int threads) {
  const PointsView view = PointsFromArray(points);
  const Options options = MakeOptions(target, threads);
  Aabb box;
  {
    nb::gil_scoped_release release;
    box = ComputeAabb(view, options);
  }
  return nb::make_tuple(ToArray(box.lo), ToArray(box.hi));
}

}  // namespace

void RegisterAabb(nb::module_& m) {
  m.def("aabb", &AabbOf, nb::arg("points"), nb::arg("target") = "", nb::arg("threads") = 0,
        "(lo, hi) of the axis-aligned box of an (n, 3) float32/float64 array. Exact, O(n).");
}

}  // namespace bvkit::python
