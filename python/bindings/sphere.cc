// bvkit._core.sphere: ComputeSphere / ComputeMinimumSphere on a numpy array,
// zero-copy, GIL released.
#include <nanobind/stl/string.h>

#include <string>

#include "bindings.h"

namespace bvkit::python {

namespace {

/// (center, radius, support): support is an int64 array for "exact", else None.
nb::tuple SphereOf(const PointsArray& points, const std::string& method_name,
                   const std::string& target, int threads) {
  const PointsView view = PointsFromArray(points);
  const SphereMethod method = ParseSphereMethod(method_name);
  const Options options = MakeOptions(target, threads);
  if (method == SphereMethod::kExact) {
    MinimumSphere exact;
    {
      nb::gil_scoped_release release;
      exact = ComputeMinimumSphere(view, options);
    }
    return nb::make_tuple(ToArray(exact.sphere.center), exact.sphere.radius,
                          ToIndexArray(exact.support));
  }
  Sphere sphere;
  {
    nb::gil_scoped_release release;
    sphere = ComputeSphere(view, method, options);
  }
  return nb::make_tuple(ToArray(sphere.center), sphere.radius, nb::none());
}

}  // namespace

void RegisterSphere(nb::module_& m) {
  m.def("sphere", &SphereOf, nb::arg("points"), nb::arg("method") = "epos26",
        nb::arg("target") = "", nb::arg("threads") = 0,
        "(center (3,), radius, support) of a bounding sphere of an (n, 3) array; method is\n"
        "\"ritter\", \"epos6\", \"epos14\", \"epos26\", \"epos98\" or \"exact\" (support: int64\n"
        "indices of the points that determine the exact sphere; None for the others).");
}

}  // namespace bvkit::python
