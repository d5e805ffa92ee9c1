#include "testing/point_sets.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace bvkit::testing {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

uint64_t Rng::Next() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double Rng::Uniform() { return static_cast<double>(Next() >> 11) * 0x1p-53; }

double Rng::Normal() {
  const double u1 = 1.0 - Uniform();  // in (0, 1]: log is finite
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

namespace {

void Push(std::vector<double>& xyz, double x, double y, double z) {
  xyz.push_back(x);
  xyz.push_back(y);
  xyz.push_back(z);
}

/// Reorders the points of `xyz` by a seeded Fisher-Yates shuffle.
void ShufflePoints(std::vector<double>& xyz, uint64_t seed) {
  Rng rng(seed);
  const size_t n = xyz.size() / 3;
  for (size_t i = n; i > 1; --i) {
    const size_t j = rng.Below(i);
    for (int c = 0; c < 3; ++c) std::swap(xyz[3 * (i - 1) + c], xyz[3 * j + c]);
  }
}

template <typename I>
std::vector<I> ShuffledSubset(size_t n, size_t m, uint64_t seed) {
  std::vector<I> idx(n);
  std::iota(idx.begin(), idx.end(), I{0});
  Rng rng(seed);
  for (size_t i = n; i > 1; --i) std::swap(idx[i - 1], idx[rng.Below(i)]);
  idx.resize(std::min(m, n));
  return idx;
}

/// A point uniform in the unit ball (rejection from the cube).
void BallPoint(Rng& rng, double* p) {
  for (;;) {
    for (int c = 0; c < 3; ++c) p[c] = rng.Uniform(-1.0, 1.0);
    if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 1.0) return;
  }
}

}  // namespace

PointSet AllEqual(size_t n) {
  PointSet s{"all_equal", {}};
  for (size_t i = 0; i < n; ++i) Push(s.xyz, 0.1, -0.2, 0.3);
  return s;
}

PointSet SinglePoint() { return {"single", {0.1, -0.2, 0.3}}; }

PointSet TwoPoints() { return {"two_points", {-0.5, 1.25, 3.0, 2.0, -1.0, 0.75}}; }

PointSet TwoDistinctRepeated(size_t n) {
  PointSet s{"two_repeated", {}};
  for (size_t i = 0; i < n; ++i) {
    if (i % 2 == 0) Push(s.xyz, 0.1, 0.7, -0.3);
    else Push(s.xyz, -0.9, 0.2, 0.4);
  }
  ShufflePoints(s.xyz, 11);
  return s;
}

PointSet CollinearExact(size_t n) {
  PointSet s{"collinear_exact", {}};
  Rng rng(12);
  // t * (1, -2, 3) with t a multiple of 1/64 in [-8, 8]: every product exact.
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(static_cast<int64_t>(rng.Below(1025)) - 512) / 64.0;
    Push(s.xyz, t, -2.0 * t, 3.0 * t);
  }
  return s;
}

PointSet CollinearRounded(size_t n) {
  PointSet s{"collinear_rounded", {}};
  Rng rng(13);
  const double a[3] = {0.3, -1.1, 0.7}, d[3] = {0.48, 0.6, -0.64};
  for (size_t i = 0; i < n; ++i) {
    const double t = rng.Uniform(-2.0, 2.0);
    Push(s.xyz, a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]);
  }
  return s;
}

PointSet CoplanarExact(size_t n) {
  PointSet s{"coplanar_exact", {}};
  Rng rng(14);
  for (size_t i = 0; i < n; ++i) Push(s.xyz, rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0.25);
  return s;
}

PointSet CoplanarTilted(size_t n) {
  PointSet s{"coplanar_tilted", {}};
  Rng rng(15);
  // The plane x + 2y - 3z = 1, solved for x.
  for (size_t i = 0; i < n; ++i) {
    const double y = rng.Uniform(-1, 1), z = rng.Uniform(-1, 1);
    Push(s.xyz, 1.0 - 2.0 * y + 3.0 * z, y, z);
  }
  return s;
}

PointSet CocircularExact() {
  PointSet s{"cocircular_exact", {}};
  const int pts[12][2] = {{5, 0},  {-5, 0},  {0, 5}, {0, -5}, {3, 4},  {3, -4},
                          {-3, 4}, {-3, -4}, {4, 3}, {4, -3}, {-4, 3}, {-4, -3}};
  for (const auto& p : pts) Push(s.xyz, p[0], p[1], 0.0);
  ShufflePoints(s.xyz, 16);
  return s;
}

PointSet CocircularRounded(size_t n) {
  PointSet s{"cocircular_rounded", {}};
  Rng rng(17);
  // Center (0.5, -0.25, 2), radius 1.5, in the plane spanned by two unit vectors.
  const double u[3] = {0.6, 0.8, 0.0}, v[3] = {0.0, 0.0, 1.0};
  for (size_t i = 0; i < n; ++i) {
    const double t = rng.Uniform(0.0, 2.0 * kPi), cs = 1.5 * std::cos(t), sn = 1.5 * std::sin(t);
    Push(s.xyz, 0.5 + cs * u[0] + sn * v[0], -0.25 + cs * u[1] + sn * v[1], 2.0 + cs * u[2] + sn * v[2]);
  }
  return s;
}

PointSet CosphericalExact(size_t n) {
  const int r = n > 30 ? 9 : 3;
  PointSet s{"cospherical_exact", {}};
  for (int x = -r; x <= r; ++x)
    for (int y = -r; y <= r; ++y)
      for (int z = -r; z <= r; ++z)
        if (x * x + y * y + z * z == r * r) Push(s.xyz, x, y, z);
  ShufflePoints(s.xyz, 18);
  return s;
}

PointSet CosphericalRounded(size_t n) {
  PointSet s{"cospherical_rounded", {}};
  Rng rng(19);
  for (size_t i = 0; i < n; ++i) {
    double p[3] = {rng.Normal(), rng.Normal(), rng.Normal()};
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    Push(s.xyz, p[0] / len, p[1] / len, p[2] / len);
  }
  return s;
}

PointSet Lattice(int m) {
  PointSet s{"lattice" + std::to_string(m), {}};
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y)
      for (int z = 0; z < m; ++z) Push(s.xyz, x, y, z);
  return s;
}

PointSet Offset1e6(size_t n) {
  PointSet s = UniformCube(n, 20);
  s.name = "offset_1e6";
  for (size_t i = 0; i < n; ++i) {
    s.xyz[3 * i] += 1e6;
    s.xyz[3 * i + 1] -= 1e6;
    s.xyz[3 * i + 2] += 1e6;
  }
  return s;
}

PointSet ScaledBall(size_t n, double scale, const std::string& name) {
  PointSet s = UniformBall(n, 21);
  s.name = name;
  for (double& v : s.xyz) v *= scale;
  return s;
}

PointSet UniformCube(size_t n, uint64_t seed) {
  PointSet s{"uniform_cube", {}};
  Rng rng(seed);
  for (size_t i = 0; i < n; ++i) Push(s.xyz, rng.Uniform(), rng.Uniform(), rng.Uniform());
  return s;
}

PointSet UniformBall(size_t n, uint64_t seed) {
  PointSet s{"uniform_ball", {}};
  Rng rng(seed);
  for (size_t i = 0; i < n; ++i) {
    double p[3];
    BallPoint(rng, p);
    Push(s.xyz, p[0], p[1], p[2]);
  }
  return s;
}

PointSet Gaussian(size_t n, uint64_t seed) {
  PointSet s{"gaussian", {}};
  Rng rng(seed);
  for (size_t i = 0; i < n; ++i) Push(s.xyz, rng.Normal(), 2.0 * rng.Normal(), 0.5 * rng.Normal());
  return s;
}

PointSet NearDuplicateClusters(size_t n) {
  PointSet s{"near_duplicates", {}};
  Rng rng(22);
  double centers[5][3];
  for (auto& c : centers)
    for (double& v : c) v = rng.Uniform(-1.0, 1.0);
  for (size_t i = 0; i < n; ++i) {
    const double* c = centers[rng.Below(5)];
    double p[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = c[k];
      const int steps = static_cast<int>(rng.Below(5)) - 2;  // -2..2 ulps
      const double toward = steps < 0 ? -2.0 : 2.0;
      for (int j = 0; j < std::abs(steps); ++j) p[k] = std::nextafter(p[k], toward);
    }
    Push(s.xyz, p[0], p[1], p[2]);
  }
  return s;
}

std::vector<PointSet> AdversarialSets(size_t n) {
  const int m = n >= 100 ? 8 : 3;  // 512 points in the standard suite, 27 in the small one
  return {AllEqual(n),
          SinglePoint(),
          TwoPoints(),
          TwoDistinctRepeated(n),
          CollinearExact(n),
          CollinearRounded(n),
          CoplanarExact(n),
          CoplanarTilted(n),
          CocircularExact(),
          CocircularRounded(n),
          CosphericalExact(n),
          CosphericalRounded(n),
          Lattice(m),
          Offset1e6(n),
          ScaledBall(n, 1e-30, "tiny_1e-30"),
          ScaledBall(n, 1e30, "huge_1e30"),
          NearDuplicateClusters(n)};
}

std::vector<PointSet> RandomSets(size_t n) {
  std::vector<PointSet> out;
  const size_t sizes[3] = {n, n + 1, n + 27};
  for (int i = 0; i < 3; ++i) {
    const uint64_t seed = 100 + 10 * i;
    for (PointSet s : {UniformCube(sizes[i], seed), UniformBall(sizes[i], seed + 1), Gaussian(sizes[i], seed + 2)}) {
      s.name += "_" + std::to_string(sizes[i]);
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<PointSet> StandardSets() {
  std::vector<PointSet> out = AdversarialSets(200);
  for (PointSet& s : RandomSets(1000)) out.push_back(std::move(s));
  return out;
}

std::vector<PointSet> SmallSets() {
  std::vector<PointSet> out;
  for (std::vector<PointSet> group : {AdversarialSets(20), RandomSets(20)}) {
    for (PointSet& s : group) {
      if (s.size() <= 30) out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<float> ToFloat32(const std::vector<double>& xyz) {
  std::vector<float> out(xyz.size());
  for (size_t i = 0; i < xyz.size(); ++i) out[i] = static_cast<float>(xyz[i]);
  return out;
}

std::vector<uint32_t> ShuffledSubsetU32(size_t n, size_t m, uint64_t seed) {
  return ShuffledSubset<uint32_t>(n, m, seed);
}
std::vector<int64_t> ShuffledSubsetI64(size_t n, size_t m, uint64_t seed) {
  return ShuffledSubset<int64_t>(n, m, seed);
}

// --- Layouts.

std::vector<Layout> AllLayouts() {
  return {Layout::kPacked32,    Layout::kPacked64,    Layout::kStride16F32, Layout::kStride24F32, Layout::kStride32F32,
          Layout::kStride48F32, Layout::kStride32F64, Layout::kStride48F64, Layout::kSoa32,       Layout::kSoa64,
          Layout::kUnaligned32, Layout::kUnaligned64, Layout::kReversed32,  Layout::kReversed64,  Layout::kIndexU32F32,
          Layout::kIndexI64F32, Layout::kIndexU32F64, Layout::kIndexI64F64};
}

std::vector<Layout> MeshLayouts() { return {Layout::kPacked32, Layout::kPacked64, Layout::kIndexU32F32}; }

const char* LayoutName(Layout layout) {
  switch (layout) {
    case Layout::kPacked32: return "packed32";
    case Layout::kPacked64: return "packed64";
    case Layout::kStride16F32: return "stride16_f32";
    case Layout::kStride24F32: return "stride24_f32";
    case Layout::kStride32F32: return "stride32_f32";
    case Layout::kStride48F32: return "stride48_f32";
    case Layout::kStride32F64: return "stride32_f64";
    case Layout::kStride48F64: return "stride48_f64";
    case Layout::kSoa32: return "soa32";
    case Layout::kSoa64: return "soa64";
    case Layout::kUnaligned32: return "unaligned32";
    case Layout::kUnaligned64: return "unaligned64";
    case Layout::kReversed32: return "reversed32";
    case Layout::kReversed64: return "reversed64";
    case Layout::kIndexU32F32: return "index_u32_f32";
    case Layout::kIndexI64F32: return "index_i64_f32";
    case Layout::kIndexU32F64: return "index_u32_f64";
    case Layout::kIndexI64F64: return "index_i64_f64";
  }
  return "?";
}

namespace {

bool IsFloat32(Layout l) {
  switch (l) {
    case Layout::kPacked32:
    case Layout::kStride16F32:
    case Layout::kStride24F32:
    case Layout::kStride32F32:
    case Layout::kStride48F32:
    case Layout::kSoa32:
    case Layout::kUnaligned32:
    case Layout::kReversed32:
    case Layout::kIndexU32F32:
    case Layout::kIndexI64F32: return true;
    default: return false;
  }
}

/// Record stride in bytes of the interleaved layouts (0 for SoA).
ptrdiff_t StrideOf(Layout l, size_t scalar) {
  switch (l) {
    case Layout::kStride16F32: return 16;
    case Layout::kStride24F32: return 24;
    case Layout::kStride32F32:
    case Layout::kStride32F64: return 32;
    case Layout::kStride48F32:
    case Layout::kStride48F64: return 48;
    case Layout::kSoa32:
    case Layout::kSoa64: return 0;
    case Layout::kReversed32:
    case Layout::kReversed64: return -3 * static_cast<ptrdiff_t>(scalar);
    default: return 3 * static_cast<ptrdiff_t>(scalar);
  }
}

/// Stores v at dst in the layout's precision (float32 rounds to nearest).
void Put(char* dst, double v, bool f32) {
  if (f32) {
    const float f = static_cast<float>(v);
    std::memcpy(dst, &f, 4);
  } else {
    std::memcpy(dst, &v, 8);
  }
}

double Widen(double v, bool f32) { return f32 ? static_cast<double>(static_cast<float>(v)) : v; }

}  // namespace

LaidOut LayOut(const std::vector<double>& xyz, const std::string& set_name, Layout layout) {
  LaidOut out;
  out.name_ = set_name + "/" + LayoutName(layout);
  const bool f32 = IsFloat32(layout);
  const size_t s = f32 ? 4 : 8;
  const size_t n = xyz.size() / 3;
  if (n == 0) throw std::invalid_argument("LayOut needs at least one point");
  const ScalarType type = f32 ? ScalarType::kFloat32 : ScalarType::kFloat64;
  auto make_view = [&](const char* x, ptrdiff_t stride, size_t count) {
    // PointsView's factories take typed pointers; build the same view by hand so
    // that one code path serves both precisions and any byte offset.
    PointsView v;
    v.base[0] = x, v.base[1] = x + s, v.base[2] = x + 2 * s;
    v.count = count, v.stride = stride, v.type = type;
    return v;
  };

  const bool indexed = layout == Layout::kIndexU32F32 || layout == Layout::kIndexI64F32 ||
                       layout == Layout::kIndexU32F64 || layout == Layout::kIndexI64F64;
  if (indexed) {
    // The set's points at shuffled slots among decoys far outside the set; the
    // index list visits the set's points in another shuffled order.
    double mag = 1.0;
    for (double v : xyz) mag = std::max(mag, std::fabs(v));
    const double decoy = 1e6 * mag;
    const size_t total = n + std::max<size_t>(1, n / 2);
    const std::vector<uint32_t> slot = ShuffledSubsetU32(total, total, 7001);
    const std::vector<uint32_t> order = ShuffledSubsetU32(n, n, 7002);
    out.storage_.assign(total * 3 * s / 8 + 1, 0.0);
    char* b = reinterpret_cast<char*>(out.storage_.data());
    Rng rng(7003);
    for (size_t j = n; j < total; ++j) {
      for (int c = 0; c < 3; ++c) Put(b + (slot[j] * 3 + c) * s, rng.Uniform() < 0.5 ? -decoy : decoy, f32);
    }
    for (size_t j = 0; j < n; ++j) {
      for (int c = 0; c < 3; ++c) Put(b + (slot[j] * 3 + c) * s, xyz[3 * j + c], f32);
    }
    out.view_ = make_view(b, static_cast<ptrdiff_t>(3 * s), total);
    for (size_t k = 0; k < n; ++k) {
      const size_t j = order[k];
      out.buffer_index_.push_back(slot[j]);
      for (int c = 0; c < 3; ++c) out.seen_.push_back(Widen(xyz[3 * j + c], f32));
    }
    if (layout == Layout::kIndexU32F32 || layout == Layout::kIndexU32F64) {
      for (size_t k = 0; k < n; ++k) out.idx32_.push_back(static_cast<uint32_t>(out.buffer_index_[k]));
      out.view_ = out.view_.WithIndices(out.idx32_.data(), n);
    } else {
      for (size_t k = 0; k < n; ++k) out.idx64_.push_back(static_cast<int64_t>(out.buffer_index_[k]));
      out.view_ = out.view_.WithIndices(out.idx64_.data(), n);
    }
    return out;
  }

  // Without an index list the view's k-th point is buffer point k (a negative
  // stride only changes where in memory it sits).
  for (size_t k = 0; k < n; ++k) {
    out.buffer_index_.push_back(k);
    for (int c = 0; c < 3; ++c) out.seen_.push_back(Widen(xyz[3 * k + c], f32));
  }

  if (layout == Layout::kSoa32 || layout == Layout::kSoa64) {
    // Three arrays with a NaN gap between them, in one allocation.
    const size_t gap = 2;
    const size_t per = n + gap;
    out.storage_.assign(3 * per * s / 8 + 1, 0.0);
    char* b = reinterpret_cast<char*>(out.storage_.data());
    for (size_t i = 0; i < 3 * per; ++i) Put(b + i * s, std::numeric_limits<double>::quiet_NaN(), f32);
    for (size_t k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) Put(b + (c * per + k) * s, xyz[3 * k + c], f32);
    out.view_.base[0] = b, out.view_.base[1] = b + per * s, out.view_.base[2] = b + 2 * per * s;
    out.view_.count = n, out.view_.stride = static_cast<ptrdiff_t>(s), out.view_.type = type;
    return out;
  }

  const ptrdiff_t stride = StrideOf(layout, s);
  const size_t record = static_cast<size_t>(stride < 0 ? -stride : stride);
  const size_t offset = (layout == Layout::kUnaligned32 || layout == Layout::kUnaligned64) ? 4 : 0;
  const size_t bytes = offset + n * record;
  out.storage_.assign(bytes / 8 + 2, 0.0);
  char* b = reinterpret_cast<char*>(out.storage_.data()) + offset;
  // Junk after each position: NaN, so that reading it cannot go unnoticed.
  for (size_t i = 0; i < n * record / s; ++i) Put(b + i * s, std::numeric_limits<double>::quiet_NaN(), f32);
  for (size_t k = 0; k < n; ++k) {
    char* rec = b + (stride < 0 ? n - 1 - k : k) * record;
    for (int c = 0; c < 3; ++c) Put(rec + c * s, xyz[3 * k + c], f32);
  }
  // A negative stride starts at the last record and walks back.
  const char* first = stride < 0 ? b + (n - 1) * record : b;
  out.view_ = make_view(first, stride, n);
  return out;
}

std::array<double, 9> RandomRotation(Rng& rng) {
  double q[4], n = 0;
  for (double& v : q) v = rng.Normal(), n += v * v;
  n = std::sqrt(n);
  for (double& v : q) v /= n;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

}  // namespace bvkit::testing
