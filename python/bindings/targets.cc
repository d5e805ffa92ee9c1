// Compute targets and the fixed option sets (k values, sphere methods), so the
// Python layer validates against the library instead of a copy of its lists.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <vector>

#include "bindings.h"

namespace bvkit::python {

namespace {

std::vector<int> FixedKdopSizes() {
  std::vector<int> sizes;
  for (int k = 1; k <= 98; ++k) {
    if (FixedSetForK(k).table != nullptr) sizes.push_back(k);
  }
  return sizes;
}

std::vector<std::string> SphereMethodNames() {
  std::vector<std::string> names;
  for (int m = static_cast<int>(SphereMethod::kRitter); m <= static_cast<int>(SphereMethod::kExact); ++m) {
    names.push_back(SphereMethodName(static_cast<SphereMethod>(m)));
  }
  return names;
}

}  // namespace

void RegisterTargets(nb::module_& m) {
  m.def("targets", &AvailableTargets,
        "Targets usable on this machine: \"scalar\" (the reference) first, the best last.");
  m.def("best_target", &BestTarget, "The target an empty name (the default) resolves to.");
  m.def("fixed_kdop_sizes", &FixedKdopSizes, "The k of the built-in normal sets: 6, 14, ...");
  m.def("sphere_methods", &SphereMethodNames, "The sphere method names, Ritter first.");
}

}  // namespace bvkit::python
