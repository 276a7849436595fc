// overlay_runtime/frame_stats.cpp — summing per-worker statistics.
#include <algorithm>

#include "overlay_runtime/render_options.h"

namespace tileshade {

void FrameStats::add(const FrameStats& o) {
#define RENDER_COUNTER(Name, Desc) Name += o.Name;
#define RENDER_TIMER(Name, Desc) Name += o.Name;
#include "overlay_runtime/render_stats.def"
  max_tile_lights = std::max(max_tile_lights, o.max_tile_lights);
  max_subtile_lights = std::max(max_subtile_lights, o.max_subtile_lights);
  for (const auto& [k, v] : o.subtiles_per_key) subtiles_per_key[k] += v;
}

uint64_t FrameStats::phaseNs() const {
  uint64_t ns = 0;
#define RENDER_COUNTER(Name, Desc)
#define RENDER_TIMER(Name, Desc) ns += Name;
#include "overlay_runtime/render_stats.def"
  return ns;
}

}  // namespace tileshade
