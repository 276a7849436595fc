// cli/bench_feature_cost.cpp — cost per feature per quad: each row's synthetic subtile classifies
// as a base key plus one feature (overlay_runtime/synthetic_subtile.h); the kernel is called on it
// repeatedly and its best time per call turned into cycles at the calibrated clock. Then the light
// loop per shaded light-quad (makeLightLoopSubtile) and its divisions' floor (bench_divider_floor.h).
#include "cli/bench_feature_cost.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "cli/bench_divider_floor.h"
#include "overlay_runtime/kernel_resolver.h"
#include "overlay_runtime/synthetic_subtile.h"
#include "permutations/kernel_isa.h"

namespace tileshade::cli {

double measureCoreGhz() {
  double best = 0;
  for (int rep = 0; rep < 25; ++rep) {  // short runs, best of many: a shared core preempts long ones
    uint64_t iters = 500000, acc = 0;
    const auto t0 = std::chrono::steady_clock::now();
    // 8 dependent adds per iteration: 8 cycles (the loop counter runs beside them).
    asm volatile(
        "1:\n\t"
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
        "dec %1\n\tjnz 1b\n"
        : "+r"(acc), "+r"(iters));
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 8.0 * 500000.0 / ns);
  }
  return best;
}

namespace {

struct Job {
  SyntheticSubtile st;
  std::vector<uint16_t> out = std::vector<uint16_t>(TS_TILE_SIZE * TS_SUBTILE_H * 4);
  std::vector<float> accum = std::vector<float>(3 * TS_SUBTILE_PIXELS);
  ts_KernelCounters counters{};
  ts_SubtileJob job{};
  uint32_t lights = 0;
  explicit Job(PermutationKey key) : Job(makeSyntheticSubtile(key, 0)) {}
  explicit Job(SyntheticSubtile subtile) : st(std::move(subtile)), job(syntheticSubtileJob(st)) {
    for (int t = 0; t < TS_LIGHT_TYPES; ++t) lights += job.count[t];
    job.accum = accum.data();
    job.out_rgba = out.data();
    job.counters = &counters;
  }
};

/// Best (minimum over repetitions) nanoseconds per kernel call: many short repetitions, so that
/// on a shared machine some run without preemption.
double nsPerCall(ts_KernelEntry entry, const ts_SubtileJob& job, int calls, int reps) {
  double best = 1e30;
  for (int rep = 0; rep < reps; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) entry(&job);
    best = std::min(best, std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / calls);
  }
  return best;
}

PermutationKey diffuseBaseKey() {
  PermutationKey base;
  for (Feature f : {Feature::MatStandard, Feature::LightPoint, Feature::DiffuseOnlyLights}) base.set(f, true);
  return base;
}

/// Cycles per shaded pair: `copies` + 1 copies of one light against 1 copy (makeLightLoopSubtile).
double lightQuadCycles(ts_KernelEntry entry, PermutationKey key, uint32_t copies, int calls, int reps, double ghz) {
  Job one(makeLightLoopSubtile(key, 1)), many(makeLightLoopSubtile(key, copies + 1));
  const double pairs = double(copies) * TS_QUADS_PER_SUBTILE;
  return (nsPerCall(entry, many.job, std::max(1, calls / 10), reps) - nsPerCall(entry, one.job, calls, reps)) * ghz / pairs;
}
}  // namespace

double diffuseLightQuadCycles() {
  const double ghz = measureCoreGhz();
  return lightQuadCycles(uberKernel(bestCpuIsa(), false), diffuseBaseKey(), 256, 20, 20, ghz);
}


void runFeatureCostBench(bool quick) {
  const KernelIsa isa = bestCpuIsa();
  const ts_KernelEntry uber = uberKernel(isa, false), stat = staticUberKernel(isa);
  double ghz = measureCoreGhz();
  const PermutationKey base = diffuseBaseKey();
  struct Row {
    std::string name;
    std::vector<Feature> add;
  };
  const std::vector<Row> rows = {
      {"base: standard, 4 diffuse-only points", {}},
      {"+ specular (lights and albedo)", {Feature::SpecularLights, Feature::SpecularAlbedo}},
      {"+ metallic", {Feature::MatMetallic, Feature::SpecularAlbedo, Feature::SpecularLights}},
      {"+ skin", {Feature::MatSkin}},
      {"+ translucent", {Feature::MatTranslucent}},
      {"+ foliage", {Feature::MatFoliage}},
      {"+ emissive", {Feature::MatEmissive}},
      {"+ 4 spot lights", {Feature::LightSpot}},
      {"+ 4 line lights", {Feature::LightLine}},
      {"+ clip planes (1 light)", {Feature::ClipPlanes}},
      {"+ stencil mask (1 light)", {Feature::StencilMask}},
      {"+ sky pixels", {Feature::Sky}},
  };
  const int calls = 50, reps = quick ? 20 : 200;
  std::printf("\ncost per feature per quad (%s kernels, one thread; cycles = ns x %.2f GHz, the clock calibrated by\n"
              "a dependent-add chain: this VM gives perf no cycle counter)\n",
              isaName(isa), ghz);
  std::printf("%-40s %6s %10s %10s %11s %10s %10s %11s\n", "synthetic subtile (32 quads)", "lights", "uber cyc/q",
              "delta", "cyc/q/light", "static c/q", "delta", "static/uber");
  double base_u = 0, base_s = 0;
  for (const Row& r : rows) {
    PermutationKey key = base;
    for (Feature f : r.add) key.set(f, true);
    Job j(key);
    const double cu = nsPerCall(uber, j.job, calls, reps) * ghz / TS_QUADS_PER_SUBTILE;
    const double cs = nsPerCall(stat, j.job, calls, reps) * ghz / TS_QUADS_PER_SUBTILE;
    if (r.add.empty()) base_u = cu, base_s = cs;
    std::printf("%-40s %6u %10.0f %+10.0f %11.1f %10.0f %+10.0f %10.2fx\n", r.name.c_str(), j.lights, cu, cu - base_u,
                cu / std::max(1u, j.lights), cs, cs - base_s, cs / cu);
  }
  // The light loop alone: the difference between 257 copies of one point light and 1, each
  // reaching every pixel, per shaded (light, quad) pair.
  constexpr uint32_t kCopies = 256;
  PermutationKey spec = base;
  spec.set(Feature::DiffuseOnlyLights, false);
  spec.set(Feature::SpecularLights, true);
  spec.set(Feature::SpecularAlbedo, true);
  for (const auto& [name, key] : {std::pair<const char*, PermutationKey>{"diffuse point", base},
                                  std::pair<const char*, PermutationKey>{"specular point", spec}}) {
    const double cu = lightQuadCycles(uber, key, kCopies, calls, reps, ghz);
    const double cs = lightQuadCycles(stat, key, kCopies, calls, reps, ghz);
    std::printf("%-40s %6u %10s %10s %11.1f %10s %10s %10.2fx\n", (std::string("per shaded light-quad, ") + name).c_str(),
                kCopies, "-", "-", cu, "-", "-", cs / cu);
  }
  std::printf("%-40s %6s %10s %10s %11.1f %10s %10s %10s\n", "floor: its divisions alone", "-", "-", "-",
              dividerFloorNsPerLightQuad(isa) * ghz, "-", "-", "-");
  ghz = std::max(ghz, measureCoreGhz());  // the clock again after the rows (best of both)
  std::printf("clock after the rows: %.2f GHz\n", ghz);
  std::printf("cyc/q: cycles per 4x4 quad per kernel call (all its lights); delta: against the base row. Every\n"
              "quad of these subtiles holds each material present (the worst case for per-quad branches).\n"
              "per shaded light-quad rows: cycles per (light, quad) pair of the light loop alone, from 257 copies of one\n"
              "point light that reaches every pixel less 1 copy (none skipped); static/uber there is the static\n"
              "übershader's cost per pair over the übershader's. floor: the kernel's two divisions and one square\n"
              "root of a light-quad alone (16 lanes, eight light-quads at a time: what the divider needs per pair).\n");
}

}  // namespace tileshade::cli
