// build_tools/build_record.h — <stem>.json: what build-one produced for one (key, ISA), read by
// the catalog step and the closing report.
#pragma once
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"

namespace tileshade::build {

struct BlobRecord {
  PermutationKey key;
  KernelIsa isa = KernelIsa::Avx512;
  std::string stem;             ///< "<keyId>.<isa>": files <stem>.bin/.h/.o
  uint32_t code_size = 0;
  uint32_t blob_size = 0;       ///< header + code
  uint32_t entry_offset = 0;
  uint64_t source_hash = 0;
  uint64_t code_checksum = 0;
  std::string digest;           ///< BLAKE2b-256 of <stem>.bin, 64 hex digits (catalog.json "blake2b")
  double compile_seconds = 0;   ///< of the compile that produced the blob (cached or not)
  double seconds = 0;           ///< of this build-one run
  bool cached = false;          ///< taken from the content cache
  uint64_t cache_address = 0;   ///< cacheAddress() of the blob: which path and tools produced it
};

/// 16 lowercase hex digits.
std::string hex16(uint64_t v);

/// One blob's record: key, names, ISA, files, sizes, hashes, timings (also a catalog.json entry).
nlohmann::ordered_json recordJson(const BlobRecord& r);
std::string recordToJson(const BlobRecord& r);
bool readRecord(const std::string& path, BlobRecord* out, std::string* err);
bool writeRecord(const std::string& path, const BlobRecord& r, std::string* err);

}  // namespace tileshade::build
