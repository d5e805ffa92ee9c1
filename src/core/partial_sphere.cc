// The sphere partials: the growth pass's candidates, the exact sphere's
// distance pass, and the core-set loop that the in-memory exact sphere and
// bvkit.dask share.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "base/sphere_growth.h"
#include "bvkit/errors.h"
#include "bvkit/partial.h"
#include "core/exact_sphere.h"
#include "core/partial_access.h"
#include "core/partial_bytes.h"
#include "core/passes.h"

namespace bvkit {
namespace {

using internal::ByteReader;
using internal::ByteWriter;
using internal::PartialKind;

bool SameSphere(const Sphere& a, const Sphere& b) {
  return internal::SameBits(a.center, b.center) && internal::SameBits({a.radius, 0, 0}, {b.radius, 0, 0});
}

void WriteSphere(ByteWriter& w, const Sphere& s) { w.Point(s.center), w.F64(s.radius); }

Sphere ReadSphere(ByteReader& r) {
  Sphere s;
  s.center = r.Point();
  s.radius = r.F64();
  if (!std::isfinite(s.center.x) || !std::isfinite(s.center.y) || !std::isfinite(s.center.z) || !(s.radius >= 0.0)) {
    r.Fail("the sphere has no finite center and radius >= 0");
  }
  return s;
}

/// Merges two position-sorted lists with their points; positions must not repeat.
void MergeByPosition(std::vector<size_t>& pos, std::vector<Vec3>& pts, const std::vector<size_t>& other_pos,
                     const std::vector<Vec3>& other_pts, const char* what) {
  std::vector<size_t> out_pos;
  std::vector<Vec3> out_pts;
  out_pos.reserve(pos.size() + other_pos.size()), out_pts.reserve(pos.size() + other_pos.size());
  size_t i = 0, j = 0;
  while (i < pos.size() || j < other_pos.size()) {
    const bool take_other = i == pos.size() || (j < other_pos.size() && other_pos[j] < pos[i]);
    if (!take_other && j < other_pos.size() && other_pos[j] == pos[i]) {
      throw InputError(std::string(what) + ".Merge: both partials hold position " + std::to_string(pos[i]) +
                       " (the same chunk merged twice?)");
    }
    out_pos.push_back(take_other ? other_pos[j] : pos[i]);
    out_pts.push_back(take_other ? other_pts[j++] : pts[i++]);
  }
  pos = std::move(out_pos), pts = std::move(out_pts);
}

void ReadPositioned(ByteReader& r, std::vector<size_t>& pos, std::vector<Vec3>& pts, bool strictly_increasing) {
  const size_t n = r.Count(32);
  pos.resize(n), pts.resize(n);
  for (size_t i = 0; i < n; ++i) {
    pos[i] = r.U64();
    pts[i] = r.Point();
    if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y) || !std::isfinite(pts[i].z))
      r.Fail("a point is not finite");
    if (strictly_increasing && i > 0 && pos[i] <= pos[i - 1]) r.Fail("positions are not increasing");
  }
}

}  // namespace

// ---- SphereGrowthPartial ----

SphereGrowthPartial SphereGrowthPartial::Of(const PointsView& chunk, const Sphere& initial, size_t first_position,
                                            const Options& options) {
  if (!(initial.radius >= 0.0) || !std::isfinite(initial.center.x + initial.center.y + initial.center.z)) {
    throw InputError("SphereGrowthPartial: the initial sphere must have a finite center and a radius >= 0");
  }
  SphereGrowthPartial out;
  out.initial_ = initial;
  if (chunk.size() == 0) return out;
  const internal::Exec exec = internal::PrepareChunk(chunk, first_position, options);
  const std::vector<size_t> local = internal::ChunkGrowthCandidates(chunk, initial.center, initial.radius, exec.target);
  // A NaN or infinite point never passes the inside test, so it is collected:
  // checking the candidates checks the chunk.
  for (size_t k : local) {
    const Vec3 p = internal::PointAt(chunk, k);
    if (!std::isfinite(p.x + p.y + p.z))
      internal::ValidateFinite(chunk, k, k + 1, chunk.indexed() ? 0 : first_position);
    out.positions_.push_back(first_position + k);
    out.points_.push_back(p);
  }
  return out;
}

void SphereGrowthPartial::Merge(const SphereGrowthPartial& other) {
  if (initial_.Empty()) {
    *this = other;
    return;
  }
  if (other.initial_.Empty()) return;
  if (!SameSphere(initial_, other.initial_)) throw InputError("SphereGrowthPartial.Merge: the initial spheres differ");
  MergeByPosition(positions_, points_, other.positions_, other.points_, "SphereGrowthPartial");
}

Sphere SphereGrowthPartial::Finish() const {
  if (initial_.Empty()) throw InputError("SphereGrowthPartial.Finish: no partial was made");
  Sphere s = initial_;
  if (points_.empty()) return s;  // nothing outside: no view over an empty buffer
  std::vector<double> xyz;
  xyz.reserve(3 * points_.size());
  for (const Vec3& p : points_) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  internal::GrowthPass(PointsView::Interleaved(xyz.data(), points_.size()), s.center, s.radius);
  return s;
}

bool SphereGrowthPartial::operator==(const SphereGrowthPartial& o) const {
  return SameSphere(initial_, o.initial_) && positions_ == o.positions_ && points_ == o.points_;
}

std::vector<uint8_t> SphereGrowthPartial::ToBytes() const {
  ByteWriter w(PartialKind::kSphereGrowth);
  WriteSphere(w, initial_);
  w.Size(positions_.size());
  for (size_t i = 0; i < positions_.size(); ++i) w.Size(positions_[i]), w.Point(points_[i]);
  return w.Finish();
}

SphereGrowthPartial SphereGrowthPartial::FromBytes(const void* data, size_t size) {
  ByteReader r(data, size, PartialKind::kSphereGrowth, "SphereGrowthPartial");
  SphereGrowthPartial out;
  out.initial_ = ReadSphere(r);
  ReadPositioned(r, out.positions_, out.points_, true);
  r.End();
  return out;
}

// ---- FarPointsPartial ----

FarPointsPartial PartialAccess::FromPass(const PointsView& points, size_t first_position, const Sphere& round_sphere,
                                         size_t keep, const kernels::FarPoints& far) {
  FarPointsPartial out;
  out.sphere_ = round_sphere;
  out.keep_ = keep;
  out.count_ = far.violator_count;
  out.upper_ = far.max_upper_distance;
  out.distances_ = far.violator_distances;
  for (size_t k : far.violators) {
    out.positions_.push_back(first_position + k);
    out.points_.push_back(internal::PointAt(points, k));
  }
  return out;
}

void FarPointsPartial::Merge(const FarPointsPartial& other) {
  if (keep_ == 0) {
    *this = other;
    return;
  }
  if (other.keep_ == 0) return;
  if (keep_ != other.keep_ || !SameSphere(sphere_, other.sphere_)) {
    throw InputError("FarPointsPartial.Merge: the partials are of different rounds");
  }
  count_ += other.count_;
  upper_ = std::max(upper_, other.upper_);
  // The farthest first, the lower position on ties: the order one pass keeps.
  std::vector<size_t> order(distances_.size() + other.distances_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto dist = [&](size_t i) {
    return i < distances_.size() ? distances_[i] : other.distances_[i - distances_.size()];
  };
  const auto pos = [&](size_t i) {
    return i < positions_.size() ? positions_[i] : other.positions_[i - positions_.size()];
  };
  const auto pt = [&](size_t i) { return i < points_.size() ? points_[i] : other.points_[i - points_.size()]; };
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return dist(a) > dist(b) || (dist(a) == dist(b) && pos(a) < pos(b)); });
  if (order.size() > keep_) order.resize(keep_);
  std::vector<double> d;
  std::vector<size_t> p;
  std::vector<Vec3> q;
  for (size_t i : order) d.push_back(dist(i)), p.push_back(pos(i)), q.push_back(pt(i));
  distances_ = std::move(d), positions_ = std::move(p), points_ = std::move(q);
}

bool FarPointsPartial::operator==(const FarPointsPartial& o) const {
  return SameSphere(sphere_, o.sphere_) && keep_ == o.keep_ && count_ == o.count_ && upper_ == o.upper_ &&
         distances_ == o.distances_ && positions_ == o.positions_ && points_ == o.points_;
}

std::vector<uint8_t> FarPointsPartial::ToBytes() const {
  ByteWriter w(PartialKind::kFarPoints);
  WriteSphere(w, sphere_);
  w.Size(keep_), w.Size(count_), w.F64(upper_);
  w.Size(positions_.size());
  for (size_t i = 0; i < positions_.size(); ++i) w.Size(positions_[i]), w.Point(points_[i]);
  for (double d : distances_) w.F64(d);
  return w.Finish();
}

FarPointsPartial FarPointsPartial::FromBytes(const void* data, size_t size) {
  ByteReader r(data, size, PartialKind::kFarPoints, "FarPointsPartial");
  FarPointsPartial out;
  out.sphere_ = ReadSphere(r);
  out.keep_ = r.U64();
  out.count_ = r.U64();
  out.upper_ = r.F64();
  if (out.keep_ == 0) r.Fail("keep is 0");
  if (!(out.upper_ >= 0.0)) r.Fail("the upper distance is not >= 0");
  ReadPositioned(r, out.positions_, out.points_, false);
  if (out.positions_.size() > out.keep_ || out.positions_.size() > out.count_) {
    r.Fail("more far points than kept or counted");
  }
  out.distances_.resize(out.positions_.size());
  for (size_t i = 0; i < out.distances_.size(); ++i) {
    out.distances_[i] = r.F64();
    if (!(out.distances_[i] >= 0.0)) r.Fail("a distance is not >= 0");
    if (i > 0 && !(out.distances_[i] < out.distances_[i - 1] ||
                   (out.distances_[i] == out.distances_[i - 1] && out.positions_[i] > out.positions_[i - 1]))) {
      r.Fail("the far points are not ordered farthest first");
    }
  }
  r.End();
  return out;
}

// ---- MinimumSphereSearch ----

MinimumSphereSearch PartialAccess::Search(const PointsView& points, std::vector<size_t> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  MinimumSphereSearch s(KdopPartial{});
  s.candidates_ = std::move(ids);
  for (size_t k : s.candidates_) s.candidate_points_.push_back(internal::PointAt(points, k));
  s.keep_ = internal::kCoreSetAddPerRound;
  s.Solve();
  return s;
}

MinimumSphereSearch::MinimumSphereSearch(const KdopPartial& extremes26, int rounds_before_doubling)
    : rounds_before_doubling_(rounds_before_doubling) {
  if (rounds_before_doubling < 1) throw InputError("MinimumSphereSearch: rounds_before_doubling must be >= 1");
  if (extremes26.normals().size() == 0) return;  // PartialAccess::Search fills it in
  if (!extremes26.has_extremes() || extremes26.empty() || extremes26.normals().fixed_k() != 26) {
    throw InputError("MinimumSphereSearch: needs a non-empty 26-DOP KdopPartial made with extremes");
  }
  if (extremes26.needs_wide()) {
    throw InputError(
        "MinimumSphereSearch: coordinates come within 1/16 of the float maximum; make the "
        "26-DOP partials with wide=true");
  }
  std::vector<std::pair<size_t, Vec3>> ids;
  for (size_t d = 0; d < extremes26.argmin().size(); ++d) {
    ids.push_back({extremes26.argmin()[d], extremes26.argmin_points()[d]});
    ids.push_back({extremes26.argmax()[d], extremes26.argmax_points()[d]});
  }
  std::sort(ids.begin(), ids.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < ids.size(); ++i) {
    if (i > 0 && ids[i].first == ids[i - 1].first) continue;
    candidates_.push_back(ids[i].first);
    candidate_points_.push_back(ids[i].second);
  }
  keep_ = internal::kCoreSetAddPerRound;
  Solve();
}

void MinimumSphereSearch::Solve() {
  const internal::CandidateSphere solved = internal::SolveCandidates(candidate_points_);
  round_.sphere = solved.sphere;
  round_.support = solved.support;
}

FarPointsPartial MinimumSphereSearch::ScanRound(const PointsView& chunk, const Sphere& s, size_t keep,
                                                size_t first_position, const Options& options) {
  // The radius may be infinite: points spread past the double maximum.
  if (keep == 0 || !(s.radius >= 0.0) || !std::isfinite(s.center.x + s.center.y + s.center.z)) {
    throw InputError("MinimumSphereSearch.ScanRound: needs keep >= 1 and a round sphere of finite center");
  }
  if (chunk.size() == 0) return PartialAccess::FromPass(chunk, first_position, s, keep, {});
  const internal::Exec exec = internal::PrepareChunk(chunk, first_position, options);
  const kernels::FarPoints far =
      internal::FarPointsPass(chunk, s.center, s.radius, internal::kCoreSetTolerance, keep, exec);
  return PartialAccess::FromPass(chunk, first_position, s, keep, far);
}

bool MinimumSphereSearch::Advance(const FarPointsPartial& all) {
  if (done_) throw InputError("MinimumSphereSearch.Advance: the search is done");
  if (all.keep() != keep_ || !SameSphere(all.round_sphere(), round_.sphere)) {
    throw InputError("MinimumSphereSearch.Advance: the scan is of another round");
  }
  if (all.violator_count() == 0) {
    final_radius_ = std::max(round_.sphere.radius, all.max_upper_distance());
    done_ = true;
    return true;
  }
  ++rounds_;
  // The in-memory loop's candidates: old and new, sorted, without repeats.
  std::vector<size_t> pos = all.positions();
  std::vector<Vec3> pts = all.points();
  std::vector<size_t> order(pos.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return pos[a] < pos[b]; });
  std::vector<size_t> new_pos;
  std::vector<Vec3> new_pts;
  for (size_t i : order) {
    if (std::binary_search(candidates_.begin(), candidates_.end(), pos[i])) continue;
    if (!new_pos.empty() && new_pos.back() == pos[i]) continue;
    new_pos.push_back(pos[i]), new_pts.push_back(pts[i]);
  }
  if (new_pos.empty()) throw InputError("MinimumSphereSearch.Advance: the scan added no new point");
  MergeByPosition(candidates_, candidate_points_, new_pos, new_pts, "MinimumSphereSearch");
  if (rounds_ >= rounds_before_doubling_) keep_ = keep_ > std::numeric_limits<size_t>::max() / 2 ? keep_ : 2 * keep_;
  Solve();
  return false;
}

MinimumSphere MinimumSphereSearch::Result() const {
  if (!done_) throw InputError("MinimumSphereSearch.Result: the search is not done");
  MinimumSphere out;
  out.sphere.center = round_.sphere.center;
  out.sphere.radius = final_radius_;
  for (size_t s : round_.support) out.support.push_back(candidates_[s]);
  return out;
}

}  // namespace bvkit
