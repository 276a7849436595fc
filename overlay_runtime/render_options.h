// overlay_runtime/render_options.h — how a frame is rendered, and what it reports.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "master_shader/kernel_abi.h"
#include "permutations/kernel_isa.h"
#include "overlay_runtime/kernel_resolver.h"
#include "overlay_runtime/local_store.h"
#include "overlay_runtime/overlay_cache.h"
#include "permutations/permutation_key.h"

namespace tileshade {

/// Which culling stages run (each only removes lights whose contribution is exactly zero).
enum class CullMode : uint8_t {
  None,     ///< every subtile gets every light of the file
  Tile,     ///< camera-frustum and 64x64 tile culling
  Subtile,  ///< ... plus 32x16 subtile bounds
  Full,     ///< ... plus clip planes, stencil masks and normal cones per subtile (default)
};

enum class RenderMode : uint8_t { Uber, Perm };


class FrameRecorder;  // overlay_runtime/frame_recording.h

struct RenderOptions {
  RenderMode mode = RenderMode::Uber;
  bool specular_sg = false;          ///< spherical-Gaussian specular (else exact pow)
  /// Uber mode, exact specular: run the static übershader (no runtime specialisation; the bench's
  /// baseline row, kernel_resolver.h) instead of the shipping one. Same image within fp16.
  bool static_uber = false;
  int workers = 0;                   ///< 0 = all hardware threads
  CullMode cull = CullMode::Full;
  /// Bin the frame's lights to tiles by screen rectangle once per frame (tile_light_bins.h), so a
  /// tile's cull reads only its bin instead of every visible light. Same lists, same bits.
  bool light_bins = true;
  /// The tile (from its bin) and subtile bounds stages for eight lights at a time
  /// (light_bounds_batch.h): the same decisions as the scalar lightTouchesRegion, so the same
  /// lists and bits. Off: one light at a time.
  bool batched_bounds = true;
  /// DMA out of full tile rows into a 16-byte aligned image with streaming (non-temporal)
  /// stores: no read of the destination lines. The same bytes either way.
  bool stream_output = true;
  /// A tile with more lights than one pass holds: each subtile's kept lights are copied into the
  /// local store on their own, in frame order, in as few passes as they fit (usually one), instead
  /// of every pass of the tile's list being copied and shaded for each subtile. The same sums in
  /// the same order, so the same bits. Off: each subtile runs every pass of the tile's list.
  bool subtile_passes = true;
  /// The subtile stage's normal-cone test (full culling): a light behind every normal of the
  /// subtile is removed. Its price is the subtile's cone (a pass over its normals) plus a test per
  /// light; what it buys depends on the scene (bench row `uber no normal-cone`). Off: the same bits.
  bool normal_cone_cull = true;
  /// The scan of a subtile inside the frame in 8-lane vectors across all its rows (subtile_scan.h)
  /// instead of pixel by pixel (bench row `uber per-pixel scan`). Off: the same scans and bits.
  bool vector_scan = true;
  /// The normal-cone stage's cone from the scan's per-component byte ranges (cull_volume.h,
  /// normalConeFromByteBox) instead of a pass over every pixel's normal (bench row `uber per-pixel
  /// cone`). Wider where the normals curve, so it may remove fewer lights. The same bits.
  bool byte_box_cone = true;
  /// The batched bounds stage's lanes gathered from the bins' inputs and compacted eight lights at
  /// a time (light_bounds_batch.h) instead of one field at a time (bench row `uber scalar
  /// gather`). The same lanes, lists and bits.
  bool transposed_gather = true;
  /// The thread that calls render is worker 0 (in the kernels' floating-point mode while it
  /// renders) and spins briefly for the others at the end, so a frame wakes one thread fewer and
  /// does not sleep through its end (bench row `uber caller waits`). Off: every worker has a
  /// thread of its own and the caller sleeps until they finish. The same bits.
  bool caller_renders = true;
  uint32_t kernel_options = TS_OPT_ALL;  ///< TS_OPT_* switches
  /// Attenuation cut-off approximation (frame_setup.h, attenuationCutoffRadius): 0 = shipping.
  double attenuation_cutoff = 0.0;
  /// Normal-cone culling threshold (cull_volume.h, NormalConeTest): 0 = shipping (only lights with
  /// N . L <= 0 at every pixel of the subtile are culled); c in (0, 1) also culls lights whose
  /// N . L is at most c there (an approximation: their grazing light is lost).
  double normal_cone_max_nl = 0.0;
  /// Math accuracy tier; not Shipping only with mode Uber and exact specular (FrameRenderer::create).
  KernelMath kernel_math = KernelMath::Shipping;
  KernelIsa isa = KernelIsa::Avx512;
  bool isa_forced = false;           ///< false: the best the CPU runs
  size_t local_store_bytes = kDefaultLocalStoreBytes;
  size_t overlay_bytes = 0;          ///< 0: the rest of the local store
  uint32_t tile_light_capacity = kDefaultTileLightCapacity;
  // --mode perm
  std::shared_ptr<const Catalog> catalog;  ///< the blobs to load (required for Perm)
  EvictionPolicy eviction = EvictionPolicy::Lru;
  bool strict = false;         ///< any non-exact resolution fails the frame
  bool group_by_key = true;    ///< run a tile's subtiles grouped by key (fewer overlay loads)
  float resident_slack = 0.25f;  ///< serve with a resident superset up to 25% costlier (<0: off)
  /// Records every tile and subtile of each frame (render --report/--debug-exr/--trace...);
  /// null = off, and then nothing is recorded or measured beyond FrameStats.
  FrameRecorder* recorder = nullptr;
};

/// Statistics of one frame (SPEC section 4).
struct FrameStats {
#define RENDER_COUNTER(Name, Desc) uint64_t Name = 0;
#define RENDER_TIMER(Name, Desc) uint64_t Name = 0;
#include "overlay_runtime/render_stats.def"
  double frame_seconds = 0;
  double setup_seconds = 0;
  int workers = 0;
  KernelIsa isa = KernelIsa::Avx2;
  size_t lights_in_file = 0, lights_visible = 0;
  /// The most lights a tile's cull kept, and a subtile's (all its lights, over every pass).
  uint64_t max_tile_lights = 0, max_subtile_lights = 0;
  uint64_t catalog_generation = 0;  ///< --mode perm: the catalog generation the whole frame ran
  uint64_t calls_permutation = 0;   ///< kernel calls served by a permutation (exact or superset)
  uint64_t calls_uber = 0;          ///< kernel calls served by the übershader
  /// Each worker's local store as allocated (docs/local_store.md): the budget, the data block, and
  /// the overlay's code memory (0 in uber mode, which loads no code).
  uint64_t local_store_budget = 0, local_store_data = 0, local_store_overlay = 0;
  std::map<uint32_t, uint64_t> subtiles_per_key;  ///< canonical key bits -> subtile count
  OverlayStats overlay;                            ///< --mode perm: totals over workers
  std::vector<OverlayStats> overlay_per_worker;
  void add(const FrameStats& o);
  /// Every phase timer of render_stats.def summed (worker time inside the phases).
  uint64_t phaseNs() const;
  /// Every phase but shading: the fixed phases (DMA in and out, scan, culling, the light copy).
  uint64_t fixedPhaseNs() const { return phaseNs() - shade_ns; }
};

}  // namespace tileshade
