// build_tools/blob_cache.cpp — lookup and atomic insertion of cache entries.
#include "build_tools/blob_cache.h"

#include <unistd.h>

#include <filesystem>

#include "permutations/blob_format.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {
const char* const kExts[] = {".bin", ".h", ".o"};
constexpr size_t kMaxFile = 64u << 20;
}  // namespace

bool cacheFetch(const std::string& cache_dir, uint64_t source_hash, const std::string& stem,
                uint32_t max_code_size, const std::string& out_dir, BlobRecord* record) {
  if (cache_dir.empty()) return false;
  const std::string entry = cache_dir + "/" + hex16(source_hash) + "/" + stem;
  std::string files[3], err;
  for (int i = 0; i < 3; ++i)
    if (!readFileBytes(entry + kExts[i], kMaxFile, &files[i], &err)) return false;
  BlobInfo info;
  const uint8_t* code = nullptr;
  if (parseBlob(reinterpret_cast<const uint8_t*>(files[0].data()), files[0].size(), max_code_size, &info,
                &code) != BlobError::None ||
      info.source_hash != source_hash || blobStem(info.key, info.isa) != stem)
    return false;
  BlobRecord original;
  if (!readRecord(entry + ".json", &original, &err)) return false;
  for (int i = 0; i < 3; ++i)
    if (!writeBytesAtomically(out_dir + "/" + stem + kExts[i], files[i], &err)) return false;
  *record = original;
  record->cached = true;
  return true;
}

bool cacheStore(const std::string& cache_dir, uint64_t source_hash, const std::string& stem,
                const std::string& out_dir, const BlobRecord& record, std::string* err) {
  if (cache_dir.empty()) return true;
  const std::string final_dir = cache_dir + "/" + hex16(source_hash);
  const std::string tmp = final_dir + ".tmp." + std::to_string(getpid());
  std::error_code ec;
  if (fs::exists(final_dir + "/" + stem + ".json", ec)) return true;  // another build stored it
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) {
    *err = "cache " + cache_dir + ": " + ec.message();
    return false;
  }
  bool ok = true;
  for (const char* ext : kExts) {
    fs::copy_file(out_dir + "/" + stem + ext, tmp + "/" + stem + ext, ec);
    ok = ok && !ec;
  }
  BlobRecord stored = record;
  stored.cached = false;
  ok = ok && writeRecord(tmp + "/" + stem + ".json", stored, err);
  if (ok) {
    fs::remove_all(final_dir, ec);  // a damaged entry (a complete one returned above)
    fs::rename(tmp, final_dir, ec);
    ok = !ec;
  }
  if (!ok) {
    if (err->empty()) *err = "cache " + final_dir + ": " + ec.message();
    fs::remove_all(tmp, ec);
  }
  return ok;
}

}  // namespace tileshade::build
