// overlay_runtime/tile_worker.h — one worker (an "SPU"): its local store, and the per-tile job.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "overlay_runtime/cull_volume.h"
#include "overlay_runtime/elapsed_ns.h"
#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/kernel_resolver.h"
#include "overlay_runtime/light_bounds_batch.h"
#include "overlay_runtime/local_store.h"
#include "overlay_runtime/render_options.h"
#include "overlay_runtime/subtile_scan.h"
#include "overlay_runtime/tile_light_bins.h"
#include "scene/hdr_image.h"

namespace tileshade {

/// What every worker reads during a frame.
struct FrameContext {
  GBufferView gbuffer;
  const FrameSetup* setup = nullptr;
  const RenderOptions* options = nullptr;
  HdrImageView output;
  int tiles_x = 0, tiles_y = 0;
  size_t lights_visible = 0;
  FrameRecorder* recorder = nullptr;          ///< options->recorder, or null
  const FrameSetup* all_lights = nullptr;     ///< --validate-culling: setup without the camera cull
  const std::vector<uint8_t>* visible = nullptr;  ///< --validate-culling: file index -> survived the camera cull
  const TileLightBins* bins = nullptr;  ///< RenderOptions::light_bins: each tile's candidate lights
  NormalConeTest cone_test = NormalConeTest::forMaxNL(0.0);  ///< options->normal_cone_max_nl
};

class TileWorker {
 public:
  TileWorker(const LocalStoreMap& map, KernelResolver* resolver, int worker_index = 0);
  /// Called once per frame before any tile: sizes scratch lists (the only allocation).
  void beginFrame(const FrameContext& ctx);
  /// Shades tile `index` (row-major over the frame's tile grid).
  void renderTile(int index);
  /// Folds the kernel's counters into stats(); call once after the frame's last tile.
  void endFrame();
  FrameStats& stats() { return stats_; }
  /// Subtiles per canonical key this frame (indexed by key bits: kKeySpace entries).
  const std::vector<uint64_t>& keyCounts() const { return key_counts_; }
  /// The keys whose count is not 0, in the order they first appeared this frame.
  const std::vector<uint32_t>& keysSeen() const { return keys_seen_; }

 private:
  /// Ends the timed span that began at the last reading: adds its nanoseconds to `timer` and
  /// returns them; the next span begins at this reading (two phases in a row share one).
  uint64_t endSpan(uint64_t FrameStats::*timer) {
    const Clock::time_point end = Clock::now();
    const uint64_t ns = nsBetween(reading_, end);
    stats_.*timer += ns;
    reading_ = end;
    return ns;
  }
  /// Starts a span here: after work that no phase counts (records, debug passes).
  void restartSpan() { reading_ = Clock::now(); }
  void dmaIn(int x0, int y0);
  void dmaOut(int x0, int y0);
  void cullTile(const RegionBounds* bounds, int x0, int y0, int x1, int y1);
  void cullTileFromBin(const RegionBounds& bounds, int tile, int x0, int y0, int x1, int y1);
  void shadePasses(int tile_x0, int tile_y0);
  /// A subtile pass after culling and classification, ready to run.
  struct PreparedSubtile {
    int subtile = 0;
    uint32_t pass = 0;
    size_t begin = 0, end = 0;  ///< the run of tile_list_ this pass culled
    PermutationKey key;
    uint32_t type_first[TS_LIGHT_TYPES] = {0, 0, 0}, list_first[TS_LIGHT_TYPES] = {0, 0, 0};
    uint32_t count[TS_LIGHT_TYPES] = {0, 0, 0};
  };
  void runSubtilePass(int subtile, size_t begin, size_t end, uint32_t pass);
  /// Culls tile_list_[begin, end) for the subtile and classifies it. The kept lights' indices go
  /// to the subtile's list in the local store, relative to the run (the run is loaded), or, with
  /// `gathered`, to gathered[0, kept) as indices of tile_list_.
  void prepareSubtilePass(int subtile, size_t begin, size_t end, uint32_t pass, PreparedSubtile* out,
                          uint32_t* gathered = nullptr);
  /// RenderOptions::subtile_passes: shades a multi-pass tile subtile by subtile, copying only each
  /// subtile's kept lights into the local store.
  void shadeSubtilePasses();
  /// The end of the pass that starts at light b of n: as many lights as the local store's light
  /// list and plane pool hold (at least one). Light j is tile_list_[order[j]], or tile_list_[j].
  size_t runEnd(const uint32_t* order, size_t b, size_t n) const;
  /// Copies lights [b, e) (as runEnd) into the local store, rebased on the tile's origin, with
  /// their clip planes (callers time it as the phase light_dma).
  void copyRun(const uint32_t* order, size_t b, size_t e);
  void executeSubtilePass(const PreparedSubtile& prepared);
  void clearSubtileOutput(int subtile);
  // Recording (only with a FrameRecorder; tile_debug_passes.cpp).
  void recordSubtilePass(const PreparedSubtile& p, const KernelChoice& choice, const ts_KernelCounters& before,
                         uint64_t shade_ns);
  void countPixelLights(const PreparedSubtile& p, ts_KernelEntry entry, const ts_SubtileJob& job);
  void validateCulling(const PreparedSubtile& p, const ts_SubtileJob& job);
  /// Runs `entry` on the subtile of `job` with only `lights` (count per type, list 0..n-1 of
  /// each) as a middle pass into debug_accum_: afterwards it holds their summed contribution.
  void runIsolated(ts_KernelEntry entry, const ts_SubtileJob& job, const ts_Light* const lights[TS_LIGHT_TYPES],
                   const uint16_t* const lists[TS_LIGHT_TYPES], const uint32_t count[TS_LIGHT_TYPES],
                   const float (*planes)[4]);

  LocalStore store_;
  KernelResolver* resolver_;
  const FrameContext* ctx_ = nullptr;
  SubtileScan scans_[8];
  std::vector<const FrameLight*> tile_list_;   // the tile's lights in frame order
  std::vector<size_t> chunk_ends_;             // end of each light pass in tile_list_
  size_t type_end_[TS_LIGHT_TYPES] = {0, 0, 0};  // end of each light type's run in tile_list_
  LightBoundsBatch bounds_batch_;              // the bin's, then tile_list_'s bounds-test inputs
  std::vector<uint8_t> bounds_kept_;           // their verdicts (the bin's, or a pass's run)
  std::vector<uint32_t> gathered_;             // a subtile's kept lights (tile_list_ indices)
  std::vector<uint64_t> key_counts_;           // subtiles per canonical key (indexed by bits)
  std::vector<uint32_t> keys_seen_;            // the non-zero entries of key_counts_: a frame
                                               // clears and reports those, not all kKeySpace
  ts_KernelCounters counters_{};
  ts_TileOrigin origin_{};       // the current tile's position origin (kernel_abi.h)
  glm::dvec3 origin_d_{0.0};     // ... in double, to rebase its lights and planes
  FrameStats stats_;
  int worker_index_ = 0;
  int tile_index_ = 0;
  Clock::time_point reading_{};  ///< the phase timers' last clock reading (endSpan)
  uint64_t debug_ns_ = 0;  ///< this tile's debug-pass time
  FrameRecorder* recorder_ = nullptr;
  // Debug passes: an accumulator, removed-light copies and their planes, index lists.
  std::vector<float> debug_accum_;
  std::vector<ts_Light> debug_lights_[TS_LIGHT_TYPES];
  std::vector<std::array<float, 4>> debug_planes_;
  std::vector<uint32_t> debug_file_index_[TS_LIGHT_TYPES];
  std::vector<uint8_t> debug_stage_[TS_LIGHT_TYPES];
  std::vector<uint16_t> debug_iota_;
  std::vector<uint8_t> in_tile_;  ///< file index -> in this tile's list
};

}  // namespace tileshade
