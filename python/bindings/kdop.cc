// bvkit._core.kdop, kdop_extremes and kdop_polytope: ComputeKdop and friends
// on numpy arrays, zero-copy, GIL released.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"

namespace bvkit::python {

namespace {

/// Per-direction bounds: (m,) float64.
using BoundsArray = nb::ndarray<const double, nb::ndim<1>, nb::device::cpu>;

/// (unit normals (m, 3), lo (m,), hi (m,)), read-only float64 arrays.
nb::tuple KdopResult(const PointsView& view, const NormalSet& set, const Options& options, nb::object normals) {
  Kdop kdop;
  {
    nb::gil_scoped_release release;
    kdop = ComputeKdop(view, set, options);
  }
  if (!normals.is_valid()) normals = FrozenRows(kdop.normals);
  return nb::make_tuple(normals, FrozenArray(kdop.lo.data(), kdop.lo.size()),
                        FrozenArray(kdop.hi.data(), kdop.hi.size()));
}

/// As KdopResult, plus argmin and argmax (writeable int64 (m,)).
nb::tuple KdopExtremesResult(const PointsView& view, const NormalSet& set, const Options& options, nb::object normals) {
  KdopExtremes extremes;
  {
    nb::gil_scoped_release release;
    extremes = ComputeKdopExtremes(view, set, options);
  }
  const Kdop& kdop = extremes.kdop;
  if (!normals.is_valid()) normals = FrozenRows(kdop.normals);
  return nb::make_tuple(normals, FrozenArray(kdop.lo.data(), kdop.lo.size()),
                        FrozenArray(kdop.hi.data(), kdop.hi.size()), IndexArray(extremes.argmin),
                        IndexArray(extremes.argmax));
}

/// The unit normals of the fixed set k as one read-only array made on first
/// use: they never change, so every result of the fast path shares it (numpy
/// cannot make it writeable). Throws InputError for a k without a fixed set.
nb::object FixedNormals(int k) {
  static std::vector<std::pair<int, nb::handle>> made;  // kept for the process's life
  for (const auto& [key, array] : made) {
    if (key == k) return nb::borrow(array);
  }
  nb::object array = FrozenRows(NormalSet::FixedRef(k).unit());
  made.emplace_back(k, array.inc_ref());
  return array;
}

nb::tuple KdopOf(const PointsArray& points, int k, const std::optional<NormalsArray>& normals,
                 const std::string& target, int threads) {
  return KdopResult(PointsFromArray(points), MakeNormalSet(k, normals), MakeOptions(target, threads), {});
}

nb::tuple KdopExtremesOf(const PointsArray& points, int k, const std::optional<NormalsArray>& normals,
                         const std::string& target, int threads) {
  return KdopExtremesResult(PointsFromArray(points), MakeNormalSet(k, normals), MakeOptions(target, threads), {});
}

/// k when it is an int (not a bool) naming a fixed set; 0 otherwise.
int PlainFixedK(nb::handle k) {
  if (!PyLong_CheckExact(k.ptr())) return 0;
  int overflow = 0;
  const long value = PyLong_AsLongAndOverflow(k.ptr(), &overflow);
  if (overflow != 0 || value < 1 || value > 98) return 0;
  return FixedSetForK(static_cast<int>(value)).table != nullptr ? static_cast<int>(value) : 0;
}

nb::object KdopTry(nb::handle points, nb::handle k_value, nb::handle target, nb::handle threads) {
  const int k = PlainFixedK(k_value);
  const std::optional<Options> options = PlainOptions(target, threads);
  if (k == 0 || !options) return nb::none();
  const PlainPoints plain(points);
  if (!plain.ok()) return nb::none();
  return KdopResult(plain.view(), NormalSet::FixedRef(k), *options, FixedNormals(k));
}

nb::object KdopExtremesTry(nb::handle points, nb::handle k_value, nb::handle target, nb::handle threads) {
  const int k = PlainFixedK(k_value);
  const std::optional<Options> options = PlainOptions(target, threads);
  if (k == 0 || !options) return nb::none();
  const PlainPoints plain(points);
  if (!plain.ok()) return nb::none();
  return KdopExtremesResult(plain.view(), NormalSet::FixedRef(k), *options, FixedNormals(k));
}

nb::tuple PolytopeOf(const NormalsArray& normals, const BoundsArray& lo, const BoundsArray& hi) {
  const size_t m = normals.shape(0);
  if (lo.shape(0) != m || hi.shape(0) != m) { throw nb::value_error("normals, lo and hi must have the same length"); }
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
  for (const auto& triangle : polytope.triangles) { corners.insert(corners.end(), triangle.begin(), triangle.end()); }
  return nb::make_tuple(ToArray(polytope.vertices), ToIndexArray(corners, 3));
}

}  // namespace

void RegisterKdop(nb::module_& m) {
  m.def("kdop", &KdopOf, nb::arg("points"), nb::arg("k") = 26, nb::arg("normals") = nb::none(), nb::arg("target") = "",
        nb::arg("threads") = 0,
        "(unit normals (m, 3), lo (m,), hi (m,)) of the k-DOP of an (n, 3) array over the fixed\n"
        "set for k, or over `normals` (an (m, 3) float64 array) when given. O(n k).");
  m.def("kdop_extremes", &KdopExtremesOf, nb::arg("points"), nb::arg("k") = 26, nb::arg("normals") = nb::none(),
        nb::arg("target") = "", nb::arg("threads") = 0,
        "As kdop, plus argmin and argmax (int64, (m,)): the rows realising each bound.");
  m.def("kdop_try", &KdopTry, nb::arg("points").none(), nb::arg("k").none(), nb::arg("target").none(),
        nb::arg("threads").none(),
        "As kdop for plain arguments (as aabb_try) and k an int naming a fixed set; None\n"
        "for anything else. The normals array is shared by every such result for k.");
  m.def("kdop_extremes_try", &KdopExtremesTry, nb::arg("points").none(), nb::arg("k").none(), nb::arg("target").none(),
        nb::arg("threads").none(), "As kdop_extremes, the way kdop_try is kdop.");
  m.def("kdop_polytope", &PolytopeOf, nb::arg("normals"), nb::arg("lo"), nb::arg("hi"),
        "(vertices (V, 3), triangles (F, 3) int64) of the intersection of the slabs.\n"
        "O(m^4) in the number m of directions; for display and export.");
}

}  // namespace bvkit::python
