// tests/test_key_set_merge.cpp — `build --max-keys N`'s merge (build_tools/key_set_merge.h): the
// merged set serves every requested key, N at or above the key count changes nothing, the rarest
// key goes where it adds least, N = 1 leaves the union, and the map names the runtime's choice.
#include <catch2/catch.hpp>

#include "build_tools/key_set_merge.h"
#include "overlay_runtime/catalog.h"

namespace tileshade::test {
namespace {

PermutationKey keyOf(std::initializer_list<Feature> fs) {
  PermutationKey k;
  for (Feature f : fs) k.set(f);
  return canonicalize(k);
}

using F = Feature;
const PermutationKey kBase = keyOf({F::MatStandard, F::LightPoint, F::DiffuseOnlyLights});
const PermutationKey kClip = keyOf({F::MatStandard, F::LightPoint, F::DiffuseOnlyLights, F::ClipPlanes});
const PermutationKey kSky = keyOf({F::MatStandard, F::LightPoint, F::DiffuseOnlyLights, F::Sky});
const PermutationKey kClipSky = keyOf({F::MatStandard, F::LightPoint, F::DiffuseOnlyLights, F::ClipPlanes, F::Sky});

const build::KeyMapping* mappingOf(const build::MergedKeySet& m, PermutationKey k) {
  for (const build::KeyMapping& x : m.map)
    if (x.requested == k) return &x;
  return nullptr;
}

}  // namespace

TEST_CASE("key-set merge: N at or above the key count builds exactly the requested keys") {
  const std::vector<build::KeyUse> uses = {{kBase, 100}, {kClip, 10}, {kSky, 1}};
  for (size_t n : {size_t(3), size_t(4), size_t(1000)}) {
    const build::MergedKeySet m = build::mergeKeySet(uses, n, PermutationKey{});
    CHECK(m.keys == std::vector<PermutationKey>{kBase, kClip, kSky});  // ascending bits
    for (const build::KeyMapping& x : m.map) CHECK(x.served_by == x.requested);
    CHECK(m.added_cost == 0u);
  }
}

TEST_CASE("key-set merge: the rarest key joins the partner that adds least weight x uses") {
  // Sky (1 use) with base (100 uses) would add Sky's weight to 100 subtiles; with clip (10 uses)
  // it adds ClipPlanes' weight (2) to its 1 subtile and Sky's (1) to clip's 10: 12 < 100, and
  // leaving it to the übershader adds the weight of every other feature to its subtile.
  const std::vector<build::KeyUse> uses = {{kBase, 100}, {kClip, 10}, {kSky, 1}};
  const build::MergedKeySet m = build::mergeKeySet(uses, 2, PermutationKey{});
  CHECK(m.keys == std::vector<PermutationKey>{kBase, kClipSky});
  REQUIRE(mappingOf(m, kSky));
  CHECK(mappingOf(m, kSky)->served_by == kClipSky);
  CHECK(mappingOf(m, kClip)->served_by == kClipSky);
  CHECK(mappingOf(m, kBase)->served_by == kBase);
  const uint64_t w_clip = estimatedKernelCost(kClip) - estimatedKernelCost(kBase);
  const uint64_t w_sky = estimatedKernelCost(kSky) - estimatedKernelCost(kBase);
  CHECK(m.added_cost == 1 * w_clip + 10 * w_sky);
  CHECK(m.map.front().requested == kBase);  // by descending use
}

TEST_CASE("key-set merge: N = 1 leaves one kernel that serves every requested key (here their union)") {
  const std::vector<build::KeyUse> uses = {{kBase, 100}, {kClip, 10}, {kSky, 1}};
  const build::MergedKeySet m = build::mergeKeySet(uses, 1, PermutationKey{});
  CHECK(m.keys == std::vector<PermutationKey>{kClipSky});
  for (const build::KeyMapping& x : m.map) CHECK(x.served_by == kClipSky);
}

TEST_CASE("key-set merge: every requested key of a real-sized set is served by the merged set, modes kept") {
  // Every canonical exact-mode key with a standard pixel and a point light, uses falling with the bits.
  std::vector<build::KeyUse> uses;
  PermutationKey sg;
  sg.set(F::SpecSg);
  for (uint32_t b = 0; b < kKeySpace; ++b) {
    const PermutationKey k{b};
    if (!isCanonical(k) || !k.has(F::MatStandard) || !k.has(F::LightPoint) || k.has(F::SpecSg)) continue;
    if (__builtin_popcount(b) > 6) continue;
    uses.push_back({k, uint64_t(1000 / (1 + __builtin_popcount(b)))});
  }
  REQUIRE(uses.size() > 64);
  for (size_t n : {size_t(64), size_t(16), size_t(4), size_t(1)}) {
    const build::MergedKeySet m = build::mergeKeySet(uses, n, PermutationKey{});
    INFO("N = " << n);
    CHECK(m.keys.size() <= n);
    CHECK(m.map.size() == uses.size());
    for (PermutationKey k : m.keys) CHECK(isCanonical(k));
    for (PermutationKey k : m.keys) CHECK_FALSE(k.has(F::SpecSg));
    for (const build::KeyMapping& x : m.map) {
      const bool built = x.served_by == uberKey(PermutationKey{}) ||
                         std::find(m.keys.begin(), m.keys.end(), x.served_by) != m.keys.end();
      CHECK(built);
      CHECK(canServe(x.served_by, x.requested));
    }
  }
}

TEST_CASE("key-set merge: the map's serving key is the runtime's rule: exact, cheapest superset, übershader") {
  const PermutationKey uber = uberKey(PermutationKey{});
  const std::vector<PermutationKey> built = {kClip, kSky, kClipSky};
  CHECK(build::servingKey(built, kClip, PermutationKey{}) == kClip);
  // base: clip (weight 2) and sky (weight 1) both serve it; sky is cheaper.
  CHECK(build::servingKey(built, kBase, PermutationKey{}) == kSky);
  const PermutationKey spot = keyOf({F::MatStandard, F::LightSpot, F::DiffuseOnlyLights});
  CHECK(build::servingKey(built, spot, PermutationKey{}) == uber);
}

}  // namespace tileshade::test
