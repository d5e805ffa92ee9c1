// AabbPartial and KdopPartial: the engine's own passes over one chunk, merged
// by the engine's own merge (core/kdop_merge.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "base/kdop_raw.h"
#include "base/sphere_growth.h"
#include "bvkit/errors.h"
#include "bvkit/partial.h"
#include "core/kdop_merge.h"
#include "core/partial_access.h"
#include "core/partial_bytes.h"
#include "core/passes.h"
#include "core/validate.h"
#include "parallel/chunks.h"

namespace bvkit {
namespace {

using internal::ByteReader;
using internal::ByteWriter;
using internal::PartialKind;

constexpr size_t kNoPosition = std::numeric_limits<size_t>::max();

bool SameNormals(const NormalSet& a, const NormalSet& b) {
  return a.fixed_k() == b.fixed_k() && a.unit() == b.unit() && a.eval() == b.eval();
}

template <class Ref, class Partial>
Ref BoundsOf(Partial& p) {
  Ref ref{p.min.data(), p.max.data()};
  if (!p.argmin.empty()) {
    ref.argmin = p.argmin.data(), ref.argmax = p.argmax.data();
    ref.min_points = p.argmin_points.data(), ref.max_points = p.argmax_points.data();
  }
  return ref;
}

}  // namespace

namespace internal {

Exec PrepareChunk(const PointsView& chunk, size_t first_position, const Options& options) {
  ValidateStructure(chunk, options);
  Exec exec{ResolveTarget(options.target), options.threads};
  if (exec.target.scalar) ValidateFinite(chunk, 0, chunk.size(), chunk.indexed() ? 0 : first_position);
  return exec;
}

bool SameBits(const Vec3& a, const Vec3& b) {
  for (int c = 0; c < 3; ++c) {
    if (std::signbit(a[c]) != std::signbit(b[c]) || !(a[c] == b[c])) return false;
  }
  return true;
}

}  // namespace internal

// ---- AabbPartial ----

AabbPartial AabbPartial::Of(const PointsView& chunk, size_t first_position, const Options& options) {
  AabbPartial out;
  if (chunk.size() == 0) return out;
  const internal::Exec exec = internal::PrepareChunk(chunk, first_position, options);
  out.box_ = internal::NamingRows(chunk, first_position, [&] { return internal::AabbPass(chunk, exec); });
  return out;
}

Aabb AabbPartial::Finish() const {
  if (empty()) throw InputError("AabbPartial.Finish: no points were merged (points is empty)");
  Aabb box = box_;
  for (int c = 0; c < 3; ++c) box.lo[c] += 0.0, box.hi[c] += 0.0;  // one zero, as AabbPass gives
  return box;
}

std::vector<uint8_t> AabbPartial::ToBytes() const {
  ByteWriter w(PartialKind::kAabb);
  w.Box(box_);
  return w.Finish();
}

AabbPartial AabbPartial::FromBytes(const void* data, size_t size) {
  ByteReader r(data, size, PartialKind::kAabb, "AabbPartial");
  AabbPartial out;
  out.box_ = r.Box();
  r.End();
  const bool empty_box = out.box_ == Aabb();
  for (int c = 0; c < 3 && !empty_box; ++c) {
    if (!std::isfinite(out.box_.lo[c]) || !std::isfinite(out.box_.hi[c]) || out.box_.lo[c] > out.box_.hi[c]) {
      r.Fail("the box is neither empty nor finite with lo <= hi");
    }
  }
  return out;
}

// ---- KdopPartial ----

KdopPartial KdopPartial::Of(const PointsView& chunk, const NormalSet& normals, const Vec3& origin,
                            size_t first_position, bool extremes, bool wide, const Options& options) {
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(origin[c])) throw InputError("KdopPartial: origin is not finite");
    if (chunk.type == ScalarType::kFloat32 && static_cast<double>(static_cast<float>(origin[c])) != origin[c]) {
      throw InputError("KdopPartial: origin must be representable in float32 for float32 points");
    }
  }
  KdopPartial out;
  out.normals_ = normals;
  out.type_ = chunk.type;
  out.origin_ = origin;
  out.extremes_ = extremes;
  out.wide_ = wide;
  out.scale_exp_ = wide && chunk.type == ScalarType::kFloat64 ? 8 : 0;  // the engine's WideIfNeeded
  const size_t m = normals.size();
  out.bounds_.min.assign(m, std::numeric_limits<double>::infinity());
  out.bounds_.max.assign(m, -std::numeric_limits<double>::infinity());
  if (extremes) {
    out.bounds_.argmin.assign(m, kNoPosition), out.bounds_.argmax.assign(m, kNoPosition);
    out.bounds_.argmin_points.assign(m, Vec3()), out.bounds_.argmax_points.assign(m, Vec3());
  }
  if (chunk.size() == 0) return out;
  const internal::Exec exec = internal::PrepareChunk(chunk, first_position, options);
  internal::KdopRaw raw = internal::NamingRows(chunk, first_position, [&] {
    return wide ? internal::ChunkKdopRawWide(chunk, normals, extremes, origin)
                : internal::KdopPassNarrow(chunk, normals, extremes, origin, exec);
  });
  out.bounds_.min = std::move(raw.min), out.bounds_.max = std::move(raw.max);
  out.box_ = raw.box;
  out.exact_box_ = wide ? internal::AabbPass(chunk, exec) : raw.box;
  if (extremes) {
    for (size_t d = 0; d < m; ++d) {
      out.bounds_.argmin[d] = first_position + raw.argmin[d];
      out.bounds_.argmax[d] = first_position + raw.argmax[d];
      out.bounds_.argmin_points[d] = internal::PointAt(chunk, raw.argmin[d]);
      out.bounds_.argmax_points[d] = internal::PointAt(chunk, raw.argmax[d]);
    }
  }
  return out;
}

void KdopPartial::Merge(const KdopPartial& other) {
  if (normals_.size() == 0) {  // a default-constructed partial: the identity
    *this = other;
    return;
  }
  if (other.normals_.size() == 0) return;
  if (!SameNormals(normals_, other.normals_)) throw InputError("KdopPartial.Merge: the normal sets differ");
  if (type_ != other.type_)
    throw InputError("KdopPartial.Merge: one partial is of float32 points, the other of float64");
  if (!internal::SameBits(origin_, other.origin_)) throw InputError("KdopPartial.Merge: the origins differ");
  if (extremes_ != other.extremes_) throw InputError("KdopPartial.Merge: only one partial has extremes");
  if (wide_ != other.wide_) throw InputError("KdopPartial.Merge: only one partial was made wide");
  internal::MergeBounds(BoundsOf<internal::BoundsRef>(bounds_), BoundsOf<internal::ConstBoundsRef>(other.bounds_),
                        normals_.size());
  box_.Merge(other.box_);
  exact_box_.Merge(other.exact_box_);
}

bool KdopPartial::needs_wide() const { return !wide_ && !empty() && internal::NeedsWidePass(box_, type_); }

internal::KdopRaw PartialAccess::Raw(const KdopPartial& p) {
  internal::KdopRaw raw;
  raw.min = p.bounds_.min, raw.max = p.bounds_.max;
  raw.box = p.box_;
  // The wide pass projects on coordinates scaled by 2^-scale_exp, its origin too.
  raw.origin = Vec3(std::ldexp(p.origin_.x, -p.scale_exp_), std::ldexp(p.origin_.y, -p.scale_exp_),
                    std::ldexp(p.origin_.z, -p.scale_exp_));
  raw.in_double = p.wide_;
  raw.scale_exp = p.scale_exp_;
  raw.exact_box = p.exact_box_;
  return raw;
}

Kdop KdopPartial::Finish() const {
  if (normals_.size() == 0 || empty()) throw InputError("KdopPartial.Finish: no points were merged (points is empty)");
  if (needs_wide()) {
    throw InputError(
        "KdopPartial.Finish: coordinates come within 1/16 of the float maximum; make every "
        "chunk's partial again with wide=true");
  }
  return internal::FinishKdop(PartialAccess::Raw(*this), normals_, type_);
}

KdopExtremes KdopPartial::FinishExtremes() const {
  if (!extremes_) throw InputError("KdopPartial.FinishExtremes: the partial was made without extremes");
  KdopExtremes out;
  out.kdop = Finish();
  out.argmin = bounds_.argmin, out.argmax = bounds_.argmax;
  return out;
}

bool KdopPartial::operator==(const KdopPartial& o) const {
  return SameNormals(normals_, o.normals_) && type_ == o.type_ && internal::SameBits(origin_, o.origin_) &&
         extremes_ == o.extremes_ && wide_ == o.wide_ && bounds_.min == o.bounds_.min && bounds_.max == o.bounds_.max &&
         bounds_.argmin == o.bounds_.argmin && bounds_.argmax == o.bounds_.argmax &&
         bounds_.argmin_points == o.bounds_.argmin_points && bounds_.argmax_points == o.bounds_.argmax_points &&
         box_ == o.box_ && exact_box_ == o.exact_box_;
}

NormalSet PartialAccess::CustomFromUnit(std::vector<Vec3> unit) {
  NormalSet set;
  set.eval_ = unit;
  set.eval_length_.assign(unit.size(), 1.0);
  set.unit_ = std::move(unit);
  return set;
}

std::vector<uint8_t> KdopPartial::ToBytes() const {
  ByteWriter w(PartialKind::kKdop);
  w.U8(type_ == ScalarType::kFloat32 ? 4 : 8);
  w.U64(static_cast<uint64_t>(normals_.fixed_k()));
  w.Size(normals_.size());
  if (!normals_.is_fixed()) {
    for (const Vec3& u : normals_.unit()) w.Point(u);
  }
  w.Point(origin_);
  w.U8(extremes_), w.U8(wide_);
  for (size_t d = 0; d < bounds_.min.size(); ++d) w.F64(bounds_.min[d]), w.F64(bounds_.max[d]);
  if (extremes_) {
    for (size_t d = 0; d < bounds_.min.size(); ++d) {
      w.Size(bounds_.argmin[d]), w.Size(bounds_.argmax[d]);
      w.Point(bounds_.argmin_points[d]), w.Point(bounds_.argmax_points[d]);
    }
  }
  w.Box(box_), w.Box(exact_box_);
  return w.Finish();
}

KdopPartial KdopPartial::FromBytes(const void* data, size_t size) {
  ByteReader r(data, size, PartialKind::kKdop, "KdopPartial");
  KdopPartial out;
  const uint8_t width = r.U8();
  if (width != 4 && width != 8) r.Fail("the precision is neither float32 nor float64");
  out.type_ = width == 4 ? ScalarType::kFloat32 : ScalarType::kFloat64;
  const uint64_t k = r.U64();
  const size_t m = r.Count(16);  // at least min and max per direction follow
  if (k != 0) {
    // Compared in 64 bits: narrowed to int first, 2^32 + 26 would read as 26.
    const int* fixed = std::find_if(std::begin(kFixedSetKs), std::end(kFixedSetKs),
                                    [k](int f) { return static_cast<uint64_t>(f) == k; });
    if (fixed == std::end(kFixedSetKs) || NormalSet::FixedRef(*fixed).size() != m) {
      r.Fail("k = " + std::to_string(k) + " with " + std::to_string(m) + " directions is no fixed normal set");
    }
    out.normals_ = NormalSet::FixedRef(*fixed);
  } else {
    if (m == 0) r.Fail("the normal set is empty");
    std::vector<Vec3> unit(m);
    for (Vec3& u : unit) {
      u = r.Point();
      const double len2 = u.x * u.x + u.y * u.y + u.z * u.z;
      if (!(std::fabs(len2 - 1.0) <= 1e-12)) r.Fail("a custom normal is not a unit vector");
    }
    out.normals_ = PartialAccess::CustomFromUnit(std::move(unit));
  }
  out.origin_ = r.Point();
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(out.origin_[c])) r.Fail("the origin is not finite");
  }
  out.extremes_ = r.Bool();
  out.wide_ = r.Bool();
  out.scale_exp_ = out.wide_ && out.type_ == ScalarType::kFloat64 ? 8 : 0;
  out.bounds_.min.resize(m), out.bounds_.max.resize(m);
  for (size_t d = 0; d < m; ++d) out.bounds_.min[d] = r.F64(), out.bounds_.max[d] = r.F64();
  if (out.extremes_) {
    out.bounds_.argmin.resize(m), out.bounds_.argmax.resize(m), out.bounds_.argmin_points.resize(m),
        out.bounds_.argmax_points.resize(m);
    for (size_t d = 0; d < m; ++d) {
      out.bounds_.argmin[d] = r.U64(), out.bounds_.argmax[d] = r.U64();
      out.bounds_.argmin_points[d] = r.Point(), out.bounds_.argmax_points[d] = r.Point();
    }
  }
  out.box_ = r.Box();
  out.exact_box_ = r.Box();
  r.End();
  // The values a pass can produce: an empty partial, or finite bounds with min <= max.
  if (!out.empty()) {
    for (size_t d = 0; d < m; ++d) {
      if (!(out.bounds_.min[d] <= out.bounds_.max[d]) || std::isnan(out.bounds_.min[d]) ||
          std::isnan(out.bounds_.max[d])) {
        r.Fail("direction " + std::to_string(d) + " has min > max or NaN");
      }
    }
    for (const Aabb* box : {&out.box_, &out.exact_box_}) {
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(box->lo[c]) || !std::isfinite(box->hi[c]) || box->lo[c] > box->hi[c]) {
          r.Fail("a box is not finite with lo <= hi while the bounds are not empty");
        }
      }
    }
    for (const auto* side : {&out.bounds_.argmin_points, &out.bounds_.argmax_points}) {
      for (const Vec3& p : *side) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          r.Fail("an extremal point is not finite");
      }
    }
  } else {
    // An empty chunk's partial, exactly: merging it must change nothing.
    bool identity = out.box_ == Aabb() && out.exact_box_ == Aabb();
    for (size_t d = 0; d < m; ++d) {
      identity = identity && out.bounds_.min[d] == std::numeric_limits<double>::infinity() &&
                 out.bounds_.max[d] == -std::numeric_limits<double>::infinity();
      if (out.extremes_) {
        identity = identity && out.bounds_.argmin[d] == kNoPosition && out.bounds_.argmax[d] == kNoPosition &&
                   out.bounds_.argmin_points[d] == Vec3() && out.bounds_.argmax_points[d] == Vec3();
      }
    }
    if (!identity) r.Fail("an empty partial with bounds");
  }
  return out;
}

// ---- initial spheres ----

Sphere EposInitialSphere(const KdopPartial& extremes) {
  if (!extremes.has_extremes() || extremes.empty()) {
    throw InputError("EposInitialSphere: needs a non-empty KdopPartial made with extremes");
  }
  std::vector<std::pair<size_t, Vec3>> ids;
  for (size_t d = 0; d < extremes.argmin().size(); ++d) {
    ids.push_back({extremes.argmin()[d], extremes.argmin_points()[d]});
    ids.push_back({extremes.argmax()[d], extremes.argmax_points()[d]});
  }
  std::sort(ids.begin(), ids.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> xyz;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (i > 0 && ids[i].first == ids[i - 1].first) continue;
    xyz.insert(xyz.end(), {ids[i].second.x, ids[i].second.y, ids[i].second.z});
  }
  return internal::EposInitialFromPoints(PointsView::Interleaved(xyz.data(), xyz.size() / 3));
}

Sphere RitterInitialSphere(const KdopPartial& extremes6) {
  if (!extremes6.has_extremes() || extremes6.empty() || extremes6.normals().fixed_k() != 6) {
    throw InputError("RitterInitialSphere: needs a non-empty 6-DOP KdopPartial made with extremes");
  }
  std::vector<double> xyz;
  for (const auto* side : {&extremes6.argmin_points(), &extremes6.argmax_points()}) {
    for (const Vec3& p : *side) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  }
  return internal::RitterInitialFromPoints(PointsView::Interleaved(xyz.data(), 6));
}

}  // namespace bvkit
