// cli/bench_measure.h — interleaved measurement of several renderer configurations for
// `tileshade bench`'s perm rows: one cold frame each, then N frames round-robin.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"

namespace tileshade::cli {

struct BenchConfig {
  std::string name;
  const Scene* scene = nullptr;
  RenderOptions options;
  size_t overlay_bytes = 0;  ///< the overlay area it really gets (for the tables)
};

struct BenchResult {
  std::string skipped;   ///< why the renderer could not be created (then nothing else is set)
  double cold_ms = 0;    ///< the first frame of a fresh renderer (empty overlay caches)
  std::vector<double> ms;  ///< the measured frames after it
  std::vector<double> setup_ms;  ///< per measured frame: the serial setup before the workers start
  std::vector<double> shade_ms, other_ms;  ///< per measured frame, summed over workers: shade
                                           ///< phase (kernels + overlay loads), all other phases
  FrameStats cold, steady;  ///< stats of the first and of the last frame
  FrameStats measured;      ///< the measured frames' stats added (phase timers summed)
  HdrImage image;           ///< the last frame
  double medianMs() const;
  double medianShadeMs() const;
  double medianOtherMs() const;
  bool ok() const { return skipped.empty(); }
};

/// Creates every renderer, renders one cold frame of each, then `frames` rounds of one frame
/// per configuration, so slow phases of a shared machine hit all rows alike. With `warm_frames`
/// > 0 each configuration renders that many untimed frames before its timed one in every round,
/// so the timed frame follows its own and not another configuration's (whose data would have
/// pushed its own out of the caches). Fails only when a frame fails.
bool measureInterleaved(const std::vector<BenchConfig>& configs, long long frames,
                        std::vector<BenchResult>* results, std::string* err, int warm_frames = 0);

/// Pixels whose RGBA halves differ bitwise; -1 when the sizes differ.
long long differingPixels(const HdrImage& a, const HdrImage& b);
/// hits / (hits + misses) in percent (0 with no lookups).
double hitRatePercent(const OverlayStats& o);
/// Share of kernel resolutions served by an exact permutation, in percent.
double exactPercent(const OverlayStats& o);

}  // namespace tileshade::cli
