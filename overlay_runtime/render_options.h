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
  /// The host's speed-ups kept behind a switch (true: shipping; off: the code each replaced, the
  /// same bits): one bool per row of implementation_switches.def, where each is described.
#define TS_IMPLEMENTATION_SWITCH(Field, BenchRow, BenchTable) bool Field = true;
#include "overlay_runtime/implementation_switches.def"
  /// The subtile stage's normal-cone test (full culling): a light behind every normal of the
  /// subtile is removed. Its price is the subtile's cone (a pass over its normals) plus a test per
  /// light; what it buys depends on the scene (bench row `uber no normal-cone`). Off: the same bits.
  bool normal_cone_cull = true;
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

/// Where bench measures a switch of implementation_switches.def.
enum class SwitchBenchTable : uint8_t { Frame, FixedPhases };

/// One row of implementation_switches.def.
struct ImplementationSwitch {
  const char* field;             ///< the RenderOptions member's name
  bool RenderOptions::*member;
  const char* bench_row;         ///< bench's row with the switch off
  SwitchBenchTable bench_table;
};

inline constexpr ImplementationSwitch kImplementationSwitches[] = {
#define TS_IMPLEMENTATION_SWITCH(Field, BenchRow, BenchTable) \
  {#Field, &RenderOptions::Field, BenchRow, SwitchBenchTable::BenchTable},
#include "overlay_runtime/implementation_switches.def"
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
