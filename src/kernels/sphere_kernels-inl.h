// Per-target sphere passes; included once per target by sphere_kernels.cc.
// See sphere_kernels.h for the contract.
#if defined(BVKIT_SPHERE_KERNELS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_SPHERE_KERNELS_INL_H_
#undef BVKIT_SPHERE_KERNELS_INL_H_
#else
#define BVKIT_SPHERE_KERNELS_INL_H_
#endif

#include <cmath>
#include <limits>

#include "base/sphere_growth.h"
#include "hwy/highway.h"
#include "kernels/far_points.h"
#include "kernels/stream-inl.h"
#include "parallel/chunks.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// The vector test's state: center and squared threshold in precision T such
/// that a lane with d2 <= threshold is certainly inside by the reference's own
/// double test (d2 <= CertainlyInsideSquared(r)).
template <typename T>
struct InsideFilter {
  T cx, cy, cz, threshold;

  InsideFilter(const Vec3& c, double inside2) {
    if constexpr (std::is_same_v<T, double>) {
      // Same expression as the reference: the same decision, not a bound.
      cx = c.x, cy = c.y, cz = c.z, threshold = inside2;
    } else {
      cx = static_cast<float>(c.x), cy = static_cast<float>(c.y), cz = static_cast<float>(c.z);
      threshold = -1.0f;  // nothing passes: every lane takes the scalar path
      if (inside2 <= 0.0) return;
      // |p - c| <= |p - c_f| + |c - c_f|, and a float d2 is within (1 +- 8u_f)
      // of |p - c_f|^2. Shrinking r by 2^-40 keeps the reference's double
      // test (margin 2^-48) true for every point this filter clears.
      const Vec3 cf(cx, cy, cz);
      const double shift = internal::UpperDistance(c, cf);
      const double r_safe = std::sqrt(inside2) * (1.0 - 0x1p-40) - shift;
      if (r_safe <= 0.0) return;
      const double t = r_safe * r_safe * (1.0 - 16 * internal::kFloatUnitRoundoff);
      if (t < 0x1p-100 || t > 0x1p100) return;  // keep clear of float under/overflow
      float tf = static_cast<float>(t);
      if (static_cast<double>(tf) > t) tf = std::nextafter(tf, 0.0f);
      threshold = tf;
    }
  }
};

/// Squared distances of a vector of points to (cx, cy, cz), in the reference's
/// order: (dx*dx + dy*dy) + dz*dz.
template <class D>
HWY_INLINE hn::Vec<D> SquaredDistance(D d, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D> z, hn::Vec<D> cx, hn::Vec<D> cy,
                                      hn::Vec<D> cz) {
  (void)d;
  const auto dx = hn::Sub(x, cx), dy = hn::Sub(y, cy), dz = hn::Sub(z, cz);
  return hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
}

/// The recorded lane boxes of v in this target's type, or null when they
/// were not recorded for exactly this view on this target.
template <class D>
HWY_INLINE const hn::TFromD<D>* UsableLaneBoxes(D d, const PointsView& v, const internal::LaneBoxes* boxes) {
  using T = hn::TFromD<D>;
  if (boxes == nullptr || boxes->target != HWY_TARGET || boxes->lanes != hn::Lanes(d) || boxes->points != v.size() ||
      boxes->box_vectors == 0) {
    return nullptr;
  }
  const size_t box_points = boxes->lanes * boxes->box_vectors;
  if (boxes->values != 6 * boxes->lanes * ((v.size() + box_points - 1) / box_points)) return nullptr;
  if constexpr (sizeof(T) == 4) {
    return boxes->f.get();
  } else {
    return boxes->d.get();
  }
}

/// Whether the filter (cx, cy, cz, threshold) certainly clears every point of
/// a box block, from its six lane-box vectors b: per lane, the far corner's
/// per-axis reach max(|lo - c|, |hi - c|), squared and summed as
/// SquaredDistance does. Rounding is monotone, so for every point of the lane
/// |fl(p - c)| <= that reach on each axis and its own squared distance is at
/// most this one: the filter would clear each of the block's vectors.
template <class D>
HWY_INLINE bool LaneBoxesInside(D d, const hn::TFromD<D>* b, hn::Vec<D> cx, hn::Vec<D> cy, hn::Vec<D> cz,
                                hn::Vec<D> threshold) {
  const size_t N = hn::Lanes(d);
  const auto reach = [&](size_t a, hn::Vec<D> c) {
    return hn::Max(hn::Abs(hn::Sub(hn::LoadU(d, b + a * N), c)), hn::Abs(hn::Sub(hn::LoadU(d, b + (3 + a) * N), c)));
  };
  const hn::Vec<D> zero = hn::Zero(d);
  const auto d2 = SquaredDistance(d, reach(0, cx), reach(1, cy), reach(2, cz), zero, zero, zero);
  return hn::AllTrue(d, hn::Le(d2, threshold));
}

/// StreamPoints over v, except the box blocks whose lane boxes the sink's
/// filter (its cx, cy, cz, threshold, read before each block) clears:
/// exactly the sink.Add calls that do anything, in order. Each run of
/// blocks that may not be cleared streams in one call; vector indices are
/// those of the whole view.
template <class D, class Sink>
void StreamUnlessCleared(D d, const PointsView& v, const internal::LaneBoxes* boxes, Sink& sink) {
  using T = hn::TFromD<D>;
  const T* b = UsableLaneBoxes(d, v, boxes);
  if (b == nullptr) {
    StreamPoints(d, v, sink);
    return;
  }
  const size_t N = hn::Lanes(d), box_vectors = boxes->box_vectors, box_points = box_vectors * N;
  const size_t n = v.size(), count = (n + box_points - 1) / box_points;
  struct Shifted {
    Sink& sink;
    size_t offset;
    HWY_INLINE void Add(D d, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D> z, size_t vi) { sink.Add(d, x, y, z, vi + offset); }
  };
  const auto cleared = [&](size_t s) {
    return LaneBoxesInside(d, b + 6 * N * s, sink.cx, sink.cy, sink.cz, sink.threshold);
  };
  for (size_t s = 0; s < count;) {
    if (cleared(s)) {
      ++s;
      continue;
    }
    size_t e = s + 1;
    while (e < count && !cleared(e)) ++e;  // the sphere may grow meanwhile: block e is tested again
    Shifted shifted{sink, s * box_vectors};
    StreamPoints(d, internal::SubView(v, s * box_points, std::min(n, e * box_points)), shifted);
    s = e;
  }
}

template <class D>
struct GrowthSink {
  using T = hn::TFromD<D>;
  const PointsView& v;
  Vec3& c;
  double& r;
  size_t n;
  hn::Vec<D> cx, cy, cz, threshold;

  GrowthSink(D d, const PointsView& view, Vec3& center, double& radius)
      : v(view), c(center), r(radius), n(view.size()) {
    Refresh(d);
  }
  HWY_INLINE void Refresh(D d) {
    const InsideFilter<T> f(c, internal::CertainlyInsideSquared(r));
    cx = hn::Set(d, f.cx), cy = hn::Set(d, f.cy), cz = hn::Set(d, f.cz), threshold = hn::Set(d, f.threshold);
  }
  HWY_INLINE void Add(D d, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D> z, size_t vi) {
    const auto d2 = SquaredDistance(d, x, y, z, cx, cy, cz);
    if (HWY_LIKELY(hn::AllTrue(d, hn::Le(d2, threshold)))) return;
    Rescan(d, vi);
  }
  /// Some lane may need the sphere to grow: runs the reference's pass over
  /// vector vi's points, in order (the sphere changes between them). Out of
  /// line: inlined, its calls clobbered every vector register, so GCC kept
  /// the deinterleave's six permutation vectors on the stack and reloaded
  /// them for every vector the filter clears (most of them).
  HWY_NOINLINE void Rescan(D d, size_t vi) {
    const size_t N = hn::Lanes(d);
    const size_t end = std::min(n, (vi + 1) * N);
    double inside2 = internal::CertainlyInsideSquared(r);
    bool grew = false;
    for (size_t k = vi * N; k < end; ++k) {
      const Vec3 p = internal::PointAt(v, k);
      const Vec3 dp = p - c;
      if (dp.x * dp.x + dp.y * dp.y + dp.z * dp.z <= inside2) continue;
      if (internal::GrowToContain(c, r, p)) inside2 = internal::CertainlyInsideSquared(r), grew = true;
    }
    if (grew) Refresh(d);
  }
};

void GrowthPassImpl(const PointsView& v, const internal::LaneBoxes* boxes, Vec3* center, double* radius) {
  auto run = [&](auto tag) {
    const hn::ScalableTag<decltype(tag)> d;
    GrowthSink<decltype(d)> sink(d, v, *center, *radius);
    StreamUnlessCleared(d, v, boxes, sink);
  };
  if (v.type == ScalarType::kFloat32) return run(float{});
  return run(double{});
}

/// Streams the view through the vector filter of (center, inside2) and calls
/// visit(k, p) for every point of each vector the filter did not clear, in
/// order. The two filtered passes below differ only in `visit`.
template <class Visit>
void FilteredPass(const PointsView& v, const internal::LaneBoxes* boxes, const Vec3& center, double inside2,
                  Visit&& visit) {
  auto run = [&](auto tag) {
    using T = decltype(tag);
    const hn::ScalableTag<T> d;
    using D = decltype(d);
    const InsideFilter<T> f(center, inside2);
    struct Sink {
      const PointsView& v;
      Visit& visit;
      size_t n;
      hn::Vec<D> cx, cy, cz, threshold;
      HWY_INLINE void Add(D d, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D> z, size_t vi) {
        const auto d2 = SquaredDistance(d, x, y, z, cx, cy, cz);
        if (HWY_LIKELY(hn::AllTrue(d, hn::Le(d2, threshold)))) return;
        VisitVector(hn::Lanes(d), vi);
      }
      /// Out of line, as GrowthSink::Rescan.
      HWY_NOINLINE void VisitVector(size_t lanes, size_t vi) {
        const size_t end = std::min(n, (vi + 1) * lanes);
        for (size_t k = vi * lanes; k < end; ++k) visit(k, internal::PointAt(v, k));
      }
    } sink{v, visit, v.size(), hn::Set(d, f.cx), hn::Set(d, f.cy), hn::Set(d, f.cz), hn::Set(d, f.threshold)};
    StreamUnlessCleared(d, v, boxes, sink);
  };
  if (v.type == ScalarType::kFloat32) return run(float{});
  return run(double{});
}

void FindFarPointsImpl(const PointsView& v, const internal::LaneBoxes* boxes, const Vec3* center, double r,
                       double tolerance, size_t keep, FarPoints* out) {
  FarPointsCollector collect(*center, r, tolerance, keep);
  FilteredPass(v, boxes, *center, collect.inside_squared(), [&](size_t k, const Vec3& p) { collect.Visit(k, p); });
  *out = collect.Finish();
}

void CollectOutsideImpl(const PointsView& v, const internal::LaneBoxes* boxes, const Vec3* center, double threshold2,
                        std::vector<size_t>* out) {
  FilteredPass(v, boxes, *center, threshold2, [&](size_t k, const Vec3& p) {
    if (OutsideSquared(p, *center, threshold2)) out->push_back(k);
  });
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_SPHERE_KERNELS_INL_H_
