// tests/test_uber_accuracy.cpp — the übershader pipeline against the double reference on the default scene.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::pipeline;

namespace {

struct Size {
  int w, h;
};
constexpr Size kSizes[] = {{1280, 720}, {1, 1}, {37, 23}, {1000, 563}};

std::string sizeName(const Size& s) { return std::to_string(s.w) + "x" + std::to_string(s.h); }

// Sky pixels must be exactly (0, 0, 0, 0); every other pixel has A = 1.0 exactly.
void checkAlphaAndSky(const GBuffer& g, const HdrImage& img) {
  int64_t bad_sky = 0, bad_lit = 0, sky = 0;
  for (size_t i = 0; i < g.pixelCount(); ++i) {
    const uint16_t* p = &img.rgba[4 * i];
    if (g.z[i] >= kSkyThreshold) {
      ++sky;
      bad_sky += p[0] != 0 || p[1] != 0 || p[2] != 0 || p[3] != 0;
    } else {
      bad_lit += p[3] != 0x3C00u;
    }
  }
  INFO("sky pixels " << sky);
  CHECK(bad_sky == 0);
  CHECK(bad_lit == 0);
}

}  // namespace

TEST_CASE("uber exact specular matches the reference on the default scene at every size", "[pipeline]") {
  for (const Size& s : kSizes) {
    DYNAMIC_SECTION("default scene " << sizeName(s)) {
      const Scene& scene = defaultScene(s.w, s.h);
      const HdrImage ref = renderRef(scene.gbuffer, scene.lights);
      const HdrImage uber = renderUber(scene.gbuffer, scene.lights);
      REQUIRE(uber.width == s.w);
      REQUIRE(uber.height == s.h);
      const CompareResult c = compare(ref, uber);
      WARN("uber exact vs reference exact, " << sizeName(s) << ": p99 rel " << c.p99_rel << ", max rel "
                                               << c.max_rel << ", mean rel " << c.mean_rel << ", pixels above floor "
                                               << c.pixels_above_floor << ", PSNR " << c.psnr_db << " dB");
      CHECK(c.nan_b == 0);
      CHECK(c.inf_b == 0);
      CHECK(c.p99_rel <= 1e-3);
      CHECK(c.max_rel <= 4e-3);
      if (s.w * s.h > 1000) CHECK(c.pixels_above_floor > int64_t(s.w) * s.h / 4);  // the metric saw the image
    }
  }
}

TEST_CASE("uber spherical-Gaussian specular stays close to the reference's SG mode", "[pipeline]") {
  for (const Size& s : kSizes) {
    DYNAMIC_SECTION("default scene " << sizeName(s)) {
      const Scene& scene = defaultScene(s.w, s.h);
      const HdrImage ref = renderRef(scene.gbuffer, scene.lights, SpecularModel::SphericalGaussian);
      const HdrImage uber = renderUber(scene.gbuffer, scene.lights, sgOptions());
      const CompareResult c = compare(ref, uber);
      WARN("uber sg vs reference sg, " << sizeName(s) << ": p99 rel " << c.p99_rel << ", max rel " << c.max_rel
                                         << ", mean rel " << c.mean_rel << ", PSNR " << c.psnr_db << " dB");
      CHECK(c.nan_b == 0);
      CHECK(c.inf_b == 0);
      CHECK(c.max_rel <= 5e-2);  // loose: the figures above are the report
    }
  }
}

TEST_CASE("uber output is finite, non-negative, sky exactly zero with A = 0 and lit pixels A = 1", "[pipeline]") {
  for (const Size& s : kSizes) {
    for (const bool sg : {false, true}) {
      DYNAMIC_SECTION("default scene " << sizeName(s) << (sg ? " sg" : " exact")) {
        const Scene& scene = defaultScene(s.w, s.h);
        const HdrImage uber = renderUber(scene.gbuffer, scene.lights, sg ? sgOptions() : RenderOptions{});
        CHECK(nonFiniteWords(uber) == 0);
        CHECK(negativeWords(uber) == 0);
        checkAlphaAndSky(scene.gbuffer, uber);
      }
    }
  }
}

TEST_CASE("uber statistics of the default scene count sky and shaded work consistently", "[pipeline]") {
  const Scene& scene = defaultScene(1280, 720);
  FrameStats st;
  const HdrImage uber = renderUber(scene.gbuffer, scene.lights, {}, &st);
  CHECK(st.tiles == uint64_t(20 * 12));          // ceil(1280 / 64) x ceil(720 / 64)
  CHECK(st.lights_in_file == scene.lights.lights.size());
  CHECK(st.lights_visible <= st.lights_in_file);
  CHECK(st.lights_visible > 0);
  // Every subtile of a non-sky tile is either shaded or skipped as all sky.
  CHECK(st.subtiles + st.subtiles_all_sky + st.tiles_all_sky * 8 == st.tiles * 8);
  CHECK(st.light_quads_att_skipped <= st.light_quads_tested);
  // Lit (light, pixel) pairs (att > 0 after the masks): without normal-cone culling the pipeline
  // evaluates the same pairs as the reference, up to pixels at the exact attenuation edge.
  RenderOptions sub;
  sub.cull = CullMode::Subtile;
  FrameStats ss;
  renderUber(scene.gbuffer, scene.lights, sub, &ss);
  ReferenceStats rs;
  HdrImage ref;
  std::string err;
  REQUIRE(renderReference(scene.gbuffer, scene.lights, {}, &ref, &rs, &err));
  INFO("uber (subtile cull) lit light-pixels " << ss.lit_light_pixels << ", full cull " << st.lit_light_pixels
                                               << ", reference " << rs.lit_light_pixels);
  CHECK(std::fabs(double(ss.lit_light_pixels) - double(rs.lit_light_pixels)) <= 1e-4 * double(rs.lit_light_pixels));
  CHECK(st.lit_light_pixels <= ss.lit_light_pixels);
}
