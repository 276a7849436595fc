// tests/test_bench_baselines.cpp — the bench's baseline rows give the right image: the static
// übershader and the plain float C++ peer against the double reference (and the übershader).
#include <string>

#include <catch2/catch.hpp>

#include "cli/bench_peer.h"
#include "overlay_runtime/frame_renderer.h"
#include "reference/reference_shader.h"
#include "scene/default_scene.h"
#include "scene/image_compare.h"
#include "tests/support/render_frame.h"

using namespace tileshade;

namespace {

const Scene& smallScene() {
  static const Scene s = makeDefaultScene(DefaultSceneParams{320, 180, 512, 3});
  return s;
}

HdrImage reference(const Scene& s) {
  HdrImage img;
  ReferenceStats rs;
  std::string err;
  REQUIRE(renderReference(s.gbuffer, s.lights, ReferenceOptions{}, &img, &rs, &err));
  return img;
}

CompareResult compareTo(const HdrImage& ref, const HdrImage& img) {
  CompareResult c;
  std::string err;
  REQUIRE(compareImages(toFloatImage(ref), toFloatImage(img), &c, &err));
  return c;
}

}  // namespace

TEST_CASE("static übershader gives the übershader's bits and meets the accuracy target", "[bench]") {
  const Scene& s = smallScene();
  RenderOptions stat;
  stat.static_uber = true;
  const HdrImage a = test::renderFrame(s, stat).image, u = test::renderFrame(s, RenderOptions{}).image;
  // Every term it evaluates beyond the übershader is an exact zero, so the sums are the same bits.
  CHECK(a.rgba == u.rgba);
  const CompareResult c = compareTo(reference(s), a);
  CHECK(c.nan_b == 0);
  CHECK(c.p99_rel <= 1e-3);
  CHECK(c.max_rel <= 4e-3);
  CHECK(c.pixels_above_floor > 320 * 180 / 4);
}

TEST_CASE("static übershader is refused outside uber mode with exact specular", "[bench]") {
  RenderOptions o;
  o.static_uber = true;
  o.specular_sg = true;
  std::string err;
  CHECK(FrameRenderer::create(o, &err) == nullptr);
  CHECK(err.find("static") != std::string::npos);
}

TEST_CASE("float C++ peer matches the reference within the accuracy target", "[bench]") {
  const Scene& s = smallScene();
  HdrImage img;
  cli::PeerStats ps;
  std::string err;
  REQUIRE(cli::renderPeerTiledDeferred(s.gbuffer, s.lights, 2, &img, &ps, &err));
  const CompareResult c = compareTo(reference(s), img);
  WARN("peer vs reference: p99 rel " << c.p99_rel << ", max rel " << c.max_rel);
  CHECK(c.nan_b == 0);
  CHECK(c.inf_b == 0);
  CHECK(c.p99_rel <= 1e-3);
  CHECK(c.max_rel <= 4e-3);
  CHECK(c.pixels_above_floor > 320 * 180 / 4);
  // It lights the same (pixel, light) pairs as the reference, up to float rounding at the edges.
  ReferenceStats rs;
  HdrImage ref;
  REQUIRE(renderReference(s.gbuffer, s.lights, ReferenceOptions{}, &ref, &rs, &err));
  CHECK(double(ps.lit_light_pixels) == Approx(double(rs.lit_light_pixels)).epsilon(1e-3));
}
