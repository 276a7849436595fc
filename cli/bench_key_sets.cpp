// cli/bench_key_sets.cpp — catalogs side by side: keys, blobs, kernels, hit rate, frame time.
#include "cli/bench_key_sets.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "cli/bench_baselines.h"
#include "cli/bench_measure.h"
#include "overlay_runtime/overlay_cache.h"

namespace tileshade::cli {

namespace {

/// Permutation blobs of the row's ISA beside the übershaders.
size_t blobsBesideUber(const Catalog& c, KernelIsa isa) {
  size_t n = 0;
  for (const CatalogEntry& e : c.entries())
    if (e.info.isa == isa && (e.info.key.bits & presenceBits()) != presenceBits()) ++n;
  return n;
}

/// The kernels the frame's keys resolve to by the runtime's rule (exact, cheapest superset,
/// übershader), through a cache large enough to hold every blob: what the overlay must hold for
/// the frame to miss nothing.
bool kernelsOfFrame(const Catalog& c, KernelIsa isa, const FrameStats& fs, size_t* kernels, size_t* bytes,
                    std::string* err) {
  size_t all = 0;
  for (const CatalogEntry& e : c.entries()) all += (e.info.code_size + 63) / 64 * 64;
  OverlayCache cache(&c, isa, false, all, EvictionPolicy::Lru);
  if (!cache.init(err)) return false;
  std::set<uint32_t> run;
  for (const auto& [bits, n] : fs.subtiles_per_key) run.insert(cache.resolve(PermutationKey{bits}).run_key);
  *kernels = run.size();
  *bytes = 0;
  for (uint32_t k : run) {
    const int i = c.find(PermutationKey{k}, isa);
    if (i >= 0) *bytes += c.entries()[size_t(i)].info.code_size;
  }
  return true;
}

}  // namespace

bool loadKeySetRows(const std::string& list, bool trust_permissions, std::vector<KeySetRow>* rows, std::string* err) {
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    auto c = std::make_shared<Catalog>();
    if (item == "embedded") {
      c->addEmbedded();
    } else {
      CatalogTrust trust;
      trust.trust_permissions = trust_permissions;
      if (!c->addDirectory(item, err, trust)) return *err = "--key-sets: " + *err, false;  // *err names the directory
      if (!c->refusals().empty()) return *err = "--key-sets: " + item + ": " + c->refusalSummary(), false;
    }
    rows->push_back({item, c});
  }
  if (rows->empty()) return *err = "--key-sets: no catalog named ('embedded' or directories, comma-separated)", false;
  return true;
}

bool runKeySetBench(const Scene& scene, const std::vector<KeySetRow>& rows, long long frames, const KernelIsa* isa_choice,
                    std::string* err) {
  std::vector<BenchConfig> configs;
  RenderOptions uber;
  if (isa_choice) uber.isa = *isa_choice, uber.isa_forced = true;
  configs.push_back({"uber", &scene, uber, 0});
  for (const KeySetRow& r : rows) {
    RenderOptions perm = uber;
    perm.mode = RenderMode::Perm;
    perm.catalog = r.catalog;
    configs.push_back({r.label, &scene, perm, 0});
  }
  std::vector<BenchResult> res;
  if (!measureInterleaved(configs, frames, &res, err)) return false;
  if (!res[0].ok()) return *err = "uber: " + res[0].skipped, false;
  const KernelIsa isa = res[0].steady.isa;
  const Spread u = spreadOf(res[0].ms);
  std::printf("\nkey sets side by side (%s, %d workers, default overlay budget %.1f KiB per worker, %lld interleaved "
              "frames after a cold one)\n",
              isaName(isa), res[0].steady.workers, double(res.back().steady.local_store_overlay) / 1024.0, frames);
  std::printf("%-34s %6s %6s %7s %8s %9s %9s %8s %9s %16s %8s %15s %8s\n", "key set", "keys", "blobs", "kernels",
              "kern KiB", "hit% 1st", "hit% stdy", "miss/fr", "median ms", "p25..p75 ms", "vs uber", "ratio p25..p75",
              "px!=uber");
  std::printf("%-34s %6zu %6s %7s %8s %9s %9s %8s %9.2f %7.2f..%-7.2f %8s %15s %8s\n", "uber",
              res[0].steady.subtiles_per_key.size(), "-", "1", "-", "-", "-", "-", u.median, u.p25, u.p75, "1.00x", "",
              "");
  for (size_t i = 1; i < res.size(); ++i) {
    const BenchResult& r = res[i];
    if (!r.ok()) {
      std::printf("%-34s skipped: %s\n", configs[i].name.c_str(), r.skipped.c_str());
      continue;
    }
    const Catalog& c = *rows[i - 1].catalog;
    size_t kernels = 0, bytes = 0;
    if (!kernelsOfFrame(c, r.steady.isa, r.steady, &kernels, &bytes, err)) return false;
    std::vector<double> ratio;  // per round: this row's frame over uber's frame of the same round
    for (size_t f = 0; f < r.ms.size() && f < res[0].ms.size(); ++f) ratio.push_back(res[0].ms[f] / r.ms[f]);
    const Spread s = spreadOf(r.ms), q = spreadOf(ratio);
    std::string label = configs[i].name;
    if (label.size() > 34) label = "..." + label.substr(label.size() - 31);
    std::printf("%-34s %6zu %6zu %7zu %8.1f %8.1f%% %8.1f%% %8llu %9.2f %7.2f..%-7.2f %7.2fx %7.2f..%-7.2f %8lld\n",
                label.c_str(), r.steady.subtiles_per_key.size(), blobsBesideUber(c, r.steady.isa), kernels,
                double(bytes) / 1024.0, hitRatePercent(r.cold.overlay), hitRatePercent(r.steady.overlay),
                (unsigned long long)r.steady.overlay.misses, s.median, s.p25, s.p75, q.median, q.p25, q.p75,
                differingPixels(res[0].image, r.image));
  }
  std::printf(
      "keys: distinct canonical keys of the frame; blobs: permutation blobs of the catalog for this ISA\n"
      "besides the übershaders; kernels / kern KiB: the kernels the frame's keys resolve to (exact, cheapest\n"
      "superset, übershader) and their code; hit%%: overlay-cache hits / lookups of the first and of the\n"
      "last frame (LRU, grouped, resident-superset substitution as `render`); vs uber: median of the\n"
      "per-round ratio uber frame / row frame (> 1: faster than uber), with its quartiles; px!=uber:\n"
      "pixels that differ from uber's frame (expected 0).\n");
  return true;
}

}  // namespace tileshade::cli
