// tests/support/forged_blob.h — the review's attack on blob integrity: code bytes replaced and both
// FNV-1a checksums recomputed, so that every format check of the blob still passes.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>

#include "permutations/blob_format.h"
#include "permutations/content_hash.h"

namespace tileshade::test {

/// Writes `n` bytes at code offset `at` (default: the entry point) and fixes both checksums.
inline std::string forgeBlobCode(std::string blob, const unsigned char* bytes, size_t n, long at = -1) {
  uint32_t entry = 0;
  std::memcpy(&entry, &blob[44], 4);
  std::memcpy(&blob[kBlobHeaderSize + (at < 0 ? entry : size_t(at))], bytes, n);
  const uint64_t code_sum = fnv1a64(blob.data() + kBlobHeaderSize, blob.size() - kBlobHeaderSize);
  std::memcpy(&blob[56], &code_sum, 8);
  std::memset(&blob[64], 0, 8);
  const uint64_t head_sum = fnv1a64(blob.data(), kBlobHeaderSize);
  std::memcpy(&blob[64], &head_sum, 8);
  return blob;
}

/// exit_group(42) over the entry point: a forged blob that ran would end the process with 42.
inline std::string forgeExit42(const std::string& blob) {
  static const unsigned char kExit42[] = {0xb8, 0xe7, 0, 0, 0, 0xbf, 0x2a, 0, 0, 0, 0x0f, 0x05};
  return forgeBlobCode(blob, kExit42, sizeof kExit42);
}

}  // namespace tileshade::test
