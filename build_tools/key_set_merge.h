// build_tools/key_set_merge.h — `build --max-keys N`: a requested key set (with how often each key
// is used) reduced to N keys by merging the rarest keys into cheap supersets, and which built key
// serves each requested one.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "permutations/permutation_key.h"

namespace tileshade::build {

/// The largest --max-keys.
constexpr long long kMaxMergedKeys = 4096;

/// A canonical key of one specular mode's key set and how often it is used (subtiles of the
/// profiled frames; a keys-file line's count, 1 when it gives none).
struct KeyUse {
  PermutationKey key;
  uint64_t uses = 1;
};

struct KeyMapping {
  PermutationKey requested;
  uint64_t uses = 0;
  PermutationKey served_by;  ///< the built key the runtime's rule picks (an übershader if none)
};

struct MergedKeySet {
  PermutationKey mode;
  std::vector<PermutationKey> keys;  ///< what to build besides the übershader: canonical, ascending
  std::vector<KeyMapping> map;       ///< every requested key, by descending use
  uint64_t added_cost = 0;           ///< sum over uses of (served kernel's cost - own kernel's cost)
};

/// Merges `requested` (keys of `mode`, or keys without specular code, which every mode shares)
/// until at most max_keys remain besides the übershader: the rarest key goes into the partner that
/// adds the least estimated cost (uses x features.def Weight of the bits the merged kernel adds,
/// on both sides), the übershader being one partner (the key is then left out). A merged kernel
/// is canonicalize(a | b), which serves both (canServe). max_keys >= the key count changes nothing.
MergedKeySet mergeKeySet(const std::vector<KeyUse>& requested, size_t max_keys, PermutationKey mode);

/// The key the runtime resolves `key` to among `built` plus the übershader of `mode`, by its own
/// rule (permutations/superset_rule.h, which OverlayCache::resolveEntry calls too): itself if
/// built, else the cheapest built superset cheaper than the übershader, else the übershader.
PermutationKey servingKey(const std::vector<PermutationKey>& built, PermutationKey key, PermutationKey mode);

/// The "key_map.json" text of a merged build: per mode, every requested key, its uses and the key
/// that serves it.
std::string keyMapJson(const std::vector<MergedKeySet>& sets, size_t max_keys);

}  // namespace tileshade::build
