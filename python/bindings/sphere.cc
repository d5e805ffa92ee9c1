// bvkit._core.sphere and sphere_try: ComputeSphere / ComputeMinimumSphere on
// a numpy array, zero-copy, GIL released.
#include <nanobind/stl/string.h>

#include <optional>
#include <string>
#include <string_view>

#include "bindings.h"

namespace bvkit::python {

namespace {

/// (center, radius, support): center a read-only (3,) float64 array; support
/// read-only int64 indices for "exact", else None.
nb::tuple SphereResult(const PointsView& view, SphereMethod method, const Options& options) {
  if (method == SphereMethod::kExact) {
    MinimumSphere exact;
    {
      nb::gil_scoped_release release;
      exact = ComputeMinimumSphere(view, options);
    }
    return nb::make_tuple(FrozenArray(exact.sphere.center), exact.sphere.radius, FrozenIndices(exact.support));
  }
  Sphere sphere;
  {
    nb::gil_scoped_release release;
    sphere = ComputeSphere(view, method, options);
  }
  return nb::make_tuple(FrozenArray(sphere.center), sphere.radius, nb::none());
}

nb::tuple SphereOf(const PointsArray& points, const std::string& method_name, const std::string& target, int threads) {
  const PointsView view = PointsFromArray(points);
  return SphereResult(view, ParseSphereMethod(method_name), MakeOptions(target, threads));
}

/// The method a str names (exactly: an embedded NUL is no match); nullopt for
/// anything else.
std::optional<SphereMethod> PlainSphereMethod(nb::handle name) {
  const std::optional<std::string_view> text = PlainStr(name);
  if (!text) return std::nullopt;
  for (int m = static_cast<int>(SphereMethod::kRitter); m <= static_cast<int>(SphereMethod::kExact); ++m) {
    const auto method = static_cast<SphereMethod>(m);
    if (*text == SphereMethodName(method)) return method;
  }
  return std::nullopt;
}

nb::object SphereTry(nb::handle points, nb::handle method_name, nb::handle target, nb::handle threads) {
  const std::optional<SphereMethod> method = PlainSphereMethod(method_name);
  const std::optional<Options> options = PlainOptions(target, threads);
  if (!method || !options) return nb::none();
  const PlainPoints plain(points);
  if (!plain.ok()) return nb::none();
  return SphereResult(plain.view(), *method, *options);
}

}  // namespace

void RegisterSphere(nb::module_& m) {
  m.def("sphere", &SphereOf, nb::arg("points"), nb::arg("method") = "epos26", nb::arg("target") = "",
        nb::arg("threads") = 0,
        "(center (3,), radius, support) of a bounding sphere of an (n, 3) array; method is\n"
        "\"ritter\", \"epos6\", \"epos14\", \"epos26\", \"epos98\" or \"exact\" (support: int64\n"
        "indices of the points that determine the exact sphere; None for the others).");
  m.def("sphere_try", &SphereTry, nb::arg("points").none(), nb::arg("method").none(), nb::arg("target").none(),
        nb::arg("threads").none(),
        "As sphere for plain arguments (as aabb_try) and a method name; None for anything\n"
        "else.");
}

}  // namespace bvkit::python
