// tests/test_api.cpp — the public API of include/tileshade/ (api/): views, light checks, catalogs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"
#include "tests/support/public_views.h"
#include "tileshade/tileshade.h"

namespace api = tileshade::api;
using tileshade::test::publicLights;
using tileshade::test::publicView;

namespace {

const tileshade::Scene& smallScene() {
  static const tileshade::Scene scene = tileshade::makeDefaultScene({136, 72, 120, 7});
  return scene;
}

std::unique_ptr<api::Renderer> uberRenderer() {
  api::RendererOptions o;
  o.kernels = api::KernelMode::Ubershader;
  o.workers = 2;
  std::string err;
  auto r = api::Renderer::create(o, api::Catalog(), &err);
  INFO(err);
  REQUIRE(r);
  return r;
}

}  // namespace

TEST_CASE("the public renderer writes the runtime renderer's bits for the same scene", "[api]") {
  const tileshade::Scene& s = smallScene();
  tileshade::RenderOptions ro;
  ro.workers = 2;
  std::string err;
  auto runtime = tileshade::FrameRenderer::create(ro, &err);
  REQUIRE(runtime);
  tileshade::HdrImage expected;
  REQUIRE(runtime->render(s.gbuffer, s.lights, &expected, nullptr, &err));

  auto r = uberRenderer();
  const std::vector<api::Light> lights = publicLights(s.lights);
  std::vector<uint16_t> pixels(expected.rgba.size(), 0xABCD);
  api::RenderStatistics stats;
  REQUIRE(r->render(publicView(s.gbuffer), lights, {pixels.data(), s.gbuffer.width, s.gbuffer.height, 0}, &stats, &err));
  CHECK(pixels == expected.rgba);
  CHECK(stats.lights_in_list == s.lights.lights.size());
  CHECK(stats.tiles == 3 * 2);  // 136x72 in 64x64 tiles
  CHECK(stats.kernel_calls == stats.kernel_calls_ubershader);
}

TEST_CASE("strided G-buffer and output views give the packed frame and leave the row padding alone", "[api]") {
  const tileshade::Scene& s = smallScene();
  const int w = s.gbuffer.width, h = s.gbuffer.height;
  auto r = uberRenderer();
  const std::vector<api::Light> lights = publicLights(s.lights);
  std::string err;
  std::vector<uint16_t> packed(size_t(w) * size_t(h) * 4);
  REQUIRE(r->render(publicView(s.gbuffer), lights, {packed.data(), w, h, 0}, nullptr, &err));

  // Each G-buffer row copied into a wider row (5 spare words of garbage); output rows 3 pixels wider.
  const size_t gstride = size_t(w) + 5, ostride = size_t(w) + 3;
  const auto strided_g = tileshade::test::withRowStride(publicView(s.gbuffer), gstride, 0x5A5A5A5Au);
  const api::GBufferView& strided = strided_g.view;
  std::vector<uint16_t> out(ostride * size_t(h) * 4, 0x7777);
  REQUIRE(r->render(strided, lights, {out.data(), w, h, ostride}, nullptr, &err));
  for (int y = 0; y < h; ++y) {
    const uint16_t* row = &out[size_t(y) * ostride * 4];
    REQUIRE(std::memcmp(row, &packed[size_t(y) * size_t(w) * 4], size_t(w) * 8) == 0);
    for (size_t i = size_t(w) * 4; i < ostride * 4; ++i) REQUIRE(row[i] == 0x7777);
  }
}

TEST_CASE("a light with a field out of range is refused, naming the light and the field, output untouched", "[api]") {
  const tileshade::Scene& s = smallScene();
  auto r = uberRenderer();
  std::vector<api::Light> lights = publicLights(s.lights);
  std::vector<uint16_t> out(size_t(s.gbuffer.width) * size_t(s.gbuffer.height) * 4, 0x1234);
  const api::OutputView view{out.data(), s.gbuffer.width, s.gbuffer.height, 0};
  std::string err;
  SECTION("a negative radius") {
    lights[5].radius = -1.0;
    REQUIRE_FALSE(r->render(publicView(s.gbuffer), lights, view, nullptr, &err));
    CHECK(err.find("light 5: field 'radius'") != std::string::npos);
  }
  SECTION("a NaN colour") {
    lights[7].color[1] = std::nan("");
    REQUIRE_FALSE(r->render(publicView(s.gbuffer), lights, view, nullptr, &err));
    CHECK(err.find("light 7: field 'color'") != std::string::npos);
  }
  SECTION("a zero spot axis") {
    lights[2].type = api::LightType::Spot;
    lights[2].outer_angle_deg = 30;
    for (double& d : lights[2].direction) d = 0;
    REQUIRE_FALSE(r->render(publicView(s.gbuffer), lights, view, nullptr, &err));
    CHECK(err.find("light 2: field 'direction'") != std::string::npos);
  }
  SECTION("five clip planes") {
    lights[0].num_clip_planes = 5;
    REQUIRE_FALSE(r->render(publicView(s.gbuffer), lights, view, nullptr, &err));
    CHECK(err.find("light 0: field 'num_clip_planes'") != std::string::npos);
  }
  CHECK(std::all_of(out.begin(), out.end(), [](uint16_t v) { return v == 0x1234; }));
}

TEST_CASE("an output view of another size or a null plane is refused before any pixel is written", "[api]") {
  const tileshade::Scene& s = smallScene();
  auto r = uberRenderer();
  const std::vector<api::Light> lights = publicLights(s.lights);
  std::vector<uint16_t> out(size_t(s.gbuffer.width) * size_t(s.gbuffer.height) * 4, 0x1234);
  std::string err;
  REQUIRE_FALSE(r->render(publicView(s.gbuffer), lights, {out.data(), s.gbuffer.width - 1, s.gbuffer.height, 0},
                          nullptr, &err));
  CHECK(err.find("output view") != std::string::npos);
  api::GBufferView missing = publicView(s.gbuffer);
  missing.planes[3] = nullptr;
  REQUIRE_FALSE(r->render(missing, lights, {out.data(), s.gbuffer.width, s.gbuffer.height, 0}, nullptr, &err));
  CHECK(err.find("plane 3 is null") != std::string::npos);
  CHECK(std::all_of(out.begin(), out.end(), [](uint16_t v) { return v == 0x1234; }));
}

TEST_CASE("permutations need a catalog with blobs, an ubershader renderer takes no catalog", "[api]") {
  std::string err;
  CHECK_FALSE(api::Renderer::create(api::RendererOptions{}, api::Catalog(), &err));
  CHECK(err.find("no blobs") != std::string::npos);
  auto r = uberRenderer();
  err.clear();
  CHECK_FALSE(r->setCatalog(api::Catalog(), &err));
  CHECK_FALSE(err.empty());
  // A directory that does not exist is refused with its name.
  api::Catalog c;
  CHECK_FALSE(api::Catalog::fromDirectory("/nonexistent/tileshade-catalog", {}, &c, &err));
  CHECK(err.find("/nonexistent/tileshade-catalog") != std::string::npos);
  CHECK(c.blobCount() == 0);
}

namespace {

/// What the switches change: light-culling outcomes, shaded and skipped quads, overlay traffic.
struct SwitchCounts {
  uint64_t kernel_calls_permutation, quads_shaded, misses, evictions, hits, substitutes;
  bool operator==(const SwitchCounts&) const = default;
};

// One worker (tiles in a fixed order, so overlay counts repeat), the avx2 kernels (every host
// runs them, so the counts do not depend on the CPU) and an overlay area of a few kernels: the
// default frame at 1280x720 resolves its subtiles to the embedded set's kernels and the
// übershader. switchOverlayBytes() is the smallest area, in steps of 4 KiB, at which both grouping
// and resident-superset substitution change the overlay's counts of that frame; it depends on the
// blobs' code sizes, so it is searched for, not written down (it moved with every change of the
// kernel's size).
SwitchCounts runtimeCountsAt(size_t overlay_bytes, void (*set)(tileshade::RenderOptions*));

size_t switchOverlayBytes() {
  static const size_t bytes = [] {
    for (size_t b = 16 * 1024; b <= 256 * 1024; b += 4 * 1024) {
      const SwitchCounts d = runtimeCountsAt(b, [](tileshade::RenderOptions*) {});
      if (d.misses == 0 || d.evictions == 0) continue;  // nothing is ever loaded, or all fits
      if (runtimeCountsAt(b, [](tileshade::RenderOptions* o) { o->group_by_key = false; }) != d &&
          runtimeCountsAt(b, [](tileshade::RenderOptions* o) { o->resident_slack = -1.0f; }) != d)
        return b;
    }
    return size_t(0);
  }();
  return bytes;
}

SwitchCounts runtimeCountsAt(size_t overlay_bytes, void (*set)(tileshade::RenderOptions*)) {
  static const tileshade::Scene scene = tileshade::makeDefaultScene({1280, 720, 1024, 1});
  tileshade::RenderOptions ro;
  ro.mode = tileshade::RenderMode::Perm;
  ro.workers = 1;
  ro.isa = tileshade::KernelIsa::Avx2;
  ro.isa_forced = true;
  ro.overlay_bytes = overlay_bytes;
  auto catalog = std::make_shared<tileshade::Catalog>();
  catalog->addEmbedded();
  ro.catalog = catalog;
  set(&ro);
  std::string err;
  auto runtime = tileshade::FrameRenderer::create(ro, &err);
  INFO(err);
  REQUIRE(runtime);
  tileshade::HdrImage image;
  tileshade::FrameStats s;
  REQUIRE(runtime->render(scene.gbuffer, scene.lights, &image, &s, &err));
  return {s.calls_permutation, s.quads_shaded, s.overlay.misses, s.overlay.evictions, s.overlay.hits,
          s.overlay.resident_substitutes};
}

SwitchCounts runtimeCounts(void (*set)(tileshade::RenderOptions*)) { return runtimeCountsAt(switchOverlayBytes(), set); }

SwitchCounts apiCounts(void (*set)(api::RendererOptions*)) {
  static const tileshade::Scene scene = tileshade::makeDefaultScene({1280, 720, 1024, 1});
  api::RendererOptions o;
  o.workers = 1;
  o.isa = "avx2";
  o.overlay_bytes = switchOverlayBytes();
  set(&o);
  std::string err;
  auto r = api::Renderer::create(o, api::Catalog::embedded(), &err);
  INFO(err);
  REQUIRE(r);
  std::vector<uint16_t> pixels(size_t(scene.gbuffer.width) * size_t(scene.gbuffer.height) * 4);
  api::RenderStatistics st;
  REQUIRE(r->render(publicView(scene.gbuffer), publicLights(scene.lights),
                    {pixels.data(), scene.gbuffer.width, scene.gbuffer.height, 0}, &st, &err));
  return {st.kernel_calls_permutation, st.quads_shaded, st.overlay_misses, st.overlay_evictions, st.overlay_hits,
          st.overlay_resident_substitutes};
}

}  // namespace

TEST_CASE("culling, disabled optimisations, eviction and grouping reach the runtime as its own options say", "[api]") {
  // Each switch written twice, as the runtime's option and as the public one, independently of
  // api/'s mapping; each but eviction changes the counts of this scene (checked against the default).
  // The search is what asserts that grouping and slack change the counts (at the size it found, by
  // definition, so the two are not checked again below).
  REQUIRE(switchOverlayBytes() != 0);  // else no overlay area up to 256 KiB makes both switches matter
  INFO("overlay bytes " << switchOverlayBytes());
  const SwitchCounts defaults = runtimeCounts([](tileshade::RenderOptions*) {});
  CHECK(apiCounts([](api::RendererOptions*) {}) == defaults);
  const SwitchCounts tile_culling = runtimeCounts([](tileshade::RenderOptions* o) { o->cull = tileshade::CullMode::Tile; });
  CHECK(tile_culling != defaults);
  CHECK(apiCounts([](api::RendererOptions* o) { o->culling = api::Culling::Tile; }) == tile_culling);
  const SwitchCounts no_sky_skip = runtimeCounts(
      [](tileshade::RenderOptions* o) { o->kernel_options = TS_OPT_ALL & ~(TS_OPT_LUT | TS_OPT_SKIP_SKY_QUADS); });
  CHECK(no_sky_skip != defaults);
  CHECK(apiCounts([](api::RendererOptions* o) { o->disabled_optimisations = api::kUnpackLut | api::kSkipSkyQuads; }) ==
        no_sky_skip);
  const SwitchCounts ungrouped = runtimeCounts([](tileshade::RenderOptions* o) { o->group_by_key = false; });
  CHECK(apiCounts([](api::RendererOptions* o) { o->group_by_key = false; }) == ungrouped);
  const SwitchCounts no_slack = runtimeCounts([](tileshade::RenderOptions* o) { o->resident_slack = -1.0f; });
  CHECK(apiCounts([](api::RendererOptions* o) { o->resident_slack = -1.0f; }) == no_slack);
  CHECK(apiCounts([](api::RendererOptions* o) { o->eviction = api::Eviction::FlushAll; }) ==
        runtimeCounts([](tileshade::RenderOptions* o) { o->eviction = tileshade::EvictionPolicy::FlushAll; }));
}

TEST_CASE("disabling kNormalConeCull reaches the runtime: the cone removes no light, the pixels are the same", "[api]") {
  const tileshade::Scene scene = tileshade::makeDefaultScene(tileshade::DefaultSceneParams{320, 180, 2048, 5});
  auto render = [&](uint32_t disabled, std::vector<uint16_t>* pixels) {
    api::RendererOptions o;
    o.kernels = api::KernelMode::Ubershader;
    o.disabled_optimisations = disabled;
    std::string err;
    auto r = api::Renderer::create(o, api::Catalog(), &err);
    INFO(err);
    REQUIRE(r);
    pixels->assign(size_t(scene.gbuffer.width) * size_t(scene.gbuffer.height) * 4, 0);
    REQUIRE(r->render(publicView(scene.gbuffer), publicLights(scene.lights),
                      {pixels->data(), scene.gbuffer.width, scene.gbuffer.height, 0}, nullptr, &err));
    return nlohmann::json::parse(r->statisticsJson())["work"]["culled_by_normal_cone"].get<uint64_t>();
  };
  std::vector<uint16_t> with_cone, without_cone;
  CHECK(render(0, &with_cone) > 0);
  CHECK(render(api::kNormalConeCull, &without_cone) == 0);
  CHECK(with_cone == without_cone);
}

TEST_CASE("statisticsJson is the runtime's statistics document of the last frame, and {} before one", "[api]") {
  const tileshade::Scene& s = smallScene();
  auto r = uberRenderer();
  CHECK(r->statisticsJson() == "{}");
  std::string err;
  std::vector<uint16_t> pixels(size_t(s.gbuffer.width) * size_t(s.gbuffer.height) * 4);
  api::RenderStatistics stats;
  REQUIRE(r->render(publicView(s.gbuffer), publicLights(s.lights), {pixels.data(), s.gbuffer.width, s.gbuffer.height, 0},
                    &stats, &err));
  const nlohmann::json j = nlohmann::json::parse(r->statisticsJson());
  CHECK(j.at("frame_seconds").get<double>() == stats.frame_seconds);
  CHECK(j.at("work").at("tiles").get<uint64_t>() == 3 * 2);
  CHECK(j.at("work").at("kernel_calls").get<uint64_t>() == stats.kernel_calls);
}

TEST_CASE("out-of-range option values and unknown ISA names are refused, naming them", "[api]") {
  std::string err;
  api::RendererOptions o;
  o.kernels = api::KernelMode::Ubershader;
  o.resident_slack = 200.0f;
  CHECK_FALSE(api::Renderer::create(o, api::Catalog(), &err));
  CHECK(err.find("resident_slack") != std::string::npos);
  o.resident_slack = 0.25f;
  o.disabled_optimisations = uint32_t(api::kAllOptimisations) + 1u;  // the first bit past the table's rows
  CHECK_FALSE(api::Renderer::create(o, api::Catalog(), &err));
  CHECK(err.find("disabled_optimisations") != std::string::npos);
  o.disabled_optimisations = 0;
  o.isa = "sse9";
  CHECK_FALSE(api::Renderer::create(o, api::Catalog(), &err));
  CHECK(err.find("unknown ISA 'sse9'") != std::string::npos);
}
