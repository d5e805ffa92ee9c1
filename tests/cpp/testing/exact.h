// Exact containment predicates: the oracle for bvkit's guarantee that every
// returned volume contains every input point as real numbers.
//
// Each predicate decides the real-number inequality for the stored doubles
// (float coordinates convert to double exactly first). A double-precision
// filter with a proven error bound settles the clear cases; everything within
// that bound of the boundary is decided with GMP rationals (mpq_set_d is exact
// for every finite double), so the answer is exact either way.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/aabb.h"
#include "bvkit/kdop.h"
#include "bvkit/obb.h"
#include "bvkit/sphere.h"

namespace bvkit::testing {

/// lo <= p <= hi in every coordinate (comparisons of doubles are exact).
bool ExactlyInAabb(const Aabb& box, double x, double y, double z);
/// lo[i] <= normals[i] . p <= hi[i] for every slab, the dot product taken
/// exactly with the stored double normals. NaN bounds contain nothing.
bool ExactlyInKdop(const Kdop& kdop, double x, double y, double z);
/// sum (p - c)^2 <= r^2 exactly. An empty sphere (r < 0) contains nothing; an
/// infinite radius (finite center) contains every finite point.
bool ExactlyInSphere(const Sphere& sphere, double x, double y, double z);

/// The same decisions without the double filter (rationals only): slow, for
/// checking the filter itself.
bool ExactlyInKdopRational(const Kdop& kdop, double x, double y, double z);
bool ExactlyInSphereRational(const Sphere& sphere, double x, double y, double z);

inline constexpr size_t kAllInside = static_cast<size_t>(-1);

/// Index of the first point of packed xyz that is not exactly contained, or kAllInside.
size_t FirstOutside(const Aabb& box, const std::vector<double>& xyz);
size_t FirstOutside(const Kdop& kdop, const std::vector<double>& xyz);
size_t FirstOutside(const Sphere& sphere, const std::vector<double>& xyz);

/// Success when every point is exactly contained; otherwise a message naming
/// the first point outside, its coordinates and the bound it violates.
::testing::AssertionResult AllExactlyInside(const Aabb& box, const std::vector<double>& xyz);
::testing::AssertionResult AllExactlyInside(const Kdop& kdop, const std::vector<double>& xyz);
::testing::AssertionResult AllExactlyInside(const Sphere& sphere, const std::vector<double>& xyz);

/// The frame form, exactly: t solves G t = A (p - c) (Cramer's rule in
/// rationals, G = A A^T from the stored axes) and |t_i| <= h_i.
::testing::AssertionResult FrameContainsExactly(const Obb& obb, const std::vector<double>& xyz);

/// %.17g formatting of a point, for messages.
std::string FormatPoint(double x, double y, double z);

}  // namespace bvkit::testing
