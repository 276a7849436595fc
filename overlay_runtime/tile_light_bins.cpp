// overlay_runtime/tile_light_bins.cpp — counting-sort binning of the frame's lights to tiles.
#include "overlay_runtime/tile_light_bins.h"

#include <algorithm>

#include "master_shader/kernel_abi.h"

namespace tileshade {

namespace {

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/// The tiles [tx0, tx1] x [ty0, ty1] whose in-frame pixel rectangles f's rectangle overlaps
/// (FrameLight::overlapsRect): each tile of the range does, since a rectangle that starts inside
/// the frame meets every tile its bounds span, clipped or not.
bool tileRange(const FrameLight& f, int width, int height, int tiles_x, int tiles_y, int* tx0, int* ty0, int* tx1,
               int* ty1) {
  if (f.rect_x1 <= f.rect_x0 || f.rect_y1 <= f.rect_y0) return false;
  if (f.rect_x0 >= width || f.rect_y0 >= height || f.rect_x1 <= 0 || f.rect_y1 <= 0) return false;
  const int t = int(TS_TILE_SIZE);
  *tx0 = std::max(0, floorDiv(f.rect_x0, t));
  *ty0 = std::max(0, floorDiv(f.rect_y0, t));
  *tx1 = std::min(tiles_x - 1, floorDiv(f.rect_x1 - 1, t));
  *ty1 = std::min(tiles_y - 1, floorDiv(f.rect_y1 - 1, t));
  return *tx0 <= *tx1 && *ty0 <= *ty1;
}

}  // namespace

void TileLightBins::build(const FrameSetup& setup, int width, int height, bool bounds_inputs) {
  const int t = int(TS_TILE_SIZE);
  tiles_x_ = (width + t - 1) / t;
  tiles_y_ = (height + t - 1) / t;
  const size_t tiles = size_t(tiles_x_) * size_t(tiles_y_);
  offsets_.assign(tiles + 1, 0);
  const size_t n = setup.visibleLights();
  by_index_.resize(n);
  inputs_.resize(bounds_inputs ? n : 0);
  traits_.resize(bounds_inputs ? n : 0);
  ranges_.resize(n);
  // Count: each light adds 1 to a run of tiles in each row of its range, as a difference at the
  // run's two ends (one row of tiles_x + 1 per tile row), then a prefix sum along the rows.
  const size_t row = size_t(tiles_x_) + 1;
  row_counts_.assign(size_t(tiles_y_) * row, 0);
  uint32_t g = 0;
  for (const std::vector<FrameLight>& list : setup.lights)
    for (const FrameLight& f : list) {
      const uint32_t index = g++;
      by_index_[index] = &f;
      if (bounds_inputs) traits_[index] = LightBoundsBatch::inputOf(f, &inputs_[index]);
      int tx0, ty0, tx1, ty1;
      TileRange& r = ranges_[index];
      if (!tileRange(f, width, height, tiles_x_, tiles_y_, &tx0, &ty0, &tx1, &ty1)) {
        r = TileRange{1, 1, 0, 0};  // empty
        continue;
      }
      r = TileRange{uint16_t(tx0), uint16_t(ty0), uint16_t(tx1), uint16_t(ty1)};
      for (int ty = ty0; ty <= ty1; ++ty) {
        ++row_counts_[size_t(ty) * row + size_t(tx0)];
        --row_counts_[size_t(ty) * row + size_t(tx1) + 1];
      }
    }
  for (int ty = 0; ty < tiles_y_; ++ty) {
    int32_t run = 0;
    for (int tx = 0; tx < tiles_x_; ++tx) {
      run += row_counts_[size_t(ty) * row + size_t(tx)];
      const size_t tile = size_t(ty) * size_t(tiles_x_) + size_t(tx);
      offsets_[tile + 1] = offsets_[tile] + uint32_t(run);
    }
  }
  index_.resize(offsets_[tiles]);
  cursor_.assign(offsets_.begin(), offsets_.end() - 1);
  // Place, in frame order, so each bin keeps frame order.
  for (uint32_t i = 0; i < uint32_t(n); ++i) {
    const TileRange r = ranges_[i];
    for (int ty = r.ty0; ty <= r.ty1; ++ty) {
      uint32_t* cursor = cursor_.data() + size_t(ty) * size_t(tiles_x_);
      for (int tx = r.tx0; tx <= r.tx1; ++tx) index_[cursor[tx]++] = i;
    }
  }
}

}  // namespace tileshade
