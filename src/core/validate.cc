#include "core/validate.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "base/visit.h"
#include "bvkit/errors.h"

namespace bvkit::internal {
namespace {

std::string FormatPoint(double x, double y, double z) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "(%.17g, %.17g, %.17g)", x, y, z);
  return buf;
}

void CheckIndices(const PointsView& v) {
  for (size_t k = 0; k < v.index_count; ++k) {
    // Signed, so that a negative int64 index is reported as such.
    const int64_t i = v.index_type == IndexType::kInt64
                          ? static_cast<const int64_t*>(v.indices)[k]
                          : static_cast<int64_t>(static_cast<const uint32_t*>(v.indices)[k]);
    if (i < 0 || static_cast<uint64_t>(i) >= v.count) {
      throw InputError("indices[" + std::to_string(k) + "] = " + std::to_string(i) + " is out of range for " +
                       std::to_string(v.count) + " points");
    }
  }
}

}  // namespace

void ValidateStructure(const PointsView& points, const Options& options) {
  if (options.threads < 0) throw InputError("threads must be >= 0 (0 = automatic)");
  if (points.count == 0 || points.size() == 0) throw InputError("points is empty");
  if (points.base[0] == nullptr || points.base[1] == nullptr || points.base[2] == nullptr) {
    throw InputError("points has a null coordinate pointer");
  }
  if (points.indexed()) {
    if (points.indices == nullptr) throw InputError("indices is null");
    CheckIndices(points);
  }
}

void ValidateFinite(const PointsView& points) { ValidateFinite(points, 0, points.size()); }

void ValidateFinite(const PointsView& points, size_t begin, size_t end, size_t row_offset) {
  // Finite check over the points the algorithms see; the first bad one is named.
  reference::Visit(points, [&](const auto& p) {
    for (size_t k = begin; k < end; ++k) {
      const auto x = p.Get(k, 0), y = p.Get(k, 1), z = p.Get(k, 2);
      if (!std::isfinite((x - x) + (y - y) + (z - z))) {  // NaN iff one is NaN or inf
        const size_t row = p.BufferIndex(k) + row_offset;
        throw InputError("points[" + std::to_string(row) + "] is not finite: " + FormatPoint(x, y, z));
      }
    }
    return 0;
  });
}

}  // namespace bvkit::internal
