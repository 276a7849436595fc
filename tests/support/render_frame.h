// tests/support/render_frame.h — one frame of a scene through FrameRenderer with given options,
// for tests that compare renders (the renderer and the frame must succeed).
#pragma once
#include <catch2/catch.hpp>

#include <string>

#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"
#include "scene/hdr_image.h"

namespace tileshade::test {

struct RenderedFrame {
  HdrImage image;
  FrameStats stats;
};

inline RenderedFrame renderFrame(const Scene& s, const RenderOptions& o) {
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  REQUIRE(r);
  RenderedFrame f;
  REQUIRE(r->render(s.gbuffer, s.lights, &f.image, &f.stats, &err));
  return f;
}

/// The frame's image as floats.
inline FloatImage renderToFloat(const Scene& s, const RenderOptions& o) { return toFloatImage(renderFrame(s, o).image); }

}  // namespace tileshade::test
