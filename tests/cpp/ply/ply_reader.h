// The one PLY reader of the tests and the benchmarks (binary little-endian,
// as the shared meshes are stored): vertex positions exactly as stored, and
// the triangles of the face element when asked for.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bvkit::ply {

struct PlyMesh {
  bool stored_float32 = true;   ///< whether the file's x, y, z are float (else double)
  std::vector<double> xyz;      ///< packed x, y, z as stored (float values widen exactly)
  std::vector<uint32_t> faces;  ///< 3 corners per triangle (empty unless read_faces)
  size_t vertex_count() const { return xyz.size() / 3; }
};

/// Reads `path`: x, y, z (float or double, among any other scalar vertex
/// properties), and with `read_faces` the face element's index list (every
/// face must have 3 corners, indices of any integer type, in range).
/// Elements may come in any order; others are skipped. Throws
/// std::runtime_error naming the file on anything it cannot parse.
PlyMesh ReadPly(const std::string& path, bool read_faces = false);

}  // namespace bvkit::ply
