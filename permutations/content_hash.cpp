// permutations/content_hash.cpp — FNV-1a 64 and 32, and the delimited content hash over FNV-1a 64.
#include "permutations/content_hash.h"

namespace tileshade {

namespace {
constexpr uint64_t kPrime64 = 1099511628211ull;
constexpr uint32_t kPrime32 = 16777619u;

/// Writes the 8 little-endian bytes of v to out.
void littleEndian(uint64_t v, unsigned char* out) {
  for (int i = 0; i < 8; ++i, v >>= 8) out[i] = static_cast<unsigned char>(v & 0xFFu);
}
}  // namespace

uint64_t fnv1a64(const void* data, size_t size, uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * kPrime64;
  return h;
}

uint32_t fnv1a32(const void* data, size_t size, uint32_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * kPrime32;
  return h;
}

ContentHash& ContentHash::add(std::string_view bytes) {
  h_ = fnv1a64(bytes.data(), bytes.size(), h_);
  // Delimiter: the length, so concatenations of different splits differ.
  unsigned char n[8];
  littleEndian(bytes.size(), n);
  h_ = fnv1a64(n, sizeof n, h_);
  return *this;
}

ContentHash& ContentHash::add(uint64_t value) {
  unsigned char v[9];
  littleEndian(value, v);
  v[8] = 0xA5u;  // delimiter of a number
  h_ = fnv1a64(v, sizeof v, h_);
  return *this;
}

std::string ContentHash::hex() const {
  static const char* d = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 0; i < 16; ++i) s[size_t(i)] = d[(h_ >> (60 - 4 * i)) & 0xFu];
  return s;
}

}  // namespace tileshade
