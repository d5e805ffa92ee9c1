// bvkit._core.aabb_batch, kdop_batch, sphere_batch and kdop_normals: the
// batch API (bvkit/batch.h) on numpy arrays, zero-copy, GIL released.
//
// Points are read in place (PointsFromArray), offsets and indices too (the
// Python layer, python/bvkit/_batch.py, converts them to C-contiguous int64,
// or uint32 for indices). Results are written by the library straight into
// freshly allocated arrays that numpy then owns (no copy). Offsets and indices
// are validated by the library (InputError -> ValueError).
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"

namespace bvkit::python {

namespace {

nb::tuple AabbBatchOf(const PointsArray& points, const OffsetsArray& offsets,
                      const std::optional<IndicesArray>& indices, const std::string& target, int threads) {
  const PointsView view = BatchView(points, indices);
  const size_t m = ObjectCount(offsets, view);
  const Options options = MakeOptions(target, threads);
  std::vector<double> lo(3 * m), hi(3 * m);
  {
    nb::gil_scoped_release release;
    ComputeAabbBatch(view, offsets.data(), m, lo.data(), hi.data(), options);
  }
  return nb::make_tuple(OwnedArray(std::move(lo), {m, 3}), OwnedArray(std::move(hi), {m, 3}));
}

nb::tuple KdopBatchOf(const PointsArray& points, const OffsetsArray& offsets,
                      const std::optional<IndicesArray>& indices, int k, const std::optional<NormalsArray>& normals,
                      const std::string& target, int threads) {
  const PointsView view = BatchView(points, indices);
  const size_t m = ObjectCount(offsets, view);
  const NormalSet set = MakeNormalSet(k, normals);
  const Options options = MakeOptions(target, threads);
  const size_t d = set.size();
  std::vector<double> lo(d * m), hi(d * m);
  {
    nb::gil_scoped_release release;
    ComputeKdopBatch(view, offsets.data(), m, set, lo.data(), hi.data(), options);
  }
  return nb::make_tuple(OwnedArray(std::move(lo), {m, d}), OwnedArray(std::move(hi), {m, d}));
}

nb::tuple SphereBatchOf(const PointsArray& points, const OffsetsArray& offsets,
                        const std::optional<IndicesArray>& indices, const std::string& method_name,
                        const std::string& target, int threads) {
  const PointsView view = BatchView(points, indices);
  const size_t m = ObjectCount(offsets, view);
  const SphereMethod method = ParseSphereMethod(method_name);
  const Options options = MakeOptions(target, threads);
  std::vector<double> centers(3 * m), radii(m);
  {
    nb::gil_scoped_release release;
    ComputeSphereBatch(view, offsets.data(), m, method, centers.data(), radii.data(), options);
  }
  return nb::make_tuple(OwnedArray(std::move(centers), {m, 3}), OwnedArray(std::move(radii), {m}));
}

DoubleArray KdopNormalsOf(int k, const std::optional<NormalsArray>& normals) {
  return ToArray(MakeNormalSet(k, normals).unit());
}

}  // namespace

void RegisterBatch(nb::module_& m) {
  m.def("aabb_batch", &AabbBatchOf, nb::arg("points"), nb::arg("offsets"), nb::arg("indices") = nb::none(),
        nb::arg("target") = "", nb::arg("threads") = 0,
        "(lo (m, 3), hi (m, 3)) of the boxes of m objects: object i is the points at positions\n"
        "offsets[i]:offsets[i+1] (int64 offsets, (m + 1,)) of points, or of points[indices] when\n"
        "indices (int64 or uint32, contiguous) is given. Empty objects: lo = inf, hi = -inf.");
  m.def("kdop_batch", &KdopBatchOf, nb::arg("points"), nb::arg("offsets"), nb::arg("indices") = nb::none(),
        nb::arg("k") = 26, nb::arg("normals") = nb::none(), nb::arg("target") = "", nb::arg("threads") = 0,
        "(lo (m, d), hi (m, d)) of the k-DOPs of m objects (as aabb_batch) over the fixed set for\n"
        "k (d = k / 2) or over `normals` ((d, 3) float64). Empty objects: lo = inf, hi = -inf.");
  m.def("sphere_batch", &SphereBatchOf, nb::arg("points"), nb::arg("offsets"), nb::arg("indices") = nb::none(),
        nb::arg("method") = "epos26", nb::arg("target") = "", nb::arg("threads") = 0,
        "(centers (m, 3), radii (m,)) of bounding spheres of m objects (as aabb_batch).\n"
        "Empty objects: center 0, radius -1.");
  m.def("kdop_normals", &KdopNormalsOf, nb::arg("k") = 26, nb::arg("normals") = nb::none(),
        "The (d, 3) unit normals the library stores for the fixed set k, or for `normals`.");
}

}  // namespace bvkit::python
