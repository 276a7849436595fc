// permutations/content_hash.h — a 64-bit content hash (FNV-1a) with typed delimiters, for blob
// checksums, build-cache keys and "built from" hashes.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace tileshade {

class ContentHash {
 public:
  /// Adds bytes followed by a delimiter, so ("ab", "c") and ("a", "bc") hash differently.
  ContentHash& add(std::string_view bytes);
  ContentHash& add(uint64_t value);
  uint64_t value() const { return h_; }
  std::string hex() const;  ///< 16 lowercase hex digits

 private:
  uint64_t h_ = 1469598103934665603ull;
};

/// FNV-1a 64 of a byte range (no delimiter): the blob code checksum.
uint64_t fnv1a64(const void* data, size_t size);

}  // namespace tileshade
