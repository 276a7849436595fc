// cli/bench_scaling.h — `tileshade bench --scaling`: the default scene at lights {256, 1k, 4k, 16k,
// 64k} x resolutions {360p, 720p, 1080p, 4K}, frame time, culling share and ns per lit light-pixel.
#pragma once
#include <string>

namespace tileshade::cli {

/// Renders every cell (uber, all workers, `frames` measured frames after a warm-up) and prints
/// the table. `max_pixels` / `max_lights` cap the cells (0: no cap). False only if a frame fails.
bool runScalingBench(long long frames, long long max_pixels, long long max_lights, std::string* err);

}  // namespace tileshade::cli
