// permutations/permutation_key.cpp — key names, ids, defines, canonical form and superset rules.
#include "permutations/permutation_key.h"

#include <cctype>
#include <cstdlib>

#include "command_line/closest_name.h"
#include "permutations/content_hash.h"

namespace tileshade {

namespace {
using namespace feature_table_detail;

constexpr uint32_t bit(Feature f) { return 1u << unsigned(f); }

// Compile-time checks of the table.
constexpr bool bitsAreUnique() {
  uint32_t seen = 0;
  for (const Row& r : kRows) {
    if (r.bit < 0 || r.bit >= 32 || (seen >> r.bit) & 1u) return false;
    seen |= 1u << r.bit;
  }
  return true;
}
static_assert(bitsAreUnique(), "features.def: bits must be unique and below 32");
constexpr bool materialColumnsAgree() {
  uint32_t ids = 0;
  for (const Row& r : kRows) {
    const bool material = r.group == FeatureGroup::Material;
    if (material != (r.material_id >= 0) || r.material_id > 255) return false;
    if (material && r.kind != FeatureKind::Presence) return false;
    if (material && r.material_id < 32 && ((ids >> r.material_id) & 1u)) return false;
    if (material && r.material_id < 32) ids |= 1u << r.material_id;
  }
  return true;
}
static_assert(materialColumnsAgree(),
              "features.def: Material rows (and only they) name a unique id 0..255 and are PRESENCE");
constexpr bool modesAreModes() {
  for (const Row& r : kRows)
    if ((r.kind == FeatureKind::Mode) != (r.group == FeatureGroup::Mode)) return false;
  return true;
}
static_assert(modesAreModes(), "features.def: Kind MODE and Group MODE go together");

// master_shader/light_types.def: ids dense from 0, each row naming a distinct LIGHT_TYPE feature,
// and every LIGHT_TYPE feature named by a row.
constexpr bool lightTypesMatchFeatures() {
  uint32_t named = 0;
  unsigned next_id = 0;
  bool ok = true;
#define TS_LIGHT_TYPE(Name, UPPER, Id, Feature_, json, Desc) \
  ok = ok && (Id) == next_id++ && !((named >> unsigned(Feature::Feature_)) & 1u); \
  named |= 1u << unsigned(Feature::Feature_);
#include "master_shader/light_types.def"
  return ok && named == featureGroupBits(FeatureGroup::LightType);
}
static_assert(lightTypesMatchFeatures(),
              "light_types.def and features.def's LIGHT_TYPE rows disagree (ids dense from 0, one feature each)");

constexpr uint32_t kMaterialBits = featureGroupBits(FeatureGroup::Material);

// The Live and Else columns as bit masks, resolved at compile time: canonicalize() runs once per
// subtile pass, so it reads these instead of the table.
struct LiveRule {
  uint32_t bit = 0, all_of = 0, any_of = 0, implied_by = 0, else_bits = 0;
  bool needs_any = false;  ///< live only with some bit of any_of
};
constexpr size_t kRowCount = sizeof(kRows) / sizeof(kRows[0]);
struct LiveRules {
  LiveRule rule[kRowCount];
  size_t count = 0;
  uint32_t all_bits = 0;  ///< presence and mode bits (not retired)
};
constexpr LiveRules makeLiveRules() {
  LiveRules rs;
  for (const Row& r : kRows) {
    if (r.kind == RETIRED) continue;
    LiveRule& x = rs.rule[rs.count++];
    x.bit = 1u << r.bit;
    x.all_of = r.live.all_of;
    x.needs_any = r.live.has_any_of_group;
    x.any_of = r.live.has_any_of_group ? groupBits(r.live.any_of_group) : 0u;
    x.implied_by = r.live.implied_by;
    x.else_bits = r.else_bits;
    rs.all_bits |= x.bit;
  }
  return rs;
}
constexpr LiveRules kLiveRules = makeLiveRules();
}  // namespace

const std::vector<FeatureInfo>& featureTable() {
  static const std::vector<FeatureInfo> table = {
#define PERM_FEATURE(Name, Bit, Macro, Kind, Group, MaterialId, Weight, Live, Else, Desc) \
  {Feature::Name, Bit, #Name, #Macro, Kind, GroupOrMode(Group).g, MaterialId, Weight, (Live).l, FeatureMask(Else).bits, Desc},
#include "permutations/features.def"
  };
  return table;
}

const FeatureInfo* findFeatureByName(std::string_view name) {
  for (const FeatureInfo& f : featureTable())
    if (name == f.name || name == f.macro) return &f;
  return nullptr;
}

const FeatureInfo* findFeatureByMacro(std::string_view macro) {
  for (const FeatureInfo& f : featureTable())
    if (macro == f.macro) return &f;
  return nullptr;
}

static uint32_t bitsOfKind(FeatureKind kind) {
  uint32_t m = 0;
  for (const FeatureInfo& f : featureTable())
    if (f.kind == kind) m |= 1u << f.bit;
  return m;
}

uint32_t allFeatureBits() { return bitsOfKind(PRESENCE) | bitsOfKind(MODE); }
uint32_t presenceBits() { return bitsOfKind(PRESENCE); }
uint32_t modeBits() { return bitsOfKind(MODE); }

PermutationKey uberKey(PermutationKey mode) {
  return PermutationKey{presenceBits() | (mode.bits & modeBits())};
}

bool featureIsLive(const FeatureInfo& f, PermutationKey key) {
  const FeatureLiveness& l = f.live;
  if ((key.bits & l.all_of) != l.all_of) return false;
  return !l.has_any_of_group || (key.bits & featureGroupBits(l.any_of_group)) != 0u;
}

PermutationKey canonicalize(PermutationKey key) {
  uint32_t b = key.bits & kLiveRules.all_bits;
  // Each round reads the whole key before changing it, so a pair that needs each other (specular
  // lights and specular pixels) goes together; a round only drops bits or sets implied ones, and
  // an Else bit is itself checked the next round: a few rounds reach the fixpoint.
  for (int round = 0; round < kFeatureBits + 1; ++round) {
    if (!(b & kMaterialBits)) return PermutationKey{b & bit(Feature::Sky)};
    uint32_t drop = 0, set = 0;
    for (size_t i = 0; i < kLiveRules.count; ++i) {
      const LiveRule& r = kLiveRules.rule[i];
      const bool live = (b & r.all_of) == r.all_of && (!r.needs_any || (b & r.any_of));
      if ((b & r.bit) && !live) {
        drop |= r.bit;
        set |= r.else_bits;
      } else if (!(b & r.bit) && live && (b & r.implied_by)) {
        set |= r.bit;
      }
    }
    const uint32_t next = (b & ~drop) | (set & ~drop);
    if (next == b) break;
    b = next;
  }
  if (!(b & kMaterialBits)) return PermutationKey{b & bit(Feature::Sky)};
  return PermutationKey{b};
}

bool isCanonical(PermutationKey key) { return canonicalize(key) == key; }

bool canServe(PermutationKey built, PermutationKey needed) {
  const uint32_t p = presenceBits();
  if ((needed.bits & p) & ~(built.bits & p)) return false;
  // A mode selects a formula only where its code is live in the needed kernel (without specular
  // code the specular mode cannot change the output).
  for (const FeatureInfo& f : featureTable())
    if (f.kind == FeatureKind::Mode && featureIsLive(f, needed) &&
        ((built.bits ^ needed.bits) & (1u << f.bit)))
      return false;
  return true;
}

std::string keyToNames(PermutationKey key) {
  std::string s;
  for (const FeatureInfo& f : featureTable()) {
    if (!((key.bits >> f.bit) & 1u)) continue;
    if (!s.empty()) s += '|';
    s += f.name;
  }
  return s.empty() ? "none" : s;
}

std::string keyToId(PermutationKey key) {
  static const char* hex = "0123456789abcdef";
  std::string s = "k";
  const int digits = key.bits > 0xFFFFu ? 8 : 4;
  for (int i = digits - 1; i >= 0; --i) s += hex[(key.bits >> (4 * i)) & 0xFu];
  return s;
}

std::optional<PermutationKey> parseKey(std::string_view text, std::string* err) {
  auto trim = [](std::string_view v) {
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '\r')) v.remove_suffix(1);
    return v;
  };
  text = trim(text);
  if (text.empty()) {
    *err = "empty key";
    return std::nullopt;
  }
  // strtoull stops at a NUL: "1\0junk" would otherwise be read as key 1.
  if (text.find('\0') != std::string_view::npos) {
    *err = "key contains a NUL byte";
    return std::nullopt;
  }
  const bool numeric = (text[0] >= '0' && text[0] <= '9') ||
                       (text.size() > 1 && text[0] == 'k' && std::isxdigit((unsigned char)text[1]) &&
                        text.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string_view::npos);
  if (numeric) {
    const std::string s(text[0] == 'k' ? text.substr(1) : text);
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s.c_str(), &end, text[0] == 'k' ? 16 : 0);
    if (*end != '\0' || v > 0xFFFFFFFFull || (v & ~uint64_t(allFeatureBits()))) {
      *err = "key '" + std::string(text) + "' has bits outside the feature table";
      return std::nullopt;
    }
    return PermutationKey{uint32_t(v)};
  }
  if (text == "none") return PermutationKey{0};
  PermutationKey key;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find_first_of("|,+", start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view name = trim(text.substr(start, end - start));
    const FeatureInfo* f = findFeatureByName(name);
    if (!f || f->kind == FeatureKind::Retired) {
      std::vector<std::string> names;
      for (const FeatureInfo& known : featureTable())
        if (known.kind != FeatureKind::Retired) names.push_back(known.name);
      *err = "unknown feature '" + std::string(name) + "' in key '" + std::string(text) + "'" +
             command_line::didYouMean(name, names);
      return std::nullopt;
    }
    key.set(f->feature);
    start = end + 1;
  }
  return key;
}

std::vector<std::string> keyToDefines(PermutationKey key) {
  std::vector<std::string> d;
  for (const FeatureInfo& f : featureTable())
    d.push_back(std::string("-D") + f.macro + "=" + (((key.bits >> f.bit) & 1u) ? "1" : "0"));
  return d;
}

uint64_t featureTableHash() { return featureTableHash(featureTable()); }

uint64_t featureTableHash(const std::vector<FeatureInfo>& rows) {
  uint64_t h = kFnv1a64Offset;
  auto mix = [&h](std::string_view s) {
    static constexpr unsigned char kDelimiter = 0xFFu;
    h = fnv1a64(&kDelimiter, 1, fnv1a64(s.data(), s.size(), h));
  };
  for (const FeatureInfo& f : rows) {
    mix(std::to_string(f.bit));
    mix(f.name);
    mix(f.macro);
    mix(std::to_string(int(f.kind)));
    mix(std::to_string(int(f.group)));
    mix(std::to_string(f.material_id));
    // The Live and Else columns decide which keys are canonical.
    mix(std::to_string(f.live.all_of) + "/" + std::to_string(f.live.has_any_of_group) + "/" +
        std::to_string(int(f.live.any_of_group)) + "/" + std::to_string(f.live.implied_by) + "/" +
        std::to_string(f.else_bits));
  }
  return h;
}

}  // namespace tileshade
