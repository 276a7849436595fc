// build_tools/cache_authentication.h — content-cache entries are authenticated: a keyed BLAKE2b
// over every file of an entry, with a per-user secret kept outside the cache (0600), so bytes
// put into the cache by anything but this user's builds are never taken for a hit.
#pragma once
#include <string>

#include "permutations/catalog_crypto.h"

namespace tileshade::build {

/// The path of the secret: $TILESHADE_CACHE_KEY, else $XDG_CONFIG_HOME/tileshade/cache.key, else
/// $HOME/.config/tileshade/cache.key. Empty when none can be formed.
std::string cacheKeyPath();

/// Reads the secret, creating it (32 random bytes, mode 0600, exclusively) on first use. Refuses
/// a key file that is a symlink, not owned by this user, or readable by group or others.
bool loadCacheKey(MacKey* key, std::string* err);

/// The tag of one cache entry: every part (source hash, stem, .bin, .h, .o, record) under the key.
Digest cacheEntryTag(const MacKey& key, const std::string& source_hash_hex, const std::string& stem,
                     const std::string& bin, const std::string& header, const std::string& object,
                     const std::string& record);

}  // namespace tileshade::build
