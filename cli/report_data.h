// cli/report_data.h — the data of the HTML report: one JSON document inlined into the page.
#pragma once
#include <nlohmann/json.hpp>

#include "cli/render_debug_outputs.h"

namespace tileshade::cli {

/// Meta, the frame and per-pixel light counts (base64), per-subtile columns, per-tile rows, the
/// key table, the culling funnel per worker, overlay-cache figures per worker, culling errors.
nlohmann::json reportData(const RecordedFrame& frame);

}  // namespace tileshade::cli
