// cli/bench_measure.cpp — interleaved measurement and small helpers of `tileshade bench`.
#include "cli/bench_measure.h"

#include <algorithm>

#include "cli/bench_perm.h"

namespace tileshade::cli {

double benchMedian(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double BenchResult::medianMs() const { return benchMedian(ms); }
double BenchResult::medianShadeMs() const { return benchMedian(shade_ms); }
double BenchResult::medianOtherMs() const { return benchMedian(other_ms); }

bool measureInterleaved(const std::vector<BenchConfig>& configs, long long frames,
                        std::vector<BenchResult>* results, std::string* err, int warm_frames) {
  results->assign(configs.size(), BenchResult{});
  std::vector<std::unique_ptr<FrameRenderer>> renderers(configs.size());
  for (size_t i = 0; i < configs.size(); ++i) {
    std::string why;
    renderers[i] = FrameRenderer::create(configs[i].options, &why);
    if (!renderers[i]) (*results)[i].skipped = why.empty() ? "could not create the renderer" : why;
  }
  for (long long round = 0; round <= frames; ++round) {
    for (size_t i = 0; i < configs.size(); ++i) {
      if (!renderers[i]) continue;
      BenchResult& r = (*results)[i];
      FrameStats fs;
      for (int w = 0; w <= (round == 0 ? 0 : warm_frames); ++w)  // the last one is timed
        if (!renderers[i]->render(configs[i].scene->gbuffer, configs[i].scene->lights, &r.image, &fs, err)) {
          *err = configs[i].name + ": " + *err;
          return false;
        }
      if (round == 0) {
        r.cold = fs;
        r.cold_ms = fs.frame_seconds * 1e3;
      } else {
        r.ms.push_back(fs.frame_seconds * 1e3);
        r.setup_ms.push_back(fs.setup_seconds * 1e3);
        r.shade_ms.push_back(double(fs.shade_ns) / 1e6);
        r.other_ms.push_back(double(fs.fixedPhaseNs()) / 1e6);
        r.steady = fs;
        r.measured.add(fs);
      }
    }
  }
  return true;
}

long long differingPixels(const HdrImage& a, const HdrImage& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size()) return -1;
  long long n = 0;
  for (size_t i = 0; i + 3 < a.rgba.size(); i += 4)
    if (a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] || a.rgba[i + 2] != b.rgba[i + 2] ||
        a.rgba[i + 3] != b.rgba[i + 3])
      ++n;
  return n;
}

double hitRatePercent(const OverlayStats& o) {
  const uint64_t lookups = o.hits + o.misses;
  return lookups ? 100.0 * double(o.hits) / double(lookups) : 0.0;
}

double exactPercent(const OverlayStats& o) {
  const uint64_t all = o.resolved_exact + o.resolved_superset + o.resolved_uber;
  return all ? 100.0 * double(o.resolved_exact) / double(all) : 0.0;
}

}  // namespace tileshade::cli
