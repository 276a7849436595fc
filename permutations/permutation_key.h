// permutations/permutation_key.h — the permutation key: a feature bit set expanded from features.def.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tileshade {

enum class FeatureKind : uint8_t { Presence, Mode, Retired };

/// One bit per row of permutations/features.def, numbered by its Bit column.
enum class Feature : uint8_t {
#define PERM_FEATURE(Name, Bit, Macro, Kind, Desc) Name = Bit,
#include "permutations/features.def"
};

struct FeatureInfo {
  Feature feature;
  int bit;
  const char* name;   ///< e.g. "MatSkin"
  const char* macro;  ///< e.g. "PERM_MAT_SKIN"
  FeatureKind kind;
  const char* description;
};

/// Every row of the table, in table order.
const std::vector<FeatureInfo>& featureTable();
const FeatureInfo* findFeatureByName(std::string_view name);   ///< by Name or Macro
const FeatureInfo* findFeatureByMacro(std::string_view macro);

/// A permutation key. Bits not in the table are never set in a valid key.
struct PermutationKey {
  uint32_t bits = 0;

  constexpr bool has(Feature f) const { return (bits >> unsigned(f)) & 1u; }
  constexpr void set(Feature f, bool on = true) {
    bits = on ? (bits | (1u << unsigned(f))) : (bits & ~(1u << unsigned(f)));
  }
  friend constexpr bool operator==(PermutationKey a, PermutationKey b) { return a.bits == b.bits; }
  friend constexpr bool operator<(PermutationKey a, PermutationKey b) { return a.bits < b.bits; }
};

/// Masks over the table.
uint32_t allFeatureBits();
uint32_t presenceBits();
uint32_t modeBits();

/// The übershader for a mode key: every presence feature on, the modes of `mode`.
PermutationKey uberKey(PermutationKey mode);

/// Collapses features that cannot change the output (like Unreal's RemapPermutation):
///  - no lights of any type -> no lighting-style features;
///  - no specular lights or no specular pixels -> no specular code: SpecularLights and
///    SpecularAlbedo off (every light then shades as diffuse-only), and the SpecSg mode off;
///  - no material at all (all-sky) -> nothing but Sky.
/// The runtime classifies, then canonicalises; the build tool builds canonical keys only.
PermutationKey canonicalize(PermutationKey key);
bool isCanonical(PermutationKey key);

/// True when a kernel built for `built` computes exactly the output of `needed`'s kernel:
/// modes equal and built's presences a superset of needed's.
bool canServe(PermutationKey built, PermutationKey needed);

/// "MatStandard|LightPoint|SpecularAlbedo" (table order); "none" for the empty key.
std::string keyToNames(PermutationKey key);
/// Stable short id "k" + 4 hex digits of the bits, used in file names.
std::string keyToId(PermutationKey key);
/// Parses names separated by '|', ',' or '+', or a number (decimal or 0x hex), or an id "k00ff".
std::optional<PermutationKey> parseKey(std::string_view text, std::string* err);

/// -DPERM_X=0|1 for every feature of the table, in table order.
std::vector<std::string> keyToDefines(PermutationKey key);

/// FNV-1a hash of the table's rows (bit, name, macro, kind): changes whenever the table does.
uint64_t featureTableHash();

}  // namespace tileshade
