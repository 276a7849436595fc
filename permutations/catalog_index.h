// permutations/catalog_index.h — catalog.json, the signed index of a catalog directory: for every
// blob its key, ISA, file name (bound to key and ISA) and BLAKE2b-256 digest. Written by the build
// (build_tools/catalog_writer.cpp), read by the runtime before any blob file is opened.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "permutations/catalog_crypto.h"
#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"

namespace tileshade {

constexpr int kCatalogIndexVersion = 2;        ///< 2: per-blob "blake2b" digests
constexpr size_t kMaxCatalogIndexBytes = 64u << 20;
constexpr size_t kMaxCatalogBlobs = 1u << 16;

struct CatalogIndexEntry {
  PermutationKey key;
  KernelIsa isa = KernelIsa::Avx2;
  std::string file;      ///< always blobStem(key, isa) + ".bin"
  Digest digest{};       ///< BLAKE2b-256 of the whole file
  uint32_t blob_size = 0;
};

struct CatalogIndex {
  std::string name;
  std::vector<CatalogIndexEntry> blobs;
};

/// The file name a blob of (key, isa) must have in a catalog directory.
std::string catalogBlobFile(PermutationKey key, KernelIsa isa);

/// Parses and validates catalog.json text: format and version, this executable's feature table,
/// kernel ABI and blob format, and every entry (canonical key, known ISA, file name bound to key
/// and ISA, 64-hex digest, no duplicates). `path` names the file in *err.
bool parseCatalogIndex(const std::string& text, const std::string& path, CatalogIndex* out, std::string* err);

}  // namespace tileshade
