// overlay_runtime/tile_light_bins.cpp — counting-sort binning of the frame's lights to tiles.
#include "overlay_runtime/tile_light_bins.h"

#include <algorithm>

#include "master_shader/kernel_abi.h"

namespace tileshade {

namespace {

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/// The tiles [tx0, tx1] x [ty0, ty1] that may overlap f's rectangle (exact bounds of the
/// overlapsRect predicate before the frame-edge clip; callers re-check each tile).
bool tileRange(const FrameLight& f, int tiles_x, int tiles_y, int* tx0, int* ty0, int* tx1, int* ty1) {
  if (f.rect_x1 <= f.rect_x0 || f.rect_y1 <= f.rect_y0) return false;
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
  // Two passes in frame order (count, then place): each bin keeps frame order.
  for (int pass = 0; pass < 2; ++pass) {
    uint32_t g = 0;
    for (const std::vector<FrameLight>& list : setup.lights)
      for (const FrameLight& f : list) {
        const uint32_t index = g++;
        if (pass == 0) {
          by_index_[index] = &f;
          if (bounds_inputs) traits_[index] = LightBoundsBatch::inputOf(f, &inputs_[index]);
        }
        int tx0, ty0, tx1, ty1;
        if (!tileRange(f, tiles_x_, tiles_y_, &tx0, &ty0, &tx1, &ty1)) continue;
        for (int ty = ty0; ty <= ty1; ++ty)
          for (int tx = tx0; tx <= tx1; ++tx) {
            const int x0 = tx * t, y0 = ty * t;
            if (!f.overlapsRect(x0, y0, std::min(x0 + t, width), std::min(y0 + t, height))) continue;
            const size_t tile = size_t(ty) * size_t(tiles_x_) + size_t(tx);
            if (pass == 0)
              ++offsets_[tile + 1];
            else
              index_[cursor_[tile]++] = index;
          }
      }
    if (pass == 0) {
      for (size_t i = 0; i < tiles; ++i) offsets_[i + 1] += offsets_[i];
      index_.resize(offsets_[tiles]);
      cursor_.assign(offsets_.begin(), offsets_.end() - 1);
    }
  }
}

}  // namespace tileshade
