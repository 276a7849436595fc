// tests/test_kernel_counters.cpp — the kernel's work counters say which (light, quad) pairs ran
// which part of the light loop: light_quads_specular counts the pairs that evaluated the lobe.
#include <cstring>
#include <vector>

#include <catch2/catch.hpp>

#include "overlay_runtime/kernel_resolver.h"
#include "overlay_runtime/synthetic_subtile.h"
#include "permutations/kernel_isa.h"

using namespace tileshade;

namespace {

PermutationKey specularKey() {
  PermutationKey k;
  for (Feature f : {Feature::MatStandard, Feature::LightPoint, Feature::SpecularLights, Feature::SpecularAlbedo})
    k.set(f, true);
  return k;
}

}  // namespace

TEST_CASE("light_quads_specular: none without specular albedo or with diffuse-only lights; every tested pair in the static übershader", "[kernel]") {
  const uint32_t n = 5;
  PermutationKey diffuse;
  for (Feature f : {Feature::MatStandard, Feature::LightPoint, Feature::DiffuseOnlyLights}) diffuse.set(f, true);
  // The specular subtile again, every light marked diffuse-only: the übershader skips its lobe.
  SyntheticSubtile diffuse_lights = makeLightLoopSubtile(specularKey(), n);
  for (ts_Light& l : diffuse_lights.lights[TS_LIGHT_POINT]) l.flags |= TS_LIGHT_FLAG_DIFFUSE_ONLY;
  for (const KernelIsa isa : {KernelIsa::Avx2, KernelIsa::Avx512}) {
    if (!cpuSupports(isa)) continue;
    INFO(isaName(isa));
    for (const SyntheticSubtile& st : {makeLightLoopSubtile(diffuse, n), diffuse_lights}) {
      const ts_KernelCounters u = runOnSyntheticSubtile(uberKernel(isa, false), st).counters;
      const ts_KernelCounters s = runOnSyntheticSubtile(staticUberKernel(isa), st).counters;
      REQUIRE(u.light_quads_tested == uint64_t(n) * u.quads_shaded);
      CHECK(u.light_quads_specular == 0);
      CHECK(s.light_quads_specular == s.light_quads_tested);  // it evaluates every lobe, then masks
    }
  }
}

TEST_CASE("light_quads_specular: once per (light, quad) pair with specular lights, in the übershader and its SG form alike", "[kernel]") {
  const uint32_t n = 6;
  const SyntheticSubtile one = makeLightLoopSubtile(specularKey(), 1), many = makeLightLoopSubtile(specularKey(), n);
  for (const KernelIsa isa : {KernelIsa::Avx2, KernelIsa::Avx512}) {
    if (!cpuSupports(isa)) continue;
    for (const bool sg : {false, true}) {
      INFO(isaName(isa) << (sg ? " sg" : " exact"));
      const ts_KernelCounters a = runOnSyntheticSubtile(uberKernel(isa, sg), one).counters;
      const ts_KernelCounters b = runOnSyntheticSubtile(uberKernel(isa, sg), many).counters;
      // n copies of one light evaluate the lobe on exactly the quads one copy does, n times each.
      CHECK(a.light_quads_specular > 0);
      CHECK(a.light_quads_specular <= a.quads_shaded);
      CHECK(b.light_quads_specular == uint64_t(n) * a.light_quads_specular);
      CHECK(b.light_quads_specular <= b.light_quads_tested);
    }
  }
}

TEST_CASE("lobe skip: a glossy subtile skips the specular terms of many pairs and writes the bits of the kernel without the skip", "[kernel]") {
  const uint32_t n = 4;
  SyntheticSubtile glossy = makeLightLoopSubtile(specularKey(), n);
  for (uint32_t& w : glossy.planes[TS_GB0]) w = (w & 0x00FFFFFFu) | 255u << 24;  // n = 2048 everywhere
  for (const KernelIsa isa : {KernelIsa::Avx2, KernelIsa::Avx512}) {
    if (!cpuSupports(isa)) continue;
    for (const bool sg : {false, true}) {
      INFO(isaName(isa) << (sg ? " sg" : " exact"));
      // The fp16 output of a whole pass, and the float sums a first pass leaves for the next.
      auto run = [&](uint32_t options, ts_KernelCounters* c, std::vector<uint16_t>* out, uint32_t pass,
                     std::vector<float>* accum) {
        accum->assign(3 * TS_SUBTILE_PIXELS, 0.0f);
        out->assign(TS_TILE_SIZE * TS_SUBTILE_H * 4, 0);
        ts_SubtileJob job = syntheticSubtileJob(glossy);
        job.options = options;
        job.pass = pass;
        job.accum = accum->data();
        job.out_rgba = out->data();
        job.counters = c;
        uberKernel(isa, sg)(&job);
      };
      ts_KernelCounters on{}, off{}, unused{};
      std::vector<uint16_t> with, without;
      std::vector<float> sums_with, sums_without;
      run(TS_OPT_ALL, &on, &with, TS_PASS_FIRST | TS_PASS_LAST, &sums_with);
      run(TS_OPT_ALL & ~TS_OPT_LOBE_SKIP, &off, &without, TS_PASS_FIRST | TS_PASS_LAST, &sums_without);
      CHECK(with == without);
      run(TS_OPT_ALL, &unused, &with, TS_PASS_FIRST, &sums_with);
      run(TS_OPT_ALL & ~TS_OPT_LOBE_SKIP, &unused, &without, TS_PASS_FIRST, &sums_without);
      CHECK(std::memcmp(sums_with.data(), sums_without.data(), sums_with.size() * sizeof(float)) == 0);
      CHECK(on.light_quads_specular == off.light_quads_specular);
      CHECK(off.light_quads_lobe_skipped == 0);
      CHECK(on.light_quads_lobe_skipped > 0);  // a lobe this narrow misses most quads
      CHECK(on.light_quads_lobe_skipped < on.light_quads_specular);  // but not the highlight's
    }
  }
}
