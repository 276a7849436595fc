// build_tools/blob_cache.h — the content-addressed blob cache: <cache>/<source_hash>/<stem>.{bin,h,o}
// plus the record of the compile that produced them and a tag (<stem>.tag) that authenticates
// all four under the user's cache key (build_tools/cache_authentication.h). Entries are written to
// a temporary directory and renamed into place, so a reader never sees half an entry.
#pragma once
#include <cstdint>
#include <string>

#include "build_tools/build_record.h"

namespace tileshade::build {

/// On a hit (all files present and trusted, the tag valid under the user's cache key, the .bin a
/// valid blob of that stem and hash, code no larger than max_code_size) copies them into out_dir,
/// fills *record (cached = true) and *bin (the blob's bytes) and returns true. A miss returns
/// false; an entry that exists but fails its tag also sets *warning (it is then rebuilt).
/// check_permissions: refuse entry files others could have written (off with --trust-cache).
/// `address` is cacheAddress(source_hash, launcher) (build_tools/blob_compiler.h).
bool cacheFetch(const std::string& cache_dir, uint64_t address, uint64_t source_hash, const std::string& stem, uint32_t max_code_size,
                const std::string& out_dir, bool check_permissions, BlobRecord* record, std::string* bin,
                std::string* warning);

/// Stores out_dir/<stem>.{bin,h,o}, the record and the tag under source_hash. Best effort: a
/// failure (full disk, read-only cache, no cache key) is reported in *err but the build goes on.
bool cacheStore(const std::string& cache_dir, uint64_t address, const std::string& stem,
                const std::string& out_dir, const BlobRecord& record, std::string* err);

}  // namespace tileshade::build
