// tests/test_light_loop_subtile.cpp — the subtile the bench's per-light-quad rows time: every
// (light, quad) pair of its live quads is shaded, none skipped, in the übershader and the static one.

#include <catch2/catch.hpp>

#include "overlay_runtime/kernel_resolver.h"
#include "overlay_runtime/synthetic_subtile.h"
#include "permutations/kernel_isa.h"
#include "scene/gbuffer.h"

using namespace tileshade;

TEST_CASE("bench: the light-loop subtile shades every light on every live pixel of every live quad, skipping none", "[bench]") {
  PermutationKey diffuse;
  for (Feature f : {Feature::MatStandard, Feature::LightPoint, Feature::DiffuseOnlyLights}) diffuse.set(f, true);
  PermutationKey specular = diffuse;
  specular.set(Feature::DiffuseOnlyLights, false);
  specular.set(Feature::SpecularLights, true);
  specular.set(Feature::SpecularAlbedo, true);
  const bool spec = GENERATE(false, true);
  const bool static_uber = GENERATE(false, true);
  INFO((spec ? "specular" : "diffuse-only") << (static_uber ? ", static übershader" : ", übershader"));
  const uint32_t n = 7;
  const SyntheticSubtile st = makeLightLoopSubtile(spec ? specular : diffuse, n);
  REQUIRE(st.lights[TS_LIGHT_POINT].size() == n);
  uint64_t live_pixels = 0;
  for (uint32_t y = 0; y < TS_SUBTILE_H; ++y)
    for (uint32_t x = 0; x < TS_SUBTILE_W; ++x) live_pixels += st.planes[TS_GBZ][y * TS_TILE_SIZE + x] < kSkyThreshold;
  REQUIRE(live_pixels > 0);
  const KernelIsa isa = bestCpuIsa();
  const ts_KernelEntry entry = static_uber ? staticUberKernel(isa) : uberKernel(isa, false);
  const ts_KernelCounters c = runOnSyntheticSubtile(entry, st).counters;
  CHECK(c.light_quads_tested == uint64_t(n) * c.quads_shaded);
  CHECK(c.light_quads_att_skipped == 0);
  CHECK(c.lit_light_pixels == uint64_t(n) * live_pixels);
}
