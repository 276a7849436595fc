// overlay_runtime/tile_worker.h — one worker (an "SPU"): its local store, and the per-tile job.
#pragma once
#include <cstdint>
#include <vector>

#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/kernel_resolver.h"
#include "overlay_runtime/local_store.h"
#include "overlay_runtime/render_options.h"
#include "overlay_runtime/subtile_scan.h"
#include "scene/hdr_image.h"

namespace tileshade {

/// What every worker reads during a frame.
struct FrameContext {
  const GBuffer* gbuffer = nullptr;
  const FrameSetup* setup = nullptr;
  const RenderOptions* options = nullptr;
  HdrImage* output = nullptr;
  int tiles_x = 0, tiles_y = 0;
};

class TileWorker {
 public:
  TileWorker(const LocalStoreMap& map, KernelResolver* resolver);
  /// Called once per frame before any tile: sizes scratch lists (the only allocation).
  void beginFrame(const FrameContext& ctx);
  /// Shades tile `index` (row-major over the frame's tile grid).
  void renderTile(int index);
  /// Folds the kernel's counters into stats(); call once after the frame's last tile.
  void endFrame();
  FrameStats& stats() { return stats_; }
  const std::vector<uint64_t>& keyCounts() const { return key_counts_; }

 private:
  void dmaIn(int x0, int y0);
  void dmaOut(int x0, int y0);
  void cullTile(const RegionBounds* bounds, int x0, int y0, int x1, int y1);
  void shadePasses(int tile_x0, int tile_y0);
  /// A subtile pass after culling and classification, ready to run.
  struct PreparedSubtile {
    int subtile = 0;
    uint32_t pass = 0;
    PermutationKey key;
    uint32_t type_first[TS_LIGHT_TYPES] = {0, 0, 0}, list_first[TS_LIGHT_TYPES] = {0, 0, 0};
    uint32_t count[TS_LIGHT_TYPES] = {0, 0, 0};
  };
  void runSubtilePass(int subtile, size_t begin, size_t end, uint32_t pass);
  void prepareSubtilePass(int subtile, size_t begin, size_t end, uint32_t pass, PreparedSubtile* out);
  void executeSubtilePass(const PreparedSubtile& prepared);
  void clearSubtileOutput(int subtile);

  LocalStore store_;
  KernelResolver* resolver_;
  const FrameContext* ctx_ = nullptr;
  SubtileScan scans_[8];
  std::vector<const FrameLight*> tile_list_;   // the tile's lights in frame order
  std::vector<size_t> chunk_ends_;             // end of each light pass in tile_list_
  std::vector<uint64_t> key_counts_;           // subtiles per canonical key (indexed by bits)
  ts_KernelCounters counters_{};
  ts_TileOrigin origin_{};       // the current tile's position origin (kernel_abi.h)
  glm::dvec3 origin_d_{0.0};     // ... in double, to rebase its lights and planes
  FrameStats stats_;
};

}  // namespace tileshade
