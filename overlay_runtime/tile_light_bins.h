// overlay_runtime/tile_light_bins.h — the per-frame binning of lights to 64x64 tiles by their
// conservative screen rectangles, so a tile's cull reads only the lights whose rectangle meets it.
#pragma once
#include <cstdint>
#include <vector>

#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/light_bounds_batch.h"

namespace tileshade {

/// For each tile (row-major over the frame's tile grid), the frame's lights whose screen rectangle
/// overlaps the tile's in-frame pixel rectangle (FrameLight::overlapsRect, the test a tile's cull
/// applies first), in frame order: light types in order, each in file order. So a tile's list
/// built from its bin is the list the scan over every light builds, in the same order.
/// A bin holds frame indices (light g of the frame: types in order, each in file order); beside
/// them, each light's bounds-stage inputs once per frame (a 32-byte Input and 3 bytes of Traits,
/// with its pointer), so a tile's cull gathers them from compact arrays instead of a line of each
/// scattered FrameLight.
class TileLightBins {
 public:
  /// Rebuilds the bins for `setup` on a width x height frame (reuses its storage across frames).
  /// bounds_inputs = false (RenderOptions::batched_bounds off): no lane inputs or traits, which
  /// only the batched bounds stage reads (inputs() and traits() are then not to be used).
  void build(const FrameSetup& setup, int width, int height, bool bounds_inputs = true);
  const uint32_t* begin(int tile) const { return index_.data() + offsets_[size_t(tile)]; }
  const uint32_t* end(int tile) const { return index_.data() + offsets_[size_t(tile) + 1]; }
  size_t references() const { return index_.size(); }
  /// Light g of the frame, its bounds inputs and traits (LightBoundsBatch::inputOf).
  const FrameLight* light(uint32_t g) const { return by_index_[g]; }
  const FrameLight* const* lightsByIndex() const { return by_index_.data(); }
  const LightBoundsBatch::Input* inputs() const { return inputs_.data(); }
  const LightBoundsBatch::Traits* traits() const { return traits_.data(); }

 private:
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<uint32_t> offsets_;  ///< tiles + 1 offsets into index_
  std::vector<uint32_t> cursor_;   ///< fill position per tile (build scratch)
  struct TileRange {
    uint16_t tx0, ty0, tx1, ty1;  ///< inclusive; tx0 > tx1: no tile
  };
  std::vector<TileRange> ranges_;     ///< per frame light: the tiles its rectangle meets (build scratch)
  std::vector<int32_t> row_counts_;   ///< per tile row, tiles_x + 1 count differences (build scratch)
  std::vector<uint32_t> index_;    ///< every bin's frame indices, bin after bin
  std::vector<const FrameLight*> by_index_;
  std::vector<LightBoundsBatch::Input> inputs_;
  std::vector<LightBoundsBatch::Traits> traits_;
};

}  // namespace tileshade
