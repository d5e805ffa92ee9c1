// The batched k-DOP finish (internal::FinishKdopBatch) equals FinishKdopInto
// object by object, bit for bit, on every target: random and adversarial
// raws (signed zeros, subnormal extents, one-point objects, huge values),
// every fixed k and a custom normal set, float32 and float64 plans, block
// tails, skipped objects and permuted output rows.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "base/kdop_raw.h"
#include "bvkit/bvkit.h"
#include "core/target_select.h"

namespace bvkit::internal {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Targets to check: 0 (the object-by-object loop) and every SIMD target.
std::vector<std::pair<std::string, int64_t>> FinishTargets() {
  std::vector<std::pair<std::string, int64_t>> out = {{"loop", 0}};
  for (const std::string& name : AvailableTargets()) {
    const ResolvedTarget t = ResolveTarget(name);
    if (!t.scalar) out.push_back({name, t.hwy_target});
  }
  return out;
}

/// Column-form raws of `count` objects with m directions.
struct Columns {
  size_t count = 0, m = 0;
  std::vector<double> min, max, box_lo, box_hi, origin;  // origin / box: 3 x count
  std::vector<uint8_t> skip;
  std::vector<uint32_t> object;
  KdopRawColumns View(bool with_skip, bool with_object) const {
    KdopRawColumns c;
    c.count = count;
    c.min = min.data();
    c.max = max.data();
    c.stride = count;
    for (int k = 0; k < 3; ++k) {
      c.box_lo[k] = box_lo.data() + k * count;
      c.box_hi[k] = box_hi.data() + k * count;
      c.origin[k] = origin.data() + k * count;
    }
    if (with_skip) c.skip = skip.data();
    if (with_object) c.object = object.data();
    return c;
  }
  KdopRaw Raw(size_t j) const {
    KdopRaw r;
    for (size_t d = 0; d < m; ++d) r.min.push_back(min[d * count + j]), r.max.push_back(max[d * count + j]);
    for (int c = 0; c < 3; ++c) {
      r.box.lo[c] = box_lo[c * count + j];
      r.box.hi[c] = box_hi[c * count + j];
      r.origin[c] = origin[c * count + j];
    }
    return r;
  }
};

/// A value drawn from an adversarial mix, at most `limit` in magnitude.
double Draw(std::mt19937_64& rng, double limit, bool float_grid) {
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double v = 0.0;
  switch (kind(rng)) {
    case 0: v = 0.0; break;
    case 1: v = -0.0; break;
    case 2: v = unit(rng) * 0x1p-1060; break;                                              // double subnormal
    case 3: v = unit(rng) * double(std::numeric_limits<float>::denorm_min()) * 64; break;  // float subnormal range
    case 4: v = unit(rng) * limit; break;                                                  // huge
    case 5: v = unit(rng) * 1e-30; break;
    default: v = unit(rng) * 100.0; break;
  }
  if (float_grid) v = static_cast<double>(static_cast<float>(v));
  return v;
}

Columns RandomColumns(size_t count, size_t m, ScalarType type, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const bool f32 = type == ScalarType::kFloat32;
  const double limit = (f32 ? double(std::numeric_limits<float>::max()) : std::numeric_limits<double>::max()) / 16;
  Columns c;
  c.count = count, c.m = m;
  c.min.resize(m * count), c.max.resize(m * count);
  c.box_lo.resize(3 * count), c.box_hi.resize(3 * count), c.origin.resize(3 * count);
  c.skip.resize(count), c.object.resize(count);
  std::uniform_int_distribution<int> shape(0, 5);
  for (size_t j = 0; j < count; ++j) {
    const int s = shape(rng);
    for (int k = 0; k < 3; ++k) {
      double o = Draw(rng, limit, f32);
      double a = Draw(rng, limit, f32), b = Draw(rng, limit, f32);
      if (s == 0) a = b = o;                             // one point: box == origin
      if (s == 1) a = o, b = o == 0.0 ? -o : o;          // +-0 against the origin
      if (s == 2) a = o - 0x1p-1070, b = o + 0x1p-1070;  // subnormal extent
      if (a > b) std::swap(a, b);
      c.box_lo[k * count + j] = std::min(a, o);
      c.box_hi[k * count + j] = std::max(b, o);
      c.origin[k * count + j] = o;
    }
    for (size_t d = 0; d < m; ++d) {
      double a = Draw(rng, limit, f32), b = Draw(rng, limit, f32);
      if (s == 0) a = (rng() & 1) ? 0.0 : -0.0, b = (rng() & 1) ? 0.0 : -0.0;  // every projection 0
      if (a > b) std::swap(a, b);
      c.min[d * count + j] = a, c.max[d * count + j] = b;
    }
    c.skip[j] = (rng() % 5 == 0) ? 1 : 0;
    c.object[j] = static_cast<uint32_t>(j);
  }
  std::shuffle(c.object.begin(), c.object.end(), rng);
  return c;
}

void ExpectBatchEqualsOneByOne(const NormalSet& normals, ScalarType type, const std::string& what) {
  const FinishPlan plan = MakeFinishPlan(normals, type);
  const size_t m = normals.size();
  for (size_t count : {1, 2, 3, 7, 8, 9, 15, 16, 17, 33, 200}) {
    const Columns c = RandomColumns(count, m, type, 1000 * count + m + (type == ScalarType::kFloat32));
    // The definition, object by object.
    std::vector<double> want_lo(count * m), want_hi(count * m);
    for (size_t j = 0; j < count; ++j) {
      FinishKdopInto(c.Raw(j), plan, want_lo.data() + j * m, want_hi.data() + j * m);
    }
    for (const auto& [name, target] : FinishTargets()) {
      for (int variant = 0; variant < 3; ++variant) {
        const bool with_skip = variant >= 1, with_object = variant == 2;
        const double sentinel = -1234.5;
        std::vector<double> lo(count * m, sentinel), hi(count * m, sentinel);
        FinishKdopBatch(plan, c.View(with_skip, with_object), lo.data(), hi.data(), m, target);
        for (size_t j = 0; j < count; ++j) {
          const size_t row = with_object ? c.object[j] : j;
          const bool skipped = with_skip && c.skip[j] != 0;
          for (size_t d = 0; d < m; ++d) {
            const double wl = skipped ? sentinel : want_lo[j * m + d];
            const double wh = skipped ? sentinel : want_hi[j * m + d];
            ASSERT_TRUE(SameBits(lo[row * m + d], wl) && SameBits(hi[row * m + d], wh))
                << what << " " << name << " count " << count << " variant " << variant << " object " << j
                << " direction " << d << ": " << lo[row * m + d] << " vs " << wl << ", " << hi[row * m + d] << " vs "
                << wh;
          }
        }
      }
    }
  }
}

TEST(FinishBatch, EqualsFinishKdopIntoForEveryFixedKCustomSetPrecisionAndTarget) {
  const Vec3 custom[] = {{1, 0, 0}, {0.3, -0.7, 0.2}, {1, 2, 3}, {0, 0, -1}, {1e-3, 1, 1e-50}, {-5, 0.25, 7}};
  std::vector<std::pair<std::string, NormalSet>> sets;
  for (int k : {6, 14, 18, 26, 98}) sets.push_back({"k" + std::to_string(k), NormalSet::Fixed(k)});
  sets.push_back({"custom", NormalSet::Custom(custom, 6)});
  for (const auto& [name, normals] : sets) {
    for (ScalarType type : {ScalarType::kFloat32, ScalarType::kFloat64}) {
      ExpectBatchEqualsOneByOne(normals, type, name + (type == ScalarType::kFloat32 ? "/f32" : "/f64"));
    }
  }
}

TEST(FinishBatch, SignedZerosAndOnePointObjects) {
  // Every object is one point at +-0 (box == origin), or +-0 extremes around
  // a +-0 origin: the results must be the canonical +0 and the same slack.
  const NormalSet normals = NormalSet::Fixed(26);
  for (ScalarType type : {ScalarType::kFloat32, ScalarType::kFloat64}) {
    const FinishPlan plan = MakeFinishPlan(normals, type);
    const size_t m = normals.size(), count = 64;
    Columns c;
    c.count = count, c.m = m;
    c.min.resize(m * count), c.max.resize(m * count);
    c.box_lo.resize(3 * count), c.box_hi.resize(3 * count), c.origin.resize(3 * count);
    for (size_t j = 0; j < count; ++j) {
      for (int k = 0; k < 3; ++k) {
        c.origin[k * count + j] = (j >> k) & 1 ? -0.0 : 0.0;
        c.box_lo[k * count + j] = (j >> (k + 3)) & 1 ? -0.0 : 0.0;
        c.box_hi[k * count + j] = (j >> ((k + 1) % 3)) & 1 ? -0.0 : 0.0;
      }
      for (size_t d = 0; d < m; ++d) {
        c.min[d * count + j] = (j + d) & 1 ? -0.0 : 0.0;
        c.max[d * count + j] = (j + d) & 2 ? -0.0 : 0.0;
      }
    }
    std::vector<double> want_lo(count * m), want_hi(count * m);
    for (size_t j = 0; j < count; ++j) FinishKdopInto(c.Raw(j), plan, want_lo.data() + j * m, want_hi.data() + j * m);
    for (const auto& [name, target] : FinishTargets()) {
      std::vector<double> lo(count * m), hi(count * m);
      FinishKdopBatch(plan, c.View(false, false), lo.data(), hi.data(), m, target);
      for (size_t e = 0; e < count * m; ++e) {
        ASSERT_TRUE(SameBits(lo[e], want_lo[e]) && SameBits(hi[e], want_hi[e])) << name << " entry " << e;
        ASSERT_FALSE(std::signbit(lo[e]) && lo[e] == 0.0) << name;
      }
    }
  }
}

}  // namespace
}  // namespace bvkit::internal
