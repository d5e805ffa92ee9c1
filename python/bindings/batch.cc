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

/// (m + 1,) int64 object boundaries, read in place.
using OffsetsArray = nb::ndarray<const int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
/// (N,) int64 or uint32 positions into points, read in place (dtype checked below).
using IndicesArray = nb::ndarray<nb::ro, nb::ndim<1>, nb::device::cpu>;

/// A float64 buffer that becomes a numpy array without a copy.
class OwnedDoubles {
 public:
  explicit OwnedDoubles(size_t size) : data_(new double[size > 0 ? size : 1]) {}
  double* data() { return data_.get(); }
  /// Hands the buffer to numpy (shape: ndim entries); this object is empty afterwards.
  DoubleArray Release(size_t ndim, const size_t* shape) {
    double* data = data_.release();
    nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
    return DoubleArray(data, ndim, shape, owner);
  }

 private:
  std::unique_ptr<double[]> data_;
};

/// The view of the batch: points, restricted to `indices` when given.
PointsView BatchView(const PointsArray& points, const std::optional<IndicesArray>& indices) {
  PointsView view = PointsFromArray(points);
  if (!indices) return view;
  const IndicesArray& idx = *indices;
  if (idx.shape(0) > 1 && idx.stride(0) != 1) { throw nb::value_error("indices must be a contiguous array"); }
  if (idx.dtype() == nb::dtype<int64_t>()) {
    return view.WithIndices(static_cast<const int64_t*>(idx.data()), idx.shape(0));
  }
  if (idx.dtype() == nb::dtype<uint32_t>()) {
    return view.WithIndices(static_cast<const uint32_t*>(idx.data()), idx.shape(0));
  }
  throw nb::type_error("indices must be an int64 or uint32 array");
}

/// Number of objects, m = len(offsets) - 1. The library accepts any offsets
/// for m == 0 (it has nothing to compute); this keeps the documented rule
/// "offsets ends at the number of points" for that case too.
size_t ObjectCount(const OffsetsArray& offsets, const PointsView& view) {
  if (offsets.shape(0) == 0) { throw nb::value_error("offsets must have at least one entry (m + 1 for m objects)"); }
  const size_t m = offsets.shape(0) - 1;
  if (m == 0) {
    const int64_t end = offsets.data()[0];
    const int64_t n = static_cast<int64_t>(view.size());
    if (end != n) {
      throw InputError("offsets must end at the number of points (" + std::to_string(n) +
                       "), got offsets[0] = " + std::to_string(end));
    }
  }
  return m;
}

nb::tuple AabbBatchOf(const PointsArray& points, const OffsetsArray& offsets,
                      const std::optional<IndicesArray>& indices, const std::string& target, int threads) {
  const PointsView view = BatchView(points, indices);
  const size_t m = ObjectCount(offsets, view);
  const Options options = MakeOptions(target, threads);
  OwnedDoubles lo(3 * m), hi(3 * m);
  {
    nb::gil_scoped_release release;
    ComputeAabbBatch(view, offsets.data(), m, lo.data(), hi.data(), options);
  }
  const size_t shape[2] = {m, 3};
  return nb::make_tuple(lo.Release(2, shape), hi.Release(2, shape));
}

nb::tuple KdopBatchOf(const PointsArray& points, const OffsetsArray& offsets,
                      const std::optional<IndicesArray>& indices, int k, const std::optional<NormalsArray>& normals,
                      const std::string& target, int threads) {
  const PointsView view = BatchView(points, indices);
  const size_t m = ObjectCount(offsets, view);
  const NormalSet set = MakeNormalSet(k, normals);
  const Options options = MakeOptions(target, threads);
  const size_t d = set.size();
  OwnedDoubles lo(d * m), hi(d * m);
  {
    nb::gil_scoped_release release;
    ComputeKdopBatch(view, offsets.data(), m, set, lo.data(), hi.data(), options);
  }
  const size_t shape[2] = {m, d};
  return nb::make_tuple(lo.Release(2, shape), hi.Release(2, shape));
}

nb::tuple SphereBatchOf(const PointsArray& points, const OffsetsArray& offsets,
                        const std::optional<IndicesArray>& indices, const std::string& method_name,
                        const std::string& target, int threads) {
  const PointsView view = BatchView(points, indices);
  const size_t m = ObjectCount(offsets, view);
  const SphereMethod method = ParseSphereMethod(method_name);
  const Options options = MakeOptions(target, threads);
  OwnedDoubles centers(3 * m), radii(m);
  {
    nb::gil_scoped_release release;
    ComputeSphereBatch(view, offsets.data(), m, method, centers.data(), radii.data(), options);
  }
  const size_t center_shape[2] = {m, 3};
  const size_t radius_shape[1] = {m};
  return nb::make_tuple(centers.Release(2, center_shape), radii.Release(1, radius_shape));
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
