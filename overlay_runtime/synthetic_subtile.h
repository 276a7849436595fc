// overlay_runtime/synthetic_subtile.h — one subtile built to classify as exactly a given key (its
// materials, specular presence, sky, light types, diffuse-only and specular lights, clip planes,
// partial stencils), laid out as in a local store, and a direct kernel call on it. Used by the
// blob probe (overlay_runtime/blob_probe_child.h) and the per-key equivalence tests.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "master_shader/kernel_abi.h"
#include "permutations/permutation_key.h"

namespace tileshade {

struct SyntheticSubtile {
  std::vector<uint32_t> planes[TS_GBUFFER_PLANES];
  std::vector<ts_Light> lights[TS_LIGHT_TYPES];
  std::vector<uint16_t> lists[TS_LIGHT_TYPES];
  std::vector<std::array<float, 4>> planes4;
  ts_FrameConstants frame{};
  ts_TileOrigin origin{};  ///< lights and planes are relative to it, as in a tile
  ts_UnpackTables tables{};
};

/// The subtile whose classification is `key`. `variant` (0, 1, 2, ...) varies depths, albedos
/// and light placement so that several distinct subtiles of one key can be compared.
SyntheticSubtile makeSyntheticSubtile(PermutationKey key, uint32_t variant = 0);

/// The subtile of `key` (which has point lights) with its lights replaced by `n` copies of its
/// first point light, made to reach every pixel (no cut-off radius): every (light, quad) pair of
/// a quad with a live pixel is shaded and none is skipped. The bench's light-loop rows time it.
SyntheticSubtile makeLightLoopSubtile(PermutationKey key, uint32_t n);

/// What one kernel call wrote: the subtile's fp16 RGBA (TS_SUBTILE_W x TS_SUBTILE_H pixels at a
/// row stride of TS_TILE_SIZE), and whether any byte around its output, accumulator or counters
/// (guard bands of 4 KiB each side) changed: a kernel must write only what the job points at.
struct KernelRun {
  std::vector<uint16_t> rgba;
  ts_KernelCounters counters{};  ///< what the call added to zeroed counters
  bool wrote_outside = false;
};

/// The job of one kernel call on the subtile (one pass: first and last, options TS_OPT_ALL),
/// pointing into `subtile`; the caller sets accum, out_rgba and counters.
ts_SubtileJob syntheticSubtileJob(const SyntheticSubtile& subtile);

/// Calls `entry` once on the subtile (one pass: first and last), options TS_OPT_ALL.
KernelRun runOnSyntheticSubtile(ts_KernelEntry entry, const SyntheticSubtile& subtile);

}  // namespace tileshade
