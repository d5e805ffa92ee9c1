// Vec3: the double-precision 3-vector every bounding volume is stored in.
//
// Volumes are stored in double whatever the input precision, so that float32
// extremes convert exactly and the outward rounding of the containment
// guarantee costs far less than one float ulp.
#pragma once

#include <cmath>
#include <cstddef>

namespace bvkit {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  constexpr double operator[](size_t i) const { return i == 0 ? x : (i == 1 ? y : z); }
  double& operator[](size_t i) { return i == 0 ? x : (i == 1 ? y : z); }

  constexpr Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  constexpr bool operator==(const Vec3& o) const { return x == o.x && y == o.y && z == o.z; }
  constexpr bool operator!=(const Vec3& o) const { return !(*this == o); }
};

/// Dot product, evaluated left to right (x, then y, then z).
constexpr double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr double LengthSquared(const Vec3& a) { return Dot(a, a); }
inline double Length(const Vec3& a) { return std::sqrt(LengthSquared(a)); }
constexpr Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

}  // namespace bvkit
