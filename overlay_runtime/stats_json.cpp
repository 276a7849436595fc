// overlay_runtime/stats_json.cpp — FrameStats to JSON.
#include "overlay_runtime/stats_json.h"

namespace tileshade {

nlohmann::json frameStatsToJson(const FrameStats& s) {
  nlohmann::json j;
  j["frame_seconds"] = s.frame_seconds;
  j["setup_seconds"] = s.setup_seconds;
  j["workers"] = s.workers;
  j["isa"] = isaName(s.isa);
  j["lights_in_file"] = s.lights_in_file;
  j["lights_visible"] = s.lights_visible;
  j["catalog_generation"] = s.catalog_generation;
  j["kernel_calls_permutation"] = s.calls_permutation;
  j["kernel_calls_uber"] = s.calls_uber;
  j["local_store_per_worker"] = {{"budget_bytes", s.local_store_budget},
                                 {"data_bytes", s.local_store_data},
                                 {"overlay_code_bytes", s.local_store_overlay},
                                 {"allocated_bytes", s.local_store_data + s.local_store_overlay}};
  nlohmann::json work, phases, desc;
#define RENDER_COUNTER(Name, Desc) work[#Name] = s.Name;
#define RENDER_TIMER(Name, Desc) phases[#Name] = s.Name;
#include "overlay_runtime/render_stats.def"
  work["max_tile_lights"] = s.max_tile_lights;
  work["max_subtile_lights"] = s.max_subtile_lights;
  const uint64_t shaded_tiles = s.tiles - s.tiles_all_sky;
  work["mean_tile_lights"] = shaded_tiles ? double(s.tile_light_refs) / double(shaded_tiles) : 0.0;
  work["mean_subtile_lights"] = s.subtiles ? double(s.subtile_light_refs) / double(s.subtiles) : 0.0;  // per shaded subtile
  j["work"] = work;
  j["phase_ns_summed_over_workers"] = phases;
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& [bits, count] : s.subtiles_per_key)
    keys.push_back({{"key", keyToId(PermutationKey{bits})},
                    {"features", keyToNames(PermutationKey{bits})},
                    {"subtile_passes", count}});
  j["permutations"] = keys;
  auto overlayJson = [](const OverlayStats& o) {
    nlohmann::json oj;
#define OVERLAY_COUNTER(Name, Desc) oj[#Name] = o.Name;
#include "overlay_runtime/overlay_stats.def"
    const uint64_t lookups = o.hits + o.misses;
    oj["hit_rate"] = lookups ? double(o.hits) / double(lookups) : 0.0;
    return oj;
  };
  if (!s.overlay_per_worker.empty()) {
    nlohmann::json per = nlohmann::json::array();
    for (const OverlayStats& o : s.overlay_per_worker) per.push_back(overlayJson(o));
    j["overlay_cache"] = {{"total", overlayJson(s.overlay)}, {"per_worker", per}};
  }
  j["distinct_keys"] = s.subtiles_per_key.size();
  return j;
}

}  // namespace tileshade
