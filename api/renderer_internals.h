// api/renderer_internals.h — the runtime objects behind the public handles, for the project's own
// tools only (not installed): `tileshade render` attaches the frame recorder its HTML report, debug
// EXR and trace read, and `watch`/`bench` drive the runtime renderer with the options `render` parses.
#pragma once
#include <memory>
#include <string>

#include "overlay_runtime/catalog.h"
#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/render_options.h"
#include "tileshade/catalog.h"
#include "tileshade/renderer.h"

namespace tileshade::api {

struct RendererInternals {
  /// The runtime options the public ones map to (with the catalog for Permutations); false with
  /// *error when one is out of range.
  static bool runtimeOptions(const RendererOptions& options, const Catalog& catalog, RenderOptions* out,
                             std::string* error);
  /// The validated runtime catalog a public Catalog holds (never null).
  static std::shared_ptr<const tileshade::Catalog> runtimeCatalog(const Catalog& catalog);
  /// Renderer::create() with `recorder` recording every frame it renders (null: none).
  static std::unique_ptr<Renderer> createRecording(const RendererOptions& options, const Catalog& catalog,
                                                   FrameRecorder* recorder, std::string* error);
  /// The last successful frame's full runtime statistics, and the options the renderer runs with.
  static const FrameStats& lastFrameStats(const Renderer& renderer);
  static const RenderOptions& options(const Renderer& renderer);
};

}  // namespace tileshade::api
