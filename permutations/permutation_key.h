// permutations/permutation_key.h — the permutation key: a feature bit set expanded from features.def.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "permutations/contracts.h"

namespace tileshade {

enum class FeatureKind : uint8_t { Presence, Mode, Retired };
/// What a feature is about (features.def's Group column); the canonical form works on groups.
enum class FeatureGroup : uint8_t { Material, LightType, LightStyle, Surface, Mode };

/// One bit per row of permutations/features.def, numbered by its Bit column.
enum class Feature : uint8_t {
#define PERM_FEATURE(Name, Bit, Macro, Kind, Group, MaterialId, Weight, Live, Else, Desc) Name = Bit,
#include "permutations/features.def"
};

/// Where a feature's code can change a kernel's output (features.def's Live column): it is live in
/// a key that holds every feature of all_of and, when any_of_group is set, some feature of that
/// group; where it is live and the key holds a feature of implied_by, its code comes with that one.
struct FeatureLiveness {
  uint32_t all_of = 0;
  bool has_any_of_group = false;
  FeatureGroup any_of_group = FeatureGroup::Material;
  uint32_t implied_by = 0;
};

struct FeatureInfo {
  Feature feature;
  int bit;
  const char* name;   ///< e.g. "MatSkin"
  const char* macro;  ///< e.g. "PERM_MAT_SKIN"
  FeatureKind kind;
  FeatureGroup group;
  int material_id;    ///< the G-buffer material id a Material row detects; -1 otherwise
  uint32_t weight;    ///< relative per-pixel cost of the feature's code (superset choice)
  FeatureLiveness live;
  uint32_t else_bits;  ///< where a dropped bit's lights fall back to (0: nowhere)
  const char* description;
};

namespace feature_table_detail {
constexpr FeatureKind PRESENCE = FeatureKind::Presence, MODE = FeatureKind::Mode, RETIRED = FeatureKind::Retired;
constexpr FeatureGroup MATERIAL = FeatureGroup::Material, LIGHT_TYPE = FeatureGroup::LightType,
                       LIGHT_STYLE = FeatureGroup::LightStyle, SURFACE = FeatureGroup::Surface;
// MODE is both a kind and a group: the Group column's MODE maps here.
struct GroupOrMode {
  FeatureGroup g;
  constexpr GroupOrMode(FeatureGroup x) : g(x) {}
  constexpr GroupOrMode(FeatureKind) : g(FeatureGroup::Mode) {}
};
// The Live and Else columns: feature names joined by '|', groups by name, NONE for no feature.
struct FeatureMask {
  uint32_t bits = 0;
  constexpr FeatureMask() = default;
  constexpr FeatureMask(Feature f) : bits(1u << unsigned(f)) {}
  friend constexpr FeatureMask operator|(FeatureMask a, FeatureMask b) {
    FeatureMask m;
    m.bits = a.bits | b.bits;
    return m;
  }
};
constexpr FeatureMask operator|(Feature a, Feature b) { return FeatureMask(a) | FeatureMask(b); }
inline constexpr FeatureMask NONE{};
struct LiveBuilder {
  FeatureLiveness l;
  constexpr LiveBuilder withAllOf(FeatureMask m) const {
    LiveBuilder b = *this;
    b.l.all_of |= m.bits;
    return b;
  }
  constexpr LiveBuilder withAnyOf(FeatureGroup g) const {
    LiveBuilder b = *this;
    b.l.has_any_of_group = true;
    b.l.any_of_group = g;
    return b;
  }
  constexpr LiveBuilder impliedByAnyOf(FeatureMask m) const {
    LiveBuilder b = *this;
    b.l.implied_by |= m.bits;
    return b;
  }
};
inline constexpr LiveBuilder ALWAYS{};
using enum Feature;
struct Row {
  int bit;
  FeatureKind kind;
  FeatureGroup group;
  int material_id;
  uint32_t weight;
  FeatureLiveness live;
  uint32_t else_bits;
};
inline constexpr Row kRows[] = {
#define PERM_FEATURE(Name, Bit, Macro, Kind, Group, MaterialId, Weight, Live, Else, Desc) \
  {Bit, Kind, GroupOrMode(Group).g, MaterialId, Weight, (Live).l, FeatureMask(Else).bits},
#include "permutations/features.def"
};
constexpr int maxBit() {
  int m = -1;
  for (const Row& r : kRows) m = r.bit > m ? r.bit : m;
  return m;
}
constexpr uint32_t groupBits(FeatureGroup g) {
  uint32_t m = 0;
  for (const Row& r : kRows)
    if (r.kind != RETIRED && r.group == g) m |= 1u << r.bit;
  return m;
}
}  // namespace feature_table_detail

/// Bits in use (the highest Bit + 1): the runtime's per-key tables have kKeySpace entries.
inline constexpr int kFeatureBits = feature_table_detail::maxBit() + 1;
inline constexpr uint32_t kKeySpace = 1u << kFeatureBits;
static_assert(kFeatureBits <= 20, "per-key tables (kKeySpace entries) would be too large: revisit them");

/// The bits of one group of features.def (retired rows excluded).
constexpr uint32_t featureGroupBits(FeatureGroup g) { return feature_table_detail::groupBits(g); }

/// Material id (GB2 byte 3) -> its feature bit; ids no row names are MatStandard.
constexpr uint32_t materialFeatureBit(uint32_t material_id) {
  for (const feature_table_detail::Row& r : feature_table_detail::kRows)
    if (r.group == FeatureGroup::Material && r.kind != FeatureKind::Retired && r.material_id == int(material_id))
      return 1u << r.bit;
  return 1u << unsigned(Feature::MatStandard);
}
/// True when every material row's id equals its bit (the scan then shifts instead of looking up).
constexpr bool materialIdsAreBits() {
  for (const feature_table_detail::Row& r : feature_table_detail::kRows)
    if (r.group == FeatureGroup::Material && r.material_id != r.bit) return false;
  return true;
}
/// The largest material id a row names, + 1.
constexpr uint32_t materialIdCount() {
  int m = -1;
  for (const feature_table_detail::Row& r : feature_table_detail::kRows)
    if (r.group == FeatureGroup::Material) m = r.material_id > m ? r.material_id : m;
  return uint32_t(m + 1);
}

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

/// Whether feature f's code can change the output of the kernel of `key` (features.def's Live).
bool featureIsLive(const FeatureInfo& f, PermutationKey key);

/// Collapses features that cannot change the code (like Unreal's RemapPermutation), from the
/// Live and Else columns of features.def, to a fixpoint:
///  - a bit that is not live in the key is dropped, and its Else feature set instead (e.g. no
///    lights: no light styles and no material code but emission; no specular pixels or no
///    specular lights: no specular code, the SpecSg mode off, specular lights diffuse-only);
///  - a live bit implied by another (its code comes with that feature's #if) is set (e.g.
///    MatStandard beside MatEmissive, MatTranslucent or MatFoliage);
///  - no material at all (an all-sky subtile) -> nothing but Sky.
/// The runtime classifies, then canonicalises; the build tool builds canonical keys only.
PermutationKey canonicalize(PermutationKey key);
bool isCanonical(PermutationKey key);

/// True when a kernel built for `built` computes exactly the output of `needed`'s kernel:
/// built's presences a superset of needed's, and every mode equal where it is live in needed.
bool canServe(PermutationKey built, PermutationKey needed);

/// "MatStandard|LightPoint|SpecularAlbedo" (table order); "none" for the empty key.
std::string keyToNames(PermutationKey key);
/// Stable short id "k" + 4 hex digits of the bits, used in file names.
std::string keyToId(PermutationKey key);
/// Parses names separated by '|', ',' or '+', or a number (decimal or 0x hex), or an id "k00ff".
std::optional<PermutationKey> parseKey(std::string_view text, std::string* err);

/// -DPERM_X=0|1 for every feature of the table, in table order.
std::vector<std::string> keyToDefines(PermutationKey key);

/// Keys are at most kKeySpace: the index of a per-key table (a key with bits outside it is a bug).
inline uint32_t keyIndex(PermutationKey key) {
  TS_DASSERT((key.bits & ~(kKeySpace - 1u)) == 0u);
  return key.bits & (kKeySpace - 1u);
}

/// FNV-1a hash of the table's rows (bit, name, macro, kind, group, material id, Live, Else): changes whenever
/// the table's meaning does (the weights only steer superset choice and are left out).
uint64_t featureTableHash();
/// The same hash over any rows (featureTableHash() is this over featureTable()).
uint64_t featureTableHash(const std::vector<FeatureInfo>& rows);

}  // namespace tileshade
