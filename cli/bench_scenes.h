// cli/bench_scenes.h — `tileshade bench --compare-scenes`: several scenes side by side in one run
// (frame time, ns per lit light-pixel per core, culling share, distinct keys, overlay hit rate).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "overlay_runtime/catalog.h"

namespace tileshade::cli {

/// `list` is comma-separated: "default" (the built-in scene at its defaults) or a directory with
/// gbuffer.exr + lights.json (import-scene). Every scene is loaded first (an error names the
/// scene); then uber and, with `catalog`, perm frames of all scenes are measured interleaved and
/// one row per scene is printed. Fails only when loading or a frame fails.
bool runSceneComparison(const std::string& list, std::shared_ptr<const Catalog> catalog, long long frames, std::string* err);

}  // namespace tileshade::cli
