// tests/test_error_report.cpp — `tileshade error-report` figures against separately computed ones on a small scene, the Pareto front, the files.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/error_report.h"
#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/frame_setup.h"
#include "reference/reference_shader.h"
#include "tests/support/render_frame.h"
#include "tests/support/report_scene.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
using namespace tileshade::cli;

namespace {

std::vector<ReportSetting> someSettings() {
  std::vector<ReportSetting> all = errorReportSettings(), some;
  for (const ReportSetting& s : all)
    if (s.name == "shipping" || s.name == "sg specular" || s.name == "cone N.L 0.2" || s.name == "cutoff 0.1")
      some.push_back(s);
  return some;
}

// The report's figures of `settings` on `scene` against compare, FLIP and a worst-pixel search of
// separately rendered images.
SceneReport checkFiguresAgainstSeparate(const Scene& scene, const std::vector<ReportSetting>& settings) {
  const std::shared_ptr<const Catalog> no_catalogs[2];
  SceneReport rep;
  std::string err;
  REQUIRE(measureScene(scene, settings, 2, no_catalogs, &rep, &err));
  REQUIRE(rep.points.size() == settings.size());
  HdrImage reference;
  ReferenceStats rs;
  REQUIRE(renderReference(scene.gbuffer, scene.lights, ReferenceOptions{}, &reference, &rs, &err));
  const FloatImage ref = toFloatImage(reference);
  for (const ReportPoint& p : rep.points) {
    INFO(p.setting.name);
    const FloatImage test = test::renderToFloat(scene, p.setting.options);
    CompareResult c;
    REQUIRE(compareImages(ref, test, &c, &err));
    CHECK(p.compare.max_rel == c.max_rel);
    CHECK(p.compare.p99_rel == c.p99_rel);
    FlipMap hdr;
    REQUIRE(hdrFlip(ref, test, flipDefaultPixelsPerDegree(), &hdr, nullptr, &err));
    CHECK(p.hdr_flip_mean == Approx(hdr.mean()).epsilon(1e-12));
    // The worst pixel: the largest per-channel relative error over pixels above the floor.
    double worst = 0;
    int wx = -1, wy = -1;
    for (int y = 0; y < ref.height; ++y)
      for (int x = 0; x < ref.width; ++x) {
        const float* r = &ref.rgba[4 * (size_t(y) * size_t(ref.width) + size_t(x))];
        const float* t = &test.rgba[4 * (size_t(y) * size_t(ref.width) + size_t(x))];
        if (std::max({r[0], r[1], r[2]}) < kCompareFloor) continue;
        for (int ch = 0; ch < 3; ++ch) {
          const double e = std::fabs(double(t[ch]) - r[ch]) / std::max(std::fabs(double(r[ch])), kCompareFloor);
          if (e > worst) {
            worst = e;
            wx = x;
            wy = y;
          }
        }
      }
    if (worst == 0) {
      CHECK(p.worst.empty());
      continue;
    }
    REQUIRE(!p.worst.empty());
    CHECK(p.worst[0].rel == worst);
    CHECK(p.worst[0].rel == Approx(c.max_rel).epsilon(1e-12));
    CHECK(p.worst[0].x == wx);
    CHECK(p.worst[0].y == wy);
    CHECK(p.worst[0].material == int(scene.gbuffer.gb2[scene.gbuffer.index(wx, wy)] >> 24));
    CHECK(!p.worst[0].key.empty());
    CHECK(p.frame_ms.size() == 2);
    CHECK(p.median_ms > 0);
  }
  // Speed figures: ns per lit light-pixel per core and the paired difference to shipping (point 0),
  // from the frame times: with 2 rounds the median and quartiles of the two differences are their
  // mean, and the 1/4 and 3/4 interpolations between them.
  for (const ReportPoint& p : rep.points) {
    INFO(p.setting.name);
    const double a = p.frame_ms[0] - rep.points[0].frame_ms[0], b = p.frame_ms[1] - rep.points[0].frame_ms[1];
    const double lo = std::min(a, b), hi = std::max(a, b);
    CHECK(p.vs_shipping_ms == Approx(0.5 * (a + b)).margin(1e-12));
    CHECK(p.vs_shipping_q1 == Approx(lo + 0.25 * (hi - lo)).margin(1e-12));
    CHECK(p.vs_shipping_q3 == Approx(lo + 0.75 * (hi - lo)).margin(1e-12));
    CHECK(p.speed_resolved == (&p != &rep.points[0] && (lo + 0.25 * (hi - lo) > 0 || lo + 0.75 * (hi - lo) < 0)));
    const double median = 0.5 * (p.frame_ms[0] + p.frame_ms[1]);
    CHECK(p.ns_per_lit_px_core == Approx(median * 1e6 * p.workers / double(p.lit_light_pixels)).epsilon(1e-12));
  }
  return rep;
}

}  // namespace

TEST_CASE("error-report figures equal the compare, FLIP and worst-pixel figures computed separately", "[error-report]") {
  const std::vector<ReportSetting> settings = someSettings();
  REQUIRE(settings.size() == 4);
  const SceneReport rep = checkFiguresAgainstSeparate(test::smallReportScene(), settings);
  // The shipping setting has the error of uber against the reference; the 10% cut-off is darker.
  CHECK(rep.points[3].hdr_flip_mean > rep.points[0].hdr_flip_mean);
}

TEST_CASE("error-report figures on every synthetic hard case equal the ones computed separately", "[error-report]") {
  std::vector<NamedScene> hard;
  errorReportSyntheticHardCases(80, 48, &hard);  // small: under ASan too, each test stays well under 20 s
  REQUIRE(hard.size() == 4);
  for (const NamedScene& ns : hard) {
    INFO(ns.name);
    checkFiguresAgainstSeparate(ns.scene, someSettings());
  }
}

namespace {

// Every setting of the report on one scene, frames 1: each keeps its documented bound.
void checkDocumentedBounds(const NamedScene& ns) {
  const std::vector<ReportSetting> settings = errorReportSettings();
  const std::shared_ptr<const Catalog> no_catalogs[2];
  SceneReport rep;
  std::string err;
  REQUIRE(measureScene(ns.scene, settings, 1, no_catalogs, &rep, &err));
  REQUIRE(rep.points.size() == settings.size());
  REQUIRE(rep.points[0].setting.shipping);
  const double shipping_flip = rep.points[0].hdr_flip_mean;
  for (const ReportPoint& pt : rep.points) {
    INFO(ns.name << ": " << pt.setting.name << ": p99 " << pt.compare.p99_rel << " (bound " << pt.setting.p99_bound
                 << "), HDR-FLIP " << pt.hdr_flip_mean << " (bound " << pt.setting.hdr_flip_bound << " + shipping "
                 << shipping_flip << "), " << pt.bound.beyond_bound << " px beyond the rounding bound");
    CHECK(pt.compare.p99_rel <= pt.setting.p99_bound);
    CHECK(pt.compare.nan_b + pt.compare.inf_b == 0);
    if (pt.setting.exact_bound) {
      CHECK(pt.bound.pixels > 0);
      CHECK(pt.bound.beyond_bound == 0);
    } else {
      CHECK(pt.hdr_flip_mean - shipping_flip <= pt.setting.hdr_flip_bound);
    }
    CHECK(pt.within_bound);
  }
}

DefaultSceneParams boundsSceneParams() {
  DefaultSceneParams p;
  p.width = 96;
  p.height = 64;
  p.num_lights = 256;
  return p;
}

}  // namespace

TEST_CASE("error-report bounds: every setting keeps its documented error bound on the default scene", "[error-report]") {
  checkDocumentedBounds({"default", "default", makeDefaultScene(boundsSceneParams())});
}

NamedScene hardCase(const std::string& name) {
  std::vector<NamedScene> hard;
  std::string err;
  REQUIRE(errorReportHardCases(boundsSceneParams(), 112, 64, &hard, &err));
  for (NamedScene& ns : hard)
    if (ns.name == name) return std::move(ns);
  FAIL("no hard case " << name);
  return {};
}

TEST_CASE("error-report bounds: every setting keeps its documented error bound on the seed-11 scene through its files", "[error-report]") {
  checkDocumentedBounds(hardCase("seed11"));
}

TEST_CASE("error-report bounds: every setting keeps its documented error bound 20 km from the origin", "[error-report]") {
  checkDocumentedBounds(hardCase("far_origin"));
}

TEST_CASE("error-report bounds: every setting keeps its documented error bound at grazing N.L (§5.2, §5.16)", "[error-report]") {
  checkDocumentedBounds(hardCase("grazing"));
}

TEST_CASE("error-report bounds: every setting keeps its documented error bound at n = 2048 on the mirror direction (§5.4, §5.5, §5.19)", "[error-report]") {
  checkDocumentedBounds(hardCase("max_specular"));
}

TEST_CASE("error-report bounds: every setting keeps its documented error bound with lights on the surface (§5.1, §5.3, §5.15)", "[error-report]") {
  checkDocumentedBounds(hardCase("lights_on_surface"));
}

TEST_CASE("error-report bounds: every setting keeps its documented error bound with degenerate lights (§5.13, §5.14, §5.17)", "[error-report]") {
  checkDocumentedBounds(hardCase("degenerate_lights"));
}

TEST_CASE("error-report hard cases: every §5 scene has lit geometry, lights of its kind and a finite reference", "[error-report]") {
  std::vector<NamedScene> hard;
  std::string err;
  REQUIRE(errorReportHardCases(boundsSceneParams(), 112, 64, &hard, &err));
  std::vector<std::string> names;
  for (const NamedScene& ns : hard) names.push_back(ns.name);
  CHECK(names == std::vector<std::string>{"seed11", "far_origin", "grazing", "max_specular", "lights_on_surface",
                                          "degenerate_lights"});
  for (const NamedScene& ns : hard) {
    INFO(ns.name);
    CHECK(ns.scene.gbuffer.width == (ns.name == "far_origin" ? 96 : 112));  // far_origin: the base scene's size
    CHECK(ns.scene.gbuffer.height == 64);
    size_t geometry = 0;
    for (uint32_t z : ns.scene.gbuffer.z) geometry += z < kSkyThreshold;
    CHECK(geometry > ns.scene.gbuffer.pixelCount() / 2);
    CHECK(!ns.scene.lights.lights.empty());
    HdrImage ref;
    ReferenceStats rs;
    REQUIRE(renderReference(ns.scene.gbuffer, ns.scene.lights, ReferenceOptions{}, &ref, &rs, &err));
    const FloatImage f = toFloatImage(ref);
    size_t lit = 0;
    for (float v : f.rgba) {
      REQUIRE(std::isfinite(v));
      lit += v > 0.0f;
    }
    CHECK(lit > 0);
  }
  // Each synthetic case holds what its name says.
  auto scene = [&](const std::string& n) -> const Scene& {
    for (const NamedScene& ns : hard)
      if (ns.name == n) return ns.scene;
    FAIL("no scene " << n);
    return hard[0].scene;
  };
  size_t full_smoothness = 0;
  const GBuffer& ms = scene("max_specular").gbuffer;
  for (size_t i = 0; i < ms.pixelCount(); ++i) full_smoothness += ms.z[i] < kSkyThreshold && (ms.gb0[i] >> 24) == 255;
  CHECK(full_smoothness > 0);
  bool zero_line = false, equal_cone = false;
  for (const Light& l : scene("degenerate_lights").lights.lights) {
    zero_line |= l.type == LightType::Line && l.position == l.end;
    equal_cone |= l.type == LightType::Spot && l.inner_angle_deg == l.outer_angle_deg;
  }
  CHECK(zero_line);
  CHECK(equal_cone);
  // Grazing: every light within 4% of its radius of the floor (y = 0) or the wall (x = -4).
  for (const Light& l : scene("grazing").lights.lights)
    CHECK(std::min(std::fabs(l.position.y), std::fabs(l.position.x + 4.0)) <= 0.04 * l.radius + 1e-12);
}

TEST_CASE("normal-cone thresholds on the grazing hard case: larger ones cull more light pairs and lose more light", "[error-report]") {
  std::vector<NamedScene> hard;
  errorReportSyntheticHardCases(320, 180, &hard);  // smaller subtiles see too deep a floor for a usable cone
  const Scene& g = hard[0].scene;
  REQUIRE(hard[0].name == "grazing");
  HdrImage reference;
  ReferenceStats rs;
  std::string err;
  REQUIRE(renderReference(g.gbuffer, g.lights, ReferenceOptions{}, &reference, &rs, &err));
  const FloatImage ref = toFloatImage(reference);
  uint64_t last_culled = 0, last_lit = ~uint64_t(0);
  double last_err = -1, last_sum = 1e300, shipping_err = 0, shipping_sum = 0;
  for (const double c : {0.0, 0.05, 0.2}) {
    INFO("max N.L " << c);
    RenderOptions o;
    o.normal_cone_max_nl = c;
    auto r = FrameRenderer::create(o, &err);
    REQUIRE(r);
    HdrImage img;
    FrameStats fs;
    REQUIRE(r->render(g.gbuffer, g.lights, &img, &fs, &err));
    const FloatImage f = toFloatImage(img);
    // Light lost: the image's sum never grows when more lights are culled (every term is >= 0).
    double sum = 0, abs_err = 0;
    for (size_t i = 0; i < f.rgba.size(); i += 4)
      for (int ch = 0; ch < 3; ++ch) {
        sum += f.rgba[i + ch];
        abs_err += std::fabs(double(f.rgba[i + ch]) - ref.rgba[i + ch]);
      }
    INFO("culled by the cone " << fs.culled_by_normal_cone << ", lit light-pixels " << fs.lit_light_pixels);
    if (c > 0) {
      CHECK(fs.culled_by_normal_cone > last_culled);
      CHECK(fs.lit_light_pixels < last_lit);
      // The grazing light of the first threshold's culled pairs can be below fp16's resolution.
      CHECK(sum <= last_sum);
      CHECK(abs_err >= last_err);
    } else {
      shipping_err = abs_err;
      shipping_sum = sum;
    }
    if (c == 0.2) {
      CHECK(sum < shipping_sum);
      CHECK(abs_err > shipping_err);
    }
    last_culled = fs.culled_by_normal_cone;
    last_lit = fs.lit_light_pixels;
    last_sum = sum;
    last_err = abs_err;
  }
  RenderOptions bad;
  bad.normal_cone_max_nl = 1.0;
  CHECK(FrameRenderer::create(bad, &err) == nullptr);
  CHECK(err.find("normal-cone threshold") != std::string::npos);
}

TEST_CASE("error-report summary: front everywhere, bounds and the worst scene per setting from the points", "[error-report]") {
  auto pt = [](const std::string& name, double flip, double p99, bool front, bool within) {
    ReportPoint p;
    p.setting.name = name;
    p.setting.shipping = name == "shipping";
    p.hdr_flip_mean = flip;
    p.compare.p99_rel = p99;
    p.on_front = front;
    p.within_bound = within;
    return p;
  };
  SceneReport a, b, c;
  a.name = "default";
  b.name = "grazing";
  c.name = "max_specular";
  a.points = {pt("shipping", 1e-5, 1e-3, true, true), pt("fast", 2e-5, 2e-3, true, true)};
  b.points = {pt("shipping", 3e-5, 2e-3, true, true), pt("fast", 9e-2, 5e-1, true, false)};
  c.points = {pt("shipping", 2e-5, 4e-3, true, true), pt("fast", 1e-4, 1e-1, false, true)};
  const std::vector<SettingSummary> s = summarizeSettings({a, b, c});
  REQUIRE(s.size() == 2);
  CHECK(s[0].setting == "shipping");
  CHECK(s[0].scenes == 3);
  CHECK(s[0].on_front_everywhere);
  CHECK(s[0].over_bound_in.empty());
  CHECK(s[0].worst_hdr_flip == 3e-5);
  CHECK(s[0].worst_hdr_flip_scene == "grazing");
  CHECK(s[0].worst_p99 == 4e-3);
  CHECK(s[0].worst_p99_scene == "max_specular");
  CHECK(s[0].worst_added_hdr_flip == 0.0);
  CHECK(s[1].setting == "fast");
  CHECK_FALSE(s[1].on_front_everywhere);
  CHECK(s[1].over_bound_in == std::vector<std::string>{"grazing"});
  CHECK(s[1].default_hdr_flip == 2e-5);
  CHECK(s[1].default_p99 == 2e-3);
  CHECK(s[1].worst_hdr_flip == 9e-2);
  CHECK(s[1].worst_hdr_flip_scene == "grazing");
  CHECK(s[1].worst_p99 == 5e-1);
  CHECK(s[1].worst_added_hdr_flip == Approx(9e-2 - 3e-5).epsilon(1e-12));
  CHECK(s[1].worst_added_scene == "grazing");
}

TEST_CASE("Pareto front: a point is on it exactly when no other is as fast and as accurate and better in one", "[error-report]") {
  auto pt = [](double ms, double e) {
    ReportPoint p;
    p.median_ms = ms;
    p.hdr_flip_mean = e;
    return p;
  };
  // (10, 0) exact and slow; (8, 0.01); (9, 0.02) dominated by (8, 0.01); (5, 0.1); (5, 0.2) dominated.
  std::vector<ReportPoint> v = {pt(10, 0), pt(8, 0.01), pt(9, 0.02), pt(5, 0.1), pt(5, 0.2), pt(10, 0)};
  markParetoFront(&v);
  CHECK(v[0].on_front);
  CHECK(v[1].on_front);
  CHECK_FALSE(v[2].on_front);
  CHECK(v[3].on_front);
  CHECK_FALSE(v[4].on_front);
  CHECK(v[5].on_front);  // equal to v[0]: neither is strictly better
}

TEST_CASE("error-report files: JSON and CSV hold every point as measured, the SVG a circle per point", "[error-report]") {
  const Scene scene = test::smallReportScene();
  const std::shared_ptr<const Catalog> no_catalogs[2];
  SceneReport rep;
  std::string err;
  rep.name = "small";
  rep.label = "small scene";
  REQUIRE(measureScene(scene, someSettings(), 1, no_catalogs, &rep, &err));
  const std::filesystem::path dir = std::filesystem::path(test::scratchDir("error_report"));
  REQUIRE(writeErrorReport(dir.string(), {rep}, {"a note"}, &err));
  std::ifstream jf(dir / "report.json");
  const nlohmann::json j = nlohmann::json::parse(jf);
  REQUIRE(j["scenes"].size() == 1);
  REQUIRE(j["scenes"][0]["points"].size() == rep.points.size());
  for (size_t i = 0; i < rep.points.size(); ++i) {
    CHECK(j["scenes"][0]["points"][i]["setting"] == rep.points[i].setting.name);
    CHECK(j["scenes"][0]["points"][i]["hdr_flip_mean"].get<double>() == rep.points[i].hdr_flip_mean);
    CHECK(j["scenes"][0]["points"][i]["max_rel"].get<double>() == rep.points[i].compare.max_rel);
    CHECK(j["scenes"][0]["points"][i]["on_pareto_front"].get<bool>() == rep.points[i].on_front);
  }
  std::ifstream cf(dir / "points.csv");
  std::string line;
  int lines = 0;
  while (std::getline(cf, line)) ++lines;
  CHECK(lines == 1 + int(rep.points.size()));
  std::ifstream sf(dir / "small_pareto.svg");
  std::stringstream svg;
  svg << sf.rdbuf();
  size_t circles = 0;
  for (size_t at = svg.str().find("<circle"); at != std::string::npos; at = svg.str().find("<circle", at + 1)) ++circles;
  CHECK(circles == rep.points.size());
  CHECK(std::filesystem::file_size(dir / "small_flip_shipping.png") > 0);
  CHECK(std::filesystem::file_size(dir / "index.html") > 0);
  std::filesystem::remove_all(dir);
}
