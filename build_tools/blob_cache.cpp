// build_tools/blob_cache.cpp — lookup, authentication and atomic insertion of cache entries.
#include "build_tools/blob_cache.h"

#include <unistd.h>

#include <filesystem>

#include "build_tools/cache_authentication.h"
#include "permutations/blob_format.h"
#include "permutations/trusted_files.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {
const char* const kExts[] = {".bin", ".h", ".o", ".json"};
constexpr size_t kMaxFile = 64u << 20;
constexpr TrustSubject kCacheSubject{"content cache", "--trust-cache"};
}  // namespace

bool cacheFetch(const std::string& cache_dir, uint64_t address, uint64_t source_hash, const std::string& stem, uint32_t max_code_size,
                const std::string& out_dir, bool check_permissions, BlobRecord* record, std::string* bin,
                std::string* warning) {
  if (cache_dir.empty()) return false;
  const std::string entry = cache_dir + "/" + hex16(address) + "/" + stem;
  std::error_code ec;
  if (!fs::exists(entry + ".tag", ec)) return false;  // a plain miss
  std::string files[4], tag_text, err;
  for (int i = 0; i < 4; ++i)
    if (!readTrustedFile(entry + kExts[i], kMaxFile, check_permissions, false, kCacheSubject, &files[i], &err))
      return *warning = "cache entry " + entry + " not used: " + err, false;
  if (!readTrustedFile(entry + ".tag", 256, check_permissions, false, kCacheSubject, &tag_text, &err))
    return *warning = "cache entry " + entry + " not used: " + err, false;
  MacKey key;
  if (!loadCacheKey(&key, &err)) return *warning = "content cache not used: " + err, false;
  Digest want{};
  const Digest got = cacheEntryTag(key, hex16(address), stem, files[0], files[1], files[2], files[3]);
  if (tag_text.size() < 64 || !fromHex(tag_text.substr(0, 64), want.data(), want.size()) || !digestsEqual(got, want))
    return *warning = "cache entry " + entry + " failed authentication (changed outside a build?): rebuilt", false;
  BlobInfo info;
  const uint8_t* code = nullptr;
  if (parseBlob(reinterpret_cast<const uint8_t*>(files[0].data()), files[0].size(), max_code_size, &info, &code) !=
          BlobError::None ||
      info.source_hash != source_hash || blobStem(info.key, info.isa) != stem)
    return false;
  BlobRecord original;
  if (!readRecord(entry + ".json", &original, &err)) return false;
  for (int i = 0; i < 3; ++i)
    if (!writeBytesAtomically(out_dir + "/" + stem + kExts[i], files[i], &err)) return false;
  *record = original;
  record->cached = true;
  *bin = files[0];
  return true;
}

bool cacheStore(const std::string& cache_dir, uint64_t address, const std::string& stem,
                const std::string& out_dir, const BlobRecord& record, std::string* err) {
  if (cache_dir.empty()) return true;
  MacKey key;
  if (!loadCacheKey(&key, err)) return false;
  const std::string final_dir = cache_dir + "/" + hex16(address);
  std::error_code ec;
  if (fs::exists(final_dir + "/" + stem + ".tag", ec)) return true;  // another build stored it
  std::string files[4];
  for (int i = 0; i < 3; ++i)
    if (!readFileBytes(out_dir + "/" + stem + kExts[i], kMaxFile, &files[i], err)) return false;
  BlobRecord stored = record;
  stored.cached = false;
  files[3] = recordToJson(stored);
  const Digest tag = cacheEntryTag(key, hex16(address), stem, files[0], files[1], files[2], files[3]);
  // A private temporary directory (mkdtemp: unpredictable, 0700), renamed into place whole.
  std::string tmpl = final_dir + ".tmp.XXXXXX";
  if (!mkdtemp(tmpl.data())) {
    *err = "cache " + cache_dir + ": cannot create a temporary entry";
    return false;
  }
  const std::string tmp = tmpl;
  bool ok = true;
  for (int i = 0; i < 4 && ok; ++i) ok = writeBytesAtomically(tmp + "/" + stem + kExts[i], files[i], err);
  ok = ok && writeBytesAtomically(tmp + "/" + stem + ".tag", toHex(tag) + "\n", err);
  if (ok) {
    fs::permissions(tmp, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                             fs::perms::others_read | fs::perms::others_exec, ec);
    fs::remove_all(final_dir, ec);  // a damaged or untagged entry (a complete one returned above)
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
