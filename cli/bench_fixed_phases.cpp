// cli/bench_fixed_phases.cpp — the fixed-phase table: each phase's share of worker time and the frame
// time with each fixed-phase switch (RenderOptions) on and off, side by side.
#include "cli/bench_fixed_phases.h"

#include <cstdio>
#include <vector>

#include "cli/bench_baselines.h"
#include "cli/bench_measure.h"
#include "overlay_runtime/optimisations.h"

namespace tileshade::cli {

namespace {

// The phase timers of render_stats.def, in its order.
struct PhaseColumn {
  const char* name;
  uint64_t FrameStats::*field;
};
const PhaseColumn kPhases[] = {
#define RENDER_COUNTER(Name, Desc)
#define RENDER_TIMER(Name, Desc) {#Name, &FrameStats::Name},
#include "overlay_runtime/render_stats.def"
};

bool isFixedPhase(const PhaseColumn& p) { return p.field != &FrameStats::shade_ns; }

}  // namespace

bool runFixedPhaseBench(const Scene& scene, std::shared_ptr<const Catalog> catalog, long long frames,
                        const KernelIsa* isa, std::string* err) {
  std::vector<BenchConfig> configs;
  auto add = [&](const std::string& name, auto tweak) {
    RenderOptions o;
    if (isa) o.isa = *isa, o.isa_forced = true;
    tweak(o);
    configs.push_back({name, &scene, o, 0});
  };
  add("uber (shipping)", [](RenderOptions&) {});
  for (const ImplementationSwitch& sw : kImplementationSwitches)  // the host's speed-ups; light-bins is in bench's first table
    if (sw.bench_table == SwitchBenchTable::FixedPhases)
      add(sw.bench_row, [m = sw.member](RenderOptions& o) { o.*m = false; });
  for (const OptimisationInfo& opt : optimisations())  // the host stages' switches; the kernel's are in bench's first table
    if (!opt.kernel_bit) add("uber no " + std::string(opt.flag), [bit = opt.bit](RenderOptions& o) { disableOptimisations(bit, &o); });
  if (catalog)
    add("perm (shipping)", [&](RenderOptions& o) {
      o.mode = RenderMode::Perm;
      o.catalog = catalog;
    });
  std::vector<BenchResult> res;
  if (!measureInterleaved(configs, frames, &res, err, 1)) return false;
  if (!res[0].ok()) return *err = configs[0].name + ": " + res[0].skipped, false;

  std::printf("\nfixed phases (%d workers, %lld interleaved frames after a cold one; shares of the summed phase time)\n",
              res[0].steady.workers, frames);
  std::printf("%-28s %9s %16s %8s %15s %8s", "configuration", "median ms", "p25..p75 ms", "vs 1st", "ratio p25..p75",
              "setup ms");
  for (const PhaseColumn& p : kPhases) {
    std::string label(p.name);
    label = label.substr(0, label.size() - 3);  // drop "_ns"
    std::printf(" %11s", label.c_str());
  }
  std::printf(" %8s %8s %8s %8s\n", "fixed", "busy ms", "gap ms", "px!=1st");
  for (size_t i = 0; i < res.size(); ++i) {
    const BenchResult& r = res[i];
    if (!r.ok()) {
      std::printf("%-28s skipped: %s\n", configs[i].name.c_str(), r.skipped.c_str());
      continue;
    }
    std::vector<double> ratio;  // per round: the first row's frame over this row's
    for (size_t f = 0; f < r.ms.size() && f < res[0].ms.size(); ++f) ratio.push_back(res[0].ms[f] / r.ms[f]);
    const Spread s = spreadOf(r.ms), q = spreadOf(ratio);
    double total = 0, fixed = 0;
    for (const PhaseColumn& p : kPhases) {
      total += double(r.measured.*p.field);
      if (isFixedPhase(p)) fixed += double(r.measured.*p.field);
    }
    std::printf("%-28s %9.2f %7.2f..%-7.2f %7.2fx %6.2f..%-6.2f %8.2f", configs[i].name.c_str(), s.median, s.p25,
                s.p75, q.median, q.p25, q.p75, spreadOf(r.setup_ms).median);
    for (const PhaseColumn& p : kPhases)
      std::printf(" %10.1f%%", total > 0 ? 100.0 * double(r.measured.*p.field) / total : 0.0);
    std::vector<double> busy, gap;  // per frame: the phases' time per worker; the frame's time outside them
    for (size_t f = 0; f < r.shade_ms.size() && f < r.other_ms.size() && f < r.ms.size() && f < r.setup_ms.size(); ++f) {
      busy.push_back((r.shade_ms[f] + r.other_ms[f]) / double(r.steady.workers > 0 ? r.steady.workers : 1));
      gap.push_back(r.ms[f] - r.setup_ms[f] - busy.back());
    }
    const double busy_ms = busy.empty() ? 0.0 : spreadOf(busy).median, gap_ms = gap.empty() ? 0.0 : spreadOf(gap).median;
    std::printf(" %7.1f%% %8.2f %8.2f %8lld\n", total > 0 ? 100.0 * fixed / total : 0.0, busy_ms, gap_ms,
                differingPixels(res[0].image, r.image));
  }
  std::printf(
      "vs 1st: median of the per-round ratio first row's frame / this row's frame (< 1: slower than the\n"
      "shipping row), with its quartiles. setup ms: median of the frame's serial setup (prepareFrame, light\n"
      "bins), before the workers start; not a phase. Phase columns: each phase timer (render_stats.def) summed over\n"
      "workers and frames, as a share of all of them; fixed: every phase but shading. busy ms: median over the\n"
      "frames of the phases' time per worker (their sum over workers / workers); gap ms: median of the\n"
      "frame's time outside the setup and that mean (dispatch, idle workers at the end, work between tiles). px!=1st: pixels\n"
      "differing from the first row (expected 0).\n");
  return true;
}

}  // namespace tileshade::cli
