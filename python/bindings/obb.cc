// bvkit._core.obb, obb_batch, obb_methods: ComputeObb and ComputeObbBatch
// (bvkit/obb.h) on numpy arrays, zero-copy, GIL released.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bindings.h"

namespace bvkit::python {

namespace {

/// (center, axes (3, 3) rows, half_extents, lo, hi), read-only float64 arrays.
nb::tuple ObbResult(const PointsView& view, ObbMethod method, const Options& options) {
  Obb obb;
  {
    nb::gil_scoped_release release;
    obb = ComputeObb(view, method, options);
  }
  // One copy of the 21 values: center, the three axes, half_extents, lo, hi.
  const double values[21] = {obb.center.x,  obb.center.y,  obb.center.z,       obb.axes[0].x,      obb.axes[0].y,
                             obb.axes[0].z, obb.axes[1].x, obb.axes[1].y,      obb.axes[1].z,      obb.axes[2].x,
                             obb.axes[2].y, obb.axes[2].z, obb.half_extents.x, obb.half_extents.y, obb.half_extents.z,
                             obb.lo[0],     obb.lo[1],     obb.lo[2],          obb.hi[0],          obb.hi[1],
                             obb.hi[2]};
  const nb::object block = FrozenBlock(values, 21);
  return nb::make_tuple(FrozenView(block, 0, {3}), FrozenView(block, 3, {3, 3}), FrozenView(block, 12, {3}),
                        FrozenView(block, 15, {3}), FrozenView(block, 18, {3}));
}

nb::tuple ObbOf(const PointsArray& points, const std::string& method_name, const std::string& target, int threads) {
  const PointsView view = PointsFromArray(points);
  return ObbResult(view, ParseObbMethod(method_name), MakeOptions(target, threads));
}

/// The method a str names (exactly: an embedded NUL is no match); nullopt for
/// anything else.
std::optional<ObbMethod> PlainObbMethod(nb::handle name) {
  const std::optional<std::string_view> text = PlainStr(name);
  if (!text) return std::nullopt;
  for (int m = static_cast<int>(ObbMethod::kDito14); m <= static_cast<int>(ObbMethod::kMinimal); ++m) {
    const auto method = static_cast<ObbMethod>(m);
    if (*text == ObbMethodName(method)) return method;
  }
  return std::nullopt;
}

nb::object ObbTry(nb::handle points, nb::handle method_name, nb::handle target, nb::handle threads) {
  const std::optional<ObbMethod> method = PlainObbMethod(method_name);
  const std::optional<Options> options = PlainOptions(target, threads);
  if (!method || !options) return nb::none();
  const PlainPoints plain(points);
  if (!plain.ok()) return nb::none();
  return ObbResult(plain.view(), *method, *options);
}

nb::tuple ObbBatchOf(const PointsArray& points, const OffsetsArray& offsets, const std::optional<IndicesArray>& indices,
                     const std::string& method_name, const std::string& target, int threads) {
  const PointsView view = BatchView(points, indices);
  const size_t m = ObjectCount(offsets, view);
  const ObbMethod method = ParseObbMethod(method_name);
  const Options options = MakeOptions(target, threads);
  std::vector<double> centers(3 * m), axes(9 * m), half(3 * m);
  {
    nb::gil_scoped_release release;
    ComputeObbBatch(view, offsets.data(), m, method, centers.data(), axes.data(), half.data(), options);
  }
  return nb::make_tuple(OwnedArray(std::move(centers), {m, 3}), OwnedArray(std::move(axes), {m, 3, 3}),
                        OwnedArray(std::move(half), {m, 3}));
}

}  // namespace

void RegisterObb(nb::module_& m) {
  m.def("obb", &ObbOf, nb::arg("points"), nb::arg("method") = "dito26", nb::arg("target") = "", nb::arg("threads") = 0,
        "(center (3,), axes (3, 3) rows, half_extents (3,), lo (3,), hi (3,)) of an oriented\n"
        "bounding box of an (n, 3) array by method dito14, dito26, pca, aabb or minimal.");
  m.def("obb_try", &ObbTry, nb::arg("points").none(), nb::arg("method").none(), nb::arg("target").none(),
        nb::arg("threads").none(),
        "As obb for plain arguments (as aabb_try) and a method name; None for anything else.");
  m.def("obb_batch", &ObbBatchOf, nb::arg("points"), nb::arg("offsets"), nb::arg("indices") = nb::none(),
        nb::arg("method") = "dito26", nb::arg("target") = "", nb::arg("threads") = 0,
        "(centers (m, 3), axes (m, 3, 3), half_extents (m, 3)) of the boxes of m objects (as\n"
        "aabb_batch). Empty objects: center 0, identity axes, half_extents -1.");
  m.def(
      "obb_methods", [] { return std::vector<std::string>{"dito14", "dito26", "pca", "aabb", "minimal"}; },
      "The names accepted as method=.");
}

}  // namespace bvkit::python
