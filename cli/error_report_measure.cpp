// cli/error_report_measure.cpp — the settings of `tileshade error-report` and their interleaved measurement against the reference.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli/bench_perm.h"
#include "cli/error_report.h"
#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/optimisations.h"
#include "reference/reference_shader.h"

namespace tileshade::cli {

std::vector<ReportSetting> errorReportSettings() {
  std::vector<ReportSetting> s;
  auto add = [&](const std::string& name, const std::string& what, auto tweak) {
    ReportSetting r{name, what, RenderOptions{}, false};
    tweak(r.options);
    s.push_back(r);
  };
  // An approximation's documented bound (docs/error_report.md, "Settings"): p99 rel, and the HDR-FLIP
  // mean it adds to the shipping setting's; 1.5 to 3 times the largest measured on any scene, the
  // hard cases (SHADING_REFERENCE §5) at 640x360 and at the tests' 112x64 included.
  auto bound = [&](double p99, double hdr_flip) {
    s.back().exact_bound = false;
    s.back().p99_bound = p99;
    s.back().hdr_flip_bound = hdr_flip;
  };
  add("shipping", "exact specular, full culling, no cut-off, and every optimisation: " + optimisationFlagList(),
      [](RenderOptions&) {});
  s.back().shipping = true;
  add("sg specular", "spherical-Gaussian lobe instead of exact pow (shipping --spec sg)",
      [](RenderOptions& o) { o.specular_sg = true; });
  bound(2e-1, 3e-2);
  for (const OptimisationInfo& opt : optimisations())  // each within the shipping bound (the same bits, or the LUT's)
    add("no " + std::string(opt.flag), opt.off, [bit = opt.bit](RenderOptions& o) { disableOptimisations(bit, &o); });
  add("cull subtile", "no normal-cone, clip-plane or stencil culling per subtile",
      [](RenderOptions& o) { o.cull = CullMode::Subtile; });
  add("cull tile", "tile culling only", [](RenderOptions& o) { o.cull = CullMode::Tile; });
  struct ConeBound {
    double max_nl, p99, hdr_flip;
  };
  for (const ConeBound cone : {ConeBound{5e-2, 2e-3, 5e-5}, ConeBound{1e-1, 2e-3, 3e-4}, ConeBound{2e-1, 1e-2, 4e-3}}) {
    const double c = cone.max_nl;
    char name[64], what[128];
    std::snprintf(name, sizeof name, "cone N.L %g", c);
    std::snprintf(what, sizeof what, "normal-cone culling also drops lights with N.L <= %g over the whole subtile", c);
    add(name, what, [c](RenderOptions& o) { o.normal_cone_max_nl = c; });
    bound(cone.p99, cone.hdr_flip);
  }
  add("rsqrt 3 steps", "rsqrt estimate + 3 Newton steps (shipping before sqrt + divide; kernel_math.h TS_MATH_RSQRT_STEPS)",
      [](RenderOptions& o) { o.kernel_math = KernelMath::Rsqrt3; });  // keeps the shipping bound
  add("rsqrt 2 steps", "rsqrt estimate + 2 Newton steps instead of sqrt + divide (kernel_math.h TS_MATH_RSQRT_STEPS)",
      [](RenderOptions& o) { o.kernel_math = KernelMath::Rsqrt2; });
  bound(4e-2, 1.5e-2);
  add("rsqrt 1 step", "rsqrt estimate + 1 Newton step instead of sqrt + divide (kernel_math.h TS_MATH_RSQRT_STEPS)",
      [](RenderOptions& o) { o.kernel_math = KernelMath::Rsqrt1; });
  bound(1.5, 6e-1);  // no useful bound: n = 2048 highlights are lost (max_specular p99 0.997)
  add("fast exp2/log2", "exp2, log2 (so pow) by degree-5 polynomials, ~1e-5 (kernel_math.h TS_MATH_FAST_EXP_LOG)",
      [](RenderOptions& o) { o.kernel_math = KernelMath::FastExpLog; });  // keeps the shipping bound
  add("exp2/log2 pre-s18", "exp2 by a degree-7 Taylor form, log2 by degree 9 in m - 1 (shipping until docs/performance.md section 18; kernel_math.h TS_MATH_PREV_EXP_LOG)",
      [](RenderOptions& o) { o.kernel_math = KernelMath::PrevExpLog; });  // keeps the shipping bound
  struct CutoffBound {
    double cutoff, p99, hdr_flip;
  };
  for (const CutoffBound cutoff_bound : {CutoffBound{1e-3, 1e-1, 2.5e-2}, CutoffBound{1e-2, 7.5e-1, 1e-1},
                                         CutoffBound{3e-2, 1.2, 2e-1}, CutoffBound{1e-1, 1.5, 5e-1}}) {
    const double c = cutoff_bound.cutoff;
    char name[64], what[96];
    std::snprintf(name, sizeof name, "cutoff %g", c);
    std::snprintf(what, sizeof what, "attenuation cut where it falls to %g of its value at R/2 (smaller radius)", c);
    add(name, what,
        [c](RenderOptions& o) { o.attenuation_cutoff = c; });
    bound(cutoff_bound.p99, cutoff_bound.hdr_flip);
  }
  add("sg + cutoff 0.01", "sg specular and the 1e-2 attenuation cut-off", [](RenderOptions& o) {
    o.specular_sg = true;
    o.attenuation_cutoff = 1e-2;
  });
  bound(7.5e-1, 1e-1);
  return s;
}

namespace {

double quantileOf(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t lo = size_t(pos);
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

std::vector<WorstPixel> worstPixels(const FloatImage& ref, const FloatImage& test, const GBuffer& g, size_t count) {
  std::vector<WorstPixel> all;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) {
      const size_t i = size_t(y) * size_t(ref.width) + size_t(x);
      const float* r = &ref.rgba[4 * i];
      const float* t = &test.rgba[4 * i];
      if (std::max({r[0], r[1], r[2]}) < kCompareFloor) continue;
      double rel = 0;
      for (int c = 0; c < 3; ++c) rel = std::max(rel, std::fabs(double(t[c]) - r[c]) / std::max(std::fabs(double(r[c])), kCompareFloor));
      if (!(rel > 0)) continue;
      WorstPixel w;
      w.x = x;
      w.y = y;
      w.rel = rel;
      for (int c = 0; c < 3; ++c) {
        w.reference[c] = r[c];
        w.test[c] = t[c];
      }
      w.material = int(g.gb2[g.index(x, y)] >> 24);
      all.push_back(w);
    }
  const size_t n = std::min(count, all.size());
  std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(n), all.end(),
                    [](const WorstPixel& a, const WorstPixel& b) { return a.rel > b.rel; });
  all.resize(n);
  return all;
}

int64_t differingPixels(const HdrImage& a, const HdrImage& b) {
  int64_t n = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4)
    n += (a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] || a.rgba[i + 2] != b.rgba[i + 2] ||
          a.rgba[i + 3] != b.rgba[i + 3]);
  return n;
}

}  // namespace

bool measureScene(const Scene& scene, const std::vector<ReportSetting>& settings, int frames,
                  const std::shared_ptr<const Catalog> perm_catalogs[2], SceneReport* out, std::string* err) {
  out->width = scene.gbuffer.width;
  out->height = scene.gbuffer.height;
  out->lights = scene.lights.lights.size();
  HdrImage reference;
  ReferenceStats rs;
  if (!renderReference(scene.gbuffer, scene.lights, ReferenceOptions{}, &reference, &rs, err)) return false;
  out->reference_seconds = rs.seconds;
  const FloatImage ref_f = toFloatImage(reference);

  std::vector<std::unique_ptr<FrameRenderer>> renderers;
  std::vector<HdrImage> images(settings.size());
  out->points.clear();
  for (const ReportSetting& s : settings) {
    auto r = FrameRenderer::create(s.options, err);
    if (!r) {
      *err = s.name + ": " + *err;
      return false;
    }
    renderers.push_back(std::move(r));
    out->points.push_back(ReportPoint{});
    out->points.back().setting = s;
  }
  // Interleaved: one warm-up round, then `frames` rounds of every setting in turn, the order rotated
  // by one each round so that no setting always runs first (or right after the same one).
  for (int round = -1; round < frames; ++round)
    for (size_t k = 0; k < settings.size(); ++k) {
      const size_t i = (k + size_t(round + 1)) % settings.size();
      FrameStats fs;
      if (!renderers[i]->render(scene.gbuffer, scene.lights, &images[i], &fs, err)) return false;
      if (round < 0) continue;
      ReportPoint& p = out->points[i];
      p.frame_ms.push_back(fs.frame_seconds * 1e3);
      p.lit_light_pixels = fs.lit_light_pixels;
      p.workers = fs.workers;
    }
  renderers.clear();

  size_t ship = 0;
  for (size_t i = 0; i < settings.size(); ++i)
    if (settings[i].shipping) ship = i;
  const double ppd = flipDefaultPixelsPerDegree();
  const HdrFlipReference hdr_ref(ref_f, ppd);
  const LdrFlipReference ldr_ref(ref_f, ppd);
  out->exposures = hdr_ref.exposures();
  double worst_flip = -1;
  for (size_t i = 0; i < settings.size(); ++i) {
    ReportPoint& p = out->points[i];
    p.median_ms = quantileOf(p.frame_ms, 0.5);
    p.q1_ms = quantileOf(p.frame_ms, 0.25);
    p.q3_ms = quantileOf(p.frame_ms, 0.75);
    p.min_ms = quantileOf(p.frame_ms, 0.0);
    p.max_ms = quantileOf(p.frame_ms, 1.0);
    p.ns_per_lit_px_core = p.median_ms * 1e6 * p.workers / double(std::max<uint64_t>(1, p.lit_light_pixels));
    std::vector<double> paired;
    for (size_t k = 0; k < p.frame_ms.size(); ++k) paired.push_back(p.frame_ms[k] - out->points[ship].frame_ms[k]);
    p.vs_shipping_ms = quantileOf(paired, 0.5);
    p.vs_shipping_q1 = quantileOf(paired, 0.25);
    p.vs_shipping_q3 = quantileOf(paired, 0.75);
    p.speed_resolved = i != ship && (p.vs_shipping_q1 > 0 || p.vs_shipping_q3 < 0);
    const FloatImage test = toFloatImage(images[i]);
    if (!compareImages(ref_f, test, &p.compare, err)) return false;
    FlipMap hdr, ldr;
    if (!hdr_ref.evaluate(test, &hdr, err) || !ldr_ref.evaluate(test, &ldr, err)) return false;
    p.hdr_flip_mean = hdr.mean();
    p.hdr_flip_p99 = hdr.quantile(0.99);
    p.hdr_flip_max = hdr.quantile(1.0);
    p.ldr_flip_mean = ldr.mean();
    p.worst = worstPixels(ref_f, test, scene.gbuffer, 5);
    if (settings[i].exact_bound) {
      if (!checkRoundingBound(scene.gbuffer, scene.lights, reference, images[i], kShippingMaxRel, ReferenceOptions{},
                              &p.bound, err))
        return false;
      p.within_bound = p.bound.beyond_bound == 0 && p.compare.p99_rel <= settings[i].p99_bound;
    }
    // The keys of the worst pixels' subtiles, from one recorded frame of the setting.
    FrameRecorder rec;
    RenderOptions ro = settings[i].options;
    ro.recorder = &rec;
    auto rr = FrameRenderer::create(ro, err);
    HdrImage recorded;
    FrameStats fs;
    if (!rr || !rr->render(scene.gbuffer, scene.lights, &recorded, &fs, err)) return false;
    for (WorstPixel& w : p.worst) {
      int tile = 0, slot = 0;
      FrameRecorder::locate(w.x, w.y, rec.tilesX(), &tile, &slot);
      w.key = keyToNames(PermutationKey{rec.subtile(tile, slot).key});
    }
    const auto& catalog = perm_catalogs[settings[i].options.specular_sg ? 1 : 0];
    if (catalog && settings[i].options.kernel_math == KernelMath::Shipping) {  // tiers are übershader only
      RenderOptions po = settings[i].options;
      po.mode = RenderMode::Perm;
      po.catalog = catalog;
      auto pr = FrameRenderer::create(po, err);
      HdrImage perm;
      if (!pr || !pr->render(scene.gbuffer, scene.lights, &perm, &fs, err)) return false;
      p.perm_pixels_differing = differingPixels(perm, images[i]);
    }
    if (p.setting.shipping) out->shipping_map = hdr;
    if (p.hdr_flip_mean > worst_flip) {
      worst_flip = p.hdr_flip_mean;
      out->worst_map = std::move(hdr);
      out->worst_name = p.setting.name;
    }
  }
  // An approximation's bound: its p99 rel, and the HDR-FLIP mean it adds to the shipping setting's of
  // the same scene (the float path's own error, bounded per pixel, comes on top of it).
  for (ReportPoint& p : out->points)
    if (!p.setting.exact_bound)
      p.within_bound = p.compare.p99_rel <= p.setting.p99_bound &&
                       p.hdr_flip_mean - out->points[ship].hdr_flip_mean <= p.setting.hdr_flip_bound;
  markParetoFront(&out->points);
  return true;
}

void markParetoFront(std::vector<ReportPoint>* points) {
  for (ReportPoint& p : *points) {
    p.on_front = true;
    for (const ReportPoint& q : *points) {
      if (&q == &p) continue;
      const bool no_worse = q.median_ms <= p.median_ms && q.hdr_flip_mean <= p.hdr_flip_mean;
      const bool better = q.median_ms < p.median_ms || q.hdr_flip_mean < p.hdr_flip_mean;
      if (no_worse && better) {
        p.on_front = false;
        break;
      }
    }
  }
}

}  // namespace tileshade::cli
