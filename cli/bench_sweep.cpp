// cli/bench_sweep.cpp — overlay-size sweep steps and chart for `tileshade bench`.
#include "cli/bench_sweep.h"

#include <algorithm>

#include "cli/svg_chart.h"
#include "scene/atomic_file.h"

namespace tileshade::cli {

namespace {
size_t round64(size_t n) { return (n + 63) / 64 * 64; }
}  // namespace

SweepBudget sweepBudget(const Catalog& catalog, KernelIsa isa, PermutationKey mode) {
  SweepBudget b;
  const PermutationKey uber = uberKey(mode);
  double sum = 0;
  size_t others = 0;
  for (const CatalogEntry& e : catalog.entries()) {
    if (e.info.isa != isa || (e.info.key.bits & modeBits()) != (uber.bits & modeBits())) continue;
    ++b.blobs;
    if (e.info.key == uber) {
      b.uber_bytes = e.info.code_size;
      continue;
    }
    b.largest_blob = std::max<size_t>(b.largest_blob, e.info.code_size);
    sum += e.info.code_size;
    ++others;
  }
  b.mean_blob = others ? sum / double(others) : 0;
  return b;
}

std::vector<SweepStep> sweepSteps(const SweepBudget& b, size_t default_bytes, bool quick) {
  const size_t uber_only = round64(b.uber_bytes);
  std::vector<SweepStep> steps;
  for (size_t k : quick ? std::vector<size_t>{32} : std::vector<size_t>{64, 48, 32, 24, 16})
    steps.push_back({std::to_string(k) + " KiB", k * 1024});
  if (!quick && b.largest_blob) steps.push_back({"uber + 1 blob", round64(uber_only + b.largest_blob)});
  steps.push_back({"uber only", uber_only});
  std::vector<SweepStep> kept;
  for (const SweepStep& s : steps)
    if (s.bytes < default_bytes && s.bytes >= uber_only &&
        std::none_of(kept.begin(), kept.end(), [&](const SweepStep& k) { return k.bytes == s.bytes; }))
      kept.push_back(s);
  std::sort(kept.begin(), kept.end(), [](const SweepStep& x, const SweepStep& y) { return x.bytes > y.bytes; });
  return kept;
}

bool writeSweepPlot(const std::string& path, const std::string& title, const std::vector<SweepPoint>& points,
                    double uber_ms, std::string* err) {
  std::vector<SweepPoint> p = points;
  std::sort(p.begin(), p.end(), [](const SweepPoint& a, const SweepPoint& b) { return a.overlay_kib < b.overlay_kib; });
  svg::LineChart chart;
  chart.id = "overlay-sweep";
  chart.title = title;
  chart.x_label = "overlay area per worker (KiB)";
  chart.left_label = "frame time (ms, median)";
  chart.right_label = "percent of lookups";
  chart.right_fixed = true;
  svg::Series ms{"perm frame ms", "#1f77b4", {}, {}, false};
  svg::Series uber{"uber frame ms (reference)", "#969696", {}, {}, false};
  svg::Series hit{"hit rate %", "#e67814", {}, {}, true};
  svg::Series exact{"served by exact permutation %", "#2ca02c", {}, {}, true};
  for (const SweepPoint& s : p) {
    ms.x.push_back(s.overlay_kib);
    ms.y.push_back(s.frame_ms);
    hit.x.push_back(s.overlay_kib);
    hit.y.push_back(s.hit_percent);
    exact.x.push_back(s.overlay_kib);
    exact.y.push_back(s.exact_percent);
  }
  if (!p.empty()) {
    uber.x = {p.front().overlay_kib, p.back().overlay_kib};
    uber.y = {uber_ms, uber_ms};
  }
  chart.series = {ms, uber, hit, exact};
  return writeBytesAtomically(path, svg::lineChart(chart), err);
}

}  // namespace tileshade::cli
