// cli/bench_perm.cpp — `tileshade bench`'s perm rows: perm vs uber on the scene and on a
// diffuse-dominant variant, the overlay cache at the default budget, eviction and grouping
// rows, and the overlay-size sweep (table + PNG), all measured interleaved in one run.
#include "cli/bench_perm.h"

#include "cli/catalog_loading.h"

#include <algorithm>
#include <cstdio>

#include "cli/bench_measure.h"
#include "cli/bench_sweep.h"
#include "reference/reference_shader.h"
#include "scene/image_compare.h"

namespace tileshade::cli {

namespace {

bool hasPermutationsBeyondUber(const Catalog& c) {
  for (const CatalogEntry& e : c.entries())
    if ((e.info.key.bits & presenceBits()) != presenceBits()) return true;
  return false;
}

/// The diffuse-dominant variant: no specular albedo anywhere, metallic pixels made standard.
Scene makeDiffuseVariant(const Scene& s) {
  Scene v = s;
  for (uint32_t& w : v.gbuffer.gb1) w &= 0x00FFFFFFu;
  for (uint32_t& w : v.gbuffer.gb2)
    if ((w >> 24) == 1u) w &= 0x00FFFFFFu;
  return v;
}

/// Share (percent) of shaded subtile passes whose key needs no specular code.
double diffuseOnlyShare(const FrameStats& fs) {
  const uint32_t materials = (1u << 6) - 1;  // MatStandard .. MatEmissive (features.def bits 0-5)
  uint64_t shaded = 0, diffuse = 0;
  for (const auto& [bits, n] : fs.subtiles_per_key) {
    if (!(bits & materials)) continue;
    shaded += n;
    if (!PermutationKey{bits}.has(Feature::SpecularAlbedo)) diffuse += n;
  }
  return shaded ? 100.0 * double(diffuse) / double(shaded) : 0.0;
}

double kib(double bytes) { return bytes / 1024.0; }

void printErrorRow(const std::string& name, const BenchResult& r, const BenchResult& uber, const FloatImage& ref,
                   bool diff_vs_uber) {
  if (!r.ok() || !uber.ok()) {
    std::printf("%-36s skipped: %s\n", name.c_str(), (r.ok() ? uber : r).skipped.c_str());
    return;
  }
  CompareResult cr;
  std::string err;
  compareImages(ref, toFloatImage(r.image), &cr, &err);
  const double ms = r.medianMs();
  char diff[32] = "";
  if (diff_vs_uber) std::snprintf(diff, sizeof diff, "%lld", differingPixels(uber.image, r.image));
  std::printf("%-36s %9.2f %7.2fx %9.2f %7.2fx %9.2f %10.2e %10.2e %10s %5zu\n", name.c_str(), ms,
              uber.medianMs() / ms, r.medianShadeMs(), uber.medianShadeMs() / r.medianShadeMs(),
              r.medianOtherMs(), cr.p99_rel, cr.max_rel, diff, r.steady.subtiles_per_key.size());
}

/// The overlay-cache figures of perm at the default budget (cold first frame vs steady state).
void printCacheFigures(const BenchResult& perm, const BenchResult& uber, size_t overlay_bytes) {
  const OverlayStats &c = perm.cold.overlay, &s = perm.steady.overlay;
  std::printf("\noverlay cache, perm at the default budget (%.1f KiB overlay per worker, %d workers, LRU, grouped):\n",
              kib(double(overlay_bytes)), perm.steady.workers);
  std::printf("  hit rate      first frame %.1f%% (%llu hits, %llu misses); steady state (frame %zu) %.1f%% "
              "(%llu hits, %llu misses)\n",
              hitRatePercent(c), (unsigned long long)c.hits, (unsigned long long)c.misses, perm.ms.size() + 1,
              hitRatePercent(s), (unsigned long long)s.hits, (unsigned long long)s.misses);
  std::printf("  per worker    steady hit rate");
  for (const OverlayStats& w : perm.steady.overlay_per_worker)
    w.hits + w.misses ? std::printf(" %.1f%%", hitRatePercent(w)) : std::printf(" (no lookups)");
  std::printf("; resident high water %.1f KiB\n", kib(double(s.resident_high_water)));
  std::printf("  per frame     first: %llu misses, %llu evictions, %.1f KiB loaded; steady: %llu misses, "
              "%llu evictions, %.1f KiB loaded\n",
              (unsigned long long)c.misses, (unsigned long long)c.evictions, kib(double(c.bytes_loaded)),
              (unsigned long long)s.misses, (unsigned long long)s.evictions, kib(double(s.bytes_loaded)));
  std::printf("  resolutions   steady: %llu exact, %llu superset, %llu uber; %zu distinct keys in the frame\n",
              (unsigned long long)s.resolved_exact, (unsigned long long)s.resolved_superset,
              (unsigned long long)s.resolved_uber, perm.steady.subtiles_per_key.size());
  auto perMissUs = [](const OverlayStats& o) { return o.misses ? double(o.load_ns) / double(o.misses) / 1e3 : 0.0; };
  std::printf("  cost of a miss  load_ns / misses: %.2f us (first frame), %.2f us (steady)\n", perMissUs(c),
              perMissUs(s));
  const double d_perm = perm.cold_ms - perm.medianMs(), d_uber = uber.cold_ms - uber.medianMs();
  const long long extra = (long long)c.misses - (long long)s.misses;
  std::printf("                  cold frame %.2f ms vs steady median %.2f ms: %+.2f ms (uber's own cold frame: "
              "%+.2f ms)\n", perm.cold_ms, perm.medianMs(), d_perm, d_uber);
  const int w = std::max(1, perm.steady.workers);
  if (c.misses)
    std::printf("                  per first-frame miss (%llu): %.2f us of frame time, %.2f us net of uber's cold "
                "penalty (x%d workers: %.2f us of worker time)\n",
                (unsigned long long)c.misses, d_perm * 1e3 / double(c.misses), (d_perm - d_uber) * 1e3 / double(c.misses),
                w, (d_perm - d_uber) * 1e3 * w / double(c.misses));
  if (extra <= 0)
    std::printf("                  (the cold frame misses no more than steady state, %llu vs %llu: its extra time is\n"
                "                  cold-start cost shared with uber, not overlay misses)\n",
                (unsigned long long)c.misses, (unsigned long long)s.misses);
}

}  // namespace

BenchCatalog loadBenchCatalog(const Arguments& args, std::shared_ptr<const Catalog>* out, std::string* label,
                              std::string* message) {
  std::shared_ptr<Catalog> catalog;
  if (!loadCatalog(args, "bench", PermutationKey{}, &catalog, message)) return BenchCatalog::Error;
  if (args.has("permutations")) {
    *label = args.get("permutations");
  } else {
    *label = "embedded";
    if (!hasPermutationsBeyondUber(*catalog)) {
      *message = "perm rows need --permutations DIR (a `tileshade build --out DIR` catalog): this executable "
                 "embeds only the übershaders";
      return BenchCatalog::None;
    }
  }
  *out = catalog;
  return BenchCatalog::Loaded;
}

namespace {

/// The interleaved configurations of the perm tables and where each group of rows starts.
struct PermConfigs {
  std::vector<BenchConfig> configs;
  size_t policy_first = 0, sweep_first = 0;
  RenderOptions perm;
};

PermConfigs permConfigs(const PermBenchInput& in, KernelIsa isa, const SweepBudget& budget, const LocalStoreMap& map,
                        const Scene* variant) {
  PermConfigs pc;
  RenderOptions uber_o;
  uber_o.isa = isa;
  uber_o.isa_forced = true;
  RenderOptions perm_o = uber_o;
  perm_o.mode = RenderMode::Perm;
  perm_o.catalog = in.catalog;
  pc.perm = perm_o;
  std::vector<BenchConfig>& configs = pc.configs;
  configs = {{"uber", in.scene, uber_o, 0},
             {"perm", in.scene, perm_o, map.overlay_bytes},
             {"diffuse variant: uber", variant, uber_o, 0},
             {"diffuse variant: perm", variant, perm_o, map.overlay_bytes}};
  if (!in.quick) {  // rows 4, 5: how much of perm's gain uber's run-time diffuse-fast path already has
    RenderOptions u = uber_o, p = perm_o;
    u.kernel_options &= ~TS_OPT_DIFFUSE_FAST;
    p.kernel_options &= ~TS_OPT_DIFFUSE_FAST;
    configs.push_back({"diffuse variant: uber no diffuse-fast", variant, u, 0});
    configs.push_back({"diffuse variant: perm no diffuse-fast", variant, p, map.overlay_bytes});
  }
  pc.policy_first = configs.size();
  if (!in.quick) {
    RenderOptions o = perm_o;
    o.eviction = EvictionPolicy::FlushAll;
    configs.push_back({"perm flush-all eviction", in.scene, o, map.overlay_bytes});
    o = perm_o;
    o.group_by_key = false;
    configs.push_back({"perm no group-by-key", in.scene, o, map.overlay_bytes});
  }
  pc.sweep_first = configs.size();
  for (const SweepStep& st : sweepSteps(budget, map.overlay_bytes, in.quick)) {
    RenderOptions o = perm_o;
    o.overlay_bytes = st.bytes;
    configs.push_back({"perm overlay " + st.label, in.scene, o, st.bytes});
  }
  return pc;
}

void printPermVsUber(const PermBenchInput& in, const PermConfigs& pc, const std::vector<BenchResult>& res,
                     const FloatImage& variant_ref_f) {
  std::printf("\n%-36s %9s %8s %9s %8s %9s %10s %10s %10s %5s\n", "perm vs uber", "median ms", "vs uber",
              "shade ms", "shade x", "other ms", "p99 rel", "max rel", "px!=uber", "keys");
  printErrorRow("uber", res[0], res[0], *in.reference, false);
  printErrorRow("perm", res[1], res[0], *in.reference, true);
  printErrorRow("diffuse variant: uber", res[2], res[2], variant_ref_f, false);
  printErrorRow("diffuse variant: perm", res[3], res[2], variant_ref_f, true);
  if (pc.policy_first == 6) {
    printErrorRow(pc.configs[4].name, res[4], res[4], variant_ref_f, false);
    printErrorRow(pc.configs[5].name, res[5], res[4], variant_ref_f, true);
  }
  std::printf("vs uber / shade x: speed-up of the median frame / of the median shade phase (kernels + overlay\n"
              "loads, summed over workers) against the uber row above it; other ms: DMA, scan, culling and the light copy\n"
              "phases summed over workers (the same work in both modes).\n");
  std::printf("diffuse variant: the scene with every GB1 specular albedo byte 0 and metallic (material 1) made\n"
              "standard (0): %.1f%% of shaded subtile passes need no specular code (scene: %.1f%%). Its rows are\n"
              "compared with its own reference; 'vs uber' is against the uber row of the same G-buffer.\n",
              diffuseOnlyShare(res[3].steady), diffuseOnlyShare(res[1].steady));
}

void printCacheTable(const PermBenchInput& in, const PermConfigs& pc, const std::vector<BenchResult>& res,
                     KernelIsa isa, size_t overlay_bytes) {
  const double uber_ms = res[0].medianMs();
  std::printf("\n%-30s %8s %10s %8s %9s %9s %8s %8s %9s %8s %8s\n", "overlay cache (perm)", "ovl KiB",
              "median ms", "vs uber", "hit% 1st", "hit% stdy", "miss/fr", "evict/fr", "KiB ld/fr", "exact%",
              "px!=uber");
  auto cacheRow = [&](const BenchConfig& c, const BenchResult& r) {
    if (!r.ok()) {
      std::printf("%-30s skipped: %s\n", c.name.c_str(), r.skipped.c_str());
      return;
    }
    const OverlayStats& s = r.steady.overlay;
    std::printf("%-30s %8.1f %10.2f %7.2fx %8.1f%% %8.1f%% %8llu %8llu %9.1f %7.1f%% %8lld\n", c.name.c_str(),
                kib(double(c.overlay_bytes)), r.medianMs(), uber_ms / r.medianMs(), hitRatePercent(r.cold.overlay),
                hitRatePercent(s), (unsigned long long)s.misses, (unsigned long long)s.evictions,
                kib(double(s.bytes_loaded)), exactPercent(s), differingPixels(res[0].image, r.image));
  };
  cacheRow({"perm LRU (default)", in.scene, pc.perm, overlay_bytes}, res[1]);
  for (size_t i = pc.policy_first; i < pc.sweep_first; ++i) cacheRow(pc.configs[i], res[i]);
  std::printf("overlay-size sweep (LRU, grouped; '1 blob' = room for the largest %s blob beside the übershader):\n",
              isaName(isa));
  cacheRow({"perm overlay default", in.scene, pc.perm, overlay_bytes}, res[1]);
  for (size_t i = pc.sweep_first; i < pc.configs.size(); ++i) cacheRow(pc.configs[i], res[i]);
  std::printf("hit%%: hits / (hits + misses) of the first (cold) and the last frame; miss/fr, evict/fr, KiB ld/fr\n"
              "and exact%% (resolutions served by an exact permutation) of the last frame; px!=uber: pixels that\n"
              "differ from the uber row (expected 0). A key whose blob can never fit counts one miss, then\n"
              "hits on the pinned übershader.\n");
}

/// A third miss-cost estimate: slope of frame time over misses across the sweep rows without uber.
void printMissSlope(const PermConfigs& pc, const std::vector<BenchResult>& res) {
  std::vector<std::pair<double, double>> xy;  // misses per frame, median ms
  auto take = [&](const BenchResult& r) {
    if (r.ok() && r.steady.overlay.resolved_uber == 0) xy.push_back({double(r.steady.overlay.misses), r.medianMs()});
  };
  take(res[1]);
  for (size_t i = pc.sweep_first; i < pc.configs.size(); ++i) take(res[i]);
  double mx = 0, my = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : xy) mx += x / double(xy.size()), my += y / double(xy.size());
  for (const auto& [x, y] : xy) sxx += (x - mx) * (x - mx), sxy += (x - mx) * (y - my);
  if (xy.size() >= 3 && sxx > 0)
    std::printf("miss cost from the sweep: slope of median frame ms over misses/frame across the %zu rows that\n"
                "never fall back to the übershader = %.2f us of frame time per miss (%.0f..%.0f misses/frame; noise-limited)\n",
                xy.size(), sxy / sxx * 1e3, std::min_element(xy.begin(), xy.end())->first,
                std::max_element(xy.begin(), xy.end())->first);
}

bool plotSweep(const PermBenchInput& in, const PermConfigs& pc, const std::vector<BenchResult>& res, KernelIsa isa,
               size_t overlay_bytes, std::string* err) {
  std::vector<SweepPoint> points;
  points.push_back({kib(double(overlay_bytes)), res[1].medianMs(), hitRatePercent(res[1].steady.overlay),
                    exactPercent(res[1].steady.overlay)});
  for (size_t i = pc.sweep_first; i < pc.configs.size(); ++i)
    if (res[i].ok())
      points.push_back({kib(double(pc.configs[i].overlay_bytes)), res[i].medianMs(),
                        hitRatePercent(res[i].steady.overlay), exactPercent(res[i].steady.overlay)});
  const std::string title = "tileshade perm: overlay size sweep (" + std::string(isaName(isa)) + ", " +
                            std::to_string(res[1].steady.workers) + " workers, " +
                            std::to_string(in.scene->gbuffer.width) + "x" + std::to_string(in.scene->gbuffer.height) + ")";
  if (!writeSweepPlot(in.plot_path, title, points, res[0].medianMs(), err)) return false;
  std::printf("wrote %s (frame ms and hit rate against overlay KiB)\n", in.plot_path.c_str());
  return true;
}

int benchFailure(const std::string& err) {
  std::fprintf(stderr, "tileshade bench: %s\n", err.c_str());
  return 1;
}

}  // namespace

int runPermBench(const PermBenchInput& in) {
  const Catalog& catalog = *in.catalog;
  const PermutationKey exact_mode{};  // the bench scene shades with exact specular
  KernelIsa isa;
  if (!catalog.chooseIsa(exact_mode, &isa)) {
    std::printf("\nperm rows skipped: catalog %s has no übershader %s for an ISA this CPU runs\n",
                in.catalog_label.c_str(), keyToId(uberKey(exact_mode)).c_str());
    return 0;
  }
  const SweepBudget budget = sweepBudget(catalog, isa, exact_mode);
  std::string err;
  LocalStoreMap map;
  if (!planLocalStore(kDefaultLocalStoreBytes, 0, kDefaultTileLightCapacity, &map, &err)) return benchFailure(err);
  const Scene variant = makeDiffuseVariant(*in.scene);
  const PermConfigs pc = permConfigs(in, isa, budget, map, &variant);

  std::printf("\nperm rows: catalog %s (%zu blobs; %zu for %s exact specular, mean %.1f KiB, largest %.1f KiB, "
              "übershader %.1f KiB), %zu configurations, one cold frame each, then %lld frames interleaved "
              "round-robin\n",
              in.catalog_label.c_str(), catalog.entries().size(), budget.blobs, isaName(isa),
              kib(budget.mean_blob), kib(double(budget.largest_blob)), kib(double(budget.uber_bytes)),
              pc.configs.size(), in.frames);
  HdrImage variant_ref;
  ReferenceStats vrs;
  if (!renderReference(variant.gbuffer, variant.lights, ReferenceOptions{}, &variant_ref, &vrs, &err))
    return benchFailure(err);
  std::vector<BenchResult> res;
  if (!measureInterleaved(pc.configs, in.frames, &res, &err)) return benchFailure(err);
  if (!res[0].ok() || !res[1].ok()) {
    std::printf("perm rows skipped: %s\n", (!res[0].ok() ? res[0] : res[1]).skipped.c_str());
    return 0;
  }
  printPermVsUber(in, pc, res, toFloatImage(variant_ref));
  printCacheFigures(res[1], res[0], map.overlay_bytes);
  printCacheTable(in, pc, res, isa, map.overlay_bytes);
  printMissSlope(pc, res);
  if (in.plot_path.empty()) return 0;  // the chart only when asked for (--plot FILE.svg)
  return plotSweep(in, pc, res, isa, map.overlay_bytes, &err) ? 0 : benchFailure(err);
}

}  // namespace tileshade::cli
