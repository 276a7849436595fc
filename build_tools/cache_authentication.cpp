// build_tools/cache_authentication.cpp — the per-user cache secret and entry tags.
#include "build_tools/cache_authentication.h"

#include <fcntl.h>
#include <sodium.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "permutations/trusted_files.h"

namespace tileshade::build {

namespace {
constexpr TrustSubject kKeySubject{"cache key", nullptr};
constexpr char kTag[] = "tileshade-cache-key";
}  // namespace

std::string cacheKeyPath() {
  if (const char* p = std::getenv("TILESHADE_CACHE_KEY"); p && *p) return p;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return std::string(x) + "/tileshade/cache.key";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.config/tileshade/cache.key";
  return "";
}

bool loadCacheKey(MacKey* key, std::string* err) {
  const std::string path = cacheKeyPath();
  if (path.empty()) return *err = "no place for the cache key (set HOME or TILESHADE_CACHE_KEY)", false;
  if (!cryptoReady()) return *err = "libsodium could not be initialised", false;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  // First use: create it exclusively, never through a symlink, private from the start.
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd >= 0) {
    MacKey fresh;
    randombytes_buf(fresh.data(), fresh.size());
    const std::string text = std::string(kTag) + " " + toHex(fresh) + "\n";
    const bool ok = write(fd, text.data(), text.size()) == ssize_t(text.size()) && fsync(fd) == 0;
    close(fd);
    sodium_memzero(fresh.data(), fresh.size());
    if (!ok) {
      unlink(path.c_str());
      return *err = path + ": cannot write the cache key: " + std::strerror(errno), false;
    }
  } else if (errno != EEXIST) {
    return *err = path + ": cannot create the cache key: " + std::strerror(errno), false;
  }
  std::string text;
  if (!readTrustedFile(path, 4096, true, true, kKeySubject, &text, err)) return false;
  const std::string prefix = std::string(kTag) + " ";
  if (text.rfind(prefix, 0) != 0 || !fromHex(text.substr(prefix.size(), 64), key->data(), key->size()))
    return *err = path + ": not a tileshade cache key", false;
  return true;
}

Digest cacheEntryTag(const MacKey& key, const std::string& source_hash_hex, const std::string& stem,
                     const std::string& bin, const std::string& header, const std::string& object,
                     const std::string& record) {
  return keyedDigest(key, {"tileshade cache entry v1", source_hash_hex, stem, bin, header, object, record});
}

}  // namespace tileshade::build
