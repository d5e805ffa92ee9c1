// libFuzzer target over the partial results' byte readers (bvkit/partial.h).
//
// Byte 0 picks the type (bits 0-1: AABB, k-DOP, growth, far points) and, with
// bit 2 set, wraps the rest in a valid header and checksum, so that the
// fuzzer reaches the payload's own validation; otherwise the rest is the
// buffer as it is. Every input must either be refused with bvkit::InputError
// or give a partial that writes back the same bytes and whose use (Finish,
// Merge with itself where that is legal, the initial spheres) either works or
// throws InputError: any other exception, a crash or a sanitizer report is a
// finding.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "bvkit/bvkit.h"
#include "core/partial_bytes.h"

namespace {

using bvkit::InputError;

template <class P, class Use>
void Check(const uint8_t* data, size_t size, Use&& use) {
  P p;
  try {
    p = P::FromBytes(data, size);
  } catch (const InputError&) { return; }
  const std::vector<uint8_t> again = p.ToBytes();
  if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  try {
    use(p);
  } catch (const InputError&) {}
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int kind = data[0] & 3;
  std::vector<uint8_t> buffer(data + 1, data + size);
  if (data[0] & 4) {
    bvkit::internal::ByteWriter w(static_cast<bvkit::internal::PartialKind>(kind + 1));
    w.Raw(buffer.data(), buffer.size());
    buffer = w.Finish();
  }
  const uint8_t* b = buffer.data();
  const size_t n = buffer.size();
  switch (kind) {
    case 0:
      Check<bvkit::AabbPartial>(b, n, [](const bvkit::AabbPartial& p) {
        bvkit::AabbPartial q = p;
        q.Merge(p);
        (void)q.Finish();
      });
      break;
    case 1:
      Check<bvkit::KdopPartial>(b, n, [](const bvkit::KdopPartial& p) {
        (void)p.Finish();
        if (p.has_extremes()) {
          (void)p.FinishExtremes();
          (void)bvkit::EposInitialSphere(p);
          if (p.normals().fixed_k() == 6) (void)bvkit::RitterInitialSphere(p);
          if (p.normals().fixed_k() == 26) (void)bvkit::MinimumSphereSearch(p);
        }
      });
      break;
    case 2:
      Check<bvkit::SphereGrowthPartial>(b, n, [](const bvkit::SphereGrowthPartial& p) { (void)p.Finish(); });
      break;
    default:
      Check<bvkit::FarPointsPartial>(b, n, [](const bvkit::FarPointsPartial& p) {
        bvkit::FarPointsPartial q;
        q.Merge(p);
        if (!(q == p)) std::abort();
      });
      break;
  }
  return 0;
}
