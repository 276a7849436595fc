// tests/test_superset_rule.cpp — the key resolution rule both the runtime's overlay cache and
// `build --max-keys` call (permutations/superset_rule.h): exact key, cheapest superset cheaper
// than the übershader, ties by code size then order, else the übershader; and the kernel cost.
#include <catch2/catch.hpp>

#include "permutations/superset_rule.h"

namespace tileshade::test {
namespace {

PermutationKey keyOf(std::initializer_list<Feature> fs) {
  PermutationKey k;
  for (Feature f : fs) k.set(f);
  return k;
}

const PermutationKey kNeeded = keyOf({Feature::MatStandard, Feature::LightPoint, Feature::DiffuseOnlyLights});
const PermutationKey kWithSpot =
    keyOf({Feature::MatStandard, Feature::LightPoint, Feature::LightSpot, Feature::DiffuseOnlyLights});
const PermutationKey kWithClip =
    keyOf({Feature::MatStandard, Feature::LightPoint, Feature::DiffuseOnlyLights, Feature::ClipPlanes});
const PermutationKey kWithBoth = keyOf({Feature::MatStandard, Feature::LightPoint, Feature::LightSpot,
                                        Feature::DiffuseOnlyLights, Feature::ClipPlanes});
const PermutationKey kNoPoint = keyOf({Feature::MatStandard, Feature::LightSpot, Feature::DiffuseOnlyLights});

}  // namespace

TEST_CASE("superset rule: the exact key wins over a cheaper superset offered before it") {
  SupersetChoice c(kNeeded, 100);
  CHECK_FALSE(c.offer(0, kWithSpot, 1));
  CHECK(c.offer(1, kNeeded, 50));
  CHECK(c.exact());
  CHECK(c.index() == 1);
  CHECK(c.offer(2, kWithClip, 0));  // nothing is offered after the exact key
  CHECK(c.index() == 1);
}

TEST_CASE("superset rule: the cheapest serving superset below the übershader's cost, never one that cannot serve") {
  SupersetChoice c(kNeeded, 10);
  c.offer(0, kNoPoint, 1);    // lacks LightPoint: cannot serve
  c.offer(1, kWithSpot, 10);  // as dear as the übershader: no better than it
  CHECK(c.index() == -1);
  c.offer(2, kWithClip, 7);
  c.offer(3, kWithBoth, 4);
  c.offer(4, kWithSpot, 6);
  CHECK_FALSE(c.exact());
  CHECK(c.index() == 3);
}

TEST_CASE("superset rule: on equal cost the smaller code wins, then the one offered first") {
  SupersetChoice c(kNeeded, 10);
  c.offer(0, kWithSpot, 5, 900);
  c.offer(1, kWithClip, 5, 300);
  c.offer(2, kWithBoth, 5, 300);
  CHECK(c.index() == 1);
}

TEST_CASE("superset rule: a kernel's cost is the sum of its features' Weight column") {
  // features.def: MatStandard 1, LightPoint 2, DiffuseOnlyLights 1, LightSpot 3, SpecSg 0.
  CHECK(estimatedKernelCost(PermutationKey{}) == 0u);
  CHECK(estimatedKernelCost(kNeeded) == 4u);
  CHECK(estimatedKernelCost(kWithSpot) == 7u);
  CHECK(estimatedKernelCost(keyOf({Feature::SpecSg})) == 0u);
}

}  // namespace tileshade::test
