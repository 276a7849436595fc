// tests/support/report_scene.h — the small default scene the error-report tests shade, and one
// frame of it rendered with given options, as floats.
#pragma once
#include <catch2/catch.hpp>

#include <string>

#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"
#include "scene/hdr_image.h"

namespace tileshade::test {

/// The default scene at 96x64 with 96 lights (seed 3): every material and light type, in seconds.
inline Scene smallReportScene() {
  DefaultSceneParams p;
  p.width = 96;
  p.height = 64;
  p.num_lights = 96;
  p.seed = 3;
  return makeDefaultScene(p);
}

/// One frame of `s` with options `o` (the renderer and the frame must succeed).
inline FloatImage renderToFloat(const Scene& s, const RenderOptions& o) {
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  REQUIRE(r);
  HdrImage img;
  FrameStats fs;
  REQUIRE(r->render(s.gbuffer, s.lights, &img, &fs, &err));
  return toFloatImage(img);
}

}  // namespace tileshade::test
