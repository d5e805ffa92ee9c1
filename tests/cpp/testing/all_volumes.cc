#include "testing/all_volumes.h"

#include <cstring>
#include <sstream>

namespace bvkit::testing {
namespace {

// Bit equality (== would call -0 and +0 equal and NaN unequal to itself).
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }
bool Same(const Vec3& a, const Vec3& b) { return Same(a.x, b.x) && Same(a.y, b.y) && Same(a.z, b.z); }
bool Same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!Same(a[i], b[i])) return false;
  }
  return true;
}
bool Same(const Kdop& a, const Kdop& b) { return Same(a.lo, b.lo) && Same(a.hi, b.hi) && a.normals == b.normals; }
bool Same(const Sphere& a, const Sphere& b) { return Same(a.center, b.center) && Same(a.radius, b.radius); }

}  // namespace

NormalSet TestCustomNormals() {
  const Vec3 dirs[] = {{1, 2, 3}, {0.3, -1, 0}, {0, 0, -5}, {1e-3, 1, 1}, {-2, 1, 0.5}};
  return NormalSet::Custom(dirs, 5);
}

AllVolumes ComputeAll(const PointsView& view, const Options& options) {
  AllVolumes all;
  all.aabb = ComputeAabb(view, options);
  std::vector<NormalSet> sets;
  for (int k : {6, 14, 18, 26, 98}) sets.push_back(NormalSet::Fixed(k));
  sets.push_back(TestCustomNormals());
  for (const NormalSet& set : sets) {
    all.kdops.push_back(ComputeKdopExtremes(view, set, options));
    all.plain_kdops.push_back(ComputeKdop(view, set, options));
  }
  for (SphereMethod m : {SphereMethod::kRitter, SphereMethod::kEpos6, SphereMethod::kEpos14, SphereMethod::kEpos26,
                         SphereMethod::kEpos98}) {
    all.spheres.push_back(ComputeSphere(view, m, options));
  }
  all.exact = ComputeMinimumSphere(view, options);
  return all;
}

std::string Difference(const AllVolumes& a, const AllVolumes& b) {
  std::ostringstream out;
  out.precision(17);
  if (!Same(a.aabb.lo, b.aabb.lo) || !Same(a.aabb.hi, b.aabb.hi)) out << "aabb differs; ";
  for (size_t i = 0; i < a.kdops.size(); ++i) {
    const KdopExtremes &x = a.kdops[i], &y = b.kdops[i];
    if (!Same(x.kdop, y.kdop)) out << "kdop set " << i << " (with extremes) differs; ";
    if (x.argmin != y.argmin || x.argmax != y.argmax) out << "kdop set " << i << " extremal indices differ; ";
    if (!Same(a.plain_kdops[i], b.plain_kdops[i])) out << "kdop set " << i << " differs; ";
    if (!Same(a.plain_kdops[i], x.kdop)) out << "kdop set " << i << " differs with/without extremes; ";
  }
  const char* names[] = {"ritter", "epos6", "epos14", "epos26", "epos98"};
  for (size_t i = 0; i < a.spheres.size(); ++i) {
    if (!Same(a.spheres[i], b.spheres[i])) {
      out << names[i] << " differs (r " << a.spheres[i].radius << " vs " << b.spheres[i].radius << "); ";
    }
  }
  if (!Same(a.exact.sphere, b.exact.sphere)) {
    out << "exact differs (r " << a.exact.sphere.radius << " vs " << b.exact.sphere.radius << "); ";
  }
  if (a.exact.support != b.exact.support) out << "exact support differs; ";
  return out.str();
}

}  // namespace bvkit::testing
