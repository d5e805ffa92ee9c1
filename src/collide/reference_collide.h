// The brute-force reference for mesh-mesh collision: every triangle pair
// whose boxes touch is decided by the exact test. The collision traversal's
// tests compare against it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "collide/rigid_motion.h"

namespace bvkit::internal {

/// A triangle mesh: packed xyz vertices and packed vertex-index triples.
struct TriangleMeshView {
  const double* xyz = nullptr;
  size_t num_vertices = 0;
  const uint32_t* triangles = nullptr;
  size_t num_triangles = 0;
};

/// A triangle of mesh a and one of mesh b, by index.
using TrianglePair = bvkit::TrianglePair;  // bvkit/collide.h

/// Throws InputError for a null buffer with a non-zero count, a vertex index
/// out of range or a non-finite coordinate; `name` prefixes the message.
void ValidateTriangleMesh(const TriangleMeshView& mesh, const char* name);

/// Every pair (i, j) of a's triangle i and b's triangle j that intersect
/// (TrianglesIntersect: exact, touching included), b's vertices first moved
/// by b_to_a (rounded to double, as the traversal does) when given. Sorted
/// by (i, j). Cost: all |a| |b| box tests (closed boxes, exact), and the
/// exact test for the pairs whose boxes touch.
std::vector<TrianglePair> ReferenceCollide(const TriangleMeshView& a, const TriangleMeshView& b,
                                           const RigidMotion* b_to_a = nullptr);

}  // namespace bvkit::internal
