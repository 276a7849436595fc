// tests/test_key_rules.cpp — unit tests of the permutation bridge over the whole key space: the
// canonical form, the superset rule, key spellings, and the classifier's mapping to feature bits.
#include <functional>

#include <catch2/catch.hpp>

#include "overlay_runtime/subtile_classifier.h"
#include "permutations/permutation_key.h"

using namespace tileshade;

namespace {

constexpr uint32_t bitOf(Feature f) { return 1u << unsigned(f); }

/// Every key the table can spell (all subsets of its bits): 2^16 today.
std::vector<PermutationKey> everyKey() {
  const uint32_t all = allFeatureBits();
  std::vector<PermutationKey> keys;
  for (uint32_t b = 0; b < kKeySpace; ++b)
    if ((b & ~all) == 0) keys.push_back(PermutationKey{b});
  return keys;
}

}  // namespace

TEST_CASE("key rules: the key space holds every table bit and keyIndex is the identity on it") {
  CHECK(kKeySpace == (1u << kFeatureBits));
  CHECK((allFeatureBits() & ~(kKeySpace - 1u)) == 0u);
  for (const FeatureInfo& f : featureTable()) CHECK(f.bit < kFeatureBits);
  CHECK(keyIndex(uberKey(PermutationKey{})) == uberKey(PermutationKey{}).bits);
}

TEST_CASE("key rules: canonicalize is idempotent over the whole key space") {
  for (PermutationKey k : everyKey()) {
    const PermutationKey c = canonicalize(k);
    INFO(keyToNames(k) << " -> " << keyToNames(c));
    REQUIRE(canonicalize(c) == c);
    REQUIRE(isCanonical(c));
  }
}

TEST_CASE("key rules: canonicalize removes only dead bits and sets only diffuse-only and implied standard") {
  // The rules written out here independently of features.def's Live column (master_shader's #if
  // nesting): light styles and every material but emission need a light; specular code needs
  // both specular lights and specular pixels, the sg mode needs specular code; dropped specular
  // lights become diffuse-only; standard's kd code is the #if emissive, translucent and foliage
  // open too; no material at all is an all-sky subtile.
  const uint32_t materials = featureGroupBits(FeatureGroup::Material);
  const uint32_t types = featureGroupBits(FeatureGroup::LightType);
  const uint32_t styles = featureGroupBits(FeatureGroup::LightStyle);
  const uint32_t lit_materials = materials & ~bitOf(Feature::MatEmissive);
  const uint32_t standard_too = bitOf(Feature::MatEmissive) | bitOf(Feature::MatTranslucent) | bitOf(Feature::MatFoliage);
  for (PermutationKey k : everyKey()) {
    const uint32_t c = canonicalize(k).bits;
    INFO(keyToNames(k) << " -> " << keyToNames(PermutationKey{c}));
    const uint32_t added = c & ~k.bits;
    const bool lit = (k.bits & types) != 0u;
    const bool specular_code = lit && (k.bits & bitOf(Feature::SpecularLights)) && (k.bits & bitOf(Feature::SpecularAlbedo));
    uint32_t expected = k.bits;
    if (!lit) expected &= ~(styles | lit_materials);
    if (!specular_code) {
      if (expected & bitOf(Feature::SpecularLights)) expected |= bitOf(Feature::DiffuseOnlyLights);
      expected &= ~(bitOf(Feature::SpecularLights) | bitOf(Feature::SpecularAlbedo) | bitOf(Feature::SpecSg));
    }
    if (lit && (k.bits & standard_too)) expected |= bitOf(Feature::MatStandard);
    if (!(expected & materials)) expected &= bitOf(Feature::Sky);  // all sky: nothing else runs
    REQUIRE(c == expected);
    REQUIRE((added & ~(bitOf(Feature::DiffuseOnlyLights) | bitOf(Feature::MatStandard))) == 0u);
  }
}

TEST_CASE("key rules: the superset rule: presences must be a superset, modes equal where specular code runs") {
  PermutationKey sg;
  sg.set(Feature::SpecSg);
  const PermutationKey uber_exact = uberKey(PermutationKey{}), uber_sg = uberKey(sg);
  const uint32_t presence = presenceBits();
  for (PermutationKey k : everyKey()) {
    const PermutationKey c = canonicalize(k);
    if (c != k) continue;  // canonical keys only: what the runtime asks for
    INFO(keyToNames(c));
    REQUIRE(canServe(c, c));
    const bool specular_code = c.has(Feature::SpecularLights) && c.has(Feature::SpecularAlbedo);
    // The übershader of the key's own mode serves it; the other mode only when no specular code runs.
    REQUIRE(canServe(c.has(Feature::SpecSg) ? uber_sg : uber_exact, c));
    REQUIRE(canServe(c.has(Feature::SpecSg) ? uber_exact : uber_sg, c) == !specular_code);
    // Dropping any presence bit the key needs makes a kernel that cannot serve it.
    for (uint32_t bits = c.bits & presence; bits; bits &= bits - 1) {
      const PermutationKey fewer{uber_exact.bits & ~(bits & (0u - bits))};
      REQUIRE_FALSE(canServe(PermutationKey{fewer.bits | (c.bits & modeBits())}, c));
    }
  }
}

TEST_CASE("key rules: every canonical key reads back from its names, its id and its number") {
  for (PermutationKey k : everyKey()) {
    if (!isCanonical(k)) continue;
    std::string err;
    INFO(keyToNames(k));
    const auto by_names = parseKey(keyToNames(k), &err);
    const auto by_id = parseKey(keyToId(k), &err);
    const auto by_number = parseKey(std::to_string(k.bits), &err);
    REQUIRE(by_names);
    REQUIRE(by_id);
    REQUIRE(by_number);
    REQUIRE(*by_names == k);
    REQUIRE(*by_id == k);
    REQUIRE(*by_number == k);
  }
}

TEST_CASE("key rules: keyToDefines sets exactly the key's macros to 1, in table order") {
  PermutationKey k;
  k.set(Feature::MatSkin);
  k.set(Feature::LightSpot);
  k.set(Feature::Sky);
  const std::vector<std::string> d = keyToDefines(k);
  REQUIRE(d.size() == featureTable().size());
  for (size_t i = 0; i < d.size(); ++i) {
    const FeatureInfo& f = featureTable()[i];
    CHECK(d[i] == std::string("-D") + f.macro + (k.has(f.feature) ? "=1" : "=0"));
  }
}

TEST_CASE("key rules: the classifier maps each scan and light fact to its own feature bit") {
  SubtileScan scan;
  SubtileLightSummary lights;
  CHECK(classifySubtile(scan, lights, false).bits == 0u);
  scan.material_bits = bitOf(Feature::MatMetallic) | bitOf(Feature::MatEmissive);
  CHECK(classifySubtile(scan, lights, false).bits == scan.material_bits);
  struct Fact {
    std::function<void(SubtileScan&, SubtileLightSummary&)> set;
    Feature feature;
  };
  const std::vector<Fact> facts = {
      {[](SubtileScan&, SubtileLightSummary& l) { l.count[TS_LIGHT_POINT] = 3; }, Feature::LightPoint},
      {[](SubtileScan&, SubtileLightSummary& l) { l.count[TS_LIGHT_SPOT] = 1; }, Feature::LightSpot},
      {[](SubtileScan&, SubtileLightSummary& l) { l.count[TS_LIGHT_LINE] = 2; }, Feature::LightLine},
      {[](SubtileScan&, SubtileLightSummary& l) { l.diffuse_only = true; }, Feature::DiffuseOnlyLights},
      {[](SubtileScan&, SubtileLightSummary& l) { l.specular = true; }, Feature::SpecularLights},
      {[](SubtileScan&, SubtileLightSummary& l) { l.clip_planes = true; }, Feature::ClipPlanes},
      {[](SubtileScan&, SubtileLightSummary& l) { l.stencil = true; }, Feature::StencilMask},
      {[](SubtileScan& s, SubtileLightSummary&) { s.any_specular = true; }, Feature::SpecularAlbedo},
      {[](SubtileScan& s, SubtileLightSummary&) { s.any_sky = true; }, Feature::Sky},
  };
  for (const Fact& f : facts) {
    SubtileScan s = scan;
    SubtileLightSummary l;
    f.set(s, l);
    INFO(keyToNames(PermutationKey{bitOf(f.feature)}));
    CHECK(classifySubtile(s, l, false).bits == (scan.material_bits | bitOf(f.feature)));
  }
  CHECK(classifySubtile(scan, lights, true).bits == (scan.material_bits | bitOf(Feature::SpecSg)));
}

TEST_CASE("key rules: the feature table hash changes with every column that changes kernels, not with weights or text") {
  const std::vector<FeatureInfo> table = featureTable();
  const uint64_t base = featureTableHash(table);
  CHECK(base == featureTableHash());
  auto changed = [&](auto edit) {
    std::vector<FeatureInfo> rows = table;
    edit(rows[2]);
    return featureTableHash(rows) != base;
  };
  CHECK(changed([](FeatureInfo& f) { f.bit = 30; }));
  CHECK(changed([](FeatureInfo& f) { f.name = "Renamed"; }));
  CHECK(changed([](FeatureInfo& f) { f.macro = "PERM_RENAMED"; }));
  CHECK(changed([](FeatureInfo& f) { f.kind = FeatureKind::Retired; }));
  CHECK(changed([](FeatureInfo& f) { f.group = FeatureGroup::Surface; }));
  CHECK(changed([](FeatureInfo& f) { f.material_id = 77; }));
  CHECK_FALSE(changed([](FeatureInfo& f) { f.weight += 5; }));         // steers superset choice only
  CHECK_FALSE(changed([](FeatureInfo& f) { f.description = "other"; }));
  std::vector<FeatureInfo> swapped = table;
  std::swap(swapped[0], swapped[1]);
  CHECK(featureTableHash(swapped) != base);  // row order is part of the table
  std::vector<FeatureInfo> fewer(table.begin(), table.end() - 1);
  CHECK(featureTableHash(fewer) != base);
}
