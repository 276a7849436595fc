// overlay_runtime/render_options.h — how a frame is rendered, and what it reports.
#pragma once
#include <cstdint>
#include <map>
#include <vector>

#include "master_shader/kernel_abi.h"
#include "overlay_runtime/cpu_isa.h"
#include "overlay_runtime/local_store.h"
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

struct RenderOptions {
  RenderMode mode = RenderMode::Uber;
  bool specular_sg = false;          ///< spherical-Gaussian specular (else exact pow)
  int workers = 0;                   ///< 0 = all hardware threads
  CullMode cull = CullMode::Full;
  uint32_t kernel_options = TS_OPT_ALL;  ///< TS_OPT_* switches
  KernelIsa isa = KernelIsa::Avx512;
  bool isa_forced = false;           ///< false: the best the CPU runs
  size_t local_store_bytes = kDefaultLocalStoreBytes;
  size_t overlay_bytes = 0;          ///< 0: the rest of the local store
  uint32_t tile_light_capacity = kDefaultTileLightCapacity;
};

/// How a subtile's kernel was chosen.
enum class KernelResolution : uint8_t { Uber = 0, Exact = 1, Superset = 2 };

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
  uint64_t max_tile_lights = 0, max_subtile_lights = 0;
  std::map<uint32_t, uint64_t> subtiles_per_key;  ///< canonical key bits -> subtile count
  void add(const FrameStats& o);
};

}  // namespace tileshade
