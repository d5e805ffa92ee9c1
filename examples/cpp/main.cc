// bvkit in a few lines: an AABB, a 26-DOP and an EPOS-26 sphere of a point set.
#include <algorithm>
#include <cstdio>

#include "bvkit/bvkit.h"

int main() {
  // The corners of the box [-1, 2] x [0, 3] x [-0.5, 0.5], then points inside it.
  const double xyz[][3] = {{-1, 0, -0.5}, {2, 0, -0.5}, {-1, 3, -0.5}, {2, 3, -0.5}, {-1, 0, 0.5},     {2, 0, 0.5},
                           {-1, 3, 0.5},  {2, 3, 0.5},  {0.5, 1.5, 0}, {0, 1, 0.25}, {1.5, 2.5, -0.25}};
  const size_t n = sizeof(xyz) / sizeof(xyz[0]);
  const bvkit::PointsView points = bvkit::PointsView::Interleaved(&xyz[0][0], n);

  const bvkit::Aabb box = bvkit::ComputeAabb(points);
  const bvkit::Kdop kdop = bvkit::ComputeKdop(points, bvkit::NormalSet::Fixed(26));
  const bvkit::Sphere sphere = bvkit::ComputeSphere(points, bvkit::SphereMethod::kEpos26);

  std::printf("aabb    lo (%g, %g, %g)  hi (%g, %g, %g)\n", box.lo.x, box.lo.y, box.lo.z, box.hi.x, box.hi.y, box.hi.z);
  for (size_t i = 0; i < kdop.normals.size(); ++i) {
    const bvkit::Vec3& d = kdop.normals[i];
    std::printf("%d-dop  (%+.3f, %+.3f, %+.3f)  [%g, %g]\n", kdop.k(), d.x, d.y, d.z, kdop.lo[i], kdop.hi[i]);
  }
  std::printf("sphere  center (%g, %g, %g)  radius %g\n", sphere.center.x, sphere.center.y, sphere.center.z,
              sphere.radius);

  // The AABB is exact: it must equal the coordinate-wise min and max.
  bvkit::Vec3 lo(xyz[0][0], xyz[0][1], xyz[0][2]), hi = lo;
  for (size_t i = 1; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], xyz[i][c]);
      hi[c] = std::max(hi[c], xyz[i][c]);
    }
  }
  if (!(box.lo == lo && box.hi == hi) || kdop.k() != 26 || !(sphere.radius > 0.0)) {
    std::fprintf(stderr, "bvkit_example: unexpected result\n");
    return 1;
  }
  return 0;
}
