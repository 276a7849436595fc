// overlay_runtime/frame_renderer.h — the runtime's facade: persistent workers that take 64x64
// tiles by atomic increment and shade them through their local stores.
#pragma once
#include <memory>
#include <string>

#include "overlay_runtime/catalog.h"
#include "overlay_runtime/render_options.h"
#include "scene/gbuffer.h"
#include "scene/hdr_image.h"
#include "scene/lights.h"

namespace tileshade {

class FrameRenderer {
 public:
  /// Validates the options (local-store plan, ISA available) and starts the worker threads.
  static std::unique_ptr<FrameRenderer> create(const RenderOptions& options, std::string* err);
  virtual ~FrameRenderer() = default;
  /// Renders one frame into *out (resized to the G-buffer's size when it differs). Fails only on
  /// an invalid camera (with *err).
  bool render(const GBuffer& gbuffer, const LightList& lights, HdrImage* out, FrameStats* stats, std::string* err);
  /// Renders one frame in place: reads `gbuffer`'s planes, writes every pixel of `out`, which
  /// must have the G-buffer's width and height (else fails with *err, nothing written).
  virtual bool renderView(const GBufferView& gbuffer, const LightList& lights, const HdrImageView& out,
                          FrameStats* stats, std::string* err) = 0;
  virtual const RenderOptions& options() const = 0;
  /// --mode perm: publishes a catalog generation, from any thread. The next render() switches
  /// to it before its first tile (every worker's overlay cache flushed and rebound), so a frame
  /// never mixes two generations; its FrameStats::catalog_generation is `generation`. The
  /// previous catalog is released then (freed when its last holder drops it). Fails at once,
  /// changing nothing, in uber mode or when the catalog lacks a fitting übershader.
  virtual bool setCatalog(std::shared_ptr<const Catalog> catalog, uint64_t generation, std::string* err) = 0;
};

}  // namespace tileshade
