#include "collide/reference_collide.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "bvkit/errors.h"
#include "collide/tri_tri.h"

namespace bvkit::internal {
namespace {

struct Box {
  Vec3 lo, hi;
};

Vec3 Vertex(const double* xyz, uint32_t i) {
  return {xyz[3 * size_t{i}], xyz[3 * size_t{i} + 1], xyz[3 * size_t{i} + 2]};
}

Box TriangleBox(const Vec3 t[3]) {
  Box b{t[0], t[0]};
  for (int i = 1; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::fmin(b.lo[k], t[i][k]);
      b.hi[k] = std::fmax(b.hi[k], t[i][k]);
    }
  }
  return b;
}

bool BoxesTouch(const Box& a, const Box& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
         b.lo.z <= a.hi.z;
}

struct Triangles {
  std::vector<Vec3> corners;  // 3 per triangle
  std::vector<Box> boxes;
};

Triangles Gather(const TriangleMeshView& m, const std::vector<double>& xyz) {
  Triangles out;
  out.corners.resize(3 * m.num_triangles);
  out.boxes.resize(m.num_triangles);
  for (size_t t = 0; t < m.num_triangles; ++t) {
    for (int k = 0; k < 3; ++k) out.corners[3 * t + k] = Vertex(xyz.data(), m.triangles[3 * t + k]);
    out.boxes[t] = TriangleBox(&out.corners[3 * t]);
  }
  return out;
}

}  // namespace

void ValidateTriangleMesh(const TriangleMeshView& mesh, const char* name) {
  const std::string prefix = std::string(name) + ": ";
  if (mesh.num_vertices > 0 && mesh.xyz == nullptr) throw InputError(prefix + "vertices is null");
  if (mesh.num_triangles > 0 && mesh.triangles == nullptr) throw InputError(prefix + "triangles is null");
  if (mesh.num_triangles > UINT32_MAX) throw InputError(prefix + "more than 2^32 - 1 triangles");
  for (size_t i = 0; i < 3 * mesh.num_vertices; ++i) {
    if (!std::isfinite(mesh.xyz[i])) {
      throw InputError(prefix + "vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
    }
  }
  for (size_t i = 0; i < 3 * mesh.num_triangles; ++i) {
    if (mesh.triangles[i] >= mesh.num_vertices) {
      throw InputError(prefix + "triangle " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(mesh.triangles[i]) + ", but there are " + std::to_string(mesh.num_vertices));
    }
  }
}

std::vector<TrianglePair> ReferenceCollide(const TriangleMeshView& a, const TriangleMeshView& b,
                                           const RigidMotion* b_to_a) {
  ValidateTriangleMesh(a, "a");
  ValidateTriangleMesh(b, "b");
  std::vector<double> a_xyz(a.xyz, a.xyz + 3 * a.num_vertices);
  std::vector<double> b_xyz(b.xyz, b.xyz + 3 * b.num_vertices);
  if (b_to_a != nullptr) {
    ApplyToPoints(*b_to_a, b_xyz.data(), b.num_vertices, b_xyz.data());
    const TriangleMeshView moved{b_xyz.data(), b.num_vertices, b.triangles, b.num_triangles};
    ValidateTriangleMesh(moved, "b under the transform");
  }
  const Triangles ta = Gather(a, a_xyz), tb = Gather(b, b_xyz);
  std::vector<TrianglePair> pairs;
  for (size_t i = 0; i < a.num_triangles; ++i) {
    for (size_t j = 0; j < b.num_triangles; ++j) {
      if (!BoxesTouch(ta.boxes[i], tb.boxes[j])) continue;
      if (TrianglesIntersect(&ta.corners[3 * i], &tb.corners[3 * j])) {
        pairs.push_back({static_cast<uint32_t>(i), static_cast<uint32_t>(j)});
      }
    }
  }
  return pairs;
}

}  // namespace bvkit::internal
