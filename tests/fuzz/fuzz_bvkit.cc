// libFuzzer target over bvkit's C++ API: bytes -> points (values, precision,
// layout, stride, index list), an algorithm with its parameters, a target, a
// thread count, and batch offsets.
//
// For every input the fuzzer predicts, independently of the library, whether
// the call must fail (no points, a non-finite coordinate among the points the
// view sees, an index out of range, bad offsets, a bad custom normal) and
// aborts if the library disagrees. When the call succeeds it aborts unless
//   * every seen point is contained exactly (GMP-backed predicates of
//     tests/cpp/testing/exact.h: a rigorous long-double filter, then
//     rationals for everything near the boundary; no tolerance),
//   * the result equals, bit for bit, the scalar reference on one thread,
//   * extremal / support indices are buffer rows of seen points, and batch
//     rows equal the single-object calls bit for bit.
// Any other exception, sanitizer report or hang is a finding too.
//
// Input format (bytes; missing bytes read as 0): an 8-byte header
//   h0: bit 0 float64, bits 1-3 layout, bit 4 misaligned (float64), bits 5-6 value mode
//   h1: layout parameter (stride, index count)
//   h2: operation, h3: its parameter (k, method, custom normal)
//   h4: target, h5: threads, h6: batch objects, h7: corruption flags
// then the coordinate payload, read according to the value mode.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "bvkit/bvkit.h"
#include "testing/exact.h"

namespace {

using namespace bvkit;

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "bvkit fuzz violation: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

struct Reader {
  const uint8_t* data;
  size_t size, pos = 0;
  uint8_t Byte() { return pos < size ? data[pos++] : 0; }
  void Bytes(void* out, size_t n) {
    auto* o = static_cast<uint8_t*>(out);
    for (size_t i = 0; i < n; ++i) o[i] = Byte();
  }
  size_t Left() const { return size - pos; }
};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(const Vec3& a, const Vec3& b) { return SameBits(a.x, b.x) && SameBits(a.y, b.y) && SameBits(a.z, b.z); }
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i], b[i])) return false;
  }
  return true;
}

enum Layout { kPacked, kStrided, kSoa, kReversed, kStrideZero, kOverlap, kIndexU32, kIndexI64 };
enum Op {
  kAabb,
  kKdopFixed,
  kKdopCustom,
  kKdopExtremes,
  kSphere,
  kMinSphere,
  kBatchAabb,
  kBatchKdop,
  kBatchSphere,
  kOpCount
};

/// One generated case: the buffer, the view into it, and what the view sees.
struct Case {
  std::vector<uint64_t> storage;  // 8-byte aligned backing
  std::vector<uint32_t> idx32;
  std::vector<int64_t> idx64;
  PointsView view;
  std::vector<double> seen;       // the seen points, x y z, exactly
  std::vector<size_t> seen_rows;  // their buffer rows
  bool bad_index = false;
  bool non_finite = false;
  size_t first_bad_row = 0;
};

/// A scalar from the payload, in one of four value modes that reach the
/// interesting regions far more often than raw bits do.
double NextValue(Reader& r, bool f64, int mode) {
  switch (mode) {
    case 0: {  // raw bits: NaN, inf, subnormals, huge, everything
      if (f64) {
        double v;
        r.Bytes(&v, 8);
        return v;
      }
      float v;
      r.Bytes(&v, 4);
      return v;
    }
    case 1:  // small integers: lattices full of exact ties and duplicates
      return static_cast<double>(static_cast<int8_t>(r.Byte()) / 16);
    case 2: {  // far from the origin, clustered within a few ulps
      const int16_t d = static_cast<int16_t>(r.Byte() | (r.Byte() << 8));
      const double v = 1e7 + d / 64.0;
      return f64 ? v : static_cast<double>(static_cast<float>(v));
    }
    default: {  // mixed scales: 1e-30 .. 1e30 and near the maximum
      const uint8_t e = r.Byte(), m = r.Byte();
      static const double kScales[] = {1e-30, 1e30, 1.0, 1e-38, 3e38, 1e-300, 1e300, 0x1p-1074};
      double v = (static_cast<int8_t>(m) / 128.0) * kScales[e & 7];
      if (e & 8) v = f64 ? std::numeric_limits<double>::max() : std::numeric_limits<float>::max();
      if (e & 16) v = -v;
      return f64 ? v : static_cast<double>(static_cast<float>(v));
    }
  }
}

void Put(char* at, double v, bool f64) {
  if (f64) {
    std::memcpy(at, &v, 8);
  } else {
    const float f = static_cast<float>(v);
    std::memcpy(at, &f, 4);
  }
}

double Get(const char* at, bool f64) {
  if (f64) {
    double v;
    std::memcpy(&v, at, 8);
    return v;
  }
  float f;
  std::memcpy(&f, at, 4);
  return f;
}

Case MakeCase(Reader& r, uint8_t h0, uint8_t h1, uint8_t h7) {
  Case c;
  const bool f64 = h0 & 1;
  const int layout = (h0 >> 1) & 7;
  const bool misaligned = f64 && (h0 & 16);
  const int mode = (h0 >> 5) & 3;
  const size_t s = f64 ? 8 : 4;
  const size_t bytes_per_value = mode == 0 ? s : mode == 1 ? 1 : 2;
  size_t n = r.Left() / (3 * bytes_per_value);
  if (layout == kStrideZero || layout == kOverlap) n = std::min<size_t>(n, 64);
  std::vector<double> values(3 * n);
  for (double& v : values) v = NextValue(r, f64, mode);

  // Buffer rows: `count` points addressed as base[c] + i * stride.
  size_t count = n;
  ptrdiff_t stride = static_cast<ptrdiff_t>(3 * s);
  size_t record = 3 * s;
  if (layout == kStrided) stride = static_cast<ptrdiff_t>((3 + h1 % 6) * s), record = static_cast<size_t>(stride);
  if (layout == kStrideZero) count = n == 0 ? 0 : 1 + (static_cast<size_t>(h1) << 6);  // one point, many times
  if (layout == kOverlap) stride = static_cast<ptrdiff_t>((1 + h1 % 2) * s);           // records overlap
  const size_t offset = misaligned ? 4 : 0;
  const size_t total = offset + (layout == kSoa ? 3 * n * s : n * record) + 3 * s;
  c.storage.assign(total / 8 + 2, 0);
  char* buf = reinterpret_cast<char*>(c.storage.data()) + offset;

  const char* base[3];
  if (layout == kSoa) {
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) Put(buf + (k * n + i) * s, values[3 * i + k], f64);
    }
    for (int k = 0; k < 3; ++k) base[k] = buf + k * n * s;
    stride = static_cast<ptrdiff_t>(s);
  } else if (layout == kOverlap) {
    // Consecutive values, each point starting `stride` bytes after the last.
    for (size_t i = 0; i < 3 * n; ++i) Put(buf + i * s, values[i], f64);
    const size_t step = static_cast<size_t>(stride) / s;
    count = n == 0 ? 0 : (3 * n - 3) / step + 1;
    for (int k = 0; k < 3; ++k) base[k] = buf + k * s;
  } else {
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) Put(buf + i * record + k * s, values[3 * i + k], f64);
    }
    for (int k = 0; k < 3; ++k) base[k] = buf + k * s;
    if (layout == kStrideZero) stride = 0;
    if (layout == kReversed && n > 0) {  // numpy's p[::-1]
      for (int k = 0; k < 3; ++k) base[k] = buf + (n - 1) * record + k * s;
      stride = -static_cast<ptrdiff_t>(record);
    }
  }
  PointsView v;
  for (int k = 0; k < 3; ++k) v.base[k] = base[k];
  v.count = count, v.stride = stride, v.type = f64 ? ScalarType::kFloat64 : ScalarType::kFloat32;

  // Index lists: a pseudo-random walk over the rows, short or long (long ones
  // cross the parallel threshold with few payload bytes); h7 bit 0 puts one
  // index out of range (negative for int64).
  std::vector<size_t> rows;
  if ((layout == kIndexU32 || layout == kIndexI64) && count > 0) {
    const size_t m = (h1 & 128) ? 600 + (h1 & 127) * 97 : 1 + (h1 & 127);
    uint64_t state = h1 * 0x9E3779B97F4A7C15ull + count;
    for (size_t k = 0; k < m; ++k) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      rows.push_back(static_cast<size_t>((state >> 33) % count));
    }
    if (h7 & 1) c.bad_index = true;
    if (layout == kIndexU32) {
      for (size_t i : rows) c.idx32.push_back(static_cast<uint32_t>(i));
      if (c.bad_index) c.idx32[m / 2] = static_cast<uint32_t>(count + (h7 >> 4));
      v = v.WithIndices(c.idx32.data(), c.idx32.size());
    } else {
      for (size_t i : rows) c.idx64.push_back(static_cast<int64_t>(i));
      if (c.bad_index) c.idx64[m / 2] = (h7 & 2) ? -1 - (h7 >> 4) : static_cast<int64_t>(count + (h7 >> 4));
      v = v.WithIndices(c.idx64.data(), c.idx64.size());
    }
  } else {
    for (size_t i = 0; i < count; ++i) rows.push_back(i);
  }
  c.view = v;
  if (c.bad_index) return c;
  // What the view sees, read independently of the library (memcpy: any alignment).
  for (size_t i : rows) {
    double p[3];
    for (int k = 0; k < 3; ++k) p[k] = Get(base[k] + static_cast<ptrdiff_t>(i) * stride, f64);
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) && !c.non_finite) {
      c.non_finite = true, c.first_bad_row = i;
    }
    c.seen.insert(c.seen.end(), p, p + 3);
    c.seen_rows.push_back(i);
  }
  return c;
}

std::string Describe(const Aabb&) { return ""; }
std::string Describe(const Kdop&) { return ""; }
std::string Describe(const Sphere& s) {
  return " the sphere " + bvkit::testing::FormatPoint(s.center.x, s.center.y, s.center.z) + " r " +
         std::to_string(s.radius);
}

template <typename Volume>
void CheckContains(const Volume& vol, const std::vector<double>& xyz, size_t begin, size_t end, const char* what) {
  // Stride-zero views repeat a point many times: check each distinct row once.
  for (size_t k = begin; k < end; ++k) {
    if (k > begin && xyz[3 * k] == xyz[3 * k - 3] && xyz[3 * k + 1] == xyz[3 * k - 2] &&
        xyz[3 * k + 2] == xyz[3 * k - 1]) {
      continue;
    }
    bool in;
    if constexpr (std::is_same_v<Volume, Aabb>) {
      in = bvkit::testing::ExactlyInAabb(vol, xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
    } else if constexpr (std::is_same_v<Volume, Kdop>) {
      in = bvkit::testing::ExactlyInKdop(vol, xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
    } else {
      in = bvkit::testing::ExactlyInSphere(vol, xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
    }
    if (!in) {
      Fail(std::string(what) + ": point " + std::to_string(k) + " " +
           bvkit::testing::FormatPoint(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]) + " is outside" + Describe(vol) +
           " (of " + std::to_string(end - begin) + " points)");
    }
  }
}

void CheckSame(const Kdop& a, const Kdop& b, const char* what) {
  if (!SameBits(a.lo, b.lo) || !SameBits(a.hi, b.hi) || a.normals != b.normals) {
    Fail(std::string(what) + ": k-DOP differs from the scalar reference");
  }
}
void CheckSame(const Sphere& a, const Sphere& b, const char* what) {
  if (!SameBits(a.center, b.center) || !SameBits(a.radius, b.radius)) {
    Fail(std::string(what) + ": sphere differs from the scalar reference (r " + std::to_string(a.radius) + " vs " +
         std::to_string(b.radius) + ")");
  }
}

bool IsSeenRow(const Case& c, size_t row) {
  for (size_t r : c.seen_rows) {
    if (r == row) return true;
  }
  return false;
}

NormalSet MakeNormals(uint8_t p, bool* bad) {
  static const int kFixed[] = {6, 14, 18, 26, 98};
  (void)kFixed;
  // Up to 4 directions with components in -2..2 (from p) plus one awkward one.
  std::vector<Vec3> d;
  const int m = 1 + (p & 3);
  for (int i = 0; i < m; ++i) {
    const int a = (p >> (i % 4)) % 5 - 2, b = (p >> ((i + 1) % 5)) % 5 - 2, e = (p * (i + 3)) % 5 - 2;
    d.push_back({static_cast<double>(a), static_cast<double>(b), static_cast<double>(e)});
  }
  if (p & 64) d.push_back({1e-300, 3.0, -7e-310});
  if (p & 128) d.push_back({1e300, 1e300, -1e300});
  *bad = false;
  for (const Vec3& v : d) {
    if (v.x == 0 && v.y == 0 && v.z == 0) *bad = true;
  }
  return *bad ? NormalSet() : NormalSet::Custom(d.data(), d.size());
}

/// Offsets of a batch over `n` points, possibly corrupted (h7 bits 2-3).
std::vector<int64_t> MakeOffsets(size_t n, uint8_t h6, uint8_t h7, bool* bad) {
  const size_t m = 1 + h6 % 8;
  std::vector<int64_t> off(m + 1, 0);
  uint64_t state = h6 + 17;
  for (size_t i = 1; i < m; ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    off[i] = static_cast<int64_t>(n == 0 ? 0 : (state >> 33) % (n + 1));
  }
  std::sort(off.begin() + 1, off.end() - 1);
  off[m] = static_cast<int64_t>(n);
  *bad = false;
  switch ((h7 >> 2) & 3) {
    case 1: off[m] = static_cast<int64_t>(n) - 1, *bad = true; break;  // does not end at n
    case 2:
      if (m >= 2 && off[1] != off[m]) std::swap(off[1], off[m]), *bad = off[1] > off[2] || off[m] != (int64_t)n;
      break;
    case 3: off[0] = (h7 & 128) ? -1 : static_cast<int64_t>(n) + 1, *bad = true; break;  // out of range
    default: break;
  }
  if (!*bad) {  // recheck the invariant independently (a swap may keep it)
    for (size_t i = 0; i < m; ++i) *bad |= off[i] > off[i + 1];
    *bad |= off[0] < 0 || off[m] != static_cast<int64_t>(n);
  }
  return off;
}

void RunOp(const Case& c, int op, uint8_t param, uint8_t h6, uint8_t h7, const Options& opt) {
  const Options ref{"scalar", 1};
  const std::vector<double>& xyz = c.seen;
  const size_t n = c.seen_rows.size();
  bool expect_error = c.bad_index || c.non_finite || c.view.size() == 0 || c.view.count == 0;
  auto expect_throw = [&](auto&& call, const char* what) {
    try {
      call();
    } catch (const InputError&) { return; }
    Fail(std::string(what) + ": expected InputError" + (c.non_finite ? " (non-finite point)" : "") +
         (c.bad_index ? " (bad index)" : ""));
  };
  static const SphereMethod kMethods[] = {SphereMethod::kRitter, SphereMethod::kEpos6,  SphereMethod::kEpos14,
                                          SphereMethod::kEpos26, SphereMethod::kEpos98, SphereMethod::kExact};
  static const int kFixed[] = {6, 14, 18, 26, 98};
  try {
    switch (op) {
      case kAabb: {
        if (expect_error) return expect_throw([&] { (void)ComputeAabb(c.view, opt); }, "aabb");
        const Aabb a = ComputeAabb(c.view, opt), b = ComputeAabb(c.view, ref);
        if (!SameBits(a.lo, b.lo) || !SameBits(a.hi, b.hi)) Fail("aabb differs from the scalar reference");
        CheckContains(a, xyz, 0, n, "aabb");
        return;
      }
      case kKdopFixed:
      case kKdopCustom:
      case kKdopExtremes: {
        bool bad_normals = false;
        const NormalSet set =
            op == kKdopCustom ? MakeNormals(param, &bad_normals) : NormalSet::Fixed(kFixed[param % 5]);
        if (bad_normals) return;  // the Custom() error path is checked in MakeNormals' caller below
        if (expect_error) {
          return expect_throw(
              [&] {
                op == kKdopExtremes ? (void)ComputeKdopExtremes(c.view, set, opt) : (void)ComputeKdop(c.view, set, opt);
              },
              "kdop");
        }
        if (op == kKdopExtremes) {
          const KdopExtremes a = ComputeKdopExtremes(c.view, set, opt), b = ComputeKdopExtremes(c.view, set, ref);
          CheckSame(a.kdop, b.kdop, "kdop_extremes");
          if (a.argmin != b.argmin || a.argmax != b.argmax) Fail("kdop extremal indices differ from the reference");
          CheckSame(a.kdop, ComputeKdop(c.view, set, opt), "kdop with/without extremes");
          for (size_t i = 0; i < a.argmin.size(); ++i) {
            if (!IsSeenRow(c, a.argmin[i]) || !IsSeenRow(c, a.argmax[i])) Fail("extremal index not a seen row");
          }
          CheckContains(a.kdop, xyz, 0, n, "kdop_extremes");
        } else {
          const Kdop a = ComputeKdop(c.view, set, opt);
          CheckSame(a, ComputeKdop(c.view, set, ref), "kdop");
          CheckContains(a, xyz, 0, n, "kdop");
        }
        return;
      }
      case kSphere:
      case kMinSphere: {
        const SphereMethod method = op == kMinSphere ? SphereMethod::kExact : kMethods[param % 6];
        if (expect_error) {
          return expect_throw(
              [&] {
                op == kMinSphere ? (void)ComputeMinimumSphere(c.view, opt) : (void)ComputeSphere(c.view, method, opt);
              },
              "sphere");
        }
        if (op == kMinSphere) {
          const MinimumSphere a = ComputeMinimumSphere(c.view, opt), b = ComputeMinimumSphere(c.view, ref);
          CheckSame(a.sphere, b.sphere, "exact sphere");
          if (a.support != b.support) Fail("exact sphere support differs from the reference");
          if (a.support.empty() || a.support.size() > 4) Fail("exact sphere: 1 to 4 support points expected");
          for (size_t row : a.support) {
            if (!IsSeenRow(c, row)) Fail("support index not a seen row");
          }
          CheckContains(a.sphere, xyz, 0, n, "exact sphere");
          // No larger than EPOS-26's sphere beyond the outward rounding of both.
          const Sphere e = ComputeSphere(c.view, SphereMethod::kEpos26, ref);
          if (std::isfinite(e.radius) && a.sphere.radius > e.radius * (1 + 1e-9) + 1e-300) {
            Fail("exact sphere larger than EPOS-26's");
          }
        } else {
          const Sphere a = ComputeSphere(c.view, method, opt);
          CheckSame(a, ComputeSphere(c.view, method, ref), SphereMethodName(method));
          CheckContains(a, xyz, 0, n, SphereMethodName(method));
        }
        return;
      }
      default: {  // batches
        bool bad_offsets = false;
        const std::vector<int64_t> off = MakeOffsets(c.view.size(), h6, h7, &bad_offsets);
        const size_t m = off.size() - 1;
        expect_error |= bad_offsets;
        bool bad_normals = false;
        const NormalSet set =
            op == kBatchKdop ? ((param & 1) ? MakeNormals(param, &bad_normals) : NormalSet::Fixed(kFixed[param % 5]))
                             : NormalSet::Fixed(6);
        if (bad_normals) return;
        const size_t k = set.size();
        std::vector<double> lo(m * std::max<size_t>(k, 3)), hi(lo.size()), centers(3 * m), radii(m);
        const SphereMethod method = kMethods[param % 6];
        auto call = [&](const Options& o) {
          if (op == kBatchAabb) ComputeAabbBatch(c.view, off.data(), m, lo.data(), hi.data(), o);
          if (op == kBatchKdop) ComputeKdopBatch(c.view, off.data(), m, set, lo.data(), hi.data(), o);
          if (op == kBatchSphere) ComputeSphereBatch(c.view, off.data(), m, method, centers.data(), radii.data(), o);
        };
        if (expect_error) return expect_throw([&] { call(opt); }, "batch");
        call(opt);
        for (size_t i = 0; i < m; ++i) {
          const size_t b = static_cast<size_t>(off[i]), e = static_cast<size_t>(off[i + 1]);
          PointsView sub = c.view;
          // The single-object view of object i: a sub-range of the sequence.
          std::vector<int64_t> sub_idx;
          for (size_t q = b; q < e; ++q) sub_idx.push_back(static_cast<int64_t>(c.seen_rows[q]));
          sub.indices = nullptr, sub.index_type = IndexType::kNone;
          sub = sub.WithIndices(sub_idx.data(), sub_idx.size());
          if (op == kBatchAabb) {
            Aabb box;
            box.lo = {lo[3 * i], lo[3 * i + 1], lo[3 * i + 2]}, box.hi = {hi[3 * i], hi[3 * i + 1], hi[3 * i + 2]};
            if (b == e) {
              if (!box.Empty()) Fail("empty batch object: AABB not empty");
              continue;
            }
            const Aabb single = ComputeAabb(sub, ref);
            if (!SameBits(box.lo, single.lo) || !SameBits(box.hi, single.hi)) Fail("batch aabb row differs");
            CheckContains(box, xyz, b, e, "batch aabb");
          } else if (op == kBatchKdop) {
            Kdop d;
            d.normals = set.unit();
            d.lo.assign(lo.begin() + i * k, lo.begin() + (i + 1) * k);
            d.hi.assign(hi.begin() + i * k, hi.begin() + (i + 1) * k);
            if (b == e) continue;
            CheckSame(d, ComputeKdop(sub, set, ref), "batch kdop row");
            CheckContains(d, xyz, b, e, "batch kdop");
          } else {
            Sphere s;
            s.center = {centers[3 * i], centers[3 * i + 1], centers[3 * i + 2]}, s.radius = radii[i];
            if (b == e) {
              if (!(s.radius < 0)) Fail("empty batch object: sphere not empty");
              continue;
            }
            CheckSame(s, ComputeSphere(sub, method, ref), "batch sphere row");
            CheckContains(s, xyz, b, e, "batch sphere");
          }
        }
        return;
      }
    }
  } catch (const InputError& e) { Fail(std::string("unexpected InputError: ") + e.what()); }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader r{data, size};
  uint8_t h[8];
  for (uint8_t& b : h) b = r.Byte();
  static const std::vector<std::string> targets = AvailableTargets();
  Options opt;
  opt.target = h[4] % (targets.size() + 1) == targets.size() ? "" : targets[h[4] % (targets.size() + 1)];
  opt.threads = h[5] % 9;
  const int op = h[2] % kOpCount;
  if (op == kKdopCustom) {  // a zero direction must be refused by NormalSet::Custom
    bool bad = false;
    MakeNormals(h[3], &bad);
    if (bad) {
      std::vector<Vec3> d{{0, 0, 0}, {1, 0, 0}};
      try {
        NormalSet::Custom(d.data(), d.size());
        Fail("zero custom normal accepted");
      } catch (const InputError&) {}
      return 0;
    }
  }
  const Case c = MakeCase(r, h[0], h[1], h[7]);
  RunOp(c, op, h[3], h[6], h[7], opt);
  return 0;
}
