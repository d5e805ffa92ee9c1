// The numpy -> PointsView bridge, and the owned numpy outputs.
#include <nanobind/stl/string.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <memory>
#include <string>
#include <utility>

#include "bindings.h"

// Only this file uses numpy's C API (its function table is static here).
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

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

/// A bytes object of `size` bytes copied from `data`: the owner of the
/// read-only results, so numpy refuses to make a view of it writeable.
nb::object BytesOf(const void* data, size_t size) {
  PyObject* bytes = PyBytes_FromStringAndSize(static_cast<const char*>(data), static_cast<Py_ssize_t>(size));
  if (bytes == nullptr) throw nb::python_error();
  return nb::steal(bytes);
}

/// numpy's dims for a shape of one or two extents; returns the rank.
int DimsOf(std::initializer_list<size_t> shape, npy_intp (&dims)[2]) {
  int ndim = 0;
  for (size_t extent : shape) dims[ndim++] = static_cast<npy_intp>(extent);
  return ndim;
}

/// A read-only C-contiguous array of `typenum` and `shape` over `data`, owned
/// by `base`. numpy's C API makes it in about 50 ns, where a call to
/// np.frombuffer took 250-300 (docs/python-call-cost.md).
nb::object FrozenArrayOver(void* data, int typenum, std::initializer_list<size_t> shape, nb::handle base) {
  npy_intp dims[2] = {0, 0};
  const int ndim = DimsOf(shape, dims);
  PyObject* array =
      PyArray_NewFromDescr(&PyArray_Type, PyArray_DescrFromType(typenum), ndim, dims, nullptr, data, 0, nullptr);
  if (array == nullptr) throw nb::python_error();
  if (PyArray_SetBaseObject(reinterpret_cast<PyArrayObject*>(array), base.inc_ref().ptr()) != 0) {
    Py_DECREF(array);  // SetBaseObject took (and released) its reference to base
    throw nb::python_error();
  }
  return nb::steal(array);
}

/// A writeable array of `typenum` and `shape` owning a copy of `size` bytes.
nb::object OwnedCopy(const void* data, size_t size, int typenum, std::initializer_list<size_t> shape) {
  npy_intp dims[2] = {0, 0};
  PyObject* array = PyArray_SimpleNew(DimsOf(shape, dims), dims, typenum);
  if (array == nullptr) throw nb::python_error();
  if (size > 0) std::memcpy(PyArray_DATA(reinterpret_cast<PyArrayObject*>(array)), data, size);
  return nb::steal(array);
}

nb::object IndexArrayOf(const std::vector<size_t>& indices, bool writeable) {
  const std::vector<int64_t> values(indices.begin(), indices.end());
  const size_t size = values.size() * sizeof(int64_t);
  if (writeable) return OwnedCopy(values.data(), size, NPY_INT64, {values.size()});
  const nb::object block = BytesOf(values.data(), size);
  return FrozenArrayOver(PyBytes_AsString(block.ptr()), NPY_INT64, {values.size()}, block);
}

}  // namespace

PlainPoints::PlainPoints(nb::handle object) {
  if (Py_TYPE(object.ptr()) != &PyArray_Type) return;
  // Strides and format: numpy fills the shape and strides of any layout, and
  // the format names the dtype ("f", "d"; byte-swapped ones carry a prefix).
  if (PyObject_GetBuffer(object.ptr(), &buffer_, PyBUF_RECORDS_RO) != 0) {
    PyErr_Clear();  // a dtype the buffer protocol cannot express: the checked path
    return;
  }
  held_ = true;
  const char* format = buffer_.format;
  const bool f32 = format != nullptr && std::strcmp(format, "f") == 0;
  const bool f64 = format != nullptr && std::strcmp(format, "d") == 0;
  // Aligned: the address and both strides are multiples of the item size.
  const auto size = static_cast<uintptr_t>(buffer_.itemsize);
  const bool aligned = buffer_.ndim == 2 && reinterpret_cast<uintptr_t>(buffer_.buf) % size == 0 &&
                       static_cast<uintptr_t>(buffer_.strides[0]) % size == 0 &&
                       static_cast<uintptr_t>(buffer_.strides[1]) % size == 0;
  if (!(f32 || f64) || !aligned || buffer_.shape[1] != 3 || buffer_.shape[0] < 1) {
    PyBuffer_Release(&buffer_);
    held_ = false;
    return;
  }
  view_.type = f32 ? ScalarType::kFloat32 : ScalarType::kFloat64;
  const char* first = static_cast<const char*>(buffer_.buf);
  for (int c = 0; c < 3; ++c) view_.base[c] = first + c * buffer_.strides[1];
  view_.count = static_cast<size_t>(buffer_.shape[0]);
  view_.stride = buffer_.strides[0];
}

PlainPoints::~PlainPoints() {
  if (held_) PyBuffer_Release(&buffer_);
}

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
  for (int c = 0; c < 3; ++c) { view.base[c] = first + c * static_cast<ptrdiff_t>(array.stride(1)) * itemsize; }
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

std::optional<std::string_view> PlainStr(nb::handle object) {
  if (!PyUnicode_CheckExact(object.ptr())) return std::nullopt;
  Py_ssize_t size = 0;
  const char* utf8 = PyUnicode_AsUTF8AndSize(object.ptr(), &size);
  if (utf8 == nullptr) {
    PyErr_Clear();  // not UTF-8 encodable (lone surrogates): not a name
    return std::nullopt;
  }
  return std::string_view(utf8, static_cast<size_t>(size));
}

std::optional<Options> PlainOptions(nb::handle target, nb::handle threads) {
  static const std::vector<std::string> available = AvailableTargets();  // fixed per process
  Options options;
  if (!target.is_none()) {
    const std::optional<std::string_view> name = PlainStr(target);
    if (!name) return std::nullopt;
    options.target.assign(name->data(), name->size());
    if (std::find(available.begin(), available.end(), options.target) == available.end()) { return std::nullopt; }
  }
  if (!threads.is_none()) {
    if (!PyLong_CheckExact(threads.ptr())) return std::nullopt;  // bool is a subclass: excluded
    int overflow = 0;
    const long count = PyLong_AsLongAndOverflow(threads.ptr(), &overflow);
    if (overflow != 0 || count < 1 || count > INT_MAX) return std::nullopt;
    options.threads = static_cast<int>(count);
  }
  return options;
}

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

nb::object FrozenBlock(const double* values, size_t count) { return BytesOf(values, count * sizeof(double)); }

nb::object FrozenView(const nb::object& block, size_t offset, std::initializer_list<size_t> shape) {
  auto* first = reinterpret_cast<double*>(PyBytes_AsString(block.ptr()));
  return FrozenArrayOver(first + offset, NPY_DOUBLE, shape, block);
}

nb::object FrozenArray(const double* values, size_t count) {
  return FrozenView(FrozenBlock(values, count), 0, {count});
}

nb::object FrozenArray(const Vec3& v) {
  const double values[3] = {v.x, v.y, v.z};
  return FrozenArray(values, 3);
}

nb::object FrozenRows(const std::vector<Vec3>& rows) {
  std::vector<double> values;
  values.reserve(3 * rows.size());
  for (const Vec3& row : rows) values.insert(values.end(), {row.x, row.y, row.z});
  return FrozenView(FrozenBlock(values.data(), values.size()), 0, {rows.size(), 3});
}

nb::object FrozenIndices(const std::vector<size_t>& indices) { return IndexArrayOf(indices, false); }

nb::object IndexArray(const std::vector<size_t>& indices) { return IndexArrayOf(indices, true); }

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
  // numpy's C API table, for the arrays above (numpy >= 2 headers, which also
  // build under the limited API of the abi3 wheel).
  if (_import_array() < 0) throw nb::python_error();
  // For tests of the zero-copy path: what view an array becomes.
  m.def(
      "describe_points",
      [](const PointsArray& points) {
        const PointsView view = PointsFromArray(points);
        nb::dict info;
        info["base"] =
            nb::make_tuple(reinterpret_cast<uintptr_t>(view.base[0]), reinterpret_cast<uintptr_t>(view.base[1]),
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
