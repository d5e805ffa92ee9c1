// Triangle meshes for the BVH tests: generated icospheres and the faces of
// the shared PLY meshes (ply/ply_reader.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bvkit::testing {

struct TriangleMesh {
  std::vector<double> xyz;      ///< packed vertices
  std::vector<uint32_t> faces;  ///< 3 corners per triangle
  bool float32 = false;         ///< the file stores float (xyz32 then holds the same values)
  std::vector<float> xyz32;
  size_t vertex_count() const { return xyz.size() / 3; }
  size_t face_count() const { return faces.size() / 3; }
};

/// The icosahedron subdivided `levels` times (20 * 4^levels triangles) on the
/// unit sphere, each vertex moved radially by a random factor in
/// [1 - perturb, 1 + perturb] (seeded, reproducible).
TriangleMesh Icosphere(int levels, double perturb, uint32_t seed);

/// The shared mesh's vertices (as stored) and faces (the triangles of its
/// face element; every face must have 3 corners). Read once, cached.
const TriangleMesh& LoadTriangleMesh(const std::string& name);

}  // namespace bvkit::testing
