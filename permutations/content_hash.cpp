// permutations/content_hash.cpp — FNV-1a 64 with delimiters.
#include "permutations/content_hash.h"

namespace tileshade {

namespace {
constexpr uint64_t kPrime = 1099511628211ull;
}

uint64_t fnv1a64(const void* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * kPrime;
  return h;
}

ContentHash& ContentHash::add(std::string_view bytes) {
  for (unsigned char c : bytes) h_ = (h_ ^ c) * kPrime;
  // Delimiter: the length, so concatenations of different splits differ.
  uint64_t n = bytes.size();
  for (int i = 0; i < 8; ++i, n >>= 8) h_ = (h_ ^ (n & 0xFFu)) * kPrime;
  return *this;
}

ContentHash& ContentHash::add(uint64_t value) {
  for (int i = 0; i < 8; ++i, value >>= 8) h_ = (h_ ^ (value & 0xFFu)) * kPrime;
  h_ = (h_ ^ 0xA5u) * kPrime;
  return *this;
}

std::string ContentHash::hex() const {
  static const char* d = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 0; i < 16; ++i) s[size_t(i)] = d[(h_ >> (60 - 4 * i)) & 0xFu];
  return s;
}

}  // namespace tileshade
