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

#include "core/sphere_growth.h"
#include "hwy/highway.h"
#include "kernels/far_points.h"
#include "kernels/stream-inl.h"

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
HWY_INLINE hn::Vec<D> SquaredDistance(D d, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D> z, hn::Vec<D> cx,
                                      hn::Vec<D> cy, hn::Vec<D> cz) {
  (void)d;
  const auto dx = hn::Sub(x, cx), dy = hn::Sub(y, cy), dz = hn::Sub(z, cz);
  return hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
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
    // Some lane may need the sphere to grow: run the reference's pass over
    // this vector's points, in order (the sphere changes between them).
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

void GrowthPassImpl(const PointsView& v, Vec3* center, double* radius) {
  auto run = [&](auto tag) {
    const hn::ScalableTag<decltype(tag)> d;
    GrowthSink<decltype(d)> sink(d, v, *center, *radius);
    StreamPoints(d, v, sink);
  };
  if (v.type == ScalarType::kFloat32) return run(float{});
  return run(double{});
}

/// Streams the view through the vector filter of (center, inside2) and calls
/// visit(k, p) for every point of each vector the filter did not clear, in
/// order. The two filtered passes below differ only in `visit`.
template <class Visit>
void FilteredPass(const PointsView& v, const Vec3& center, double inside2, Visit&& visit) {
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
        const size_t N = hn::Lanes(d);
        const size_t end = std::min(n, (vi + 1) * N);
        for (size_t k = vi * N; k < end; ++k) visit(k, internal::PointAt(v, k));
      }
    } sink{v, visit, v.size(), hn::Set(d, f.cx), hn::Set(d, f.cy), hn::Set(d, f.cz), hn::Set(d, f.threshold)};
    StreamPoints(d, v, sink);
  };
  if (v.type == ScalarType::kFloat32) return run(float{});
  return run(double{});
}

void FindFarPointsImpl(const PointsView& v, const Vec3* center, double r, double tolerance, size_t keep,
                       FarPoints* out) {
  FarPointsCollector collect(*center, r, tolerance, keep);
  FilteredPass(v, *center, collect.inside_squared(), [&](size_t k, const Vec3& p) { collect.Visit(k, p); });
  *out = collect.Finish();
}

void CollectOutsideImpl(const PointsView& v, const Vec3* center, double threshold2, std::vector<size_t>* out) {
  FilteredPass(v, *center, threshold2, [&](size_t k, const Vec3& p) {
    if (OutsideSquared(p, *center, threshold2)) out->push_back(k);
  });
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_SPHERE_KERNELS_INL_H_
