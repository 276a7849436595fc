// cli/trace_json.h — a recorded frame in the Chrome trace-event format (Perfetto, chrome://tracing):
// one track per worker, one slice per tile, its phases nested inside.
#pragma once
#include <nlohmann/json.hpp>

#include "tileshade/frame_recording.h"

namespace tileshade::cli {

nlohmann::json frameTrace(const api::FrameRecording& rec, const std::string& label);

}  // namespace tileshade::cli
