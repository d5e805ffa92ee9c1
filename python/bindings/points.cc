// The numpy -> PointsView bridge, and the owned numpy outputs.
#include <nanobind/stl/string.h>

#include <algorithm>
#include <climits>
#include <cstring>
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

/// numpy objects the fast paths use, looked up once when _core is imported
/// (RegisterPoints) and kept for the life of the process.
struct NumpyHandles {
  PyObject* ndarray = nullptr;     // the numpy.ndarray type
  PyObject* frombuffer = nullptr;  // numpy.frombuffer
  PyObject* int64 = nullptr;       // numpy.dtype("int64")
  PyObject* reshape = nullptr;     // the str "reshape"
};
NumpyHandles g_numpy;

void InitNumpyHandles() {
  nb::module_ numpy = nb::module_::import_("numpy");
  g_numpy.ndarray = nb::object(numpy.attr("ndarray")).release().ptr();
  g_numpy.frombuffer = nb::object(numpy.attr("frombuffer")).release().ptr();
  g_numpy.int64 = nb::object(numpy.attr("dtype")("int64")).release().ptr();
  g_numpy.reshape = nb::str("reshape").release().ptr();
}

/// np.frombuffer(buffer) or np.frombuffer(buffer, dtype): a 1-D array over `buffer`.
nb::object FromBuffer(nb::object buffer, PyObject* dtype = nullptr) {
  PyObject* args[3] = {nullptr, buffer.ptr(), dtype};
  const size_t nargs = dtype == nullptr ? 1 : 2;
  PyObject* array = PyObject_Vectorcall(g_numpy.frombuffer, args + 1, nargs | PY_VECTORCALL_ARGUMENTS_OFFSET, nullptr);
  if (array == nullptr) throw nb::python_error();
  return nb::steal(array);
}

/// A bytes (or, writeable, bytearray) object of `size` bytes copied from `data`.
nb::object BufferOf(const void* data, size_t size, bool writeable) {
  const char* bytes = static_cast<const char*>(data);
  const auto length = static_cast<Py_ssize_t>(size);
  PyObject* buffer =
      writeable ? PyByteArray_FromStringAndSize(bytes, length) : PyBytes_FromStringAndSize(bytes, length);
  if (buffer == nullptr) throw nb::python_error();
  return nb::steal(buffer);
}

nb::object IndexArrayOf(const std::vector<size_t>& indices, bool writeable) {
  const std::vector<int64_t> values(indices.begin(), indices.end());
  return FromBuffer(BufferOf(values.data(), values.size() * sizeof(int64_t), writeable), g_numpy.int64);
}

}  // namespace

PlainPoints::PlainPoints(nb::handle object) {
  if (Py_TYPE(object.ptr()) != reinterpret_cast<PyTypeObject*>(g_numpy.ndarray)) return;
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

nb::object FrozenArray(const double* values, size_t count) {
  return FromBuffer(BufferOf(values, count * sizeof(double), false));
}

nb::object FrozenArray(const Vec3& v) {
  const double values[3] = {v.x, v.y, v.z};
  return FrozenArray(values, 3);
}

nb::object FrozenRows(const std::vector<Vec3>& rows) {
  std::vector<double> values;
  values.reserve(3 * rows.size());
  for (const Vec3& row : rows) values.insert(values.end(), {row.x, row.y, row.z});
  nb::object flat = FrozenArray(values.data(), values.size());
  nb::object count = nb::int_(rows.size());
  nb::object three = nb::int_(3);
  PyObject* args[3] = {flat.ptr(), count.ptr(), three.ptr()};
  PyObject* shaped = PyObject_VectorcallMethod(g_numpy.reshape, args, 3, nullptr);
  if (shaped == nullptr) throw nb::python_error();
  return nb::steal(shaped);
}

nb::object RowView(const nb::object& rows, size_t i) {
  PyObject* row = PySequence_GetItem(rows.ptr(), static_cast<Py_ssize_t>(i));
  if (row == nullptr) throw nb::python_error();
  return nb::steal(row);
}

nb::object RowsView(const nb::object& rows, size_t i, size_t end) {
  PyObject* slice = PySequence_GetSlice(rows.ptr(), static_cast<Py_ssize_t>(i), static_cast<Py_ssize_t>(end));
  if (slice == nullptr) throw nb::python_error();
  return nb::steal(slice);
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
  InitNumpyHandles();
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
