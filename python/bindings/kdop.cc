// bvkit._core.kdop, kdop_extremes and kdop_polytope: ComputeKdop and friends
// on numpy arrays, zero-copy, GIL released.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.h"

namespace bvkit::python {

namespace {

/// Per-direction bounds: (m,) float64.
using BoundsArray = nb::ndarray<const double, nb::ndim<1>, nb::device::cpu>;

nb::tuple KdopOf(const PointsArray& points, int k, const std::optional<NormalsArray>& normals,
                 const std::string& target, int threads) {
  const PointsView view = PointsFromArray(points);
  const NormalSet set = MakeNormalSet(k, normals);
  const Options options = MakeOptions(target, threads);
  Kdop kdop;
  {
    nb::gil_scoped_release release;
    kdop = ComputeKdop(view, set, options);
  }
  return nb::make_tuple(ToArray(kdop.normals), ToArray(kdop.lo), ToArray(kdop.hi));
}

nb::tuple KdopExtremesOf(const PointsArray& points, int k,
                         const std::optional<NormalsArray>& normals, const std::string& target,
                         int threads) {
  const PointsView view = PointsFromArray(points);
  const NormalSet set = MakeNormalSet(k, normals);
  const Options options = MakeOptions(target, threads);
  KdopExtremes extremes;
  {
    nb::gil_scoped_release release;
    extremes = ComputeKdopExtremes(view, set, options);
  }
  const Kdop& kdop = extremes.kdop;
  return nb::make_tuple(ToArray(kdop.normals), ToArray(kdop.lo), ToArray(kdop.hi),
                        ToIndexArray(extremes.argmin), ToIndexArray(extremes.argmax));
}

nb::tuple PolytopeOf(const NormalsArray& normals, const BoundsArray& lo, const BoundsArray& hi) {
  const size_t m = normals.shape(0);
  if (lo.shape(0) != m || hi.shape(0) != m) {
    throw nb::value_error("normals, lo and hi must have the same length");
  }
  Kdop kdop;
  kdop.normals = RowsOf(normals);
  auto lo_view = lo.view();
  auto hi_view = hi.view();
  for (size_t i = 0; i < m; ++i) {
    kdop.lo.push_back(lo_view(i));
    kdop.hi.push_back(hi_view(i));
  }
  Polytope polytope;
  {
    nb::gil_scoped_release release;
    polytope = KdopPolytope(kdop);
  }
  std::vector<size_t> corners;
  corners.reserve(3 * polytope.triangles.size());
  for (const auto& triangle : polytope.triangles) {
    corners.insert(corners.end(), triangle.begin(), triangle.end());
  }
  return nb::make_tuple(ToArray(polytope.vertices), ToIndexArray(corners, 3));
}

}  // namespace

void RegisterKdop(nb::module_& m) {
  m.def("kdop", &KdopOf, nb::arg("points"), nb::arg("k") = 26, nb::arg("normals") = nb::none(),
        nb::arg("target") = "", nb::arg("threads") = 0,
        "(unit normals (m, 3), lo (m,), hi (m,)) of the k-DOP of an (n, 3) array over the fixed\n"
        "set for k, or over `normals` (an (m, 3) float64 array) when given. O(n k).");
  m.def("kdop_extremes", &KdopExtremesOf, nb::arg("points"), nb::arg("k") = 26,
        nb::arg("normals") = nb::none(), nb::arg("target") = "", nb::arg("threads") = 0,
        "As kdop, plus argmin and argmax (int64, (m,)): the rows realising each bound.");
  m.def("kdop_polytope", &PolytopeOf, nb::arg("normals"), nb::arg("lo"), nb::arg("hi"),
        "(vertices (V, 3), triangles (F, 3) int64) of the intersection of the slabs.\n"
        "O(m^4) in the number m of directions; for display and export.");
}

}  // namespace bvkit::python
