// tests/test_recorded_phases.cpp — the recorder's per-tile phases are the frame's phase timers
// split by tile: each sums, over the tiles, to its timer exactly (the light copy among them), and
// each tile's phases fit in its span.
#include <iterator>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"

using namespace tileshade;

TEST_CASE("recording: each tile's phase times add up to the frame's phase timers, the light copy among them; each tile's phases fit in its span", "[recording]") {
  // Every timer of render_stats.def, in its order: the recorder's phases before kPhaseDebug.
  const uint64_t FrameStats::*const timers[] = {
#define RENDER_COUNTER(Name, Desc)
#define RENDER_TIMER(Name, Desc) &FrameStats::Name,
#include "overlay_runtime/render_stats.def"
  };
  static_assert(std::size(timers) == size_t(kPhaseDebug), "a recorded phase per timer, then the debug passes");
  const Scene s = makeDefaultScene(DefaultSceneParams{320, 200, 3000, 5});
  // Capacity 16: multi-pass tiles, whose light copies interleave with the subtile passes.
  const uint32_t capacity = GENERATE(uint32_t(kDefaultTileLightCapacity), 16u);
  // The pass paths (grouped by key, each subtile's own runs, the tile list's passes) and the
  // debug passes, whose time is the tile's debug phase and in no other.
  const int variant = GENERATE(0, 1, 2, 3);
  INFO("tile light capacity " << capacity << ", variant " << variant);
  FrameRecorder::Options ro;
  ro.pixel_lights = ro.validate_culling = variant == 3;
  ro.validate_rate = 0.1;
  FrameRecorder rec(ro);
  RenderOptions o;
  o.recorder = &rec;
  o.tile_light_capacity = capacity;
  o.group_by_key = variant != 1;
  o.subtile_passes = variant != 2;
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  INFO(err);
  REQUIRE(r);
  HdrImage image;
  FrameStats stats;
  REQUIRE(r->render(s.gbuffer, s.lights, &image, &stats, &err));
  for (int p = 0; p < kPhaseDebug; ++p) {
    uint64_t sum = 0;
    for (const TileRecord& t : rec.tiles()) sum += t.phase_ns[p];
    INFO("phase " << tilePhaseName(p));
    CHECK(sum == stats.*timers[p]);
    CHECK(sum > 0);
  }
  // A tile's phases lie inside its span, which lies inside the frame; the debug passes' time is
  // the debug phase's alone.
  uint64_t debug = 0;
  for (const TileRecord& t : rec.tiles()) debug += t.phase_ns[kPhaseDebug];
  CHECK((debug > 0) == (variant == 3));
  for (const TileRecord& t : rec.tiles()) {
    uint64_t phases = 0;
    for (int p = 0; p < kPhaseDebug; ++p) phases += t.phase_ns[p];
    CHECK(t.end_ns >= t.start_ns);
    CHECK(phases + t.phase_ns[kPhaseDebug] <= t.end_ns - t.start_ns);
    if (variant != 3) CHECK(t.phase_ns[kPhaseDebug] == 0);
    CHECK(double(t.end_ns) <= stats.frame_seconds * 1e9);
  }
}
