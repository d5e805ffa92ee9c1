// FNV-1a, 64 bits: the checksum of bvkit's byte formats (partial results,
// hierarchy files). It catches any corruption short of a deliberate forgery,
// which is not what the formats defend against (they are not a security
// boundary; the readers validate every field on their own).
#pragma once

#include <cstddef>
#include <cstdint>

namespace bvkit::internal {

inline uint64_t Fnv1a(const uint8_t* data, size_t size) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace bvkit::internal
