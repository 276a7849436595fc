// cli/bench_recording.h — `tileshade bench`'s recording-cost rows: the same frame with the frame
// recorder off and on (and with the debug-only passes), measured interleaved.
#pragma once
#include <memory>
#include <string>

#include "overlay_runtime/catalog.h"
#include "scene/default_scene.h"

namespace tileshade::cli {

/// Prints the rows; `catalog` may be null (then uber rows only). Fails only when a frame fails.
bool runRecordingBench(const Scene& scene, std::shared_ptr<const Catalog> catalog, long long frames, std::string* err);

}  // namespace tileshade::cli
