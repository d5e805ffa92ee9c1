#include "core/partial_bytes.h"

#include <cstring>

#include "base/fnv1a.h"
#include "bvkit/errors.h"

namespace bvkit::internal {
namespace {

constexpr char kMagic[8] = {'b', 'v', 'k', 'i', 't', 'P', 'R', 'T'};
constexpr size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8;

void PutLe(uint8_t* out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint64_t GetLe(const uint8_t* in, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(in[i]) << (8 * i);
  return v;
}

}  // namespace

void ByteWriter::U64(uint64_t v) {
  const size_t at = payload_.size();
  payload_.resize(at + 8);
  PutLe(payload_.data() + at, v, 8);
}

void ByteWriter::F64(double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  U64(bits);
}

std::vector<uint8_t> ByteWriter::Finish() const {
  std::vector<uint8_t> out(kHeaderBytes + payload_.size());
  std::memcpy(out.data(), kMagic, 8);
  PutLe(out.data() + 8, kPartialFormatVersion, 4);
  PutLe(out.data() + 12, static_cast<uint32_t>(kind_), 4);
  PutLe(out.data() + 16, payload_.size(), 8);
  PutLe(out.data() + 24, Fnv1a(payload_.data(), payload_.size()), 8);
  if (!payload_.empty()) std::memcpy(out.data() + kHeaderBytes, payload_.data(), payload_.size());
  return out;
}

ByteReader::ByteReader(const void* data, size_t size, PartialKind kind, const char* what) : what_(what) {
  const auto* bytes = static_cast<const uint8_t*>(data);
  if (bytes == nullptr || size < kHeaderBytes || std::memcmp(bytes, kMagic, 8) != 0) {
    Fail("not a bvkit partial result (" + std::to_string(size) + " bytes without its header)");
  }
  const uint64_t version = GetLe(bytes + 8, 4);
  if (version != kPartialFormatVersion) {
    Fail("format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kPartialFormatVersion));
  }
  if (GetLe(bytes + 12, 4) != static_cast<uint32_t>(kind)) Fail("the buffer holds another kind of partial result");
  const uint64_t length = GetLe(bytes + 16, 8);
  if (length != size - kHeaderBytes) {
    Fail("truncated or padded: the header announces " + std::to_string(length) + " payload bytes, the buffer has " +
         std::to_string(size - kHeaderBytes));
  }
  at_ = bytes + kHeaderBytes;
  end_ = at_ + length;
  if (GetLe(bytes + 24, 8) != Fnv1a(at_, length)) Fail("corrupted: the checksum does not match");
}

uint8_t ByteReader::U8() {
  if (end_ - at_ < 1) Fail("truncated");
  return *at_++;
}

uint64_t ByteReader::U64() {
  if (end_ - at_ < 8) Fail("truncated");
  const uint64_t v = GetLe(at_, 8);
  at_ += 8;
  return v;
}

double ByteReader::F64() {
  const uint64_t bits = U64();
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

bool ByteReader::Bool() {
  const uint8_t v = U8();
  if (v > 1) Fail("a flag is neither 0 nor 1");
  return v == 1;
}

size_t ByteReader::Count(size_t item_bytes) {
  const uint64_t n = U64();
  if (n > static_cast<uint64_t>(end_ - at_) / item_bytes) Fail("a count exceeds the buffer");
  return static_cast<size_t>(n);
}

void ByteReader::End() const {
  if (at_ != end_) Fail("trailing bytes after the payload");
}

void ByteReader::Fail(const std::string& why) const { throw InputError(std::string(what_) + ".FromBytes: " + why); }

}  // namespace bvkit::internal
