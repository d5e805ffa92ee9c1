// libFuzzer target over the hierarchy's file reader (Bvh::FromBytes, which
// bvkit.Bvh.load uses).
//
// Byte 0, bit 0 set: the rest gets a valid checksum in its last 8 bytes, so
// that the fuzzer reaches the structural checks behind it; otherwise the rest
// is the file as it is. Every input must either be refused with
// bvkit::InputError or give a tree that writes back the same bytes and that
// refits and answers queries (on vertices made up here, at most 4,096) with
// results or InputError: any other exception, a crash or a sanitizer report
// is a finding.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "base/fnv1a.h"
#include "bvkit/bvkit.h"

namespace {

using bvkit::InputError;

template <class F>
void Tolerate(F&& f) {
  try {
    f();
  } catch (const InputError&) {}
}

void Use(bvkit::Bvh& tree, const uint8_t* seed, size_t seed_size) {
  (void)tree.Depths();
  (void)tree.TreeBytes();
  Tolerate([&] { (void)tree.SahCost(); });
  const size_t n = tree.vertex_count();
  if (n == 0 || n > 4096) return;
  // Vertices in [-1, 1] from the input's bytes (any values do: the refit
  // makes the volumes contain them).
  std::vector<double> xyz(3 * n);
  for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = double(seed[i % seed_size]) / 127.5 - 1.0;
  const bvkit::PointsView v = bvkit::PointsView::Interleaved(xyz.data(), n);
  bvkit::Options one;
  one.threads = 1;
  Tolerate([&] { tree.Refit(v, one); });
  Tolerate([&] { (void)bvkit::SelfCollide(tree, v, one); });
  Tolerate([&] { (void)bvkit::Collide(tree, v, tree, v, nullptr, one); });
  Tolerate([&] { (void)bvkit::CollideAny(tree, v, tree, v, nullptr, one); });
  Tolerate([&] { (void)bvkit::Overlap(tree, v, bvkit::Aabb{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}}); });
  Tolerate([&] { (void)bvkit::Overlap(tree, v, bvkit::Sphere{{0.1, 0.2, 0.3}, 0.4}); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  std::vector<uint8_t> buffer(data + 1, data + size);
  if ((data[0] & 1) && buffer.size() >= 8) {
    const uint64_t h = bvkit::internal::Fnv1a(buffer.data(), buffer.size() - 8);
    std::memcpy(buffer.data() + buffer.size() - 8, &h, 8);
  }
  bvkit::Bvh tree;
  try {
    tree = bvkit::Bvh::FromBytes(buffer.data(), buffer.size());
  } catch (const InputError&) { return 0; }
  if (tree.ToBytes() != buffer) std::abort();
  Use(tree, data, size);
  return 0;
}
