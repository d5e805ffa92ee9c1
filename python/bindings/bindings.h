// Shared pieces of the bvkit._core bindings: the numpy -> PointsView bridge,
// Options, owned numpy outputs, and one Register* function per family.
//
// The bindings are thin: they check what memory safety needs (a 2-D CPU array
// of float32 or float64 with three columns), build a zero-copy PointsView,
// release the GIL around the C++ call and hand results back as numpy arrays.
// Friendly validation (lists, integer dtypes, names of valid options) lives in
// the Python package (python/bvkit/_points.py, __init__.py).
//
// The single-volume functions also have a *_try form, for the call from Python
// with plain arguments: a numpy array read through the buffer protocol
// (PlainPoints) and options in their usual form (PlainOptions). It returns
// None for anything else, so that the Python layer checks and converts only
// what needs it, and nothing is checked twice (docs/python-call-cost.md).
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bvkit/bvkit.h"

namespace bvkit::python {

namespace nb = nanobind;

/// Any 2-D CPU array, read-only, of any dtype and any (element) strides.
/// PointsFromArray checks the column count and the dtype, so nothing is
/// converted (or copied) implicitly.
using PointsArray = nb::ndarray<nb::ro, nb::ndim<2>, nb::device::cpu>;
/// Arrays handed back to Python: freshly allocated, owned by a capsule.
using DoubleArray = nb::ndarray<nb::numpy, double>;
using Int64Array = nb::ndarray<nb::numpy, int64_t>;

/// A numpy array of `shape` that owns `values`: the vector moves into a
/// capsule, so the result is never copied. (The fast paths hand back read-only
/// arrays over their own buffer instead: FrozenArray.)
template <typename T>
nb::ndarray<nb::numpy, T> OwnedArray(std::vector<T> values, size_t ndim, const size_t* shape) {
  if (values.empty()) values.reserve(1);  // a valid data pointer even for size 0
  auto owned = std::make_unique<std::vector<T>>(std::move(values));
  T* data = owned->data();
  nb::capsule owner(owned.get(), [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  owned.release();
  return nb::ndarray<nb::numpy, T>(data, ndim, shape, owner);
}
template <typename T>
nb::ndarray<nb::numpy, T> OwnedArray(std::vector<T> values, std::initializer_list<size_t> shape) {
  return OwnedArray(std::move(values), shape.size(), shape.begin());
}

/// A view of `array` (shape (n, 3), float32 or float64, any strides) without a
/// copy: coordinate c of row i lives at data + i * stride(0) + c * stride(1)
/// elements. Throws ValueError on a wrong shape, TypeError on another dtype.
/// The array must outlive the view (it does: it is the caller's argument).
PointsView PointsFromArray(const PointsArray& array);

/// A batch's (m + 1,) int64 object boundaries, read in place.
using OffsetsArray = nb::ndarray<const int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
/// A batch's (N,) int64 or uint32 positions into its points, read in place.
using IndicesArray = nb::ndarray<nb::ro, nb::ndim<1>, nb::device::cpu>;
/// The view of a batch: points, restricted to `indices` when given.
PointsView BatchView(const PointsArray& points, const std::optional<IndicesArray>& indices);
/// A batch's object count m = len(offsets) - 1, with the rule "offsets ends at
/// the number of points" checked for m == 0 too (the library has nothing to
/// compute then, so it accepts any offsets).
size_t ObjectCount(const OffsetsArray& offsets, const PointsView& view);

/// Directions given by the caller: (m, 3) float64 (the Python layer converts).
using NormalsArray = nb::ndarray<const double, nb::shape<-1, 3>, nb::device::cpu>;
/// The rows of an (m, 3) array as vectors.
std::vector<Vec3> RowsOf(const NormalsArray& rows);
/// The fixed set for k, or the caller's directions (k is then ignored).
NormalSet MakeNormalSet(int k, const std::optional<NormalsArray>& normals);

/// A zero-copy view of `object` when it is exactly a numpy.ndarray of native,
/// aligned float32 or float64 with shape (n, 3), n >= 1: the arrays that the
/// Python layer passes on unchanged. For anything else (lists, subclasses,
/// other dtypes or shapes, empty, byte-swapped or misaligned data) ok() is
/// false and no Python error is set. Holds the buffer until destroyed (the
/// GIL must be held then).
class PlainPoints {
 public:
  explicit PlainPoints(nb::handle object);
  ~PlainPoints();
  PlainPoints(const PlainPoints&) = delete;
  PlainPoints& operator=(const PlainPoints&) = delete;

  bool ok() const { return held_; }
  const PointsView& view() const { return view_; }

 private:
  Py_buffer buffer_{};
  bool held_ = false;
  PointsView view_;
};

/// Options from the Python arguments ("" = best target, 0 threads = automatic).
Options MakeOptions(const std::string& target, int threads);
/// Options from the *_try functions' target and threads when both are plain:
/// None (the default) or a str naming an available target; None or an int
/// from 1 to 2**31 - 1. Anything else gives nullopt: the Python layer then
/// checks it with its own messages (bvkit/_options.py).
std::optional<Options> PlainOptions(nb::handle target, nb::handle threads);
/// The text of an exact str (an embedded NUL stays in it, so it matches no
/// name); nullopt for anything else, including a str that is not UTF-8
/// encodable (lone surrogates). The view lives as long as the str.
std::optional<std::string_view> PlainStr(nb::handle object);

/// Numpy arrays owning a copy of the values: shape (3,), (n, 3) or (n,).
DoubleArray ToArray(const Vec3& v);
DoubleArray ToArray(const std::vector<Vec3>& rows);
DoubleArray ToArray(const std::vector<double>& values);
/// Shape (n,) when columns is 0, else (n / columns, columns) from row-major values.
Int64Array ToIndexArray(const std::vector<size_t>& indices, size_t columns = 0);

/// The single-volume results: read-only float64 numpy arrays holding a copy
/// of the values, shape (3,), (n,) or (m, 3), over a bytes object (so numpy
/// refuses to make them writeable), made through numpy's C API.
nb::object FrozenArray(const Vec3& v);
nb::object FrozenArray(const double* values, size_t count);
nb::object FrozenRows(const std::vector<Vec3>& rows);
/// Several results from one copy: FrozenBlock copies the values into one bytes
/// object, FrozenView is a read-only array of `shape` over it from value
/// `offset` on (one buffer and a cheap array each, instead of a buffer each).
nb::object FrozenBlock(const double* values, size_t count);
nb::object FrozenView(const nb::object& block, size_t offset, std::initializer_list<size_t> shape);
/// int64 indices, shape (n,): read-only (FrozenIndices) or writeable (over a
/// owned: IndexArray, for results that callers may modify).
nb::object FrozenIndices(const std::vector<size_t>& indices);
nb::object IndexArray(const std::vector<size_t>& indices);

void RegisterPoints(nb::module_& m);
void RegisterTargets(nb::module_& m);
void RegisterAabb(nb::module_& m);
void RegisterKdop(nb::module_& m);
void RegisterSphere(nb::module_& m);

}  // namespace bvkit::python
