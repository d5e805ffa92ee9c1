// The small OBB nodes' fit (bvh_obb_fit.h): moments, their frame, and the
// box of a node's corners along the best of three frames.
#include "bvh/bvh_obb_fit.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/obb_internal.h"
#include "core/obb_rounding.h"

namespace bvkit::bvh_internal {
namespace {

using Frame = std::array<Vec3, 3>;

/// The axis rule of include/bvkit/obb.h, as obb_finish.cc applies it:
/// decreasing extent (stable), the first two axes with their largest
/// component positive, the third signed for a right-handed frame.
void AxisRule(Obb& obb) {
  auto negate = [&](int i) {
    obb.axes[i] = obb.axes[i] * -1.0;  // exact, and Dot(-a, p) = -Dot(a, p) exactly
    const double lo = obb.lo[i];
    obb.lo[i] = -obb.hi[i] + 0.0, obb.hi[i] = -lo + 0.0;
  };
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int a, int b) { return obb.hi[a] - obb.lo[a] > obb.hi[b] - obb.lo[b]; });
  const Obb in = obb;
  for (int i = 0; i < 3; ++i) obb.axes[i] = in.axes[order[i]], obb.lo[i] = in.lo[order[i]], obb.hi[i] = in.hi[order[i]];
  for (int i = 0; i < 2; ++i) {
    const Vec3& a = obb.axes[i];
    int c = 0;
    for (int j = 1; j < 3; ++j) {
      if (std::fabs(a[j]) > std::fabs(a[c])) c = j;
    }
    if (a[c] < 0) negate(i);
  }
  if (Dot(Cross(obb.axes[0], obb.axes[1]), obb.axes[2]) < 0) negate(2);
}

/// One double step toward -inf / +inf (x finite), by the bits.
inline double StepDown(double x) {
  if (x == 0.0) return -0x1p-1074;
  uint64_t b;
  std::memcpy(&b, &x, 8);
  b += (b >> 63) ? 1 : -1;
  std::memcpy(&x, &b, 8);
  return x;
}
inline double StepUp(double x) { return -StepDown(-x); }

/// A unit vector orthogonal to the unit u.
Vec3 Perpendicular(const Vec3& u) {
  const Vec3 e = std::fabs(u.x) <= std::fabs(u.y) && std::fabs(u.x) <= std::fabs(u.z) ? Vec3(1, 0, 0)
                 : std::fabs(u.y) <= std::fabs(u.z)                                   ? Vec3(0, 1, 0)
                                                                                      : Vec3(0, 0, 1);
  const Vec3 p = Cross(u, e);
  return p * (1.0 / Length(p));
}

/// The unit eigenvector of the symmetric a for its eigenvalue w: the longest
/// cross product of two rows of a - w I (the rows span the plane orthogonal
/// to it); false when a - w I is about zero.
bool EigenVector(const double a[3][3], double w, Vec3& out) {
  const Vec3 r0(a[0][0] - w, a[0][1], a[0][2]), r1(a[1][0], a[1][1] - w, a[1][2]), r2(a[2][0], a[2][1], a[2][2] - w);
  const Vec3 c[3] = {Cross(r0, r1), Cross(r0, r2), Cross(r1, r2)};
  int best = 0;
  double len[3];
  for (int i = 0; i < 3; ++i) len[i] = Dot(c[i], c[i]);
  for (int i = 1; i < 3; ++i) best = len[i] > len[best] ? i : best;
  if (!(len[best] > 0.0) || !std::isfinite(len[best])) return false;
  out = c[best] * (1.0 / std::sqrt(len[best]));
  return true;
}

/// The principal frame of the symmetric a (largest eigenvalue first): the
/// eigenvalues in closed form (Smith 1961, "Eigenvalues of a symmetric 3 x 3
/// matrix"), the eigenvectors of the two eigenvalues of the larger gap by
/// cross products of rows, the middle one their cross product. Five times
/// cheaper than Jacobi sweeps; a frame needs no more accuracy (the slabs are
/// measured on the points afterwards, and the frame is re-orthogonalised).
bool SymmetricFrame(const double a[3][3], Frame& out) {
  const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
  const double d0 = a[0][0] - q, d1 = a[1][1] - q, d2 = a[2][2] - q;
  const double p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
  if (!(p2 > 0.0) || !std::isfinite(p2)) return false;  // a multiple of I (or no spread)
  const double p = std::sqrt(p2 / 6.0);
  const double inv = 1.0 / p;
  const double b00 = d0 * inv, b11 = d1 * inv, b22 = d2 * inv;
  const double b01 = a[0][1] * inv, b02 = a[0][2] * inv, b12 = a[1][2] * inv;
  const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
  const double r = std::fmax(-1.0, std::fmin(1.0, 0.5 * det));
  const double phi = std::acos(r) / 3.0;
  const double w0 = q + 2.0 * p * std::cos(phi);
  const double w2 = q + 2.0 * p * std::cos(phi + 2.0943951023931954923);  // 2 pi / 3
  const double w1 = 3.0 * q - w0 - w2;
  Vec3 u0, u2;
  const bool first_largest = w0 - w1 >= w1 - w2;  // the better separated eigenvalue first
  if (first_largest) {
    if (!EigenVector(a, w0, u0)) return false;
    Vec3 v;
    v = EigenVector(a, w2, v) ? v - u0 * Dot(v, u0) : Vec3(0, 0, 0);
    const double l = Length(v);
    u2 = l > 0.5 ? v * (1.0 / l) : Perpendicular(u0);
  } else {
    if (!EigenVector(a, w2, u2)) return false;
    Vec3 v;
    v = EigenVector(a, w0, v) ? v - u2 * Dot(v, u2) : Vec3(0, 0, 0);
    const double l = Length(v);
    u0 = l > 0.5 ? v * (1.0 / l) : Perpendicular(u2);
  }
  const Vec3 u1 = Cross(u2, u0);
  out = {u0, u1, Cross(u0, u1)};
  return true;
}

typedef double V2 __attribute__((vector_size(16)));
inline V2 Min(V2 a, V2 b) { return b < a ? b : a; }
inline V2 Max(V2 a, V2 b) { return a < b ? b : a; }
inline V2 Splat(double x) { return V2{x, x}; }
inline double MinOf(V2 v) { return std::min(v[0], v[1]); }
inline double MaxOf(V2 v) { return std::max(v[0], v[1]); }

/// x rounded up by a relative 2^-50 and an absolute 2^-1070: covers a few
/// round-to-nearest operations before it (each errs by at most 2^-53 of its
/// result) and the rounding of this step itself; x >= 0.
inline double PadUp(double x) { return x * (1.0 + 0x1p-50) + 0x1p-1070; }

/// Fills center and half_extents from axes, lo and hi, as obb_finish.cc's
/// FrameFormFromSlabs proves (|t_i| <= r_i + 3 eps R / (1 - 3 eps)), with
/// a priori error bounds in place of its operation-by-operation directed
/// rounding (which cost about a microsecond a node): a dot product of
/// computed a and c errs by at most gamma_3 sum |a_k c_k| < 2^-51 of that sum
/// (Higham, Theorem 3.1), and the axes have norm 1 to rounding. A frame of
/// coordinate axes (the exact box) keeps the directed rounding, which pads
/// nothing there, so its half-extents stay those of the exact box.
void FrameForm(Obb& obb) {
  const auto& a = obb.axes;
  double mid[3];
  for (int i = 0; i < 3; ++i) mid[i] = 0.5 * obb.lo[i] + 0.5 * obb.hi[i];
  obb.center = a[0] * mid[0] + a[1] * mid[1] + a[2] * mid[2];  // any point will do
  const Vec3& c = obb.center;
  bool axis_frame = true;
  for (int i = 0; i < 3; ++i) {
    int ones = 0, zeros = 0;
    for (int k = 0; k < 3; ++k) ones += std::fabs(a[i][k]) == 1.0, zeros += a[i][k] == 0.0;
    axis_frame = axis_frame && ones == 1 && zeros == 2;
  }
  if (axis_frame) {  // exact dot products and eps = 0: as FrameFormFromSlabs
    for (int i = 0; i < 3; ++i) {
      const double d = Dot(a[i], c);
      obb.half_extents[i] = std::fmax(internal::SubUp(obb.hi[i], d), internal::SubUp(d, obb.lo[i]));
    }
    return;
  }
  double r[3], big = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double d = Dot(a[i], c);
    const double err = (std::fabs(a[i].x * c.x) + std::fabs(a[i].y * c.y) + std::fabs(a[i].z * c.z)) * 0x1p-50;
    // The exact r_i <= max(hi - d, d - lo) + err; both differences round once.
    r[i] = PadUp(std::fmax(obb.hi[i] - d, d - obb.lo[i]) + err);
    big = std::fmax(big, r[i]);
  }
  double eps = 0.0;  // bounds |Dot(a_i, a_j) - delta_ij| (sum |a_ik a_jk| <= 1 + 2^-50)
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const double g = Dot(a[i], a[j]);
      eps = std::fmax(eps, std::fabs(i == j ? g - 1.0 : g));
    }
  }
  eps = PadUp(eps + 0x1p-50);
  // 1 / (1 - 3 eps) <= 1 + 4 eps for eps <= 1/12; beyond that the axes are no frame.
  const double pad = eps > 1.0 / 12 || !(eps == eps) ? INFINITY : PadUp(PadUp(3.0 * eps * big) * (1.0 + 4.0 * eps));
  for (int i = 0; i < 3; ++i) obb.half_extents[i] = PadUp(r[i] + pad);
}

}  // namespace

double ObbMomentScale(const Aabb& box, const Vec3& origin) {
  double reach = 0.0;
  for (int c = 0; c < 3; ++c) {
    reach = std::fmax(reach, std::fmax(std::fabs(box.lo[c] - origin[c]), std::fabs(box.hi[c] - origin[c])));
  }
  if (!(reach > 0.0) || !std::isfinite(reach)) return 1.0;
  int e;
  std::frexp(reach, &e);
  return std::ldexp(1.0, -std::max(e, -1000));
}

ObbMoments PointMoments(const double* x, const double* y, const double* z, size_t count, const Vec3& origin,
                        double scale) {
  ObbMoments m;
  for (size_t k = 0; k < count; ++k) {
    const double q0 = (x[k] - origin.x) * scale, q1 = (y[k] - origin.y) * scale, q2 = (z[k] - origin.z) * scale;
    m.s[0] += q0, m.s[1] += q1, m.s[2] += q2;
    m.ss[0] += q0 * q0, m.ss[1] += q0 * q1, m.ss[2] += q0 * q2;
    m.ss[3] += q1 * q1, m.ss[4] += q1 * q2, m.ss[5] += q2 * q2;
  }
  m.n = double(count);
  return m;
}

Frame MomentFrame(const ObbMoments& m) {
  const Frame identity{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  if (!(m.n > 0.0)) return identity;
  const double inv = 1.0 / m.n;
  const double mean[3] = {m.s[0] * inv, m.s[1] * inv, m.s[2] * inv};
  double a[3][3];
  const int at[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[i][j] = m.ss[at[i][j]] * inv - mean[i] * mean[j];
  }
  Frame f;
  return SymmetricFrame(a, f) ? f : identity;
}

Obb FitSmallObb(const double* x, const double* y, const double* z, size_t count, const Frame& own,
                const Frame* parent) {
  // One pass: the slabs along own's and parent's axes, the coordinate box and
  // the largest coordinate magnitude, two corners a step (the GCC/Clang
  // vector extension: SSE2 on x86; min and max do not round, so the lanes
  // change nothing).
  const Frame& other = parent != nullptr ? *parent : own;
  constexpr double inf = INFINITY;
  V2 lo[9], hi[9];
  for (int d = 0; d < 9; ++d) lo[d] = Splat(inf), hi[d] = Splat(-inf);
  V2 reach = Splat(0.0);
  double a[6][3];
  for (int d = 0; d < 6; ++d) {
    const Vec3& n = d < 3 ? own[d] : other[d - 3];
    a[d][0] = n.x, a[d][1] = n.y, a[d][2] = n.z;
  }
  const auto step = [&](V2 px, V2 py, V2 pz) {
    for (int d = 0; d < 6; ++d) {
      const V2 t = (Splat(a[d][0]) * px + Splat(a[d][1]) * py) + Splat(a[d][2]) * pz;
      lo[d] = Min(lo[d], t), hi[d] = Max(hi[d], t);
    }
    lo[6] = Min(lo[6], px), hi[6] = Max(hi[6], px);
    lo[7] = Min(lo[7], py), hi[7] = Max(hi[7], py);
    lo[8] = Min(lo[8], pz), hi[8] = Max(hi[8], pz);
  };
  size_t k = 0;
  for (; k + 2 <= count; k += 2) step(V2{x[k], x[k + 1]}, V2{y[k], y[k + 1]}, V2{z[k], z[k + 1]});
  if (k < count) step(Splat(x[k]), Splat(y[k]), Splat(z[k]));
  for (int c = 6; c < 9; ++c) reach = Max(reach, Max(-lo[c], hi[c]));  // max |coordinate|
  const double r = MaxOf(reach);
  const int frames = parent != nullptr ? 2 : 1;
  Obb best;
  double best_volume = 0.0;
  for (int f = 0; f < frames; ++f) {
    Obb o;
    double volume = 1.0;
    for (int i = 0; i < 3; ++i) {
      const int d = 3 * f + i;
      const Vec3& n = f == 0 ? own[i] : other[i];
      o.axes[i] = n;
      // Dot's fl(fl(fl(ax x) + fl(ay y)) + fl(az z)) errs by at most gamma_3
      // |a|_1 r (Higham, Theorem 3.1); 2^-49 |a|_1 r covers that and the
      // bound's own rounding, 2^-1070 underflow; one step outward covers the
      // rounding of the subtraction and addition.
      const double err = (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z)) * r * 0x1p-49 + 0x1p-1070;
      o.lo[i] = StepDown(MinOf(lo[d]) - err) + 0.0, o.hi[i] = StepUp(MaxOf(hi[d]) + err) + 0.0;
      volume *= o.hi[i] - o.lo[i];
    }
    if (f == 0 || volume < best_volume) best = o, best_volume = volume;
  }
  // The coordinate axes last: their slabs are exact (no rounding to bound).
  Obb box;
  double volume = 1.0;
  for (int i = 0; i < 3; ++i) {
    box.lo[i] = MinOf(lo[6 + i]) + 0.0, box.hi[i] = MaxOf(hi[6 + i]) + 0.0;
    volume *= box.hi[i] - box.lo[i];
  }
  if (volume < best_volume) best = box;
  AxisRule(best);
  FrameForm(best);
  return best;
}

}  // namespace bvkit::bvh_internal
