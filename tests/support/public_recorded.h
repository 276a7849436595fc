// tests/support/public_recorded.h — a frame rendered and recorded through the public API, as
// `tileshade render` records it (the embedded key set's catalog), for the recording tests.
#pragma once
#include <memory>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "api/catalog_impl.h"
#include "cli/public_scene.h"
#include "scene/hdr_image.h"
#include "tests/pipeline_helpers.h"
#include "tileshade/renderer.h"

namespace tileshade::test {

/// A frame rendered and recorded through the public API, as `tileshade render` records it.
struct PublicRecorded {
  std::unique_ptr<api::Renderer> renderer;  ///< holds the recording
  HdrImage image;
  api::RenderStatistics stats;
  nlohmann::json stats_json;
  const api::FrameRecording& recording() const { return renderer->recording(); }
};

inline PublicRecorded renderRecorded(const GBuffer& g, const LightList& lights, api::KernelMode mode,
                              const api::RecordingOptions& recording, int workers = 2) {
  api::RendererOptions o;
  o.kernels = mode;
  o.workers = workers;
  o.record = true;
  o.recording = recording;
  std::string err;
  PublicRecorded out;
  out.renderer = api::Renderer::create(o, api::publicCatalog(pipeline::embeddedKeySetCatalog()), &err);
  INFO(err);
  REQUIRE(out.renderer);
  out.image.resize(g.width, g.height);
  REQUIRE(out.renderer->render(cli::publicView(g), cli::publicLights(lights), {out.image.rgba.data(), g.width, g.height, 0},
                               &out.stats, &err));
  out.stats_json = nlohmann::json::parse(out.renderer->statisticsJson());
  return out;
}

}  // namespace tileshade::test
