// tests/test_light_bins.cpp — the per-frame light bins: each tile's bin is exactly the lights whose
// screen rectangle meets the tile, in frame order, with each light's precomputed bounds inputs,
// and binned culling renders the same bits.
#include <cstring>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/tile_light_bins.h"
#include "scene/default_scene.h"

using namespace tileshade;

TEST_CASE("light bins hold exactly the lights whose rectangle meets each tile, in frame order, with their bounds inputs", "[pipeline]") {
  for (auto [w, h] : {std::pair{200, 130}, std::pair{320, 180}}) {
    const Scene s = makeDefaultScene(DefaultSceneParams{w, h, 3000, 7});
    FrameSetup setup;
    std::string err;
    REQUIRE(prepareFrame(s.gbuffer, s.lights, &setup, &err));
    TileLightBins bins;
    bins.build(setup, w, h);
    const int t = int(TS_TILE_SIZE), tx = (w + t - 1) / t, ty = (h + t - 1) / t;
    size_t total = 0;
    for (int tile = 0; tile < tx * ty; ++tile) {
      const int x0 = (tile % tx) * t, y0 = (tile / tx) * t;
      std::vector<const FrameLight*> expected;  // brute force: every light, frame order
      for (const auto& list : setup.lights)
        for (const FrameLight& f : list)
          if (f.rect_x0 < std::min(x0 + t, w) && x0 < f.rect_x1 && f.rect_y0 < std::min(y0 + t, h) && y0 < f.rect_y1)
            expected.push_back(&f);
      std::vector<const FrameLight*> got;
      for (const uint32_t* g = bins.begin(tile); g < bins.end(tile); ++g) got.push_back(bins.light(*g));
      INFO(w << "x" << h << " tile " << tile);
      CHECK(got == expected);
      total += expected.size();
    }
    CHECK(bins.references() == total);
    // Each light's precomputed lane inputs and traits are inputOf's for it.
    size_t g = 0, mismatched = 0;
    for (const auto& list : setup.lights)
      for (const FrameLight& f : list) {
        LightBoundsBatch::Input in;
        const LightBoundsBatch::Traits want = LightBoundsBatch::inputOf(f, &in);
        const LightBoundsBatch::Input& got = bins.inputs()[g];
        const LightBoundsBatch::Traits& got_traits = bins.traits()[g];
        mismatched += bins.light(uint32_t(g)) != &f || std::memcmp(&got, &in, sizeof(in)) != 0 || got_traits != want;
        ++g;
      }
    CHECK(mismatched == 0);
    CHECK(total > size_t(tx * ty));  // the scene's lights really overlap tiles
  }
}

TEST_CASE("binned tile culling renders the same bits and tile lists as the scan over every light", "[pipeline]") {
  const Scene s = makeDefaultScene(DefaultSceneParams{320, 180, 2048, 5});
  RenderOptions off;
  off.light_bins = false;
  std::string err;
  auto binned = FrameRenderer::create(RenderOptions{}, &err);
  auto unbinned = FrameRenderer::create(off, &err);
  REQUIRE(binned);
  REQUIRE(unbinned);
  HdrImage a, b;
  FrameStats fa, fb;
  REQUIRE(binned->render(s.gbuffer, s.lights, &a, &fa, &err));
  REQUIRE(unbinned->render(s.gbuffer, s.lights, &b, &fb, &err));
  CHECK(a.rgba == b.rgba);
  CHECK(fa.tile_light_refs == fb.tile_light_refs);
  CHECK(fa.subtile_light_refs == fb.subtile_light_refs);
  CHECK(fa.tile_light_refs > 0);
}
