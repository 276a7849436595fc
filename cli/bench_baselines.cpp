// cli/bench_baselines.cpp — the baseline table of `tileshade bench`: static übershader (every
// feature everywhere, branch-free), übershader (runtime specialisation per quad), perm, and the
// plain float C++ tiled-deferred peer, interleaved frame by frame, each checked against the reference.
#include "cli/bench_baselines.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>

#include "cli/bench_measure.h"
#include "cli/bench_peer.h"
#include "overlay_runtime/frame_renderer.h"
#include "scene/image_compare.h"
#include "scene/worker_count.h"

namespace tileshade::cli {

Spread spreadOf(std::vector<double> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))]; };
  s.median = v[v.size() / 2];
  s.p25 = at(0.25);
  s.p75 = at(0.75);
  s.min = v.front();
  s.max = v.back();
  return s;
}

namespace {

struct BaselineRow {
  std::string name;
  std::function<bool(HdrImage*, double* ms, double* shade_ms, uint64_t* lit, std::string*)> frame;
  std::vector<double> ms, shade_ms;
  uint64_t lit = 0;
  HdrImage image;
};

}  // namespace

bool runBaselineBench(const Scene& scene, const FloatImage& reference, std::shared_ptr<const Catalog> catalog,
                      long long frames, std::string* err) {
  std::vector<BaselineRow> rows;
  auto uber_stats = std::make_shared<FrameStats>();  // the uber row's last frame: its light-loop mix
  auto addRenderer = [&](const std::string& name, RenderOptions o, std::shared_ptr<FrameStats> keep = nullptr) {
    std::string why;
    auto r = std::shared_ptr<FrameRenderer>(FrameRenderer::create(o, &why).release());
    if (!r) {
      std::printf("%-26s skipped: %s\n", name.c_str(), why.c_str());
      return;
    }
    BaselineRow row;
    row.name = name;
    row.frame = [r, &scene, keep](HdrImage* img, double* ms, double* shade_ms, uint64_t* lit, std::string* e) {
      FrameStats fs;
      if (!r->render(scene.gbuffer, scene.lights, img, &fs, e)) return false;
      if (keep) *keep = fs;
      *ms = fs.frame_seconds * 1e3;
      *shade_ms = double(fs.shade_ns) / 1e6;
      *lit = fs.lit_light_pixels;
      return true;
    };
    rows.push_back(std::move(row));
  };
  RenderOptions stat;
  stat.static_uber = true;
  addRenderer("static uber (branch-free)", stat);
  addRenderer("uber", RenderOptions{}, uber_stats);
  if (catalog) {
    RenderOptions perm;
    perm.mode = RenderMode::Perm;
    perm.catalog = catalog;
    addRenderer("perm", perm);
  }
  BaselineRow peer;
  peer.name = "peer: float C++ tiled";
  peer.frame = [&scene](HdrImage* img, double* ms, double* shade_ms, uint64_t* lit, std::string* e) {
    PeerStats ps;
    if (!renderPeerTiledDeferred(scene.gbuffer, scene.lights, 0, img, &ps, e)) return false;
    *ms = ps.seconds * 1e3;
    *shade_ms = 0;
    *lit = ps.lit_light_pixels;
    return true;
  };
  rows.push_back(std::move(peer));

  for (long long round = 0; round <= frames; ++round)  // round 0: warm-up, not measured
    for (BaselineRow& row : rows) {
      double ms = 0, shade = 0;
      if (!row.frame(&row.image, &ms, &shade, &row.lit, err)) {
        *err = row.name + ": " + *err;
        return false;
      }
      if (round > 0) row.ms.push_back(ms), row.shade_ms.push_back(shade);
    }

  const int workers = workerCount(0);
  const double static_ms = spreadOf(rows[0].ms).median, peer_ms = spreadOf(rows.back().ms).median;
  const HdrImage* uber_img = rows.size() > 1 ? &rows[1].image : nullptr;
  std::printf("\nbaselines, interleaved (%lld frames each, %d workers)\n", frames, workers);
  std::printf("%-26s %9s %17s %8s %8s %9s %8s %10s %10s %9s\n", "row", "median ms", "p25..p75 ms", "vs static",
              "vs peer", "shade ms", "ns/lp/c", "p99 rel", "max rel", "px!=uber");
  for (const BaselineRow& row : rows) {
    const Spread s = spreadOf(row.ms);
    CompareResult cr;
    compareImages(reference, toFloatImage(row.image), &cr, err);
    char shade[16] = "-";
    if (row.name.rfind("peer", 0) != 0) std::snprintf(shade, sizeof shade, "%.2f", spreadOf(row.shade_ms).median);
    std::printf("%-26s %9.2f %8.2f..%-8.2f %7.2fx %7.2fx %9s %8.3f %10.2e %10.2e %9lld\n", row.name.c_str(),
                s.median, s.p25, s.p75, static_ms / s.median, peer_ms / s.median, shade,
                s.median * 1e6 * workers / double(std::max<uint64_t>(1, row.lit)), cr.p99_rel, cr.max_rel,
                uber_img ? differingPixels(*uber_img, row.image) : -1);
  }
  std::printf(
      "static uber: every feature on every quad and light, no skips, masks select (TS_STATIC_UBER); uber:\n"
      "runtime specialisation per quad; peer: per 16x16 tile light list, per pixel per light, float,\n"
      "-O3 -march=native (cli/bench_peer.cpp). shade ms: kernel phase summed over workers. ns/lp/c:\n"
      "median frame x workers per lit light-pixel. Errors against the double reference.\n");
  // Which pairs the light loop ran, so the per-pair cycles of the cost-per-feature table below
  // can be weighed against this frame.
  const FrameStats& u = *uber_stats;
  if (u.light_quads_tested == 0) return true;  // the uber row was skipped (its reason is printed above)
  const uint64_t shaded = u.light_quads_tested - u.light_quads_att_skipped;
  std::printf("uber's light loop: %llu (light, quad) pairs tested, %llu shaded past the range and cone tests, %llu\n"
              "(%.1f%% of the shaded) with the specular lobe, of which %llu (%.1f%%) skipped its terms: a lobe of 0 at\n"
              "every lane (TS_OPT_LOBE_SKIP)\n",
              (unsigned long long)u.light_quads_tested, (unsigned long long)shaded,
              (unsigned long long)u.light_quads_specular,
              100.0 * double(u.light_quads_specular) / double(std::max<uint64_t>(1, shaded)),
              (unsigned long long)u.light_quads_lobe_skipped,
              100.0 * double(u.light_quads_lobe_skipped) / double(std::max<uint64_t>(1, u.light_quads_specular)));
  return true;
}

}  // namespace tileshade::cli
