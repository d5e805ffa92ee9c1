// The byte format of partial results (include/bvkit/partial.h): a header
// (magic, format version, kind, payload length, checksum of the payload), then
// the payload in little-endian fixed-width fields. The reader checks every
// field against the buffer's size, so no buffer makes it read out of bounds,
// and the checksum rejects a corrupted payload before any value is used.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bvkit/aabb.h"
#include "bvkit/vec3.h"

namespace bvkit::internal {

enum class PartialKind : uint32_t { kAabb = 1, kKdop = 2, kSphereGrowth = 3, kFarPoints = 4 };

/// Bumped whenever a payload's layout changes: older buffers are refused.
inline constexpr uint32_t kPartialFormatVersion = 1;

class ByteWriter {
 public:
  explicit ByteWriter(PartialKind kind) : kind_(kind) {}
  void U8(uint8_t v) { payload_.push_back(v); }
  void U64(uint64_t v);
  void F64(double v);
  void Point(const Vec3& p) { F64(p.x), F64(p.y), F64(p.z); }
  void Box(const Aabb& b) { Point(b.lo), Point(b.hi); }
  void Size(size_t v) { U64(v); }
  /// Bytes as they are (the fuzz target's payloads).
  void Raw(const uint8_t* data, size_t n) { payload_.insert(payload_.end(), data, data + n); }
  /// Header + payload.
  std::vector<uint8_t> Finish() const;

 private:
  PartialKind kind_;
  std::vector<uint8_t> payload_;
};

class ByteReader {
 public:
  /// Validates the header and checksum; `what` names the type in errors.
  ByteReader(const void* data, size_t size, PartialKind kind, const char* what);
  uint8_t U8();
  uint64_t U64();
  double F64();
  Vec3 Point() { return {F64(), F64(), F64()}; }
  Aabb Box() {
    Aabb b;
    b.lo = Point(), b.hi = Point();
    return b;
  }
  bool Bool();
  /// A count of items of `item_bytes` each that must still fit in the payload.
  size_t Count(size_t item_bytes);
  /// Throws unless the whole payload was read.
  void End() const;
  [[noreturn]] void Fail(const std::string& why) const;

 private:
  const uint8_t* at_;
  const uint8_t* end_;
  const char* what_;
};

}  // namespace bvkit::internal
