// overlay_runtime/stats_json.h — FrameStats as the JSON of `--stats FILE` (SPEC section 4).
#pragma once
#include <nlohmann/json.hpp>

#include "overlay_runtime/render_options.h"

namespace tileshade {

/// Counters and timers (from render_stats.def), derived figures, and usage per permutation key.
nlohmann::json frameStatsToJson(const FrameStats& stats);

}  // namespace tileshade
