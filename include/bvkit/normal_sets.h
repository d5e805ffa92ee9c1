// Normal sets for k-DOPs: constexpr tables with components in {0, +-1, +-2}.
//
// Integer normals keep projections cheap (x - z is one subtraction) and, in
// float, exact or nearly so. Order: axes, corners, edges, then EPOS-98's
// 36 directions: (0,1,2)-type, (1,1,2)-type, (1,2,2)-type, one of each +- pair.
// Tests check the tables (count, distinctness, no antipodal pairs).
#pragma once

#include <cstddef>
#include <cstdint>

namespace bvkit {

struct IntNormal {
  int8_t x, y, z;
};

// One line a family of directions, as the comments name them.
// clang-format off
inline constexpr IntNormal kNormals98[49] = {
    // axes (6-DOP)
    {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
    // corners (14-DOP adds these)
    {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1},
    // edges (18-DOP: axes + edges; 26-DOP: axes + corners + edges)
    {1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1},
    // (0,1,2)-type: 12
    {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {2, 0, 1}, {1, 2, 0}, {2, 1, 0},
    {0, 1, -2}, {0, 2, -1}, {1, 0, -2}, {2, 0, -1}, {1, -2, 0}, {2, -1, 0},
    // (1,1,2)-type: 12
    {1, 1, 2}, {2, 1, 1}, {1, 2, 1}, {1, -1, 2}, {1, 1, -2}, {1, -1, -2},
    {2, -1, 1}, {2, 1, -1}, {2, -1, -1}, {1, -2, 1}, {1, 2, -1}, {1, -2, -1},
    // (1,2,2)-type: 12
    {2, 2, 1}, {1, 2, 2}, {2, 1, 2}, {2, -2, 1}, {2, 2, -1}, {2, -2, -1},
    {1, -2, 2}, {1, 2, -2}, {1, -2, -2}, {2, -1, 2}, {2, 1, -2}, {2, -1, -2},
};
// clang-format on

/// A fixed set: where its directions start in kNormals98 (axes first, always).
struct FixedNormalSet {
  int k;  ///< number of planes (2 per direction)
  const IntNormal* table;
  size_t count;  ///< directions (k / 2)
};

inline constexpr IntNormal kNormals18[9] = {{1, 0, 0}, {0, 1, 0},  {0, 0, 1}, {1, 1, 0}, {1, -1, 0},
                                            {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};

/// The k of every fixed set (those FixedSetForK knows), smallest first.
inline constexpr int kFixedSetKs[] = {6, 14, 18, 26, 98};

/// The fixed sets by k: 6, 14, 18, 26, 98. Returns nullptr-table for others.
constexpr FixedNormalSet FixedSetForK(int k) {
  switch (k) {
    case 6: return {6, kNormals98, 3};
    case 14: return {14, kNormals98, 7};
    case 18: return {18, kNormals18, 9};
    case 26: return {26, kNormals98, 13};
    case 98: return {98, kNormals98, 49};
    default: return {k, nullptr, 0};
  }
}

}  // namespace bvkit
