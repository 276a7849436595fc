// permutations/content_hash.h — the project's one FNV-1a (64- and 32-bit) and a 64-bit content hash
// with typed delimiters over it, for blob checksums, build-cache keys and "built from" hashes.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace tileshade {

/// The 64-bit start value. NOT the standard FNV offset basis 14695981039346656037 (a digit short
/// of it since the first blob format): every blob checksum and cache key was made with this one, so
/// it stays; the prime and the byte step are FNV-1a's.
inline constexpr uint64_t kFnv1a64Offset = 1469598103934665603ull;
/// The standard 32-bit FNV offset basis.
inline constexpr uint32_t kFnv1a32Offset = 2166136261u;

class ContentHash {
 public:
  /// Adds bytes followed by a delimiter, so ("ab", "c") and ("a", "bc") hash differently.
  ContentHash& add(std::string_view bytes);
  ContentHash& add(uint64_t value);
  uint64_t value() const { return h_; }
  std::string hex() const;  ///< 16 lowercase hex digits

 private:
  uint64_t h_ = kFnv1a64Offset;
};

/// FNV-1a 64 of a byte range (no delimiter), continuing from `h`: the blob code checksum, and
/// the core of ContentHash and featureTableHash().
uint64_t fnv1a64(const void* data, size_t size, uint64_t h = kFnv1a64Offset);
/// FNV-1a 32 of a byte range, continuing from `h` (the blob header's kernelAbiLayout()).
uint32_t fnv1a32(const void* data, size_t size, uint32_t h = kFnv1a32Offset);

}  // namespace tileshade
