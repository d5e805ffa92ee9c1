// Dispatch for obb_kernels.h: compiles obb_kernels-inl.h once per target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/obb_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/obb_kernels-inl.h"

#if HWY_ONCE
#include "kernels/dispatch.h"
#include "kernels/obb_kernels.h"

namespace bvkit::kernels {
namespace {
int64_t Resolve(int64_t target) { return target == 0 ? int64_t{HWY_EMU128} : target; }
}  // namespace

HWY_EXPORT(ObbKdopBlocksImpl);
HWY_EXPORT(ObbAttainersImpl);
HWY_EXPORT(ObbAxesPassImpl);

void ObbKdopBlocks(const PointsView& v, int k, const Vec3& origin, int64_t target, internal::KdopRaw* raw,
                   ObbBlocks* blocks, bool* maybe_nonfinite) {
  BVKIT_DISPATCH(ObbKdopBlocksImpl, Resolve(target))(v, k, &origin, raw, blocks, maybe_nonfinite);
}

void ObbAttainers(const PointsView& v, int k, const internal::KdopRaw& raw, const ObbBlocks& blocks, int64_t target,
                  Vec3* best, char* found) {
  BVKIT_DISPATCH(ObbAttainersImpl, Resolve(target))(v, k, &raw, &blocks, best, found);
}

void ObbAxesPass(const PointsView& v, const Vec3* eval, size_t count, const Vec3& origin, const ObbBlocks& blocks,
                 int64_t target, double* lo, double* hi) {
  BVKIT_DISPATCH(ObbAxesPassImpl, Resolve(target))(v, eval, count, &origin, &blocks, lo, hi);
}

namespace {
template <typename T>
double Project(const Vec3& e, const Vec3& o, const Vec3& p) {
  const T qx = static_cast<T>(p.x) - static_cast<T>(o.x), qy = static_cast<T>(p.y) - static_cast<T>(o.y),
          qz = static_cast<T>(p.z) - static_cast<T>(o.z);
  return (static_cast<T>(e.x) * qx + static_cast<T>(e.y) * qy) + static_cast<T>(e.z) * qz;  // no contraction
}
}  // namespace

double ObbProject(ScalarType type, const Vec3& eval, const Vec3& origin, const Vec3& p) {
  return type == ScalarType::kFloat32 ? Project<float>(eval, origin, p) : Project<double>(eval, origin, p);
}

}  // namespace bvkit::kernels
#endif  // HWY_ONCE
