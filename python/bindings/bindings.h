// Shared pieces of the bvkit._core bindings: the numpy -> PointsView bridge,
// Options, owned numpy outputs, and one Register* function per family.
//
// The bindings are thin: they check what memory safety needs (a 2-D CPU array
// of float32 or float64 with three columns), build a zero-copy PointsView,
// release the GIL around the C++ call and hand results back as numpy arrays.
// Friendly validation (lists, integer dtypes, names of valid options) lives in
// the Python package (python/bvkit/_points.py, __init__.py).
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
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

/// A view of `array` (shape (n, 3), float32 or float64, any strides) without a
/// copy: coordinate c of row i lives at data + i * stride(0) + c * stride(1)
/// elements. Throws ValueError on a wrong shape, TypeError on another dtype.
/// The array must outlive the view (it does: it is the caller's argument).
PointsView PointsFromArray(const PointsArray& array);

/// Directions given by the caller: (m, 3) float64 (the Python layer converts).
using NormalsArray = nb::ndarray<const double, nb::shape<-1, 3>, nb::device::cpu>;
/// The rows of an (m, 3) array as vectors.
std::vector<Vec3> RowsOf(const NormalsArray& rows);
/// The fixed set for k, or the caller's directions (k is then ignored).
NormalSet MakeNormalSet(int k, const std::optional<NormalsArray>& normals);

/// Options from the Python arguments ("" = best target, 0 threads = automatic).
Options MakeOptions(const std::string& target, int threads);

/// Numpy arrays owning a copy of the values: shape (3,), (n, 3) or (n,).
DoubleArray ToArray(const Vec3& v);
DoubleArray ToArray(const std::vector<Vec3>& rows);
DoubleArray ToArray(const std::vector<double>& values);
/// Shape (n,) when columns is 0, else (n / columns, columns) from row-major values.
Int64Array ToIndexArray(const std::vector<size_t>& indices, size_t columns = 0);

void RegisterPoints(nb::module_& m);
void RegisterTargets(nb::module_& m);
void RegisterAabb(nb::module_& m);
void RegisterKdop(nb::module_& m);
void RegisterSphere(nb::module_& m);

}  // namespace bvkit::python
