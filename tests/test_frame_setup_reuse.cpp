// tests/test_frame_setup_reuse.cpp — one FrameSetup passed to prepareFrame frame after frame (as the
// renderer does, so that setup allocates nothing once warm) holds exactly what a fresh one holds.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/frame_setup.h"
#include "scene/default_scene.h"

using namespace tileshade;

namespace {

void requireSameLight(const FrameLight& a, const FrameLight& b) {
  CHECK(a.type == b.type);
  CHECK(a.file_index == b.file_index);
  CHECK(std::memcmp(&a.kernel, &b.kernel, sizeof(ts_Light)) == 0);  // floats and words, no padding
  CHECK(a.position_d == b.position_d);
  CHECK(a.num_planes == b.num_planes);
  CHECK(a.sphere_center == b.sphere_center);
  CHECK(a.sphere_radius == b.sphere_radius);
  CHECK(a.reach == b.reach);
  CHECK(a.cull_inputs_finite == b.cull_inputs_finite);
  CHECK((a.rect_x0 == b.rect_x0 && a.rect_y0 == b.rect_y0 && a.rect_x1 == b.rect_x1 && a.rect_y1 == b.rect_y1));
}

void requireSameSetup(const FrameSetup& a, const FrameSetup& b) {
  CHECK(std::memcmp(&a.constants, &b.constants, sizeof(ts_FrameConstants)) == 0);
  CHECK(std::memcmp(&a.tables, &b.tables, sizeof(ts_UnpackTables)) == 0);
  CHECK(a.camera.position == b.camera.position);
  CHECK(a.camera.ndc_to_relative == b.camera.ndc_to_relative);
  CHECK(a.lights_in_file == b.lights_in_file);
  CHECK(a.lights_dropped_zero_radius == b.lights_dropped_zero_radius);
  CHECK(a.lights_outside_camera == b.lights_outside_camera);
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    REQUIRE(a.lights[t].size() == b.lights[t].size());
    for (size_t i = 0; i < a.lights[t].size(); ++i) requireSameLight(a.lights[t][i], b.lights[t][i]);
  }
}

}  // namespace

TEST_CASE("a FrameSetup reused after a larger frame holds exactly what a fresh one holds", "[pipeline]") {
  // Frame 1: many lights, another seed (another camera and lights); frame 2: fewer lights, some
  // of zero radius, so every list and counter of frame 1 must be replaced, not added to.
  Scene big = makeDefaultScene(DefaultSceneParams{160, 96, 3000, 7});
  for (size_t i = 0; i < big.lights.lights.size(); i += 13) big.lights.lights[i].radius = 0.0;
  Scene small = makeDefaultScene(DefaultSceneParams{200, 120, 300, 3});
  for (size_t i = 0; i < small.lights.lights.size(); i += 17) small.lights.lights[i].radius = 0.0;
  std::string err;
  FrameSetup reused;
  REQUIRE(prepareFrame(big.gbuffer, big.lights, &reused, &err));
  REQUIRE(reused.visibleLights() > 300);
  REQUIRE(reused.lights_dropped_zero_radius > 0);
  REQUIRE(reused.lights_outside_camera > 0);
  REQUIRE(prepareFrame(small.gbuffer, small.lights, &reused, &err));
  FrameSetup fresh;
  REQUIRE(prepareFrame(small.gbuffer, small.lights, &fresh, &err));
  REQUIRE(fresh.lights_dropped_zero_radius > 0);
  requireSameSetup(reused, fresh);
}

TEST_CASE("prepareFrame keeps a reused FrameSetup's light-list storage", "[pipeline]") {
  const Scene s = makeDefaultScene(DefaultSceneParams{160, 96, 1000, 5});
  std::string err;
  FrameSetup setup;
  REQUIRE(prepareFrame(s.gbuffer, s.lights, &setup, &err));
  const FrameLight* before[TS_LIGHT_TYPES];
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    REQUIRE(!setup.lights[t].empty());  // the default scene has every light type
    before[t] = setup.lights[t].data();
  }
  REQUIRE(prepareFrame(s.gbuffer, s.lights, &setup, &err));
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) CHECK(setup.lights[t].data() == before[t]);
}

TEST_CASE("prepareFrame with an invalid camera fails and leaves the FrameSetup as it was", "[pipeline]") {
  const Scene s = makeDefaultScene(DefaultSceneParams{160, 96, 500, 5});
  std::string err;
  FrameSetup setup;
  REQUIRE(prepareFrame(s.gbuffer, s.lights, &setup, &err));
  FrameSetup copy;
  REQUIRE(prepareFrame(s.gbuffer, s.lights, &copy, &err));
  GBuffer broken = s.gbuffer;
  broken.camera.world_to_ndc[1][1] = std::nan("");
  err.clear();
  CHECK_FALSE(prepareFrame(broken, s.lights, &setup, &err));
  CHECK(err.find("non-finite") != std::string::npos);
  requireSameSetup(setup, copy);
}

TEST_CASE("one renderer shading a large frame then a smaller one gives the smaller frame's fresh bits", "[pipeline]") {
  const Scene big = makeDefaultScene(DefaultSceneParams{192, 128, 2000, 7});
  const Scene small = makeDefaultScene(DefaultSceneParams{192, 128, 200, 3});
  RenderOptions options;
  options.mode = RenderMode::Uber;
  options.workers = 2;
  std::string err;
  auto renderer = FrameRenderer::create(options, &err);
  REQUIRE(renderer);
  auto fresh_renderer = FrameRenderer::create(options, &err);
  REQUIRE(fresh_renderer);
  HdrImage first, second, fresh;
  FrameStats stats;
  REQUIRE(renderer->render(big.gbuffer, big.lights, &first, &stats, &err));
  REQUIRE(renderer->render(small.gbuffer, small.lights, &second, &stats, &err));
  const size_t visible_second = stats.lights_visible;
  REQUIRE(fresh_renderer->render(small.gbuffer, small.lights, &fresh, &stats, &err));
  CHECK(visible_second == stats.lights_visible);
  CHECK(second.rgba == fresh.rgba);
  CHECK(first.rgba != fresh.rgba);  // the two frames really differ
}
