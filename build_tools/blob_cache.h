// build_tools/blob_cache.h — the content-addressed blob cache: <cache>/<source_hash>/<stem>.{bin,h,o}
// plus the record of the compile that produced them. Entries are written to a temporary
// directory and renamed into place, so a reader never sees half an entry.
#pragma once
#include <cstdint>
#include <string>

#include "build_tools/build_record.h"

namespace tileshade::build {

/// On a hit (all three files present, the .bin a valid blob of that stem and hash, code no
/// larger than max_code_size) copies them into out_dir, fills *record (cached = true) and
/// returns true. A miss or a damaged entry returns false.
bool cacheFetch(const std::string& cache_dir, uint64_t source_hash, const std::string& stem,
                uint32_t max_code_size, const std::string& out_dir, BlobRecord* record);

/// Stores out_dir/<stem>.{bin,h,o} and the record under source_hash. Best effort: a failure
/// (full disk, read-only cache) is reported in *err but the build goes on.
bool cacheStore(const std::string& cache_dir, uint64_t source_hash, const std::string& stem,
                const std::string& out_dir, const BlobRecord& record, std::string* err);

}  // namespace tileshade::build
