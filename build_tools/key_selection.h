// build_tools/key_selection.h — which permutation keys a build compiles: from a keys file, from
// profiling scenes, or every canonical key; always the übershaders; canonicalised, de-duplicated.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "permutations/permutation_key.h"

namespace tileshade::build {

/// `--all` builds at most this many keys unless --max raises it.
constexpr size_t kDefaultMaxAllKeys = 4096;

/// The mode keys of --spec exact|sg|both.
bool parseSpecModes(const std::string& spec, std::vector<PermutationKey>* modes, std::string* err);

/// One key as a keys-file line writes it (feature names A|B|C, a number, an id k0241, or `uber`,
/// `uber-exact`, `uber-sg` for the übershaders), appended to *out; false with *err when unknown.
bool parseKeyWord(const std::string& word, std::vector<PermutationKey>* out, std::string* err);

/// Reads one key per line (feature names A|B|C, a number, or an id k0241; '#' starts a comment;
/// blank lines ignored; `uber`, `uber-exact`, `uber-sg` name the übershaders), optionally followed
/// by how often the key is used (up to 15 decimal digits, 1 to kMaxKeyUses; 1 when absent), the weight
/// `build --max-keys` merges by (`render --stats`'s `subtiles_per_key` gives such counts). An
/// unknown name, a bad count or a third word fails with the file and line. `uses`, when not null,
/// is made as long as *out, keys already in *out counting 1, and gets each appended key's count.
bool readKeysFile(const std::string& path, std::vector<PermutationKey>* out, std::string* err,
                  std::vector<uint64_t>* uses = nullptr);
/// The largest use count a keys-file line may give: 2^32, far above any frame's subtiles, and small
/// enough that a 16 MiB keys file's counts times the features' weights stay far below 2^64 in the
/// merge's sums (build_tools/key_set_merge.cpp).
constexpr uint64_t kMaxKeyUses = uint64_t(1) << 32;

/// Every canonical key whose mode is one of `modes`, ascending.
std::vector<PermutationKey> allCanonicalKeys(const std::vector<PermutationKey>& modes);

/// The size of the whole key space (2^presence features x modes) and how many of it are
/// canonical (the funnel's first two lines).
uint64_t keySpaceSize();
uint64_t canonicalKeySpaceSize();

struct KeySelection {
  std::vector<PermutationKey> keys;  ///< canonical, unique, ascending
  size_t given = 0;                  ///< keys as requested (all sources, before de-duplication)
  size_t from_file = 0, from_profile = 0, from_all = 0, uber = 0;
  size_t before_merge = 0;           ///< --max-keys: distinct canonical keys before merging (0: none)
};

/// Adds keys (canonicalising them); call finish() once after the last add.
void addKeys(KeySelection* sel, const std::vector<PermutationKey>& keys);
/// Adds uberKey(mode) for every mode, sorts and de-duplicates.
void finishSelection(KeySelection* sel, const std::vector<PermutationKey>& modes);

}  // namespace tileshade::build
