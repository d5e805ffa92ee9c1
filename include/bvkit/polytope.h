// The enclosing polytope of a k-DOP: vertices and triangles of the
// intersection of its slabs (the paper mentions it; here it is built).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "bvkit/kdop.h"

namespace bvkit {

struct Polytope {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
};

/// Intersects the 2m half-spaces of `kdop`. Cost O(m^4) (m directions), a few
/// milliseconds for the 98-DOP; meant for display and export, not inner loops.
/// Degenerate k-DOPs (flat or a point) give the vertices and no or degenerate faces.
Polytope KdopPolytope(const Kdop& kdop);

}  // namespace bvkit
