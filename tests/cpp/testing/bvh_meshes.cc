#include "testing/bvh_meshes.h"

#include <cmath>
#include <map>
#include <mutex>
#include <random>

#include "ply/ply_reader.h"
#include "testing/meshes.h"

namespace bvkit::testing {

TriangleMesh Icosphere(int levels, double perturb, uint32_t seed) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<double> v = {-1, t,  0,  1, t, 0,  -1, -t, 0,  1, -t, 0, 0,  -1, t,  0,  1, t,
                           0,  -1, -t, 0, 1, -t, t,  0,  -1, t, 0,  1, -t, 0,  -1, -t, 0, 1};
  std::vector<uint32_t> f = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                             4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                             6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const uint32_t i = static_cast<uint32_t>(v.size() / 3);
      for (int c = 0; c < 3; ++c) v.push_back(0.5 * (v[3 * a + c] + v[3 * b + c]));
      mid[key] = i;
      return i;
    };
    std::vector<uint32_t> next;
    next.reserve(4 * f.size());
    for (size_t j = 0; j < f.size(); j += 3) {
      const uint32_t a = f[j], b = f[j + 1], c = f[j + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f.swap(next);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1.0 - perturb, 1.0 + perturb);
  for (size_t i = 0; i < v.size(); i += 3) {
    const double r = std::sqrt(v[i] * v[i] + v[i + 1] * v[i + 1] + v[i + 2] * v[i + 2]);
    const double s = u(rng) / r;
    for (int c = 0; c < 3; ++c) v[i + c] *= s;
  }
  return {std::move(v), std::move(f)};
}

namespace {

TriangleMesh ReadTriangles(const std::string& name) {
  ply::PlyMesh file = ply::ReadPly(MeshPath(name), /*read_faces=*/true);
  TriangleMesh mesh;
  mesh.float32 = file.stored_float32;
  mesh.xyz32.assign(file.xyz.begin(), file.xyz.end());  // rounded to nearest float
  mesh.xyz = std::move(file.xyz);
  mesh.faces = std::move(file.faces);
  return mesh;
}

}  // namespace

const TriangleMesh& LoadTriangleMesh(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, TriangleMesh> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, ReadTriangles(name)).first;
  return it->second;
}

}  // namespace bvkit::testing
