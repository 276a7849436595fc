// tests/test_tile_phase_switches.cpp — the host's speed-up switches (implementation_switches.def:
// batched bounds, streamed DMA out, subtile passes, the gathered lanes, the vector scan, the
// byte-box cone, ...) render the same bits (and, but for the cone, the same light lists) as without.
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"
#include "tests/support/render_frame.h"

using namespace tileshade;

namespace {

using Frame = test::RenderedFrame;
using test::renderFrame;

/// The same image and light lists; with same_keys, the same subtiles per key too (a change to
/// which pass a multi-pass subtile's key describes changes the keys, not the lists).
void requireSameFrame(const Frame& a, const Frame& b, bool same_keys = true) {
  CHECK(a.image.rgba == b.image.rgba);
  CHECK(a.stats.tile_light_refs == b.stats.tile_light_refs);
  CHECK(a.stats.subtile_light_refs == b.stats.subtile_light_refs);
  CHECK(a.stats.culled_by_clip_planes == b.stats.culled_by_clip_planes);
  CHECK(a.stats.culled_by_stencil == b.stats.culled_by_stencil);
  CHECK(a.stats.culled_by_normal_cone == b.stats.culled_by_normal_cone);
  if (same_keys) CHECK(a.stats.subtiles_per_key == b.stats.subtiles_per_key);
}

}  // namespace

TEST_CASE("batched tile and subtile bounds render the same bits and light lists as one light at a time", "[pipeline]") {
  // 213x147: partial tiles on both edges; 2048 lights of every type.
  for (auto [w, h] : {std::pair{320, 180}, std::pair{213, 147}}) {
    const Scene s = makeDefaultScene(DefaultSceneParams{w, h, 2048, 5});
    for (const CullMode cull : {CullMode::Tile, CullMode::Subtile, CullMode::Full}) {
      RenderOptions on, off;
      on.cull = off.cull = cull;
      off.batched_bounds = false;
      INFO(w << "x" << h << " cull " << int(cull));
      const Frame a = renderFrame(s, on), b = renderFrame(s, off);
      requireSameFrame(a, b);
      if (cull != CullMode::Tile) CHECK(a.stats.subtile_light_refs < a.stats.tile_light_refs * 8);  // it culls
      // The batched subtile stage decides lights from their traits (never without the batch), and
      // both tile culls test the same bins.
      if (cull != CullMode::Tile) CHECK(a.stats.subtile_lights_unread > 0);
      CHECK(b.stats.subtile_lights_unread == 0);
      CHECK(a.stats.bin_light_refs == b.stats.bin_light_refs);
      CHECK(a.stats.bin_light_refs >= a.stats.tile_light_refs);
    }
  }
}

TEST_CASE("batched bounds agree with one light at a time over multi-pass tiles and without light bins", "[pipeline]") {
  const Scene s = makeDefaultScene(DefaultSceneParams{320, 180, 2048, 9});
  struct Variant {
    const char* name;
    void (*set)(RenderOptions&);
  };
  const Variant variants[] = {
      {"tile light capacity 16 (a pass's run starts mid-list)", [](RenderOptions& o) { o.tile_light_capacity = 16; }},
      {"no light bins (scalar tile cull, batched subtile stage)", [](RenderOptions& o) { o.light_bins = false; }},
  };
  for (const Variant& v : variants) {
    RenderOptions on, off;
    v.set(on);
    v.set(off);
    off.batched_bounds = false;
    INFO(v.name);
    const Frame a = renderFrame(s, on), b = renderFrame(s, off);
    requireSameFrame(a, b);
    if (on.tile_light_capacity == 16) CHECK(a.stats.tile_passes > a.stats.tiles);  // really multi-pass
  }
}

TEST_CASE("streamed DMA out writes the bytes of cached copies into aligned, odd-width and unaligned images", "[pipeline]") {
  // 320 wide: every full row of every tile starts 16-byte aligned (streamed); 213 wide: rows
  // alternate between aligned and not, and the last tile column is partial (copied).
  for (auto [w, h] : {std::pair{320, 180}, std::pair{213, 147}}) {
    const Scene s = makeDefaultScene(DefaultSceneParams{w, h, 1024, 5});
    RenderOptions streamed, cached;
    cached.stream_output = false;
    INFO(w << "x" << h);
    const Frame a = renderFrame(s, streamed), b = renderFrame(s, cached);
    CHECK(a.image.rgba == b.image.rgba);
    // An image 8 bytes past an aligned address, rows 4 pixels wider than the frame: at 320 wide
    // no tile row starts 16-byte aligned (every row is copied), at 213 every other one does; the
    // margins past each row stay untouched.
    const size_t stride = size_t(w) + 4;
    std::vector<uint16_t> storage(4 + stride * size_t(h) * 4, 0xABCD);
    const HdrImageView view{storage.data() + 4, w, h, stride};
    std::string err;
    auto r = FrameRenderer::create(streamed, &err);
    REQUIRE(r);
    FrameStats stats;
    REQUIRE(r->renderView(s.gbuffer.view(), s.lights, view, &stats, &err));
    size_t differing = 0, margin_touched = 0;
    for (int y = 0; y < h; ++y)
      for (size_t x = 0; x < stride; ++x)
        for (int c = 0; c < 4; ++c) {
          const uint16_t got = storage[4 + (size_t(y) * stride + x) * 4 + size_t(c)];
          if (x >= size_t(w))
            margin_touched += got != 0xABCD;
          else
            differing += got != a.image.rgba[(size_t(y) * size_t(w) + x) * 4 + size_t(c)];
        }
    CHECK(differing == 0);
    CHECK(margin_touched == 0);
  }
}

TEST_CASE("subtile passes of multi-pass tiles render the bits and light lists of the tile's passes", "[pipeline]") {
  // 2048 lights of every type (clip planes and stencil masks among them) in tiles of up to a few
  // hundred lights: capacity 16 splits both the tile lists and many subtiles' own lists, 100 only
  // the tile lists; every cull level.
  const Scene s = makeDefaultScene(DefaultSceneParams{320, 180, 2048, 9});
  for (const uint32_t capacity : {16u, 100u})
    for (const CullMode cull : {CullMode::Tile, CullMode::Subtile, CullMode::Full}) {
      RenderOptions on, off;
      on.tile_light_capacity = off.tile_light_capacity = capacity;
      on.cull = off.cull = cull;
      off.subtile_passes = false;
      INFO("capacity " << capacity << " cull " << int(cull));
      const Frame a = renderFrame(s, on), b = renderFrame(s, off);
      requireSameFrame(a, b, false);
      CHECK(a.stats.subtiles == b.stats.subtiles);
      CHECK(a.stats.light_quads_tested == b.stats.light_quads_tested);
      CHECK(a.stats.lit_light_pixels == b.stats.lit_light_pixels);
      REQUIRE(b.stats.tile_passes > b.stats.tiles);  // really multi-pass tiles
      // At capacity 16 some subtiles keep more lights than one run holds: runs after the first
      // (no TS_PASS_FIRST, their own type offsets) are exercised too.
      if (capacity == 16 && cull != CullMode::Tile) CHECK(a.stats.kernel_calls > a.stats.subtiles);
      // A subtile that culls shades its own lights in fewer kernel calls than one per tile pass;
      // without the subtile stage it keeps the whole list, and its runs are the tile's passes.
      if (cull == CullMode::Tile)
        CHECK(a.stats.kernel_calls == b.stats.kernel_calls);
      else
        CHECK(a.stats.kernel_calls < b.stats.kernel_calls);
    }
}

TEST_CASE("the light copy into the local store is a timed phase, counted among the fixed phases", "[pipeline]") {
  const Scene s = makeDefaultScene(DefaultSceneParams{320, 180, 1024, 5});
  for (const bool subtile_passes : {true, false}) {
    RenderOptions o;
    o.tile_light_capacity = 16;  // multi-pass tiles: both ways of copying run
    o.subtile_passes = subtile_passes;
    const Frame f = renderFrame(s, o);
    INFO("subtile passes " << subtile_passes);
    CHECK(f.stats.light_dma_ns > 0);
    const FrameStats& t = f.stats;
    CHECK(t.phaseNs() == t.dma_in_ns + t.scan_ns + t.cull_tile_ns + t.light_dma_ns + t.cull_subtile_ns + t.shade_ns +
                             t.dma_out_ns);
    CHECK(t.fixedPhaseNs() == t.phaseNs() - t.shade_ns);
  }
}

TEST_CASE("the normal-cone stage switched off renders the same bits and keeps exactly the lights it removed", "[pipeline]") {
  const Scene s = makeDefaultScene(DefaultSceneParams{320, 180, 2048, 5});
  RenderOptions on, off;
  off.normal_cone_cull = false;
  const Frame a = renderFrame(s, on), b = renderFrame(s, off);
  CHECK(a.image.rgba == b.image.rgba);
  REQUIRE(a.stats.culled_by_normal_cone > 0);  // the stage removes lights in this scene
  CHECK(b.stats.culled_by_normal_cone == 0);
  CHECK(b.stats.subtile_light_refs == a.stats.subtile_light_refs + a.stats.culled_by_normal_cone);
  CHECK(b.stats.culled_by_clip_planes == a.stats.culled_by_clip_planes);
  CHECK(b.stats.culled_by_stencil == a.stats.culled_by_stencil);
}

namespace {
/// The default scene at 320x180 and at 213x147 (partial tiles and subtiles on both edges) rendered
/// with the shipping options and with `switch_off` applied, then `check(on, off)`.
template <typename SwitchOff, typename Check>
void compareAtTwoSizes(int lights, uint64_t seed, SwitchOff switch_off, Check check) {
  for (auto [w, h] : {std::pair{320, 180}, std::pair{213, 147}}) {
    const Scene s = makeDefaultScene(DefaultSceneParams{w, h, lights, seed});
    RenderOptions on, off;
    switch_off(off);
    INFO(w << "x" << h);
    check(renderFrame(s, on), renderFrame(s, off));
  }
}
}  // namespace

TEST_CASE("the bounds lanes gathered eight lights at a time render the bits and light lists of one field at a time", "[pipeline]") {
  // 2048 lights: bins of many lights, groups of eight and tails.
  compareAtTwoSizes(2048, 7, [](RenderOptions& o) { o.transposed_gather = false; }, [](const Frame& a, const Frame& b) {
    requireSameFrame(a, b);
    CHECK(a.stats.bin_light_refs > a.stats.tile_light_refs);  // the tile cull compacts its bins
  });
}

TEST_CASE("the vector scan renders the bits, light lists and keys of the per-pixel scan", "[pipeline]") {
  // Partial subtiles take the per-pixel path in both, beside full ones.
  compareAtTwoSizes(1024, 3, [](RenderOptions& o) { o.vector_scan = false; }, [](const Frame& a, const Frame& b) {
    requireSameFrame(a, b);
    CHECK(a.stats.unknown_material_pixels == b.stats.unknown_material_pixels);
  });
}

TEST_CASE("the normal cone from the scan's byte box renders the bits of the per-pixel cone and still culls", "[pipeline]") {
  // The cones differ (the box's is wider where normals curve), so the lights each removes may too;
  // the image may not.
  compareAtTwoSizes(2048, 5, [](RenderOptions& o) { o.byte_box_cone = false; }, [](const Frame& a, const Frame& b) {
    CHECK(a.image.rgba == b.image.rgba);
    CHECK(a.stats.tile_light_refs == b.stats.tile_light_refs);
    CHECK(a.stats.culled_by_normal_cone > 0);
    CHECK(b.stats.culled_by_normal_cone > 0);
  });
}

TEST_CASE("every switch of implementation_switches.def, off, renders the shipping image bits and light lists", "[pipeline]") {
  // A row added to the table is tested here whatever else tests it. 213x147: partial tiles and
  // rows that are streamed beside rows that are copied; a tile list of 16: multi-pass tiles, so the
  // subtile passes choose; 2 workers, so the caller's part in the frame matters.
  const Scene s = makeDefaultScene(DefaultSceneParams{213, 147, 2048, 13});
  RenderOptions base;
  base.tile_light_capacity = 16;
  base.workers = 2;
  const Frame shipping = renderFrame(s, base);
  REQUIRE(shipping.stats.tile_passes > shipping.stats.tiles);
  std::set<std::string> rows;
  for (const ImplementationSwitch& sw : kImplementationSwitches) {
    INFO(sw.field);
    CHECK(RenderOptions{}.*sw.member);  // on in shipping
    CHECK(rows.insert(sw.bench_row).second);
    RenderOptions off = base;
    off.*sw.member = false;
    const Frame f = renderFrame(s, off);
    // The byte-box cone may remove other lights at the normal-cone stage (and so change the
    // keys); every other switch keeps every list.
    if (sw.member == &RenderOptions::byte_box_cone) {
      CHECK(f.image.rgba == shipping.image.rgba);
      CHECK(f.stats.tile_light_refs == shipping.stats.tile_light_refs);
    } else {
      requireSameFrame(f, shipping, sw.member != &RenderOptions::subtile_passes);
    }
  }
}
