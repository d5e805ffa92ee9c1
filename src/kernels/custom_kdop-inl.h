// Per-target k-DOP pass of any normal set (not one of the fixed tables):
// coefficients and bounds in memory, the reference's floating-point
// projection.
#if defined(BVKIT_CUSTOM_KDOP_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BVKIT_CUSTOM_KDOP_INL_H_
#undef BVKIT_CUSTOM_KDOP_INL_H_
#else
#define BVKIT_CUSTOM_KDOP_INL_H_
#endif

#include <algorithm>
#include <limits>
#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/kdop.h"
#include "hwy/aligned_allocator.h"
#include "hwy/highway.h"
#include "kernels/extremes_resolve-inl.h"
#include "kernels/extremes_track-inl.h"
#include "kernels/nonfinite_probe-inl.h"
#include "kernels/stream-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bvkit {
namespace kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Any normal set: coefficients and bounds live in memory; the three axes
/// are always tracked first (they give the box the error bound needs).
template <class D>
void CustomKdop(D d, const PointsView& v, const NormalSet& normals, bool extremes, internal::KdopRaw& raw,
                bool* maybe_nonfinite) {
  using T = hn::TFromD<D>;
  using V = hn::Vec<D>;
  const size_t N = hn::Lanes(d);
  const size_t m = normals.size() + 3;
  std::vector<Vec3> eval = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  eval.insert(eval.end(), normals.eval().begin(), normals.eval().end());
  std::vector<char> axis(m);
  std::vector<T> a(m), b(m), c(m);
  for (size_t i = 0; i < m; ++i) {
    a[i] = static_cast<T>(eval[i].x), b[i] = static_cast<T>(eval[i].y), c[i] = static_cast<T>(eval[i].z);
    axis[i] = internal::IsAxis(eval[i]);
  }
  const T x0 = static_cast<T>(raw.origin.x), y0 = static_cast<T>(raw.origin.y), z0 = static_cast<T>(raw.origin.z);
  ExtremeTrack<T> track(extremes ? m : 0, N, BlockShift(v.size()));
  auto mn_mem = hwy::AllocateAligned<T>(m * N), mx_mem = hwy::AllocateAligned<T>(m * N);
  auto reset = [&] {
    std::fill(mn_mem.get(), mn_mem.get() + m * N, std::numeric_limits<T>::infinity());
    std::fill(mx_mem.get(), mx_mem.get() + m * N, -std::numeric_limits<T>::infinity());
  };
  reset();
  struct Sink {
    D d;
    const std::vector<T>&a, &b, &c;
    const std::vector<char>& axis;
    T* mn;
    T* mx;
    V ox, oy, oz, probe;
    size_t m, N;
    bool extremes;
    ExtremeTrack<T>* track;
    decltype(reset)& reset_fn;
    HWY_INLINE void Add(D, V x, V y, V z, size_t vi) {
      const V qx = hn::Sub(x, ox), qy = hn::Sub(y, oy), qz = hn::Sub(z, oz);
      probe = AddNonFiniteProbe(d, probe, hn::Add(hn::Add(x, y), z));
      for (size_t i = 0; i < m; ++i) {
        const V px = axis[i] ? x : qx, py = axis[i] ? y : qy, pz = axis[i] ? z : qz;
        const V p = hn::Add(hn::Add(hn::Mul(hn::Set(d, a[i]), px), hn::Mul(hn::Set(d, b[i]), py)),
                            hn::Mul(hn::Set(d, c[i]), pz));
        hn::Store(hn::Min(hn::Load(d, mn + i * N), p), d, mn + i * N);
        hn::Store(hn::Max(hn::Load(d, mx + i * N), p), d, mx + i * N);
      }
      if (extremes && track->EndsBlock(vi)) Flush(track->BlockOf(vi));
    }
    void Flush(size_t block) {
      for (size_t i = 0; i < m; ++i) track->Merge(d, i, hn::Load(d, mn + i * N), hn::Load(d, mx + i * N), block);
      reset_fn();
    }
  } sink{
      d,           a, b, c,        axis,   mn_mem.get(), mx_mem.get(), hn::Set(d, x0), hn::Set(d, y0), hn::Set(d, z0),
      hn::Zero(d), m, N, extremes, &track, reset};
  const size_t vectors = StreamPoints(d, v, sink);
  *maybe_nonfinite = !hn::AllTrue(d, hn::Eq(sink.probe, hn::Zero(d)));
  std::vector<double> all_min(m), all_max(m);
  if (extremes) {
    if (vectors % track.BlockVectors() != 0) sink.Flush(track.BlockOf(vectors));
    internal::KdopRaw box_part;
    box_part.origin = raw.origin;
    box_part.min.resize(m);
    box_part.max.resize(m);
    ResolveExtremes<T>(v, eval, axis, track, N, box_part);
    for (int k = 0; k < 3; ++k) raw.box.lo[k] = box_part.min[k], raw.box.hi[k] = box_part.max[k];
    raw.min.assign(box_part.min.begin() + 3, box_part.min.end());
    raw.max.assign(box_part.max.begin() + 3, box_part.max.end());
    raw.argmin.assign(box_part.argmin.begin() + 3, box_part.argmin.end());
    raw.argmax.assign(box_part.argmax.begin() + 3, box_part.argmax.end());
    return;
  }
  for (size_t i = 0; i < m; ++i) {
    all_min[i] = hn::GetLane(hn::MinOfLanes(d, hn::Load(d, mn_mem.get() + i * N)));
    all_max[i] = hn::GetLane(hn::MaxOfLanes(d, hn::Load(d, mx_mem.get() + i * N)));
  }
  for (int k = 0; k < 3; ++k) raw.box.lo[k] = all_min[k], raw.box.hi[k] = all_max[k];
  raw.min.assign(all_min.begin() + 3, all_min.end());
  raw.max.assign(all_max.begin() + 3, all_max.end());
}

}  // namespace HWY_NAMESPACE
}  // namespace kernels
}  // namespace bvkit
HWY_AFTER_NAMESPACE();

#endif  // BVKIT_CUSTOM_KDOP_INL_H_
