// cli/bench_recording.cpp — recording off vs on, side by side (docs/visualisation.md, "Cost").
#include "cli/bench_recording.h"

#include <algorithm>
#include <cstdio>

#include "cli/bench_measure.h"
#include "overlay_runtime/frame_recording.h"

namespace tileshade::cli {

namespace {

/// The q-quantile (0..1) of `v`, nearest rank.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

bool runRecordingBench(const Scene& scene, std::shared_ptr<const Catalog> catalog, long long frames, std::string* err) {
  FrameRecorder records;  // what --trace, --record and the per-subtile layers need
  FrameRecorder::Options debug_options;
  debug_options.pixel_lights = true;
  FrameRecorder with_pixels(debug_options);  // + the debug-only per-pixel light count
  std::vector<BenchConfig> configs;
  auto add = [&](const std::string& name, RenderMode mode, FrameRecorder* rec) {
    BenchConfig c;
    c.name = name;
    c.scene = &scene;
    c.options.mode = mode;
    c.options.catalog = catalog;
    c.options.recorder = rec;
    configs.push_back(c);
  };
  if (catalog) {
    add("perm recording off", RenderMode::Perm, nullptr);
    add("perm recording on", RenderMode::Perm, &records);
  }
  add("uber recording off", RenderMode::Uber, nullptr);
  add("uber recording on", RenderMode::Uber, &records);
  add("uber + pixel lights", RenderMode::Uber, &with_pixels);
  std::vector<BenchResult> results;
  if (!measureInterleaved(configs, frames, &results, err)) return false;
  std::printf("\n%-26s %10s %10s %10s %10s %10s %10s\n", "recording cost", "median ms", "vs off", "paired", "p25..p75",
              "shade ms", "px!=off");
  for (size_t i = 0; i < configs.size(); ++i) {
    const BenchResult& r = results[i];
    if (!r.ok()) {
      std::printf("%-26s skipped: %s\n", configs[i].name.c_str(), r.skipped.c_str());
      continue;
    }
    // Each "on" row is compared with the "off" row of its mode (the first row of that mode).
    size_t off = i;
    while (off > 0 && configs[off - 1].options.mode == configs[i].options.mode) --off;
    const double ratio = results[off].medianMs() > 0 ? r.medianMs() / results[off].medianMs() : 0;
    // Paired: frame k of this row against frame k of the off row (rendered right before it), so a
    // slow phase of the machine cancels; its median and quartiles are the cost and its spread.
    std::vector<double> paired;
    for (size_t k = 0; k < r.ms.size() && k < results[off].ms.size(); ++k)
      if (results[off].ms[k] > 0) paired.push_back((r.ms[k] / results[off].ms[k] - 1.0) * 100.0);
    char spread[48] = "";
    if (off != i) std::snprintf(spread, sizeof spread, "%+.1f..%+.1f%%", quantile(paired, 0.25), quantile(paired, 0.75));
    char med[24] = "";
    if (off != i) std::snprintf(med, sizeof med, "%+.1f%%", quantile(paired, 0.5));
    std::printf("%-26s %10.2f %+9.1f%% %10s %10s %10.2f %10lld\n", configs[i].name.c_str(), r.medianMs(), (ratio - 1.0) * 100.0,
                med, spread, r.medianShadeMs(), differingPixels(results[off].image, r.image));
  }
  std::printf(
      "recording on: per-tile and per-subtile records (what --trace, --record and the debug.* layers\n"
      "other than pixelLights need); + pixel lights: also the exact per-pixel light count (each kept\n"
      "light shaded alone once more: debug only). Frames interleaved, medians of %lld. vs off: ratio of\n"
      "the medians; paired: median of the per-round ratios (each frame against the off frame of its\n"
      "round), p25..p75 their quartiles. Instruction counts: benchmarks/recording_cost_callgrind.sh.\n",
      frames);
  return true;
}

}  // namespace tileshade::cli
