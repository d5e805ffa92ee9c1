// bvkit._core: the nanobind extension module. Each family registers itself
// (points.cc, targets.cc, aabb.cc, kdop.cc, sphere.cc, batch.cc); this file ties them
// together and maps bvkit::InputError to ValueError.
#include <exception>

#include "bindings.h"

namespace nb = nanobind;

namespace bvkit::python {
void RegisterBatch(nb::module_& m);     // batch.cc: aabb_batch, kdop_batch, sphere_batch, kdop_normals
void RegisterPartials(nb::module_& m);  // partials.cc: mergeable partial results for bvkit.dask
void RegisterTiming(nb::module_& m);    // timing.cc: time_volume (the benchmark's C++ timing loop)
void RegisterObb(nb::module_& m);       // obb.cc: obb, obb_batch, obb_methods
void RegisterBvh(nb::module_& m);       // bvh.cc: the Bvh class
void RegisterCollide(nb::module_& m);   // collide.cc: collide, self_collide
}  // namespace bvkit::python

NB_MODULE(_core, m) {
  m.doc() = "bvkit._core: the C++ implementation behind the bvkit package (private; use bvkit.*).";
  m.attr("__version__") = BVKIT_VERSION_STRING;

  // Bad input (empty, NaN rows, unknown target or method, bad normals) is a
  // ValueError carrying the library's message, which names the problem.
  nb::register_exception_translator([](const std::exception_ptr& error, void*) {
    try {
      std::rethrow_exception(error);
    } catch (const bvkit::InputError& e) { PyErr_SetString(PyExc_ValueError, e.what()); }
  });

  bvkit::python::RegisterPoints(m);
  bvkit::python::RegisterTargets(m);
  bvkit::python::RegisterAabb(m);
  bvkit::python::RegisterKdop(m);
  bvkit::python::RegisterSphere(m);
  bvkit::python::RegisterBatch(m);
  bvkit::python::RegisterPartials(m);
  bvkit::python::RegisterTiming(m);
  bvkit::python::RegisterObb(m);
  bvkit::python::RegisterBvh(m);
  bvkit::python::RegisterCollide(m);
}
