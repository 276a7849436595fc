// overlay_runtime/tile_light_bins.h — the per-frame binning of lights to 64x64 tiles by their
// conservative screen rectangles, so a tile's cull reads only the lights whose rectangle meets it.
#pragma once
#include <cstdint>
#include <vector>

#include "overlay_runtime/frame_setup.h"

namespace tileshade {

/// For each tile (row-major over the frame's tile grid), the frame's lights whose screen rectangle
/// overlaps the tile's in-frame pixel rectangle (FrameLight::overlapsRect, the test a tile's cull
/// applies first), in frame order: light types in order, each in file order. So a tile's list
/// built from its bin is the list the scan over every light builds, in the same order.
class TileLightBins {
 public:
  /// Rebuilds the bins for `setup` on a width x height frame (reuses its storage across frames).
  void build(const FrameSetup& setup, int width, int height);
  const FrameLight* const* begin(int tile) const { return lights_.data() + offsets_[size_t(tile)]; }
  const FrameLight* const* end(int tile) const { return lights_.data() + offsets_[size_t(tile) + 1]; }
  size_t references() const { return lights_.size(); }

 private:
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<uint32_t> offsets_;        ///< tiles + 1 offsets into lights_
  std::vector<uint32_t> cursor_;         ///< fill position per tile (build scratch)
  std::vector<const FrameLight*> lights_;
};

}  // namespace tileshade
