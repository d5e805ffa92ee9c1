// The numpy -> PointsView bridge, and the owned numpy outputs.
#include <nanobind/stl/string.h>

#include <memory>
#include <string>
#include <utility>

#include "bindings.h"

namespace bvkit::python {

namespace {

std::string ShapeText(const PointsArray& array) {
  std::string text = "(";
  for (size_t i = 0; i < array.ndim(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(array.shape(i));
  }
  return text + ")";
}

/// A numpy array of `shape` that owns `values` (moved into a capsule).
template <typename T>
nb::ndarray<nb::numpy, T> OwnedArray(std::vector<T> values, size_t ndim, const size_t* shape) {
  if (values.empty()) values.reserve(1);  // a valid data pointer even for size 0
  auto owned = std::make_unique<std::vector<T>>(std::move(values));
  T* data = owned->data();
  nb::capsule owner(owned.get(), [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  owned.release();
  return nb::ndarray<nb::numpy, T>(data, ndim, shape, owner);
}

}  // namespace

PointsView PointsFromArray(const PointsArray& array) {
  if (array.shape(1) != 3) {
    throw nb::value_error(("points must have shape (n, 3), got " + ShapeText(array)).c_str());
  }
  PointsView view;
  if (array.dtype() == nb::dtype<float>()) {
    view.type = ScalarType::kFloat32;
  } else if (array.dtype() == nb::dtype<double>()) {
    view.type = ScalarType::kFloat64;
  } else {
    throw nb::type_error("points must be a float32 or float64 array");
  }
  // nanobind strides count elements; PointsView counts bytes.
  const auto itemsize = static_cast<ptrdiff_t>(view.ScalarSize());
  const char* first = static_cast<const char*>(array.data());
  for (int c = 0; c < 3; ++c) {
    view.base[c] = first + c * static_cast<ptrdiff_t>(array.stride(1)) * itemsize;
  }
  view.count = array.shape(0);
  view.stride = static_cast<ptrdiff_t>(array.stride(0)) * itemsize;
  return view;
}

std::vector<Vec3> RowsOf(const NormalsArray& rows) {
  auto v = rows.view();
  std::vector<Vec3> out(rows.shape(0));
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(v(i, 0), v(i, 1), v(i, 2));
  return out;
}

NormalSet MakeNormalSet(int k, const std::optional<NormalsArray>& normals) {
  if (!normals) return NormalSet::Fixed(k);
  const std::vector<Vec3> directions = RowsOf(*normals);
  return NormalSet::Custom(directions.data(), directions.size());
}

Options MakeOptions(const std::string& target, int threads) {
  Options options;
  options.target = target;
  options.threads = threads;
  return options;
}

DoubleArray ToArray(const Vec3& v) {
  const size_t shape[1] = {3};
  return OwnedArray(std::vector<double>{v.x, v.y, v.z}, 1, shape);
}

DoubleArray ToArray(const std::vector<Vec3>& rows) {
  std::vector<double> values;
  values.reserve(3 * rows.size());
  for (const Vec3& row : rows) values.insert(values.end(), {row.x, row.y, row.z});
  const size_t shape[2] = {rows.size(), 3};
  return OwnedArray(std::move(values), 2, shape);
}

DoubleArray ToArray(const std::vector<double>& values) {
  const size_t shape[1] = {values.size()};
  return OwnedArray(values, 1, shape);
}

Int64Array ToIndexArray(const std::vector<size_t>& indices, size_t columns) {
  std::vector<int64_t> values(indices.begin(), indices.end());
  if (columns == 0) {
    const size_t shape[1] = {values.size()};
    return OwnedArray(std::move(values), 1, shape);
  }
  const size_t shape[2] = {values.size() / columns, columns};
  return OwnedArray(std::move(values), 2, shape);
}

void RegisterPoints(nb::module_& m) {
  // For tests of the zero-copy path: what view an array becomes.
  m.def(
      "describe_points",
      [](const PointsArray& points) {
        const PointsView view = PointsFromArray(points);
        nb::dict info;
        info["base"] = nb::make_tuple(reinterpret_cast<uintptr_t>(view.base[0]),
                                      reinterpret_cast<uintptr_t>(view.base[1]),
                                      reinterpret_cast<uintptr_t>(view.base[2]));
        info["count"] = view.count;
        info["stride"] = view.stride;
        info["dtype"] = view.type == ScalarType::kFloat32 ? "float32" : "float64";
        return info;
      },
      nb::arg("points"),
      "The PointsView that `points` becomes: base addresses of x, y, z of row 0, the count,\n"
      "the row stride in bytes and the dtype. No copy is made; for tests and debugging.");
}

}  // namespace bvkit::python
